#include "engine/recon/surfel_map.h"

#include <gtest/gtest.h>

namespace sgf::recon {
namespace {

Surfel MakeSurfel(float x, SegmentId label, bool stable, std::int32_t frame) {
    Surfel s;
    s.position = {x, 0.0f, 1.0f};
    s.normal = {0.0f, 0.0f, -1.0f};
    s.radius_m = 0.01f;
    s.confidence = stable ? 2.0f : 1.0f;
    s.stable = stable;
    s.first_seen = s.last_seen = frame;
    s.label = label;
    s.label_confidence = 1.0f;
    return s;
}

TEST(SurfelMapTest, CountsSegmentsThroughAddRelabelAndRemoval) {
    SurfelMap map;
    const SegmentId a = map.NewSegment(), b = map.NewSegment();
    EXPECT_EQ(a, SegmentId(1));
    EXPECT_EQ(b, SegmentId(2));
    map.Add(MakeSurfel(0.0f, a, true, 0));
    map.Add(MakeSurfel(1.0f, a, false, 0));
    map.Add(MakeSurfel(2.0f, b, false, 5));
    EXPECT_EQ(map.size(), 3u);
    EXPECT_EQ(map.StableCount(), 1u);
    EXPECT_EQ(map.SegmentCount(), 2u);
    EXPECT_EQ(map.SegmentSurfelCount(a), 2);
    map.SetLabel(2, a, 1.0f);  // b loses its only surfel
    EXPECT_EQ(map.SegmentCount(), 1u);
    EXPECT_EQ(map.SegmentSurfelCount(a), 3);
    EXPECT_EQ(map.TakeEmptied(), std::vector<std::int32_t>{2});
    // Frame 31: surfel 1 (unstable, last seen 0) is stale; surfel 2 (seen at 5) is not.
    EXPECT_EQ(map.RemoveStale(31, 30), 1u);
    EXPECT_EQ(map.size(), 2u);
    EXPECT_EQ(map.SegmentSurfelCount(a), 2);
    EXPECT_FLOAT_EQ(map.positions()[1].x(), 2.0f);  // the last surfel filled the gap
}

TEST(SurfelMapTest, FuseAveragesByConfidenceAndBecomesStable) {
    SurfelMap map;
    map.Add(MakeSurfel(0.0f, SegmentId(0), false, 0));
    map.Fuse(0, {0.3f, 0.0f, 1.0f}, {0.0f, 0.0f, -1.0f}, {90, 60, 30}, 0.005f, 2.0f, 1, 100.0f,
             2.0f);
    const Surfel s = map.Get(0);
    EXPECT_NEAR(s.position.x(), 0.2f, 1e-6f);  // (1 * 0 + 2 * 0.3) / 3
    EXPECT_FLOAT_EQ(s.confidence, 3.0f);
    EXPECT_FLOAT_EQ(s.radius_m, 0.005f);
    EXPECT_TRUE(s.stable);
    EXPECT_EQ(s.last_seen, 1);
    EXPECT_EQ(s.color.r, 60);
    EXPECT_EQ(map.StableCount(), 1u);
}

TEST(SurfelMapTest, RemapAndGroupBySegment) {
    SurfelMap map;
    const SegmentId a = map.NewSegment(), b = map.NewSegment(), c = map.NewSegment();
    for (int i = 0; i < 6; ++i)
        map.Add(MakeSurfel(float(i), i % 3 == 0 ? a : (i % 3 == 1 ? b : c), true, 0));
    map.RemapLabels({0, 1, 1, 3});  // b merges into a
    EXPECT_EQ(map.SegmentSurfelCount(a), 4);
    EXPECT_EQ(map.SegmentSurfelCount(b), 0);
    EXPECT_EQ(map.SegmentIds(), (std::vector<SegmentId>{a, c}));
    std::vector<std::uint32_t> offsets, indices;
    map.GroupBySegment(&offsets, &indices);
    ASSERT_EQ(offsets.size(), 5u);
    EXPECT_EQ(offsets[1], 0u);  // no unknown surfels
    EXPECT_EQ(offsets[2] - offsets[1], 4u);
    EXPECT_EQ(offsets[4] - offsets[3], 2u);
    for (std::uint32_t k = offsets[3]; k < offsets[4]; ++k) EXPECT_EQ(map.label(indices[k]), c);
    std::vector<std::uint32_t> of_c;
    map.CollectSegmentSurfels(c, &of_c);
    EXPECT_EQ(of_c, (std::vector<std::uint32_t>{2, 5}));
}

}  // namespace
}  // namespace sgf::recon
