#pragma once
/// The online pipeline scored like the paper's incremental rows (Table 3 (i)): the runner goes
/// through a generated sequence, and its final graph, labelled from the ground truth, is scored
/// with the fused predictions it holds at the end.

#include <string>

#include "engine/gnn/model.h"
#include "engine/graph/graph_sample.h"
#include "engine/pipeline/pipeline_runner.h"
#include "engine/pipeline/training_data.h"

namespace sgf::pipeline {

/// The final graph of one online run and what the runner believed about it.
struct OnlineSceneResult {
    graph::GraphSample sample;   ///< labelled, nodes with enough stable surfels
    gnn::Prediction prediction;  ///< fused distributions, aligned with `sample`
    std::size_t updates = 0;     ///< prediction updates merged
    int unpredicted_nodes = 0;   ///< sample nodes without a prediction (uniform in `prediction`)
};

/// Fused predictions of `runner` as a Prediction aligned with `sample` (rows of nodes and edges
/// without one are uniform / 0, counted in `missing`).
gnn::Prediction AlignPredictions(const GraphPredictions& p, const graph::GraphSample& sample,
                                 int* missing = nullptr);

/// Runs `model` online (`online`, usually sync for a reproducible score) over the generated
/// scene `scene_dir` and labels its final graph as ExtractTrainingGraphs does.
OnlineSceneResult RunOnlineScene(const std::string& scene_dir, const PipelineParams& params,
                                 const gnn::Model& model, const OnlineParams& online,
                                 const ExtractParams& extract = {});

}  // namespace sgf::pipeline
