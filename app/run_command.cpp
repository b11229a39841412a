// `sgfusion run PATH --out DIR [--model M | --no-gnn]`: the pipeline over a whole sequence,
// writing the segmented map (segments.ply), the scene graph with the network's class and
// predicate distributions (graph.json) and stage times (timing.json).
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "app/command.h"
#include "app/frame_log.h"
#include "app/frame_progress.h"
#include "engine/core/error.h"
#include "engine/core/interrupt.h"
#include "engine/export/export_set.h"
#include "engine/gnn/model.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/run_outputs.h"
#include "engine/pipeline/sequence_run.h"

namespace sgf::app {
namespace {

struct RunArgs {
    std::string path;
    std::string out;
    std::string model;
    io::SourceOptions source;
    PipelineOptions pipeline;
    bool sync = false;      // the only mode so far: the threaded runner is a later issue
    std::string frame_log;  // --frame-log CSV (app/frame_log.h)
};

std::vector<std::uint8_t> Bytes(const std::string& text) { return {text.begin(), text.end()}; }

int RunRun(const RunArgs& args) {
    const pipeline::PipelineParams params = MakePipelineParams(args.pipeline);
    InstallInterruptHandlers();  // Ctrl-C stops between frames and writes, exit status 130

    auto source = io::OpenFrameSource(args.path, args.source);
    pipeline::PrepareOutputDir(args.out);
    // Load the model before any work: a missing or broken model is an error, never an empty graph.
    std::optional<gnn::Model> model;
    if (!args.pipeline.no_gnn) {
        model.emplace(LoadInferenceModel(args.model));
    }

    pipeline::Pipeline pipe(params);
    pipeline::SequenceRunResult run;
    FrameLog frame_log(args.frame_log);
    {
        FrameProgress progress;
        run = pipeline::RunSequence(*source, pipe, [&](std::size_t done, std::size_t n) {
            progress.Show("run", done, n);
            frame_log.Record(done, pipe);
        });
    }
    if (run.timings.size() == 0) throw InputError(args.path, std::nullopt, "no readable frames");

    const std::filesystem::path dir(args.out);
    const std::string scan_id = pipeline::ScanIdFromPath(args.path);
    // Until the online GNN thread lands, the network predicts once on the final graph.
    std::optional<pipeline::GraphPredictions> predictions;
    if (model) predictions = pipeline::PredictGraph(pipe.map(), pipe.graph(), *model);
    pipeline::WriteFilesAtomic({
        {(dir / "segments.ply").string(), pipeline::SegmentsPly(pipe.map())},
        {(dir / "graph.json").string(),
         Bytes(pipeline::GraphJson(pipe.graph(), params, scan_id, pipe.frames(), 1,
                                   predictions ? &*predictions : nullptr))},
        {(dir / "timing.json").string(), Bytes(run.timings.ToJson())},
    });

    frame_log.Write();

    const pipeline::StageSummary total = run.timings.Summary(pipeline::kStageNames.size() - 1);
    std::cout << fmt::format(
        "wrote {}: segments.ply ({} stable surfels), graph.json ({} segments, {} edges{}), "
        "timing.json ({} frames{}, median {:.1f} ms per frame)\n",
        args.out, pipe.map().StableCount(), pipe.graph().nodes().size(),
        pipe.graph().neighbours().EdgeCount(),
        predictions ? fmt::format(", {} predicted by {}", predictions->node_probs.size(),
                                  predictions->model_id)
                    : std::string(),
        run.timings.size(),
        run.skipped_frames > 0 ? fmt::format(", {} skipped", run.skipped_frames) : "",
        total.median_ms);
    std::cout << exporter::ExportResult(args.out, args.out).Describe() << "\n";
    return 0;
}

}  // namespace

void RegisterRunCommand(CLI::App& app, CommandRun& run) {
    auto args = std::make_shared<RunArgs>();
    CLI::App* cmd = app.add_subcommand(
        "run", "Run the pipeline over a sequence: segments.ply, graph.json, timing.json");
    cmd->add_option("PATH", args->path, "sequence folder or .sens file")->required();
    cmd->add_option("--out", args->out, "output folder (created)")->required();
    CLI::Option* no_gnn = AddPipelineOptions(
        *cmd, args->pipeline, "reconstruction, segments and neighbour graph only (no predictions)");
    cmd->add_option("--model", args->model, "model (X.pt or X.json; default: the shipped one)")
        ->excludes(no_gnn);
    cmd->add_flag("--sync", args->sync, "process synchronously on one thread (the default now)");
    cmd->add_option("--frame-log", args->frame_log,
                    "also write a CSV row per frame: time, map size, memory (long runs)");
    AddSourceOptions(*cmd, args->source);
    cmd->callback([args, &run] { run = [args] { return RunRun(*args); }; });
}

}  // namespace sgf::app
