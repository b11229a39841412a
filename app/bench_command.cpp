// `sgfusion bench PATH [--no-gnn] [--json FILE] [--plot PNG]`: per-stage timing, throughput and
// memory of the pipeline, and of the scene graph network's incremental updates (the paper's
// supplementary runtime table and figure). Processing time excludes read/decode, which is
// reported on its own. With the network, two passes: the online runner with its GNN thread,
// unpinned (end-to-end frames per second), then everything inline on one pinned core, each
// update compared with a full recompute of the same graph.
#include <fmt/format.h>
#include <sched.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "app/command.h"
#include "app/frame_progress.h"
#include "engine/core/error.h"
#include "engine/gnn/blas_kernels.h"
#include "engine/io/image_io.h"
#include "engine/io/plot.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/pipeline_runner.h"
#include "engine/pipeline/sequence_run.h"

namespace sgf::app {
namespace {

struct BenchArgs {
    std::string path;
    std::string json;
    io::SourceOptions source;
    PipelineOptions pipeline;
    std::string model;
    std::string plot;
    int full_every = 1;
    bool pin = true;
};

/// Figures of the network passes.
struct GnnBench {
    std::vector<pipeline::GnnUpdateRecord> updates;  // pinned, inline pass
    std::vector<double> full_ms;                     // full recompute, per compared update
    std::vector<double> full_frames;
    std::vector<double> compared_update_ms;  // the incremental update of those
    // Multiply-adds of the network's matrix products of the same pairs (UpdateStats)
    std::vector<double> full_products, compared_update_products;
    // Taking the fused predictions with label completion (PipelineRunner::Predictions) after
    // each update, as the viewer does
    std::vector<double> predictions_ms;
    int thread_frames = 0;
    double thread_wall_s = 0.0;
    std::size_t thread_updates = 0;
    long long thread_discarded = 0;
};

// Peak resident set size (VmHWM), MiB; 0 when /proc is unavailable.
double PeakRssMb() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("VmHWM:", 0) != 0) continue;
        std::istringstream s(line.substr(6));
        double kb = 0.0;
        s >> kb;
        return kb / 1024.0;
    }
    return 0.0;
}

// Pins the process to the CPU it runs on, so every stage is timed on one core; -1 on failure.
int PinToCurrentCpu() {
    const int cpu = sched_getcpu();
    if (cpu < 0) return -1;
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    return sched_setaffinity(0, sizeof(set), &set) == 0 ? cpu : -1;
}

// Share of stable surfels in graph nodes with at least `min_surfels` stable surfels.
double LargeSegmentShare(const pipeline::Pipeline& pipe, int* large_segments) {
    std::size_t in_large = 0;
    *large_segments = 0;
    for (const auto& [id, p] : pipe.graph().nodes()) {
        if (p.surfel_count < pipe.params().graph.min_surfels) continue;
        ++*large_segments;
        in_large += static_cast<std::size_t>(p.surfel_count);
    }
    const std::size_t stable = pipe.map().StableCount();
    return stable == 0 ? 0.0 : static_cast<double>(in_large) / static_cast<double>(stable);
}

struct BenchReport {
    nlohmann::json json;
    std::string text;
};

