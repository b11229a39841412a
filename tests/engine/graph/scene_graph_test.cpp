#include "engine/graph/scene_graph.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/engine/graph/graph_test_util.h"

namespace sgf::graph {
namespace {

using recon::SegmentEvent;
using test::AddLattice;
using test::AddSurfel;
using Type = SegmentEvent::Type;

// The incremental graph equals one rebuilt from scratch: same nodes, same edges.
::testing::AssertionResult SameAsRebuild(const SceneGraph& g, const recon::SurfelMap& map) {
    SceneGraph ref(g.params());
    ref.Rebuild(map, g.frame());
    if (g.nodes().size() != ref.nodes().size())
        return ::testing::AssertionFailure()
               << g.nodes().size() << " nodes, rebuild has " << ref.nodes().size();
    for (const auto& [id, p] : ref.nodes()) {
        const SegmentProperties* q = g.Node(id);
        if (q == nullptr) return ::testing::AssertionFailure() << "node " << id << " missing";
        if (!test::SameNode(*q, p))
            return ::testing::AssertionFailure() << "node " << id << " differs from rebuild";
    }
    if (g.Edges() != ref.Edges()) return ::testing::AssertionFailure() << "edges differ";
    return ::testing::AssertionSuccess();
}

SegmentEvent Ev(Type t, SegmentId s, SegmentId into = SegmentId(0)) { return {t, s, into}; }

TEST(SceneGraphTest, IncrementalEqualsRebuildThroughAddGrowMergeRemove) {
    recon::SurfelMap map;
    SceneGraph g;
    const SegmentId s1 = map.NewSegment(), s2 = map.NewSegment(), s3 = map.NewSegment();
    const SegmentId s4 = map.NewSegment(), s5 = map.NewSegment();
    // Frame 0: s1 [0, 0.2], s2 [0.8, 1.0] and s5 [1.9, 2.0] on x; s3 far away.
    AddLattice(&map, {0, 0, 0}, {0.2f, 0.2f, 0.2f}, s1);
    AddLattice(&map, {0.8f, 0, 0}, {1.0f, 0.2f, 0.2f}, s2);
    AddLattice(&map, {1.9f, 0, 0}, {2.0f, 0.2f, 0.2f}, s5);
    AddLattice(&map, {6, 6, 6}, {6.5f, 6.5f, 6.5f}, s3);
    GraphUpdate u = g.ApplyFrame(
        map,
        {Ev(Type::kAdded, s1), Ev(Type::kAdded, s2), Ev(Type::kAdded, s3), Ev(Type::kAdded, s5)},
        0);
    EXPECT_EQ(u.added, (std::vector<SegmentId>{s1, s2, s3, s5}));
    EXPECT_TRUE(u.edges_changed);
    EXPECT_TRUE(SameAsRebuild(g, map));
    EXPECT_EQ(g.Edges(), (std::vector<SegmentPair>{{s1, s2}, {s2, s5}}));
    const std::uint64_t v0 = g.version();

    // Frame 1: s1 grows a little (no structural change); s3 gets unstable surfels only.
    AddSurfel(&map, {0.1f, 0.25f, 0.1f}, s1);
    AddSurfel(&map, {60, 60, 60}, s3, false);
    u = g.ApplyFrame(map, {Ev(Type::kGrown, s1), Ev(Type::kGrown, s3)}, 1);
    EXPECT_EQ(u.updated, (std::vector<SegmentId>{s1, s3}));
    EXPECT_FALSE(u.edges_changed);
    EXPECT_EQ(g.version(), v0);
    EXPECT_EQ(g.Node(s1)->last_changed_frame, 1);
    EXPECT_EQ(g.Node(s2)->last_changed_frame, 0);
    EXPECT_EQ(g.Node(s3)->surfel_count, 27) << "unstable surfels do not count";
    EXPECT_TRUE(SameAsRebuild(g, map));

    // Frame 2: s2 merges into s1; s2's neighbour s5 becomes s1's neighbour.
    std::vector<std::int32_t> root = {0, 1, 1, 3, 4, 5};
    map.RemapLabels(root);
    u = g.ApplyFrame(map, {Ev(Type::kMerged, s2, s1), Ev(Type::kGrown, s1)}, 2);
    EXPECT_EQ(u.removed, std::vector<SegmentId>{s2});
    EXPECT_EQ(u.merged, (std::vector<SegmentPair>{{s2, s1}}));
    EXPECT_EQ(g.Node(s2), nullptr);
    EXPECT_EQ(g.Edges(), (std::vector<SegmentPair>{{s1, s5}}));
    EXPECT_GT(g.version(), v0);
    EXPECT_TRUE(SameAsRebuild(g, map));

    // Frame 3: s3's surfels move to a new segment s4 (s3 removed, s4 added near s5).
    for (std::size_t i = 0; i < map.size(); ++i) {
        if (map.label(i) == s3) map.SetLabel(i, s4, 1.0f);
    }
    for (std::size_t i = 0; i < map.size(); ++i) {
        if (map.label(i) == s4 && map.stable(i))
            map.Fuse(i, map.positions()[i] - Eigen::Vector3f(3.8f, 6, 6), Eigen::Vector3f::UnitZ(),
                     {1, 2, 3}, 0.01f, 1000.0f, 3, 100.0f, 2.0f);
    }
    u = g.ApplyFrame(map, {Ev(Type::kAdded, s4), Ev(Type::kRemoved, s3)}, 3);
    EXPECT_EQ(u.added, std::vector<SegmentId>{s4});
    EXPECT_EQ(u.removed, std::vector<SegmentId>{s3});
    EXPECT_TRUE(SameAsRebuild(g, map));
    EXPECT_EQ(g.neighbours().Neighbours(s4).count(s5), 1u);

    // Frame 4: all of s5's surfels lose their label (removed).
    for (std::size_t i = 0; i < map.size(); ++i) {
        if (map.label(i) == s5) map.SetLabel(i, SegmentId(0), 0.0f);
    }
    u = g.ApplyFrame(map, {Ev(Type::kRemoved, s5)}, 4);
    EXPECT_EQ(u.removed, std::vector<SegmentId>{s5});
    EXPECT_TRUE(g.neighbours().Neighbours(s4).empty());
    EXPECT_TRUE(SameAsRebuild(g, map));
    EXPECT_EQ(g.nodes().size(), 2u);
}

TEST(SceneGraphTest, DueSegmentsFollowTheScheduler) {
    recon::SurfelMap map;
    SceneGraph g;
    const SegmentId big = map.NewSegment(), small = map.NewSegment();
    AddLattice(&map, {0, 0, 0}, {1, 1, 1}, big, 9);    // 729 surfels
    AddLattice(&map, {0, 0, 2}, {1, 1, 3}, small, 7);  // 343
    g.ApplyFrame(map, {Ev(Type::kAdded, big), Ev(Type::kAdded, small)}, 0);
    EXPECT_EQ(g.DueSegments(), std::vector<SegmentId>{big});
    g.MarkFed(g.DueSegments(), 0);
    EXPECT_TRUE(g.DueSegments().empty());
    for (int i = 0; i < 80; ++i) AddSurfel(&map, {0.5f, 0.5f, 0.01f * i}, big);  // +11%
    g.ApplyFrame(map, {Ev(Type::kGrown, big)}, 1);
    EXPECT_EQ(g.DueSegments(), std::vector<SegmentId>{big});
    g.MarkFed({big}, 1);
    g.ApplyFrame(map, {}, 61);
    EXPECT_EQ(g.DueSegments(), std::vector<SegmentId>{big});
}

TEST(SceneGraphTest, EdgeDescriptor) {
    SegmentProperties a, b;
    a.centroid_m = {1, 2, 3};
    b.centroid_m = {0.5f, 2, 4};
    a.std_m = {0.1f, 0.2f, 0.3f};
    b.std_m = {0.2f, 0.2f, 0.1f};
    a.bbox = {{0, 0, 0}, {2, 1, 1}};
    b.bbox = {{0, 0, 0}, {1, 1, 0}};  // flat: z clamped to 1 mm
    const EdgeDescriptor d = ComputeEdgeDescriptor(a, b, 1e-3f);
    const float expected[kEdgeDescriptorSize] = {
        0.5f,          0, -1, -0.1f, 0, 0.2f, std::log(2.0f), 0, std::log(1e3f), std::log(2e3f),
        std::log(2.0f)};
    for (int k = 0; k < kEdgeDescriptorSize; ++k)
        EXPECT_NEAR(d[static_cast<std::size_t>(k)], expected[k], 1e-5f) << k;
    const EdgeDescriptor r = ComputeEdgeDescriptor(b, a, 1e-3f);
    for (std::size_t k = 0; k < d.size(); ++k) EXPECT_NEAR(r[k], -d[k], 1e-6f) << k;
}

}  // namespace
}  // namespace sgf::graph
