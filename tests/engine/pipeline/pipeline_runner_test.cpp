#include "engine/pipeline/pipeline_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/io/frame_source.h"
#include "tests/support/update_outputs.h"

namespace sgf::pipeline {
namespace {

using sgf::test::MaxDifference;

const std::string kSample = std::string(SGF_SHARED_DIR) + "/data/7scenes-redkitchen-50";
const std::string kModel = std::string(SGF_SOURCE_DIR) + "/assets/models/sgfusion";

const gnn::Model& ShippedModel() {
    static const gnn::Model model = [] {
        gnn::Model m = gnn::Model::Load(kModel);
        gnn::Model::SetThreads(1);
        return m;
    }();
    return model;
}

TEST(PipelineRunnerTest, IncrementalUpdatesEqualAFullRecomputeOfTheSameGraph) {
    auto source = io::OpenFrameSource(kSample);
    OnlineParams online;
    online.sync = true;
    PipelineRunner runner(PipelineParams{}, &ShippedModel(), online);
    int compared = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i < source->Size(); ++i) {
        runner.Step(source->Read(i));
        const gnn::UpdateOutput cached = runner.CachedOutputs();
        if (cached.nodes.empty()) continue;
        const double d = MaxDifference(cached, runner.RecomputeCached());
        worst = std::max(worst, d);
        ++compared;
    }
    EXPECT_GE(compared, 30);
    EXPECT_LE(worst, 1e-4);
    // The cache is used: at steady state most updates encode only a few of the nodes, and the
    // first GNN layer touches fewer nodes than the graph has in some update.
    ASSERT_GE(runner.updates().size(), 10u);
    int partial_encode = 0, partial_layer = 0, reused_terms = 0, reused_messages = 0;
    int reused_node_terms = 0;
    for (const GnnUpdateRecord& u : runner.updates()) {
        partial_encode += u.stats.node_features < u.stats.nodes ? 1 : 0;
        partial_layer += u.stats.layer_nodes[0] < u.stats.nodes ? 1 : 0;
        // Layer 2's edges whose own features did not change reuse their cached edge term.
        EXPECT_LE(u.stats.layer_edge_terms[1], u.stats.layer_edges[1]);
        reused_terms += u.stats.layer_edge_terms[1] < u.stats.layer_edges[1] ? 1 : 0;
        // The first layer's node half takes the messages of unchanged incoming edges from the
        // cache (the shipped model's FAT attention keeps them per edge).
        reused_messages += u.stats.layer_messages_reused[0] > 0 ? 1 : 0;
        // A layer multiplies only the nodes whose features changed (the fed ones, then those
        // the first layer recomputed); the other nodes it reads keep their cached terms.
        EXPECT_LE(u.stats.layer_node_terms[0], u.stats.node_features);
        EXPECT_LE(u.stats.layer_node_terms[1], u.stats.layer_nodes[0]);
        reused_node_terms += u.stats.layer_node_terms[1] < u.stats.layer_nodes[1] ? 1 : 0;
        EXPECT_LE(u.stats.class_predictions, u.stats.nodes);
        EXPECT_LE(u.stats.layer_nodes[0], u.stats.layer_nodes[1]);
    }
    EXPECT_GE(partial_encode, static_cast<int>(runner.updates().size()) / 2);
    EXPECT_GE(partial_layer, 1);
    EXPECT_GE(reused_terms, static_cast<int>(runner.updates().size()) / 2);
    EXPECT_GE(reused_messages, static_cast<int>(runner.updates().size()) / 2);
    EXPECT_GE(reused_node_terms, static_cast<int>(runner.updates().size()) / 3);
    // Every node of the final graph the network sees has a fused, normalised prediction.
    runner.Finish();
    const GraphPredictions p = runner.Predictions();
    int eligible = 0;
    for (const auto& [id, node] : runner.pipeline().graph().nodes()) {
        if (node.surfel_count < runner.pipeline().graph().params().min_surfels) continue;
        ++eligible;
        ASSERT_EQ(p.node_probs.count(id), 1u) << id;
        const auto& row = p.node_probs.at(id);
        EXPECT_NEAR(std::accumulate(row.begin(), row.end(), 0.0), 1.0, 1e-4);
        EXPECT_GE(p.node_weight.at(id), 1.0f);
        EXPECT_EQ(p.instance.count(id), 1u);
    }
    EXPECT_GE(eligible, 10);
    EXPECT_EQ(p.node_probs.size(), static_cast<std::size_t>(eligible));
}

GraphPredictions RunSync(bool fusion) {
    auto source = io::OpenFrameSource(kSample);
    OnlineParams online;
    online.sync = true;
    online.fusion.enabled = fusion;
    PipelineRunner runner(PipelineParams{}, &ShippedModel(), online);
    for (std::size_t i = 0; i < source->Size(); i += 2) runner.Step(source->Read(i));
    runner.Finish();
    return runner.Predictions();
}

TEST(PipelineRunnerTest, SyncRunsAreDeterministicAndFusionChangesTheResult) {
    const GraphPredictions a = RunSync(true), b = RunSync(true), c = RunSync(false);
    ASSERT_FALSE(a.node_probs.empty());
    EXPECT_EQ(a.node_probs, b.node_probs);
    EXPECT_EQ(a.node_weight, b.node_weight);
    EXPECT_EQ(a.edge_probs, b.edge_probs);
    EXPECT_EQ(a.instance, b.instance);
    // Without fusion every weight is 1 and the distributions are the latest predictions.
    ASSERT_EQ(c.node_probs.size(), a.node_probs.size());
    float max_weight = 0.0f;
    for (const auto& [id, w] : a.node_weight) max_weight = std::max(max_weight, w);
    EXPECT_GT(max_weight, 1.0f);
    for (const auto& [id, w] : c.node_weight) EXPECT_EQ(w, 1.0f) << id;
    EXPECT_NE(a.node_probs, c.node_probs);
}

TEST(PipelineRunnerTest, TheGnnThreadPredictsTheFinalGraph) {
    auto source = io::OpenFrameSource(kSample);
    PipelineRunner runner(PipelineParams{}, &ShippedModel(), OnlineParams{});
    for (std::size_t i = 0; i < source->Size(); ++i) runner.Step(source->Read(i));
    runner.Finish();
    ASSERT_FALSE(runner.updates().empty());
    for (const GnnUpdateRecord& u : runner.updates()) {
        EXPECT_GE(u.merged_at, u.frame);
        EXPECT_GE(u.stats.total_ms, 0.0);
    }
    // After Finish the worker's cache holds the final graph and equals a full recompute.
    EXPECT_LE(MaxDifference(runner.CachedOutputs(), runner.RecomputeCached()), 1e-4);
    const GraphPredictions p = runner.Predictions();
    const graph::SceneGraph& g = runner.pipeline().graph();
    int eligible = 0;
    for (const auto& [id, node] : g.nodes()) {
        if (node.surfel_count < g.params().min_surfels) continue;
        ++eligible;
        EXPECT_EQ(p.node_probs.count(id), 1u) << id;
    }
    EXPECT_GE(eligible, 10);
    for (const auto& [key, probs] : p.edge_probs) {
        EXPECT_NE(g.Node(key.first), nullptr);
        EXPECT_NE(g.Node(key.second), nullptr);
    }
}

TEST(PipelineRunnerTest, WithoutAModelItIsThePipeline) {
    auto source = io::OpenFrameSource(kSample);
    PipelineRunner runner(PipelineParams{}, nullptr, OnlineParams{});
    Pipeline plain;
    for (std::size_t i = 0; i < 10; ++i) {
        const RgbdFrame f = source->Read(i);
        runner.Step(f);
        plain.Step(f);
    }
    runner.Finish();
    EXPECT_EQ(runner.pipeline().graph().Edges(), plain.graph().Edges());
    EXPECT_TRUE(runner.Predictions().node_probs.empty());
    EXPECT_TRUE(runner.updates().empty());
}

}  // namespace
}  // namespace sgf::pipeline
