#include "engine/pipeline/online_eval.h"

#include <filesystem>

#include "engine/core/error.h"
#include "engine/io/frame_source.h"
#include "engine/pipeline/sequence_run.h"

namespace sgf::pipeline {

gnn::Prediction AlignPredictions(const GraphPredictions& p, const graph::GraphSample& sample,
                                 int* missing) {
    gnn::Prediction out;
    out.nodes = sample.nodes();
    out.edges = sample.edges();
    out.class_probs.assign(out.nodes * io::kNumClasses, 1.0f / io::kNumClasses);
    out.predicate_probs.assign(out.edges * io::kNumPredicates, 0.0f);
    int absent = 0;
    for (std::size_t i = 0; i < out.nodes; ++i) {
        const auto it = p.node_probs.find(sample.node_ids[i]);
        if (it == p.node_probs.end()) {
            ++absent;
            continue;
        }
        std::copy(it->second.begin(), it->second.end(),
                  out.class_probs.begin() + static_cast<std::ptrdiff_t>(i * io::kNumClasses));
    }
    for (std::size_t k = 0; k < out.edges; ++k) {
        const graph::SegmentPair key{sample.node_ids[static_cast<std::size_t>(sample.edge_from[k])],
                                     sample.node_ids[static_cast<std::size_t>(sample.edge_to[k])]};
        const auto it = p.edge_probs.find(key);
        if (it == p.edge_probs.end()) continue;
        std::copy(
            it->second.begin(), it->second.end(),
            out.predicate_probs.begin() + static_cast<std::ptrdiff_t>(k * io::kNumPredicates));
    }
    if (missing != nullptr) *missing = absent;
    return out;
}

OnlineSceneResult RunOnlineScene(const std::string& scene_dir, const PipelineParams& params,
                                 const gnn::Model& model, const OnlineParams& online,
                                 const ExtractParams& extract) {
    eval::GtSurfaceParams gt_params;
    gt_params.visibility_frame_step = 1000000;  // visibility is not needed for labels
    const eval::GtSurface gt = eval::LoadGtSurface(scene_dir, gt_params);
    const std::vector<eval::GtRelationship> relationships = eval::LoadGtRelationships(scene_dir);
    auto source = io::OpenFrameSource(scene_dir);
    if (source->Size() == 0) throw InputError(scene_dir, std::nullopt, "no frames");
    PipelineRunner runner(params, &model, online);
    RunSequence(*source, runner);
    OnlineSceneResult r;
    r.sample = graph::BuildGraphSample(runner.pipeline().map(), runner.pipeline().graph(),
                                       extract.points_per_node, extract.seed);
    r.sample.scan_id = std::filesystem::path(scene_dir).filename().string();
    LabelSample(runner.pipeline().map(), gt, relationships, extract.assign_distance_m, &r.sample);
    r.prediction = AlignPredictions(runner.Predictions(), r.sample, &r.unpredicted_nodes);
    r.updates = runner.updates().size();
    return r;
}

}  // namespace sgf::pipeline
