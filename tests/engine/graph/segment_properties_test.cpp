#include "engine/graph/segment_properties.h"

#include <set>

#include <gtest/gtest.h>

#include "tests/engine/graph/graph_test_util.h"

namespace sgf::graph {
namespace {

using test::AddSurfel;

TEST(SegmentPropertiesTest, KnownSurfelSet) {
    recon::SurfelMap map;
    const SegmentId a = map.NewSegment(), b = map.NewSegment();
    AddSurfel(&map, {0, 0, 0}, a);
    AddSurfel(&map, {9, 9, 9}, b);  // another segment
    AddSurfel(&map, {2, 0, 0}, a);
    AddSurfel(&map, {50, -50, 50}, a, false);  // unstable: not counted
    AddSurfel(&map, {0, 4, 0}, a);
    AddSurfel(&map, {2, 4, 2}, a);
    const SegmentProperties p = ComputeSegmentProperties(map, a, 7);
    EXPECT_EQ(p.id, a);
    EXPECT_EQ(p.surfel_count, 4);
    EXPECT_EQ(p.last_changed_frame, 7);
    EXPECT_NEAR(p.centroid_m.x(), 1.0f, 1e-6f);
    EXPECT_NEAR(p.centroid_m.y(), 2.0f, 1e-6f);
    EXPECT_NEAR(p.centroid_m.z(), 0.5f, 1e-6f);
    EXPECT_NEAR(p.std_m.x(), 1.0f, 1e-6f);
    EXPECT_NEAR(p.std_m.y(), 2.0f, 1e-6f);
    EXPECT_NEAR(p.std_m.z(), std::sqrt(0.75f), 1e-6f);
    EXPECT_EQ(p.bbox.min_m, Eigen::Vector3f(0, 0, 0));
    EXPECT_EQ(p.bbox.max_m, Eigen::Vector3f(2, 4, 2));
    EXPECT_FLOAT_EQ(p.max_length_m, 4.0f);
    EXPECT_FLOAT_EQ(p.volume_m3, 16.0f);

    const SegmentProperties pb = ComputeSegmentProperties(map, b, 0);
    EXPECT_EQ(pb.surfel_count, 1);
    EXPECT_EQ(pb.std_m, Eigen::Vector3f::Zero());
    EXPECT_FLOAT_EQ(pb.volume_m3, 0.0f);
    EXPECT_EQ(ComputeSegmentProperties(map, SegmentId(99), 0).surfel_count, 0);
}

TEST(SegmentPropertiesTest, BatchEqualsOneByOne) {
    recon::SurfelMap map;
    std::vector<SegmentId> ids;
    for (int s = 0; s < 5; ++s) ids.push_back(map.NewSegment());
    for (int i = 0; i < 200; ++i) {
        AddSurfel(&map, {0.01f * i, std::sin(0.1f * i), 0.3f * (i % 7)}, ids[(i * 7) % 5],
                  i % 3 != 0);
    }
    const auto batch = ComputeSegmentProperties(map, {ids[4], ids[1], ids[2]}, 3);
    ASSERT_EQ(batch.size(), 3u);
    EXPECT_TRUE(batch[0].SameGeometry(ComputeSegmentProperties(map, ids[4], 3)));
    EXPECT_TRUE(batch[1].SameGeometry(ComputeSegmentProperties(map, ids[1], 3)));
    EXPECT_TRUE(batch[2].SameGeometry(ComputeSegmentProperties(map, ids[2], 3)));
    EXPECT_GT(batch[0].surfel_count, 0);
}

TEST(SegmentPropertiesTest, SamplerIsDeterministicAndUsesOnlyStableSurfels) {
    recon::SurfelMap map;
    const SegmentId a = map.NewSegment(), b = map.NewSegment();
    std::set<float> stable_x;
    for (int i = 0; i < 2000; ++i) {
        const bool stable = i % 3 != 0;
        AddSurfel(&map, {static_cast<float>(i), 0, 0}, a, stable);
        if (stable) stable_x.insert(static_cast<float>(i));
        AddSurfel(&map, {-1, -1, -1}, b);
    }
    const SegmentSample s1 = SampleStableSurfels(map, a, 512, 42);
    const SegmentSample s2 = SampleStableSurfels(map, a, 512, 42);
    const SegmentSample s3 = SampleStableSurfels(map, a, 512, 43);
    ASSERT_EQ(s1.positions.size(), 512u);
    ASSERT_EQ(s1.normals.size(), 512u);
    ASSERT_EQ(s1.colors.size(), 512u);
    EXPECT_EQ(s1.positions, s2.positions);
    EXPECT_NE(s1.positions, s3.positions);
    std::set<float> seen;
    for (const Eigen::Vector3f& p : s1.positions) {
        EXPECT_EQ(stable_x.count(p.x()), 1u) << "unstable or foreign surfel sampled: " << p.x();
        seen.insert(p.x());
    }
    EXPECT_EQ(seen.size(), 512u) << "enough stable surfels: no repeats";
}

TEST(SegmentPropertiesTest, SamplerRepeatsWhenTooFewAndCoversAll) {
    recon::SurfelMap map;
    const SegmentId a = map.NewSegment();
    for (int i = 0; i < 100; ++i) AddSurfel(&map, {static_cast<float>(i), 1, 2}, a, i < 40);
    const SegmentSample s = SampleStableSurfels(map, a, 512, 1);
    ASSERT_EQ(s.positions.size(), 512u);
    std::set<float> seen;
    for (const Eigen::Vector3f& p : s.positions) {
        EXPECT_LT(p.x(), 40.0f);
        seen.insert(p.x());
    }
    EXPECT_EQ(seen.size(), 40u);
    EXPECT_TRUE(SampleStableSurfels(map, SegmentId(7), 512, 1).positions.empty());
}

}  // namespace
}  // namespace sgf::graph
