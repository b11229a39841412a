// `sgfusion export`: the labelled glTF and the scene-graph files of a result folder, or the whole
// pipeline plus export for a list of sequences (formats in docs/FORMATS.md).
//   export RESULT_DIR [--glb FILE] [--out DIR] [--surfels-as-discs]
//   export --list FILE --out DIR [--shard I/N] [--jobs J] [--model M | --no-gnn] [source options]
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "app/command.h"
#include "app/export_batch.h"
#include "engine/core/interrupt.h"
#include "engine/export/export_set.h"

namespace sgf::app {
namespace {

struct ExportArgs {
    std::string result;
    std::string glb;
    BatchArgs batch;  // --out, --list, --shard, --jobs, --model, exports, source, pipeline
};

int RunExport(const ExportArgs& args, const CLI::App& cmd) {
    const BatchArgs& b = args.batch;
    // Ctrl-C stops between frames, scans and file writes; finished outputs stay, status 130.
    InstallInterruptHandlers();
    if (args.result.empty() == b.list.empty()) {
        throw UsageError("give a RESULT_DIR or --list FILE (one of them)");
    }
    if (!b.list.empty()) {
        if (!args.glb.empty()) throw UsageError("--glb is for RESULT_DIR; batches write scene.glb");
        if (b.out.empty()) throw UsageError("--list needs --out DIR");
        return RunExportBatch(b);
    }
    for (const char* batch_only :
         {"--shard", "--jobs", "--model", "--no-gnn", "--working-level", "--params"}) {
        if (cmd.count(batch_only) > 0) {
            throw UsageError(std::string(batch_only) + " is for --list batches");
        }
    }
    if (!args.glb.empty()) {
        const exporter::ExportSummary s = exporter::ExportGlb(args.result, args.glb, b.exports.glb);
        std::cout << "wrote " << args.glb << " (" << s.surfels << " surfels, " << s.segments
                  << " segments in " << s.instances << " instances"
                  << (b.exports.glb.surfels_as_discs ? ", discs" : ", points") << ")\n";
    }
    // The whole set goes to --out, or into the result folder when neither --glb nor --out is given.
    if (!b.out.empty() || args.glb.empty()) {
        const std::string out = b.out.empty() ? args.result : b.out;
        std::cout << exporter::ExportResult(args.result, out, b.exports).Describe() << "\n";
    }
    return 0;
}

}  // namespace

void RegisterExportCommand(CLI::App& app, CommandRun& run) {
    auto args = std::make_shared<ExportArgs>();
    CLI::App* cmd = app.add_subcommand(
        "export",
        "Labelled glTF (scene.glb), graph.dot/.svg/.png, 3DSSG objects.json/relationships.json, "
        "predictions.json and semantic.ply from a result folder; or run and export a list of "
        "sequences");
    cmd->add_option("RESULT_DIR", args->result,
                    "a result folder of `sgfusion run` (segments.ply, graph.json)");
    cmd->add_option("--glb", args->glb, "write only the glTF binary, to this file");
    cmd->add_option("--out", args->batch.out,
                    "write the whole set into this folder (created); with --list: one subfolder "
                    "per scan");
    cmd->add_flag("--surfels-as-discs", args->batch.exports.glb.surfels_as_discs,
                  "surfels as oriented discs (triangles) instead of points, for ordinary viewers");
    cmd->add_option("--disc-sides", args->batch.exports.glb.disc_sides,
                    "triangles per disc with --surfels-as-discs")
        ->check(CLI::Range(3, 32));
    cmd->add_option("--graph-max-edges", args->batch.exports.graph.max_drawn_edges,
                    "draw at most this many edges with predicates in graph.dot/.svg/.png, the "
                    "most probable")
        ->check(PositiveCheck());
    cmd->add_option("--list", args->batch.list,
                    "batch: a text file with one sequence path per line ('#' comments)");
    cmd->add_option("--shard", args->batch.shard,
                    "batch: shard I of N (0 <= I < N), round-robin over the listed scans");
    cmd->add_option("--jobs", args->batch.jobs, "batch: scans run in parallel")
        ->check(PositiveCheck());
    CLI::Option* no_gnn = AddPipelineOptions(
        *cmd, args->batch.pipeline, "batch: reconstruction and graph only (no predictions)");
    cmd->add_option("--model", args->batch.model,
                    "batch: model (X.pt or X.json; default: the shipped one)")
        ->excludes(no_gnn);
    AddSourceOptions(*cmd, args->batch.source);
    cmd->callback([args, cmd, &run] { run = [args, cmd] { return RunExport(*args, *cmd); }; });
}

}  // namespace sgf::app
