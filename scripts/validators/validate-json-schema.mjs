#!/usr/bin/env node
// Validates JSON files against a JSON Schema (draft 2020-12) with Ajv in strict mode, so a
// schema with unknown keywords is itself an error.
// Usage: node validate-json-schema.mjs SCHEMA FILE...
// Prints "FILE: valid" or every violation; exits 1 when a file violates the schema, 2 on bad
// usage, an unreadable file or an invalid schema.
import { readFile } from 'node:fs/promises';
import Ajv2020 from 'ajv/dist/2020.js';

const [schemaPath, ...files] = process.argv.slice(2);
if (!schemaPath || files.length === 0) {
    console.error('usage: validate-json-schema.mjs SCHEMA FILE...');
    process.exit(2);
}

async function readJson(file) {
    try {
        return JSON.parse(await readFile(file, 'utf8'));
    } catch (e) {
        console.error(`${file}: ${e.message}`);
        process.exit(2);
    }
}

const ajv = new Ajv2020({ allErrors: true, strict: true });
let validate;
try {
    validate = ajv.compile(await readJson(schemaPath));
} catch (e) {
    console.error(`${schemaPath}: invalid schema: ${e.message}`);
    process.exit(2);
}

let failed = false;
for (const file of files) {
    if (validate(await readJson(file))) {
        console.log(`${file}: valid`);
        continue;
    }
    failed = true;
    for (const e of validate.errors) {
        console.log(`${file}: ${e.instancePath || '/'} ${e.message} ${JSON.stringify(e.params)}`);
    }
}
process.exit(failed ? 1 : 0);
