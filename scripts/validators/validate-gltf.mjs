#!/usr/bin/env node
// Validates glTF 2.0 files (.glb or .gltf) with the Khronos glTF-Validator.
// Usage: node validate-gltf.mjs FILE...
// Prints one summary line per file and every issue found (errors and warnings; infos and hints
// with --verbose); exits 1 when any file has an error, 2 on bad usage or an unreadable file.
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const kSeverity = ['error', 'warning', 'info', 'hint'];

const args = process.argv.slice(2);
const verbose = args.includes('--verbose');
const files = args.filter((a) => a !== '--verbose');
if (files.length === 0) {
    console.error('usage: validate-gltf.mjs [--verbose] FILE...');
    process.exit(2);
}

let failed = false;
for (const file of files) {
    let bytes;
    try {
        bytes = new Uint8Array(await readFile(file));
    } catch (e) {
        console.error(`${file}: cannot read: ${e.message}`);
        process.exit(2);
    }
    const report = await validator.validateBytes(bytes, {
        uri: path.basename(file),
        maxIssues: 0,  // no limit
        externalResourceFunction: (uri) =>
            readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))),
    });
    const n = report.issues;
    console.log(`${file}: ${n.numErrors} errors, ${n.numWarnings} warnings, ${n.numInfos} infos, ` +
                `${n.numHints} hints (glTF-Validator ${report.validatorVersion})`);
    for (const m of n.messages) {
        if (m.severity > 1 && !verbose) continue;
        console.log(`  ${kSeverity[m.severity]} ${m.code} at ${m.pointer ?? m.offset ?? ''}: ${m.message}`);
    }
    if (n.numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
