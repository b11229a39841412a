// Scene graph metrics on hand-made graphs whose right answers are known.
#include "engine/eval/graph_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "engine/eval/graph_labels.h"
#include "tests/engine/gnn/toy_graphs.h"

namespace sgf::eval {
namespace {

// Three nodes: two segments of one chair (instance 1) and the floor (instance 2); edges in both
// directions; chair segments stand on the floor.
graph::GraphSample Scene() {
    graph::GraphSample g = sgf::testing::ToyGraph(3, 4, 1);
    g.node_class = {4, 4, io::kFloorClass};
    g.node_instance = {1, 1, 2};
    g.edge_predicates.assign(g.edges() * io::kNumPredicates, 0);
    for (std::size_t e = 0; e < g.edges(); ++e) {
        const int a = g.edge_from[e], b = g.edge_to[e];
        std::uint8_t* row = &g.edge_predicates[e * io::kNumPredicates];
        if (a < 2 && b < 2) row[io::kSamePart] = 1;
        if (a < 2 && b == 2) row[io::kStandingOn] = 1;
    }
    // Surfels: 10 per node, all on their instance.
    for (int n = 0; n < 3; ++n) {
        for (int k = 0; k < 10; ++k) {
            g.surfel_segment.push_back(
                static_cast<std::int32_t>(g.node_ids[static_cast<std::size_t>(n)].value()));
            g.surfel_instance.push_back(g.node_instance[static_cast<std::size_t>(n)]);
        }
    }
    g.instance_class = {0, 4, io::kFloorClass};
    return g;
}

// A prediction that puts `confidence` on the truth.
gnn::Prediction Perfect(const graph::GraphSample& g, float confidence) {
    gnn::Prediction p;
    p.nodes = g.nodes();
    p.edges = g.edges();
    p.class_probs.assign(p.nodes * io::kNumClasses, (1.0f - confidence) / (io::kNumClasses - 1));
    for (std::size_t i = 0; i < p.nodes; ++i) {
        p.class_probs[i * io::kNumClasses + static_cast<std::size_t>(g.node_class[i])] = confidence;
    }
    p.predicate_probs.assign(p.edges * io::kNumPredicates, 0.05f);
    for (std::size_t k = 0; k < p.predicate_probs.size(); ++k) {
        if (g.edge_predicates[k]) p.predicate_probs[k] = 0.9f;
    }
    return p;
}

TEST(GraphMetricsTest, PerfectPredictionScoresFull) {
    const graph::GraphSample g = Scene();
    const GraphMetrics m = Finish(ScoreGraph(g, Perfect(g, 0.9f)));
    EXPECT_DOUBLE_EQ(m.object_r1, 1.0);
    EXPECT_DOUBLE_EQ(m.predicate_r1, 1.0);
    EXPECT_DOUBLE_EQ(m.relationship_r1, 1.0);
    EXPECT_DOUBLE_EQ(m.miou, 1.0);
    EXPECT_DOUBLE_EQ(m.segment_miou, 1.0);
    EXPECT_DOUBLE_EQ(m.pq, 100.0);  // chair instance found through same part, floor as stuff
    EXPECT_EQ(m.nodes, 3);
    EXPECT_EQ(m.predicate_pairs, 4);  // 2 same part + 2 standing on
}

TEST(GraphMetricsTest, MissingSamePartSplitsTheInstance) {
    const graph::GraphSample g = Scene();
    gnn::Prediction p = Perfect(g, 0.9f);
    for (std::size_t e = 0; e < g.edges(); ++e)
        p.predicate_probs[e * io::kNumPredicates + io::kSamePart] = 0.01f;
    const GraphMetrics m = Finish(ScoreGraph(g, p));
    EXPECT_DOUBLE_EQ(m.miou, 1.0);  // semantics unchanged
    // Chair: each half has IoU 0.5, not a match (> 0.5 needed): 0 TP, 2 FP, 1 FN; floor: 1 TP.
    EXPECT_NEAR(m.pq, 50.0, 1e-9);
    EXPECT_LT(m.predicate_r1, 1.0);
    // The per-class figures behind the mean.
    const std::size_t chair = 4;  // the chair's class id in Scene()
    EXPECT_EQ(m.class_pq_tp[chair], 0);
    EXPECT_EQ(m.class_pq_fp[chair], 2);
    EXPECT_EQ(m.class_pq_fn[chair], 1);
    EXPECT_DOUBLE_EQ(m.class_pq[chair], 0.0);
    const auto floor = static_cast<std::size_t>(io::kFloorClass);
    EXPECT_DOUBLE_EQ(m.class_pq[floor], 100.0);
    EXPECT_EQ(m.class_pq_tp[floor], 1);
    EXPECT_DOUBLE_EQ(m.class_pq[3], -1.0);  // bed (class 3): absent
    const nlohmann::json j = nlohmann::json::parse(GraphMetricsJson(m));
    EXPECT_EQ(j["panoptic_class"]["chair"]["fp"], 2);
    EXPECT_DOUBLE_EQ(j["panoptic_class"]["floor"]["pq"].get<double>(), 100.0);
    EXPECT_FALSE(j["panoptic_class"].contains("bed"));
}

// Scene() with surfel positions: node 0's surfels at x = 0..0.09 m, node 1's at 0.10..0.19 m
// (1 cm apart), the floor's 3 m away. Then 25 chair surfels of a segment too small to be a
// node, 3 mm apart from x = 0.20 m, and 5 more chair surfels 5 m away.
graph::GraphSample SceneWithSmallSegments() {
    graph::GraphSample g = Scene();
    for (std::size_t i = 0; i < g.surfel_segment.size(); ++i) {
        const float x = 0.01f * static_cast<float>(i);
        g.surfel_position.insert(g.surfel_position.end(), {x, 0.0f, i < 20 ? 0.0f : -3.0f});
    }
    for (int k = 0; k < 30; ++k) {
        g.surfel_segment.push_back(99);
        g.surfel_instance.push_back(1);
        const float x = k < 25 ? 0.2f + 0.003f * static_cast<float>(k) : 5.0f;
        g.surfel_position.insert(g.surfel_position.end(), {x, 0.0f, 0.0f});
    }
    return g;
}

TEST(GraphMetricsTest, CompletionGivesASmallSegmentTheLabelOfItsNeighbours) {
    const graph::GraphSample g = SceneWithSmallSegments();
    const GraphMetrics m = Finish(ScoreGraph(g, Perfect(g, 0.9f)));
    // The network's segments alone: the predicted chair holds 20 of the chair's 50 surfels (IoU
    // 0.4), no match; chair surfel IoU 0.4, floor 1.
    EXPECT_NEAR(m.pq_network, 50.0, 1e-9);
    EXPECT_NEAR(m.miou_network, 0.7, 1e-9);
    // Completed: 25 of segment 99's 30 surfels lie within 0.1 m of the chair, so all 30 (the 5
    // far ones too) join the chair instance: IoU 1.
    EXPECT_NEAR(m.pq, 100.0, 1e-9);
    EXPECT_NEAR(m.miou, 1.0, 1e-9);
    EXPECT_NEAR(m.pq_nn, 100.0, 1e-9);  // nothing left for the mapping
    const nlohmann::json j = nlohmann::json::parse(GraphMetricsJson(m));
    EXPECT_NEAR(j["pq_network"].get<double>(), 50.0, 1e-9);
    EXPECT_NEAR(j["miou_network"].get<double>(), 0.7, 1e-9);
    // A radius that reaches nothing completes nothing; 0 turns completion off.
    GraphMetricParams tight;
    tight.completion_radius_m = 0.003f;
    tight.pq_nn_radius_m = 0.0f;
    EXPECT_NEAR(Finish(ScoreGraph(g, Perfect(g, 0.9f), tight)).pq, 50.0, 1e-9);
    GraphMetricParams off;
    off.completion_radius_m = 0.0f;
    const GraphMetrics o = Finish(ScoreGraph(g, Perfect(g, 0.9f), off));
    EXPECT_NEAR(o.pq, 50.0, 1e-9);
    EXPECT_NEAR(o.miou, 0.7, 1e-9);
}

TEST(GraphMetricsTest, ANodeNeverPredictedLabelsNoSurfel) {
    const graph::GraphSample g = SceneWithSmallSegments();
    gnn::Prediction p = Perfect(g, 0.9f);
    // The floor node (index 2) was never predicted: a flat row, as AlignPredictions leaves it.
    std::fill_n(p.class_probs.begin() + 2 * io::kNumClasses, io::kNumClasses,
                1.0f / io::kNumClasses);
    const GraphMetrics m = Finish(ScoreGraph(g, p));
    // Its surfels count as unlabelled floor, not as class 0 (its flat argmax).
    EXPECT_DOUBLE_EQ(m.surfel_iou[0], -1.0);
    EXPECT_DOUBLE_EQ(m.surfel_iou[static_cast<std::size_t>(io::kFloorClass)], 0.0);
    // The floor lies 3 m from every labelled surfel, so completion does not reach it.
    EXPECT_EQ(m.class_pq_fn[static_cast<std::size_t>(io::kFloorClass)], 1);
}

TEST(GraphMetricsTest, NearestNeighbourMappingGivesSmallSegmentsTheNearestPrediction) {
    const graph::GraphSample g = SceneWithSmallSegments();
    GraphMetricParams params;
    params.completion_radius_m = 0.0f;  // the surfel mapping alone
    const GraphMetrics m = Finish(ScoreGraph(g, Perfect(g, 0.9f), params));
    EXPECT_NEAR(m.pq, 50.0, 1e-9);
    // Mapped: the 25 near surfels join it (IoU 45 / 50); the 5 far ones stay unpredicted.
    EXPECT_NEAR(m.pq_nn, 0.5 * (100.0 * 0.9 + 100.0), 1e-6);
    EXPECT_NEAR(m.sq_nn, 0.5 * (90.0 + 100.0), 1e-6);
    EXPECT_NEAR(m.rq_nn, 100.0, 1e-9);
    const nlohmann::json j = nlohmann::json::parse(GraphMetricsJson(m));
    EXPECT_NEAR(j["pq_nn"].get<double>(), 95.0, 1e-6);
    // A radius that reaches nothing leaves the unmapped figures; 0 turns the mapping off.
    GraphMetricParams tight = params;
    tight.pq_nn_radius_m = 0.003f;
    EXPECT_NEAR(Finish(ScoreGraph(g, Perfect(g, 0.9f), tight)).pq_nn, 50.0, 1e-9);
    GraphMetricParams off = params;
    off.pq_nn_radius_m = 0.0f;
    EXPECT_DOUBLE_EQ(Finish(ScoreGraph(g, Perfect(g, 0.9f), off)).pq_nn, -1.0);
    // Without surfel positions (graphs cached before they were recorded) neither runs.
    const GraphMetrics none = Finish(ScoreGraph(Scene(), Perfect(Scene(), 0.9f)));
    EXPECT_DOUBLE_EQ(none.pq_nn, -1.0);
    EXPECT_DOUBLE_EQ(none.pq, none.pq_network);
}

TEST(GraphMetricsTest, WrongClassesLowerRecallAndIoU) {
    const graph::GraphSample g = Scene();
    gnn::Prediction p = Perfect(g, 0.9f);
    // Node 0 predicted as table (second best: chair).
    float* row = &p.class_probs[0];
    row[4] = 0.3f;
    row[6] = 0.6f;
    const GraphMetrics m = Finish(ScoreGraph(g, p));
    EXPECT_NEAR(m.object_r1, 2.0 / 3.0, 1e-9);
    EXPECT_DOUBLE_EQ(m.object_r3, 1.0);
    EXPECT_LT(m.miou, 1.0);
    EXPECT_LT(m.relationship_r1, 1.0);
}

// A node or edge the network never predicted (the uniform class row and all-zero predicate
// row that eval's online modes give it) is a miss, not a tie that counts as a hit.
TEST(GraphMetricsTest, UnpredictedNodesAndEdgesScoreNoHits) {
    const graph::GraphSample g = Scene();
    gnn::Prediction p = Perfect(g, 0.9f);
    std::fill_n(&p.class_probs[0], io::kNumClasses, 1.0f / io::kNumClasses);
    std::size_t edge = 0;  // an edge between the chair's two segments: same part
    while (g.edge_from[edge] >= 2 || g.edge_to[edge] >= 2) ++edge;
    std::fill_n(&p.predicate_probs[edge * io::kNumPredicates], io::kNumPredicates, 0.0f);
    const GraphMetrics m = Finish(ScoreGraph(g, p));
    EXPECT_NEAR(m.object_r1, 2.0 / 3.0, 1e-9);
    EXPECT_NEAR(m.object_r3, 2.0 / 3.0, 1e-9);
    const auto pairs = static_cast<double>(m.predicate_pairs);
    EXPECT_NEAR(m.predicate_r1, (pairs - 1.0) / pairs, 1e-9);
    EXPECT_NEAR(m.predicate_r2, (pairs - 1.0) / pairs, 1e-9);
    // Every triplet with node 0 at an end, and the unpredicted edge's, is missed.
    std::size_t hit = 0;
    for (std::size_t e = 0; e < g.edges(); ++e) {
        const bool labelled = std::any_of(&g.edge_predicates[e * io::kNumPredicates],
                                          &g.edge_predicates[(e + 1) * io::kNumPredicates],
                                          [](std::uint8_t v) { return v != 0; });
        hit += labelled && e != edge && g.edge_from[e] != 0 && g.edge_to[e] != 0;
    }
    EXPECT_NEAR(m.relationship_r1, static_cast<double>(hit) / static_cast<double>(m.triplets),
                1e-9);
    EXPECT_LT(m.relationship_r1, 1.0);
}

// Equal scores share no rank: with two ground-truth predicates on one edge at the same
// probability, only one of them is first.
TEST(GraphMetricsTest, TiedPredicatesShareNoRank) {
    graph::GraphSample g = Scene();
    gnn::Prediction p = Perfect(g, 0.9f);
    std::size_t edge = 0;  // chair -> floor: standing on, now also supported by
    while (g.edge_from[edge] >= 2 || g.edge_to[edge] != 2) ++edge;
    g.edge_predicates[edge * io::kNumPredicates + io::kSupportedBy] = 1;
    p.predicate_probs[edge * io::kNumPredicates + io::kSupportedBy] = 0.9f;
    const GraphMetrics m = Finish(ScoreGraph(g, p));
    const auto pairs = static_cast<double>(m.predicate_pairs);
    EXPECT_NEAR(m.predicate_r1, (pairs - 1.0) / pairs, 1e-9);
    EXPECT_DOUBLE_EQ(m.predicate_r2, 1.0);
}

TEST(GraphMetricsTest, CountsAccumulateOverScenes) {
    const graph::GraphSample g = Scene();
    GraphMetricCounts all;
    all.Add(ScoreGraph(g, Perfect(g, 0.9f)));
    all.Add(ScoreGraph(g, Perfect(g, 0.9f)));
    EXPECT_EQ(Finish(all).scenes, 2);
    EXPECT_EQ(Finish(all).nodes, 6);
}

// The oracle knows the ground truth of every segment, so on clean segments it scores full marks.
TEST(GraphMetricsTest, OracleScoresFullOnCleanSegments) {
    const graph::GraphSample g = Scene();
    const GraphMetrics m = Finish(ScoreGraph(g, OraclePrediction(g)));
    EXPECT_DOUBLE_EQ(m.object_r1, 1.0);
    EXPECT_DOUBLE_EQ(m.predicate_r1, 1.0);
    EXPECT_DOUBLE_EQ(m.pq, 100.0);
}

// A segment that also holds most of a second chair: the rule leaves it unlabelled, the oracle
// still gives it its majority instance's class and joins it by same part, and the second chair
// stays unmatched, which no prediction on these segments can change.
TEST(GraphMetricsTest, OracleIsBoundedByUnderSegmentation) {
    graph::GraphSample g = Scene();
    g.node_class[1] = graph::kUnknownClass;
    g.node_instance[1] = 0;
    for (std::size_t e = 0; e < g.edges(); ++e) {
        if (g.edge_from[e] == 1 || g.edge_to[e] == 1) {
            std::fill_n(&g.edge_predicates[e * io::kNumPredicates], io::kNumPredicates, 0);
            g.edge_predicates[e * io::kNumPredicates] = graph::kEdgeIgnored;
        }
    }
    for (int k = 0; k < 8; ++k) {  // 8 surfels of chair 3 inside segment 1 (10 of chair 1)
        g.surfel_segment.push_back(static_cast<std::int32_t>(g.node_ids[1].value()));
        g.surfel_instance.push_back(3);
    }
    g.instance_class = {0, 4, io::kFloorClass, 4};
    const gnn::Prediction p = OraclePrediction(g);
    EXPECT_EQ(p.ArgmaxClass(1), 4);
    for (std::size_t e = 0; e < g.edges(); ++e) {
        const bool chair_pair = g.edge_from[e] < 2 && g.edge_to[e] < 2;
        EXPECT_FLOAT_EQ(p.PredicateRow(e)[io::kSamePart], chair_pair ? 1.0f : 0.0f) << e;
    }
    const GraphMetrics m = Finish(ScoreGraph(g, p));
    const std::size_t chair = 4;
    EXPECT_EQ(m.class_pq_tp[chair], 1);  // chair 1: IoU 20 / 28
    EXPECT_EQ(m.class_pq_fn[chair], 1);  // chair 3
    EXPECT_EQ(m.class_pq_fp[chair], 0);
    EXPECT_NEAR(m.class_pq[chair], 100.0 * (20.0 / 28.0) / 1.5, 1e-9);
    EXPECT_NEAR(m.pq, 0.5 * (100.0 + 100.0 * (20.0 / 28.0) / 1.5), 1e-9);
}

TEST(GraphLabelsTest, PaperMatchingRule) {
    // Segment 1: 6 of 10 on instance 3, 1 on 4 -> matched to 3.
    // Segment 2: 6 on 3, 3 on 4 -> another instance above 10%: unmatched.
    // Segment 3: 4 of 10 on 5 -> below 50%: unmatched.
    std::vector<std::int64_t> seg;
    std::vector<std::uint32_t> inst;
    const auto add = [&](std::int64_t s, std::uint32_t i, int n) {
        for (int k = 0; k < n; ++k) seg.push_back(s), inst.push_back(i);
    };
    add(1, 3, 6), add(1, 4, 1), add(1, 0, 3);
    add(2, 3, 6), add(2, 4, 3), add(2, 0, 1);
    add(3, 5, 4), add(3, 0, 6);
    const auto m = MatchSegments(seg, inst);
    EXPECT_EQ(m.at(SegmentId(1)), 3u);
    EXPECT_EQ(m.at(SegmentId(2)), 0u);
    EXPECT_EQ(m.at(SegmentId(3)), 0u);
}

TEST(GraphLabelsTest, EdgesInheritInstanceRelationships) {
    graph::GraphSample g = sgf::testing::ToyGraph(3, 4, 1);
    const std::map<SegmentId, std::uint32_t> matches = {
        {g.node_ids[0], 7}, {g.node_ids[1], 7}, {g.node_ids[2], 9}};
    std::vector<int> instance_class(10, 0);
    instance_class[7] = 6, instance_class[9] = io::kFloorClass;
    LabelGraphSample(matches, instance_class, {{7, 9, io::kStandingOn}}, &g);
    EXPECT_EQ(g.node_class, (std::vector<int>{6, 6, io::kFloorClass}));
    for (std::size_t e = 0; e < g.edges(); ++e) {
        const std::uint8_t* row = &g.edge_predicates[e * io::kNumPredicates];
        const int a = g.edge_from[e], b = g.edge_to[e];
        EXPECT_EQ(row[io::kSamePart], a < 2 && b < 2 ? 1 : 0);
        EXPECT_EQ(row[io::kStandingOn], a < 2 && b == 2 ? 1 : 0);  // direction kept
    }
}

}  // namespace
}  // namespace sgf::eval
