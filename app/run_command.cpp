// `sgfusion run PATH --out DIR [--model M | --no-gnn] [--sync] [--graph-every K]`: the online
// pipeline over a whole sequence (reconstruction here, the network in its own thread on a
// feature cache, predictions fused over time), writing the segmented map (segments.ply), the
// scene graph with fused class and predicate distributions and instances (graph.json), stage
// and prediction times (timing.json) and the export set.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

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
#include "engine/pipeline/pipeline_runner.h"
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
    bool sync = false;
    bool no_fusion = false;
    FusionOptions fusion;
    graph::InstanceRule instances = graph::InstanceRule::kAverageLinkage;
    float completion_radius_m = pipeline::OnlineParams{}.completion_radius_m;
    bool history = false;
    int graph_every = 0;
    std::string frame_log;  // --frame-log CSV (app/frame_log.h)
};

/// timing.json: the stage times plus the prediction updates' figures.
std::string TimingJson(const pipeline::SequenceRunResult& run,
                       const pipeline::PipelineRunner& runner) {
    nlohmann::json j = nlohmann::json::parse(run.timings.ToJson());
    if (runner.has_model()) {
        std::vector<double> total, copy, merge;
        long long discarded = 0;
        for (const pipeline::GnnUpdateRecord& u : runner.updates()) {
            total.push_back(u.stats.total_ms);
            copy.push_back(u.copy_ms);
            merge.push_back(u.merge_ms);
            discarded += u.discarded;
        }
        j["gnn"] = {{"mode", runner.online().sync ? "sync" : "thread"},
                    {"updates", runner.updates().size()},
                    {"update_median_ms", pipeline::Quantile(total, 0.5)},
                    {"update_p95_ms", pipeline::Quantile(total, 0.95)},
                    {"copy_median_ms", pipeline::Quantile(copy, 0.5)},
                    {"merge_median_ms", pipeline::Quantile(merge, 0.5)},
                    {"discarded_stale", discarded}};
    }
    return j.dump(2) + "\n";
}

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

    pipeline::OnlineParams online;
    online.sync = args.sync;
    online.fusion.enabled = !args.no_fusion;
    args.fusion.ApplyTo(&online.fusion);
    online.instance_rule = args.instances;
    online.completion_radius_m = args.completion_radius_m;
    online.history = args.history;
    pipeline::PipelineRunner runner(params, model ? &*model : nullptr, online);
    const pipeline::Pipeline& pipe = runner.pipeline();
    const std::filesystem::path dir(args.out);
    const std::string scan_id = pipeline::ScanIdFromPath(args.path);

    // --graph-every K: the graph as it stands after every K-th processed frame.
    int processed = 0;
    const auto every = [&](pipeline::PipelineRunner& r) {
        if (args.graph_every <= 0 || ++processed % args.graph_every != 0) return;
        const pipeline::GraphPredictions p = r.Predictions();
        const std::string name = fmt::format("graph_{:06d}.json", r.pipeline().frames());
        pipeline::WriteFilesAtomic(
            {{(dir / "graphs" / name).string(),
              Bytes(pipeline::GraphJson(r.pipeline().graph(), params, scan_id,
                                        r.pipeline().frames(), 1, model ? &p : nullptr,
                                        &source->Gravity()))}});
    };
    if (args.graph_every > 0) std::filesystem::create_directories(dir / "graphs");

    pipeline::SequenceRunResult run;
    FrameLog frame_log(args.frame_log);
    {
        FrameProgress progress;
        run = pipeline::RunSequence(
            *source, runner,
            [&](std::size_t done, std::size_t n) {
                progress.Show("run", done, n);
                frame_log.Record(done, pipe);
            },
            every);
    }
    if (run.timings.size() == 0) throw InputError(args.path, std::nullopt, "no readable frames");

    std::optional<pipeline::GraphPredictions> predictions;
    if (model) predictions = runner.Predictions();
    pipeline::WriteFilesAtomic({
        {(dir / "segments.ply").string(), pipeline::SegmentsPly(pipe.map())},
        {(dir / "graph.json").string(),
         Bytes(pipeline::GraphJson(pipe.graph(), params, scan_id, pipe.frames(), 1,
                                   predictions ? &*predictions : nullptr, &source->Gravity(),
                                   &run.trajectory))},
        {(dir / "timing.json").string(), Bytes(TimingJson(run, runner))},
    });

    frame_log.Write();

    const pipeline::StageSummary total = run.timings.Summary(pipeline::kStageNames.size() - 1);
    std::cout << fmt::format(
        "wrote {}: segments.ply ({} stable surfels), graph.json ({} segments, {} edges{}), "
        "timing.json ({} frames{}, median {:.1f} ms per frame)\n",
        args.out, pipe.map().StableCount(), pipe.graph().nodes().size(),
        pipe.graph().neighbours().EdgeCount(),
        predictions ? fmt::format(", {} predicted by {}, {} completed from them",
                                  predictions->node_probs.size(), predictions->model_id,
                                  predictions->completed.size())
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
    cmd->add_flag("--sync", args->sync,
                  "predict inline on the reconstruction thread (deterministic output)");
    cmd->add_flag("--no-fusion", args->no_fusion,
                  "keep only each node's and edge's latest prediction (no running average)")
        ->excludes(no_gnn);
    AddFusionOptions(*cmd, args->fusion)->excludes(no_gnn);
    AddInstanceOption(*cmd, args->instances)->excludes(no_gnn);
    AddCompletionOption(*cmd, args->completion_radius_m)->excludes(no_gnn);
    cmd->add_flag("--history", args->history,
                  "graph.json lists every segment's fused class after each update");
    cmd->add_option("--graph-every", args->graph_every,
                    "also write graphs/graph_NNNNNN.json after every K-th frame (K > 0)")
        ->check(PositiveCheck());
    cmd->add_option("--frame-log", args->frame_log,
                    "also write a CSV row per frame: time, map size, memory (long runs)");
    AddSourceOptions(*cmd, args->source);
    cmd->callback([args, &run] { run = [args] { return RunRun(*args); }; });
}

}  // namespace sgf::app