double Mean(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

/// Full recompute against incremental update over the compared pairs, per pair and in total,
/// over all of them and over the second half (the steady state).
struct Comparison {
    std::vector<double> ratio, steady;
    double total = 0.0, steady_total = 0.0;  // sum of the full ones over that of the updates
};

Comparison Compare(const std::vector<double>& full, const std::vector<double>& update) {
    Comparison c;
    double full_sum = 0.0, update_sum = 0.0, steady_full_sum = 0.0, steady_update_sum = 0.0;
    for (std::size_t k = 0; k < full.size(); ++k) {
        if (update[k] <= 0.0) continue;
        c.ratio.push_back(full[k] / update[k]);
        full_sum += full[k];
        update_sum += update[k];
        if (2 * k >= full.size()) {
            c.steady.push_back(c.ratio.back());
            steady_full_sum += full[k];
            steady_update_sum += update[k];
        }
    }
    c.total = update_sum > 0.0 ? full_sum / update_sum : 0.0;
    c.steady_total = steady_update_sum > 0.0 ? steady_full_sum / steady_update_sum : 0.0;
    return c;
}

/// The network's part of the report: JSON and the paper's table as text.
void AddGnnReport(const GnnBench& g, nlohmann::json* json, std::string* text) {
    std::vector<double> total, nodes, edges, unchanged, products;
    std::vector<double> count[5], ms[5];
    for (const pipeline::GnnUpdateRecord& u : g.updates) {
        const gnn::UpdateStats& s = u.stats;
        total.push_back(s.total_ms);
        products.push_back(static_cast<double>(s.multiply_adds));
        nodes.push_back(s.nodes);
        edges.push_back(s.edges);
        count[0].push_back(s.node_features);
        unchanged.push_back(s.unchanged_fed);
        ms[0].push_back(s.node_ms);
        count[1].push_back(s.edge_features);
        ms[1].push_back(s.edge_ms);
        for (std::size_t l = 0; l < 2 && l < s.layer_nodes.size(); ++l) {
            count[2 + l].push_back(s.layer_nodes[l] + s.layer_edges[l]);
            ms[2 + l].push_back(s.layer_ms[l]);
        }
        count[4].push_back(s.class_predictions + s.predicate_predictions);
        ms[4].push_back(s.heads_ms);
    }
    const Comparison timed = Compare(g.full_ms, g.compared_update_ms);
    // The same for the matrix products: the compute the cache saves, free of timing noise and
    // of bookkeeping.
    const Comparison products_saved = Compare(g.full_products, g.compared_update_products);
    // The graph grows over the sequence: the update median of each third of the updates.
    const std::array<double, 3> thirds = pipeline::ThirdMedians(total);
    static const char* kRows[5] = {"node_features", "edge_features", "gnn_layer_1", "gnn_layer_2",
                                   "predictions"};
    nlohmann::json table = nlohmann::json::object();
    std::string rows;
    for (int r = 0; r < 5; ++r) {
        table[kRows[r]] = {{"computed_mean", Mean(count[r])}, {"ms_mean", Mean(ms[r])}};
        rows += fmt::format("  {:<20} {:>10.1f} {:>9.2f}\n", kRows[r], Mean(count[r]), Mean(ms[r]));
    }
    const double thread_fps =
        g.thread_wall_s > 0.0 ? static_cast<double>(g.thread_frames) / g.thread_wall_s : 0.0;
    (*json)["fps"] = thread_fps;
    (*json)["gnn"] = {
        {"updates", g.updates.size()},
        {"graph_nodes_median", pipeline::Quantile(nodes, 0.5)},
        {"graph_edges_median", pipeline::Quantile(edges, 0.5)},
        {"update_median_ms", pipeline::Quantile(total, 0.5)},
        {"update_p95_ms", pipeline::Quantile(total, 0.95)},
        {"update_ms_thirds", {thirds[0], thirds[1], thirds[2]}},
        {"full_median_ms", pipeline::Quantile(g.full_ms, 0.5)},
        {"full_vs_update_median", pipeline::Quantile(timed.ratio, 0.5)},
        {"full_vs_update_steady_median", pipeline::Quantile(timed.steady, 0.5)},
        {"full_vs_update_total", timed.total},
        {"full_vs_update_steady_total", timed.steady_total},
        {"update_multiply_adds_mean", Mean(products)},
        {"full_multiply_adds_mean", Mean(g.full_products)},
        {"full_vs_update_products_median", pipeline::Quantile(products_saved.ratio, 0.5)},
        {"full_vs_update_products_steady_median", pipeline::Quantile(products_saved.steady, 0.5)},
        {"per_update", table},
        {"predictions_median_ms", pipeline::Quantile(g.predictions_ms, 0.5)},
        {"predictions_p95_ms", pipeline::Quantile(g.predictions_ms, 0.95)},
        {"fed_unchanged_mean", Mean(unchanged)},
        {"thread",
         {{"frames", g.thread_frames},
          {"wall_s", g.thread_wall_s},
          {"fps", thread_fps},
          {"updates", g.thread_updates},
          {"discarded_stale", g.thread_discarded}}}};
    const gnn::BlasKernels blas = gnn::CurrentBlasKernels();
    (*json)["gnn"]["blas"] = {
        {"library", blas.library}, {"core", blas.core}, {"coretype_env", blas.forced}};
    *text += fmt::format(
        "network updates (inline, same core): {} updates, graph median {:.0f} nodes / {:.0f} "
        "directed edges\n  matrix products on   {}\n  {:<20} {:>10} {:>9}\n{}"
        "  fed but unchanged    {:>10.1f}           (inputs as cached: not encoded again)\n"
        "  update total         median {:.2f} ms, p95 {:.2f} ms (median by thirds {:.2f} / {:.2f} /"
        " {:.2f} ms)\n"
        "  full recompute       median {:.2f} ms ({} compared; full / incremental median {:.1f}x,"
        " steady state {:.1f}x; in total {:.1f}x, steady state {:.1f}x)\n"
        "  matrix products      update mean {:.1f} M multiply-adds, full recompute mean {:.1f} M"
        " (full / incremental median {:.1f}x, steady state {:.1f}x)\n"
        "  predictions taken    median {:.2f} ms, p95 {:.2f} ms (fused state and label completion,"
        " after each update)\n"
        "end to end with the GNN thread: {:.1f} fps ({} frames in {:.1f} s, {} updates)\n",
        g.updates.size(), pipeline::Quantile(nodes, 0.5), pipeline::Quantile(edges, 0.5),
        gnn::DescribeBlasKernels(blas), "per update", "computed", "ms (mean)", rows,
        Mean(unchanged), pipeline::Quantile(total, 0.5), pipeline::Quantile(total, 0.95), thirds[0],
        thirds[1], thirds[2], pipeline::Quantile(g.full_ms, 0.5), g.full_ms.size(),
        pipeline::Quantile(timed.ratio, 0.5), pipeline::Quantile(timed.steady, 0.5), timed.total,
        timed.steady_total, 1e-6 * Mean(products), 1e-6 * Mean(g.full_products),
        pipeline::Quantile(products_saved.ratio, 0.5),
        pipeline::Quantile(products_saved.steady, 0.5), pipeline::Quantile(g.predictions_ms, 0.5),
        pipeline::Quantile(g.predictions_ms, 0.95), thread_fps, g.thread_frames, g.thread_wall_s,
        g.thread_updates);
}

/// Prediction time over the sequence (the paper's runtime figure).
void WriteGnnPlot(const GnnBench& g, const std::string& path) {
    io::PlotSeries inc{"incremental update", {}, {}, {31, 119, 180}};
    for (const pipeline::GnnUpdateRecord& u : g.updates) {
        inc.x.push_back(u.frame);
        inc.y.push_back(u.stats.total_ms);
    }
    io::PlotSeries full{"full recompute", g.full_frames, g.full_ms, {214, 39, 40}};
    io::WritePng(path, io::LinePlot("scene graph prediction time per update", "frame",
                                    "milliseconds", {full, inc}));
}

BenchReport Report(const BenchArgs& args, const pipeline::Pipeline& pipe,
                   const pipeline::TimingLog& log, int cpu) {
    const auto& g = pipe.inseg().geometry();
    const double total_ms = log.TotalProcessingMs();
    const double fps = total_ms > 0.0 ? 1000.0 * static_cast<double>(log.size()) / total_ms : 0.0;
    const auto thirds = log.ProcessingThirds();
    int large = 0;
    const double share = LargeSegmentShare(pipe, &large);
    BenchReport r;
    nlohmann::json stages = nlohmann::json::object();
    std::string rows;
    for (std::size_t k = 0; k < pipeline::kStageNames.size(); ++k) {
        const pipeline::StageSummary s = log.Summary(k);
        stages[pipeline::kStageNames[k]] = {{"median_ms", s.median_ms}, {"p95_ms", s.p95_ms}};
        rows += fmt::format("  {:<20} {:>9.2f} {:>9.2f}\n", pipeline::kStageNames[k], s.median_ms,
                            s.p95_ms);
    }
    r.json = {{"path", args.path},
              {"frames", log.size()},
              {"fps", fps},
              {"stages", stages},
              {"peak_rss_mb", PeakRssMb()},
              {"surfels", pipe.map().size()},
              {"stable_surfels", pipe.map().StableCount()},
              {"segments", pipe.map().SegmentCount()},
              {"graph_nodes", pipe.graph().nodes().size()},
              {"graph_edges", pipe.graph().neighbours().EdgeCount()},
              {"large_segments", large},
              {"large_segment_stable_share", share},
              {"working_level", pipe.params().recon.pyramid.working_level},
              {"working_size", {g.width(), g.height()}},
              {"frame_ms_thirds", {thirds[0], thirds[1], thirds[2]}},
              {"pinned_cpu", cpu}};
    r.text = fmt::format(
        "bench {}: {} frames, working size {}x{} (level {}), {}\n"
        "  {:<20} {:>9} {:>9}\n{}"
        "  (processing = everything but read_decode)\n"
        "fps (processing)        {:.1f}\n"
        "frame ms by thirds      {:.2f} / {:.2f} / {:.2f} (median of first, middle, last third)\n"
        "surfels                 {} ({} stable)\n"
        "segments                {} ({} with >= {} stable surfels, holding {:.1f}% of them)\n"
        "graph                   {} nodes, {} edges\n"
        "peak RSS                {:.1f} MB\n",
        args.path, log.size(), g.width(), g.height(), pipe.params().recon.pyramid.working_level,
        cpu >= 0 ? fmt::format("pinned to CPU {}", cpu) : std::string("not pinned"), "stage",
        "median ms", "p95 ms", rows, fps, thirds[0], thirds[1], thirds[2], pipe.map().size(),
        pipe.map().StableCount(), pipe.map().SegmentCount(), large, pipe.params().graph.min_surfels,
        100.0 * share, pipe.graph().nodes().size(), pipe.graph().neighbours().EdgeCount(),
        PeakRssMb());
    return r;
}

/// Pass 1: the online runner with its GNN thread, unpinned, timed end to end (read included).
void ThreadPass(const BenchArgs& args, const pipeline::PipelineParams& params,
                const gnn::Model& model, GnnBench* g) {
    auto source = io::OpenFrameSource(args.path, args.source);
    pipeline::PipelineRunner runner(params, &model, pipeline::OnlineParams{});
    const auto start = std::chrono::steady_clock::now();
    pipeline::SequenceRunResult run;
    {
        FrameProgress progress;
        run = pipeline::RunSequence(*source, runner, [&](std::size_t done, std::size_t n) {
            progress.Show("bench (GNN thread)", done, n);
        });
    }
    g->thread_wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    g->thread_frames = static_cast<int>(run.timings.size());
    g->thread_updates = runner.updates().size();
    for (const auto& u : runner.updates()) g->thread_discarded += u.discarded;
}

int RunBench(const BenchArgs& args) {
    const pipeline::PipelineParams params = MakePipelineParams(args.pipeline);
    auto source = io::OpenFrameSource(args.path, args.source);
    std::optional<gnn::Model> model;
    std::optional<GnnBench> gnn_bench;
    if (!args.pipeline.no_gnn) {
        model.emplace(LoadInferenceModel(args.model));
        gnn_bench.emplace();
        ThreadPass(args, params, *model, &*gnn_bench);
    }
    const int cpu = args.pin ? PinToCurrentCpu() : -1;

    // The pinned pass: reconstruction stages, and each update next to a full recompute.
    pipeline::OnlineParams online;
    online.sync = true;
    pipeline::PipelineRunner runner(params, model ? &*model : nullptr, online);
    std::size_t seen = 0;
    const auto compare = [&](pipeline::PipelineRunner& r) {
        if (!gnn_bench || r.updates().size() == seen) return;
        seen = r.updates().size();
        const auto taken = std::chrono::steady_clock::now();
        const pipeline::GraphPredictions predictions = r.Predictions();
        gnn_bench->predictions_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - taken)
                .count());
        if ((seen - 1) % static_cast<std::size_t>(args.full_every) != 0) return;
        const gnn::UpdateStats full = r.RecomputeCached().stats;
        const gnn::UpdateStats& update = r.updates().back().stats;
        gnn_bench->full_ms.push_back(full.total_ms);
        gnn_bench->full_frames.push_back(r.updates().back().frame);
        gnn_bench->compared_update_ms.push_back(update.total_ms);
        gnn_bench->full_products.push_back(static_cast<double>(full.multiply_adds));
        gnn_bench->compared_update_products.push_back(static_cast<double>(update.multiply_adds));
    };
    pipeline::SequenceRunResult run;
    {
        FrameProgress progress;
        run = pipeline::RunSequence(
            *source, runner,
            [&progress](std::size_t done, std::size_t n) { progress.Show("bench", done, n); },
            compare);
    }
    if (run.timings.size() == 0) throw InputError(args.path, std::nullopt, "no readable frames");
    BenchReport report = Report(args, runner.pipeline(), run.timings, cpu);
    if (gnn_bench) {
        gnn_bench->updates = runner.updates();
        report.json["processing_fps"] = report.json["fps"];
        AddGnnReport(*gnn_bench, &report.json, &report.text);
        if (!args.plot.empty()) WriteGnnPlot(*gnn_bench, args.plot);
    }
    if (!args.json.empty()) io::WriteFileAtomic(args.json, report.json.dump(2) + "\n");
    std::cout << report.text;
    return 0;
}

}  // namespace

void RegisterBenchCommand(CLI::App& app, CommandRun& run) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* cmd = app.add_subcommand(
        "bench", "Per-stage timing, throughput and memory of the pipeline over a sequence");
    cmd->add_option("PATH", args->path, "sequence folder or .sens file")->required();
    CLI::Option* no_gnn =
        AddPipelineOptions(*cmd, args->pipeline, "time reconstruction and graph layer only");
    cmd->add_option("--model", args->model, "model (X.pt or X.json; default: the shipped one)")
        ->excludes(no_gnn);
    cmd->add_option("--plot", args->plot, "write prediction time per update as a PNG plot")
        ->excludes(no_gnn);
    cmd->add_option("--full-every", args->full_every,
                    "compare every N-th update with a full recompute (default 1)")
        ->check(PositiveCheck())
        ->excludes(no_gnn);
    cmd->add_option("--json", args->json, "also write the figures to this JSON file");
    cmd->add_flag("!--no-pin", args->pin, "do not pin the process to one CPU");
    AddSourceOptions(*cmd, args->source);
    cmd->callback([args, &run] { run = [args] { return RunBench(*args); }; });
}

}  // namespace sgf::app
