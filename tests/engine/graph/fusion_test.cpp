#include "engine/graph/fusion.h"

#include <gtest/gtest.h>

namespace sgf::graph {
namespace {

std::array<float, io::kNumClasses> OneHot(int k) {
    std::array<float, io::kNumClasses> p{};
    p[static_cast<std::size_t>(k)] = 1.0f;
    return p;
}

TEST(PredictionFusionTest, RunningAverageWithACappedWeight) {
    FusionParams params;
    params.weight_cap = 3.0f;
    PredictionFusion f(params);
    const SegmentId s(4);
    f.AddNode(s, OneHot(0).data(), 1);
    EXPECT_FLOAT_EQ(f.nodes().at(s).probs[0], 1.0f);
    EXPECT_FLOAT_EQ(f.nodes().at(s).weight, 1.0f);
    f.AddNode(s, OneHot(1).data(), 2);  // (1 * e0 + e1) / 2
    EXPECT_FLOAT_EQ(f.nodes().at(s).probs[0], 0.5f);
    EXPECT_FLOAT_EQ(f.nodes().at(s).probs[1], 0.5f);
    EXPECT_FLOAT_EQ(f.nodes().at(s).weight, 2.0f);
    f.AddNode(s, OneHot(1).data(), 3);  // (2 * p + e1) / 3
    EXPECT_FLOAT_EQ(f.nodes().at(s).probs[1], 2.0f / 3.0f);
    EXPECT_FLOAT_EQ(f.nodes().at(s).weight, 3.0f);
    f.AddNode(s, OneHot(1).data(), 4);  // weight capped at 3: (3 * p + e1) / 4
    EXPECT_FLOAT_EQ(f.nodes().at(s).probs[1], 0.75f);
    EXPECT_FLOAT_EQ(f.nodes().at(s).weight, 3.0f);
    EXPECT_EQ(f.nodes().at(s).updates, 4);
    EXPECT_EQ(f.nodes().at(s).last_frame, 4);
}

// With weight_by_size a prediction counts by the surfels its segment had: an early one on 512
// surfels weighs 1, a later one on 1,536 weighs 3; the cap still bounds the sum. Sizes are
// ignored without it.
TEST(PredictionFusionTest, WeightBySizeCountsLargerViewsMore) {
    FusionParams params;
    params.weight_by_size = true;
    params.weight_cap = 10.0f;
    PredictionFusion f(params);
    EXPECT_FLOAT_EQ(f.ObservationWeight(100), 1.0f);  // at least 1
    EXPECT_FLOAT_EQ(f.ObservationWeight(1024), 2.0f);
    const SegmentId s(7);
    f.AddNode(s, OneHot(0).data(), 1, 512);
    f.AddNode(s, OneHot(1).data(), 2, 1536);  // (1 * e0 + 3 * e1) / 4
    EXPECT_FLOAT_EQ(f.nodes().at(s).probs[0], 0.25f);
    EXPECT_FLOAT_EQ(f.nodes().at(s).probs[1], 0.75f);
    EXPECT_FLOAT_EQ(f.nodes().at(s).weight, 4.0f);
    f.AddNode(s, OneHot(2).data(), 3, 5120 * 2);  // weight 20: (4 p + 20 e2) / 24, capped at 10
    EXPECT_FLOAT_EQ(f.nodes().at(s).probs[2], 20.0f / 24.0f);
    EXPECT_FLOAT_EQ(f.nodes().at(s).weight, 10.0f);

    // The first prediction of an edge takes its own weight (capped).
    const SegmentPair e{SegmentId(1), SegmentId(2)};
    std::array<float, io::kNumPredicates> a{}, b{};
    a[0] = 1.0f;
    f.AddEdge(e, a.data(), 1, 512 * 30);
    EXPECT_FLOAT_EQ(f.edges().at(e).weight, 10.0f);
    f.AddEdge(e, b.data(), 2, 512 * 10);  // (10 * 1 + 10 * 0) / 20
    EXPECT_FLOAT_EQ(f.edges().at(e).probs[0], 0.5f);

    PredictionFusion plain;  // the paper's: each prediction weighs 1 whatever its size
    plain.AddNode(s, OneHot(0).data(), 1, 512);
    plain.AddNode(s, OneHot(1).data(), 2, 1536);
    EXPECT_FLOAT_EQ(plain.nodes().at(s).probs[1], 0.5f);
}

TEST(PredictionFusionTest, DisabledKeepsTheLatestPrediction) {
    FusionParams params;
    params.enabled = false;
    PredictionFusion f(params);
    const SegmentPair e{SegmentId(1), SegmentId(2)};
    std::array<float, io::kNumPredicates> a{}, b{};
    a[0] = 0.9f;
    b[0] = 0.1f;
    f.AddEdge(e, a.data(), 1);
    f.AddEdge(e, b.data(), 2);
    EXPECT_FLOAT_EQ(f.edges().at(e).probs[0], 0.1f);
    EXPECT_FLOAT_EQ(f.edges().at(e).weight, 1.0f);
}

TEST(PredictionFusionTest, MergesCombineByWeightAndMoveEdges) {
    PredictionFusion f;
    const SegmentId a(1), b(2), c(3);
    for (int k = 0; k < 3; ++k) f.AddNode(a, OneHot(0).data(), k);  // weight 3, class 0
    f.AddNode(b, OneHot(1).data(), 5);                              // weight 1, class 1
    std::array<float, io::kNumPredicates> p{}, q{};
    p[2] = 1.0f;
    f.AddEdge({a, c}, p.data(), 1);
    f.AddEdge({b, c}, q.data(), 1);
    f.AddEdge({a, b}, p.data(), 1);
    f.Merge(a, b);
    ASSERT_EQ(f.nodes().count(a), 0u);
    EXPECT_FLOAT_EQ(f.nodes().at(b).probs[0], 0.75f);
    EXPECT_FLOAT_EQ(f.nodes().at(b).probs[1], 0.25f);
    EXPECT_FLOAT_EQ(f.nodes().at(b).weight, 4.0f);
    EXPECT_EQ(f.nodes().at(b).last_frame, 5);
    // (a, c) moved onto (b, c) and combined with it; (a, b) became a self edge and is gone.
    EXPECT_EQ(f.edges().size(), 1u);
    EXPECT_FLOAT_EQ(f.edges().at({b, c}).probs[2], 0.5f);
    f.Retain({b}, {});
    EXPECT_TRUE(f.edges().empty());
    EXPECT_EQ(f.nodes().size(), 1u);
}

TEST(InstanceTrackerTest, IdsStayWhileComponentsChange) {
    InstanceTracker t;
    const SegmentId s1(1), s2(2), s3(3), s4(4);
    const std::set<SegmentId> alive{s1, s2, s3, s4};
    std::map<SegmentId, int> surfels{{s1, 100}, {s2, 900}, {s3, 500}, {s4, 50}};
    // {1, 2} and {3, 4}: new components take their smallest member.
    auto ids = t.Assign({{s1, s1}, {s2, s1}, {s3, s3}, {s4, s3}}, surfels, alive);
    EXPECT_EQ(ids[s2], s1);
    EXPECT_EQ(ids[s4], s3);
    // 1 leaves its instance: the bigger remainder {2} keeps id 1? No: segment 1 is alive and
    // outside it, so {2} cannot keep "1"; {1} keeps it and {2} gets its own id.
    ids = t.Assign({{s1, s1}, {s2, s2}, {s3, s3}, {s4, s3}}, surfels, alive);
    EXPECT_EQ(ids[s1], s1);
    EXPECT_EQ(ids[s2], s2);
    EXPECT_EQ(ids[s4], s3);
    // 3 and 4 join 2 (keyed by any member): the biggest overlap (2, then 3) decides.
    surfels[s3] = 100;
    ids = t.Assign({{s1, s1}, {s2, s4}, {s3, s4}, {s4, s4}}, surfels, alive);
    EXPECT_EQ(ids[s2], s2);
    EXPECT_EQ(ids[s3], s2);
    EXPECT_EQ(ids[s4], s2);
    // Segment 2 merged away in the map (no longer alive): its instance keeps id 2.
    ids = t.Assign({{s1, s1}, {s3, s3}, {s4, s3}}, surfels, {s1, s3, s4});
    EXPECT_EQ(ids[s3], s2);
    EXPECT_EQ(ids[s4], s2);
}

}  // namespace
}  // namespace sgf::graph
