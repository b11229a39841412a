// `sgfusion bench PATH --no-gnn [--json FILE]`: per-stage timing, throughput and memory of the
// synchronous pipeline. Processing time excludes read/decode, which is reported on its own.
#include <fmt/format.h>
#include <sched.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/command.h"
#include "app/frame_progress.h"
#include "engine/core/error.h"
#include "engine/io/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/sequence_run.h"

namespace sgf::app {
namespace {

struct BenchArgs {
    std::string path;
    std::string json;
    io::SourceOptions source;
    PipelineOptions pipeline;
    bool pin = true;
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

int RunBench(const BenchArgs& args) {
    if (!args.pipeline.no_gnn) {
        throw UsageError("bench times reconstruction and graph only so far (use --no-gnn)");
    }
    const pipeline::PipelineParams params = MakePipelineParams(args.pipeline);
    auto source = io::OpenFrameSource(args.path, args.source);
    const int cpu = args.pin ? PinToCurrentCpu() : -1;

    pipeline::Pipeline pipe(params);
    pipeline::SequenceRunResult run;
    {
        FrameProgress progress;
        run = pipeline::RunSequence(*source, pipe, [&progress](std::size_t done, std::size_t n) {
            progress.Show("bench", done, n);
        });
    }
    if (run.timings.size() == 0) throw InputError(args.path, std::nullopt, "no readable frames");
    const BenchReport report = Report(args, pipe, run.timings, cpu);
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
    AddPipelineOptions(*cmd, args->pipeline, "time reconstruction and graph layer only");
    cmd->add_option("--json", args->json, "also write the figures to this JSON file");
    cmd->add_flag("!--no-pin", args->pin, "do not pin the process to one CPU");
    AddSourceOptions(*cmd, args->source);
    cmd->callback([args, &run] { run = [args] { return RunBench(*args); }; });
}

}  // namespace sgf::app
