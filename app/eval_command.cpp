// `sgfusion eval --segments --data DIR [--json FILE]`: segmentation quality of the pipeline's
// surfel segments against the ground truth of generated scenes (engine/eval).
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>

#include "app/command.h"
#include "app/frame_progress.h"
#include "engine/eval/gt_scene.h"
#include "engine/eval/segment_quality.h"
#include "engine/io/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/sequence_run.h"
#include "engine/synth/stats.h"

namespace sgf::app {
namespace {

struct EvalArgs {
    std::string data;
    std::string json_path;
    bool segments = false;
    io::SourceOptions source;
    eval::GtSurfaceParams gt;
    eval::SegmentQualityParams quality;
};

nlohmann::json QualityJson(const eval::SegmentQuality& q) {
    return {{"purity", q.purity},
            {"undersegmentation", q.undersegmentation},
            {"coverage", q.coverage},
            {"matched_surfel_share", q.matched_surfel_share},
            {"unassigned_share", q.unassigned_share},
            {"segments", q.segments},
            {"surfels", q.surfels},
            {"instances", q.instances.size()}};
}

std::string QualityLine(const std::string& name, const eval::SegmentQuality& q) {
    return fmt::format(
        "{:<14} purity {:.3f}  under-seg {:.3f}  coverage {:.3f}  matched {:.3f}  "
        "({} segments, {} surfels)",
        name, q.purity, q.undersegmentation, q.coverage, q.matched_surfel_share, q.segments,
        q.surfels);
}

eval::SegmentQuality EvaluateScene(const std::string& folder, const EvalArgs& args) {
    auto source = io::OpenFrameSource(folder, args.source);
    pipeline::Pipeline pipe;
    FrameProgress progress;
    pipeline::RunSequence(*source, pipe, [&](std::size_t done, std::size_t total) {
        progress.Show(folder.c_str(), done, total);
    });
    progress.Clear();
    // Stable surfels with their (merge-resolved) segment ids.
    const recon::SurfelMap& map = pipe.map();
    std::vector<Eigen::Vector3f> positions;
    std::vector<std::int64_t> labels;
    for (std::size_t i = 0; i < map.size(); ++i) {
        if (!map.stable(i)) continue;
        positions.push_back(map.positions()[i]);
        labels.push_back(pipe.inseg().ResolveSegment(map.label(i)).value());
    }
    return eval::EvaluateSegments(eval::LoadGtSurface(folder, args.gt), positions, labels,
                                  args.quality);
}

int RunEval(const EvalArgs& args) {
    if (!args.segments) {
        throw UsageError(
            "only --segments is available yet (scene-graph metrics "
            "come with the network)");
    }
    const std::vector<std::string> folders = synth::ListSceneFolders(args.data);
    if (folders.empty()) throw InputError(args.data, std::nullopt, "no generated scenes in it");
    std::vector<eval::SegmentQuality> per_scene;
    nlohmann::json scenes = nlohmann::json::array();
    for (const std::string& folder : folders) {
        per_scene.push_back(EvaluateScene(folder, args));
        std::cout << QualityLine(std::filesystem::path(folder).filename().string(),
                                 per_scene.back())
                  << "\n";
        nlohmann::json entry = QualityJson(per_scene.back());
        entry["scene"] = std::filesystem::path(folder).filename().string();
        scenes.push_back(entry);
    }
    const eval::SegmentQuality all = eval::Combine(per_scene);
    std::cout << QualityLine("all", all) << "\n";
    if (!args.json_path.empty()) {
        nlohmann::json j = QualityJson(all);
        j["scenes"] = scenes;
        io::WriteFileAtomic(args.json_path, j.dump(2) + "\n");
    }
    return 0;
}

}  // namespace

void RegisterEvalCommand(CLI::App& app, CommandRun& run) {
    auto args = std::make_shared<EvalArgs>();
    CLI::App* cmd = app.add_subcommand(
        "eval",
        "Score the pipeline on generated scenes with ground truth (--segments: purity, "
        "under-segmentation, coverage, matched surfel share)");
    cmd->add_option("--data", args->data, "folder of generated scenes (sgfusion synth --out)")
        ->required();
    cmd->add_flag("--segments", args->segments, "segment quality against GT instances");
    cmd->add_option("--json", args->json_path, "also write the metrics as JSON to this file");
    cmd->add_option("--gt-spacing", args->gt.sample_spacing_m, "GT surface sample spacing, metres");
    AddSourceOptions(*cmd, args->source);
    cmd->callback([args, &run] { run = [args] { return RunEval(*args); }; });
}

}  // namespace sgf::app
