// `sgfusion eval --data DIR [--model M] [--json FILE] [--modes LIST]`: scene-graph, semantic and
// panoptic metrics of the network on generated scenes, in the paper's modes: "full" (one
// prediction on each final map), "incremental" (the online runner, inline for a reproducible
// score, with fusion, scored on the final graph), "incremental_no_fusion" (latest prediction
// only), "incremental_no_same_part" (the incremental run with every segment its own
// instance: the panoptic ablation) and "oracle" (ground-truth classes and `same part` on the
// final segments: what the segmentation allows); `--segments`: segmentation quality of segments.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>

#include "app/command.h"
#include "app/frame_progress.h"
#include "engine/eval/graph_metrics.h"
#include "engine/eval/gt_scene.h"
#include "engine/eval/segment_quality.h"
#include "engine/gnn/model.h"
#include "engine/io/image_io.h"
#include "engine/io/plot.h"
#include "engine/pipeline/online_eval.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/sequence_run.h"
#include "engine/pipeline/training_data.h"
#include "engine/synth/stats.h"

namespace sgf::app {
namespace {

struct EvalArgs {
    std::string data;
    std::string json_path;
    bool segments = false;
    std::string model;
    std::string cache;
    std::string confusion;
    double edge_keep = 1.0;
    eval::GraphMetricParams metric;
    PipelineOptions pipeline;         ///< --params
    pipeline::PipelineParams params;  ///< loaded from it before the first scene
    std::vector<std::string> modes = {"full", "incremental", "incremental_no_fusion"};
    FusionOptions fusion;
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
            {"unlabelled_share", q.unlabelled_share},
            {"segments", q.segments},
            {"surfels", q.surfels},
            {"instances", q.instances.size()}};
}

std::string ClassName(int class_id) {
    return std::string(io::kClassNames[static_cast<std::size_t>(class_id)]);
}

// The under-segmented segments of one scene, each with its instances (id, class, surfels).
nlohmann::json MixedJson(const eval::SegmentQuality& q) {
    nlohmann::json out = nlohmann::json::array();
    for (const eval::MixedSegment& m : q.mixed) {
        nlohmann::json instances = nlohmann::json::array();
        for (const eval::MixedSegment::Part& p : m.instances) {
            instances.push_back({{"instance", p.instance},
                                 {"class", ClassName(p.class_id)},
                                 {"surfels", p.surfels}});
        }
        out.push_back({{"segment", m.segment}, {"surfels", m.surfels}, {"instances", instances}});
    }
    return out;
}

// The mixed segments of every scene by the two classes they join, most first.
nlohmann::json MixedByClassesJson(const std::vector<eval::MixedClassPair>& pairs) {
    nlohmann::json out = nlohmann::json::array();
    for (const eval::MixedClassPair& p : pairs) {
        out.push_back({{"classes", {ClassName(p.class_a), ClassName(p.class_b)}},
                       {"segments", p.segments},
                       {"surfels", p.surfels}});
    }
    return out;
}

void PrintMixedByClasses(const std::vector<eval::MixedClassPair>& pairs) {
    if (pairs.empty()) return;
    std::cout << "mixed segments by the classes of their two largest instances:\n"
              << fmt::format("  {:<34} {:>8} {:>9}\n", "classes", "segments", "surfels");
    for (const eval::MixedClassPair& p : pairs) {
        std::cout << fmt::format("  {:<34} {:>8} {:>9}\n",
                                 ClassName(p.class_a) + " + " + ClassName(p.class_b), p.segments,
                                 p.surfels);
    }
}

std::string QualityLine(const std::string& name, const eval::SegmentQuality& q) {
    return fmt::format(
        "{:<14} purity {:.3f}  under-seg {:.3f}  coverage {:.3f}  matched {:.3f}  "
        "unlabelled {:.3f}  ({} segments, {} surfels)",
        name, q.purity, q.undersegmentation, q.coverage, q.matched_surfel_share, q.unlabelled_share,
        q.segments, q.surfels);
}

eval::SegmentQuality EvaluateScene(const std::string& folder, const EvalArgs& args) {
    auto source = io::OpenFrameSource(folder, args.source);
    pipeline::Pipeline pipe(args.params);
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

std::string Pct(double v) { return fmt::format("{:5.1f}", 100.0 * v); }

void PrintGraphMetrics(const std::string& mode, const eval::GraphMetrics& m) {
    std::cout << fmt::format(
        "mode {}: {} scenes, {} segments, {} predicate pairs\n"
        "  object R@1 {}  R@3 {}   predicate R@1 {}  R@2 {}   relationship R@1 {}  R@3 {}\n"
        "  segment mIoU {}  surfel mIoU {}   PQ {:.1f}  SQ {:.1f}  RQ {:.1f}\n",
        mode, m.scenes, m.nodes, m.predicate_pairs, Pct(m.object_r1), Pct(m.object_r3),
        Pct(m.predicate_r1), Pct(m.predicate_r2), Pct(m.relationship_r1), Pct(m.relationship_r3),
        Pct(m.segment_miou), Pct(m.miou), m.pq, m.sq, m.rq);
    std::cout << fmt::format(
        "  network's segments only (no completion):  surfel mIoU {}   PQ {:.1f}  SQ {:.1f}  RQ "
        "{:.1f}\n",
        Pct(m.miou_network), m.pq_network, m.sq_network, m.rq_network);
    if (m.pq_nn >= 0) {
        std::cout << fmt::format(
            "  nearest-neighbour mapping (unlabelled surfels take the nearest label):  PQ {:.1f}  "
            "SQ {:.1f}  RQ {:.1f}\n",
            m.pq_nn, m.sq_nn, m.rq_nn);
    }
    std::cout << "  per class: IoU (segments / surfels), panoptic PQ / SQ / RQ and matches\n";
    const auto num = [](double v) { return v < 0 ? std::string("-") : fmt::format("{:.1f}", v); };
    for (int k = 0; k < io::kNumClasses; ++k) {
        const auto u = static_cast<std::size_t>(k);
        if (m.class_iou[u] < 0 && m.surfel_iou[u] < 0 && m.class_pq[u] < 0) continue;
        std::cout << fmt::format(
            "    {:<16} {:>6} {:>6}   {:>5} {:>5} {:>5}   tp {:>3} fp {:>3} fn {:>3}\n",
            io::kClassNames[u], m.class_iou[u] < 0 ? "-" : Pct(m.class_iou[u]),
            m.surfel_iou[u] < 0 ? "-" : Pct(m.surfel_iou[u]), num(m.class_pq[u]),
            num(m.class_sq[u]), num(m.class_rq[u]), m.class_pq_tp[u], m.class_pq_fp[u],
            m.class_pq_fn[u]);
    }
}

/// Scores every scene in every requested mode.
struct ModeScores {
    std::map<std::string, eval::GraphMetricCounts> counts;
    nlohmann::json per_scene = nlohmann::json::array();
};

void ScoreScene(const EvalArgs& args, const std::string& scene, const gnn::Model& model,
                const std::string& cache, ModeScores* scores) {
    const auto want = [&](const std::string& m) {
        return std::find(args.modes.begin(), args.modes.end(), m) != args.modes.end();
    };
    nlohmann::json entry = {{"scene", std::filesystem::path(scene).filename().string()}};
    const auto add = [&](const std::string& mode, const eval::GraphMetricCounts& c) {
        scores->counts[mode].Add(c);
        entry[mode] = nlohmann::json::parse(eval::GraphMetricsJson(eval::Finish(c)));
    };
    if (want("full") || want("oracle")) {
        pipeline::ExtractParams extract;
        extract.fractions = {1.0};
        const auto graphs =
            pipeline::LoadOrExtractTrainingGraphs(scene, cache, args.params, extract);
        const graph::GraphSample final_graph =
            args.edge_keep < 1.0 ? graph::SubsampleEdges(graphs.back(), args.edge_keep, 17)
                                 : graphs.back();
        if (want("full")) {
            add("full", eval::ScoreGraph(final_graph, model.Predict(final_graph), args.metric));
        }
        if (want("oracle")) {
            add("oracle",
                eval::ScoreGraph(final_graph, eval::OraclePrediction(final_graph), args.metric));
        }
    }
    for (const bool fusion : {true, false}) {
        const std::string mode = fusion ? "incremental" : "incremental_no_fusion";
        if (!want(mode) && !(fusion && want("incremental_no_same_part"))) continue;
        pipeline::OnlineParams online;
        online.sync = true;
        online.fusion.enabled = fusion;
        args.fusion.ApplyTo(&online.fusion);
        online.instance_rule = args.metric.instance_rule;
        online.completion_radius_m = args.metric.completion_radius_m;
        const pipeline::OnlineSceneResult r =
            pipeline::RunOnlineScene(scene, args.params, model, online);
        if (want(mode)) add(mode, eval::ScoreGraph(r.sample, r.prediction, args.metric));
        if (fusion && want("incremental_no_same_part")) {
            eval::GraphMetricParams alone = args.metric;
            alone.same_part_threshold = 2.0f;  // no edge joins two segments
            add("incremental_no_same_part", eval::ScoreGraph(r.sample, r.prediction, alone));
        }
        if (fusion) {
            entry["updates"] = r.updates;
            entry["unpredicted_nodes"] = r.unpredicted_nodes;
        }
    }
    scores->per_scene.push_back(entry);
}

int RunGraphEval(const EvalArgs& args) {
    const std::string model_path = args.model.empty() ? DefaultModelPath() : args.model;
    const gnn::Model model = LoadInferenceModel(model_path);
    const std::vector<std::string> scenes = pipeline::ListGeneratedScenes(args.data);
    const std::string cache = args.cache.empty()
                                  ? (std::filesystem::path(args.data) / "graph-cache").string()
                                  : args.cache;
    ModeScores scores;
    {
        FrameProgress progress;
        for (std::size_t k = 0; k < scenes.size(); ++k) {
            progress.ShowText(fmt::format("eval: scene {}/{}", k + 1, scenes.size()));
            ScoreScene(args, scenes[k], model, cache, &scores);
        }
    }
    std::cout << fmt::format(
        "model {} ({}){}\n", model.id(), model_path,
        args.edge_keep < 1.0 ? fmt::format(", {:.0f}% of edges (full mode)", 100 * args.edge_keep)
                             : std::string());
    nlohmann::json modes = nlohmann::json::object();
    for (const std::string& mode : args.modes) {
        const eval::GraphMetrics m = eval::Finish(scores.counts[mode]);
        PrintGraphMetrics(mode, m);
        modes[mode] = nlohmann::json::parse(eval::GraphMetricsJson(m));
    }
    std::string confusion = args.confusion;
    if (confusion.empty() && !args.json_path.empty()) {
        confusion =
            std::filesystem::path(args.json_path).replace_extension(".confusion.png").string();
    }
    if (!confusion.empty()) {
        const std::string mode = args.modes.front();
        std::vector<std::string> names(io::kClassNames.begin(), io::kClassNames.end());
        io::WritePng(confusion, io::ConfusionMatrixImage(
                                    "segment classes, mode " + mode + " (" + model.id() + ")",
                                    scores.counts[mode].confusion, names));
        std::cout << "wrote " << confusion << " (mode " << mode << ")\n";
    }
    if (!args.json_path.empty()) {
        const nlohmann::json j = {
            {"model", model.id()},
            {"data", args.data},
            {"edge_keep", args.edge_keep},
            {"instance_rule", graph::InstanceRuleName(args.metric.instance_rule)},
            {"same_part_threshold", args.metric.same_part_threshold},
            {"completion_radius_m", args.metric.completion_radius_m},
            {"pq_nn_radius_m", args.metric.pq_nn_radius_m},
            {"modes", modes},
            {"scenes", scores.per_scene}};
        io::WriteFileAtomic(args.json_path, j.dump(2) + "\n");
    }
    return 0;
}

int RunEval(EvalArgs args) {
    args.params = MakePipelineParams(args.pipeline);  // a bad --params file fails before any work
    if (!args.segments) return RunGraphEval(args);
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
        entry["mixed_segments"] = MixedJson(per_scene.back());
        scenes.push_back(entry);
    }
    const eval::SegmentQuality all = eval::Combine(per_scene);
    std::cout << QualityLine("all", all) << "\n";
    const std::vector<eval::MixedClassPair> mixed = eval::MixedByClasses(per_scene);
    PrintMixedByClasses(mixed);
    if (!args.json_path.empty()) {
        nlohmann::json j = QualityJson(all);
        j["mixed_by_classes"] = MixedByClassesJson(mixed);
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
        "Score the pipeline on generated scenes with ground truth: scene-graph recalls, mIoU and "
        "PQ (default), or --segments: purity, under-segmentation, coverage, matched share");
    cmd->add_option("--data", args->data, "folder of generated scenes (sgfusion synth --out)")
        ->required();
    cmd->add_flag("--segments", args->segments, "segment quality against GT instances");
    cmd->add_option("--model", args->model, "model (X.pt or X.json; default: the shipped one)");
    cmd->add_option("--edge-keep", args->edge_keep,
                    "keep this share of neighbour edges (the paper's 50% ablation)")
        ->check(CLI::Range(0.01, 1.0));
    AddParamsOption(*cmd, args->pipeline);
    cmd->add_option(
           "--same-part-threshold", args->metric.same_part_threshold,
           "instances: the probability (--instances components) or mean probability (average) "
           "of same part that a join needs (default 0.5)")
        ->check(CLI::Range(0.0, 1.0));
    AddInstanceOption(*cmd, args->metric.instance_rule);
    AddCompletionOption(*cmd, args->metric.completion_radius_m);
    cmd->add_option("--pq-nn-radius", args->metric.pq_nn_radius_m,
                    "nearest-neighbour panoptic figures: surfels still unlabelled after "
                    "completion take the nearest labelled surfel's label within this many metres "
                    "(default 0.1; 0: off)")
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--modes", args->modes,
                    "modes to score: full incremental incremental_no_fusion "
                    "incremental_no_same_part oracle (default: the first three; oracle: ground-"
                    "truth classes and same part on the final segments, the segmentation's bound)")
        ->delimiter(',')
        ->check(CLI::IsMember({"full", "incremental", "incremental_no_fusion",
                               "incremental_no_same_part", "oracle"}));
    cmd->add_option("--cache", args->cache, "graph cache folder (default DATA/graph-cache)");
    AddFusionOptions(*cmd, args->fusion);
    cmd->add_option("--confusion", args->confusion, "confusion-matrix PNG (default beside --json)");
    cmd->add_option("--json", args->json_path, "also write the metrics as JSON to this file");
    cmd->add_option("--gt-spacing", args->gt.sample_spacing_m, "GT surface sample spacing, metres");
    AddSourceOptions(*cmd, args->source);
    cmd->callback([args, &run] { run = [args] { return RunEval(*args); }; });
}

}  // namespace sgf::app
