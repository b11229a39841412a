#include "engine/eval/segment_quality.h"

#include <gtest/gtest.h>

namespace sgf::eval {
namespace {

// Two instances side by side: instance 1 samples on x in [0, 1), instance 2 on x in [2, 3), a
// 1 cm grid in the z = 0 plane, all visible.
GtSurface TwoPlanes() {
    GtSurface gt;
    for (int i = 0; i < 100; ++i) {
        for (int j = 0; j < 50; ++j) {
            for (std::uint32_t id : {1u, 2u}) {
                const float x0 = id == 1 ? 0.0f : 2.0f;
                gt.points.push_back({x0 + 0.01f * i, 0.01f * j, 0.0f});
                gt.normals.push_back({0, 0, 1});
                gt.instance.push_back(id);
                gt.visible.push_back(1);
            }
        }
    }
    gt.instance_class = {0, 6, 4};
    return gt;
}

TEST(SegmentQualityTest, PureSegmentsScorePerfectly) {
    const GtSurface gt = TwoPlanes();
    std::vector<Eigen::Vector3f> p = gt.points;
    std::vector<std::int64_t> seg;
    for (std::uint32_t id : gt.instance) seg.push_back(id == 1 ? 10 : 20);
    const SegmentQuality q = EvaluateSegments(gt, p, seg);
    EXPECT_DOUBLE_EQ(q.purity, 1.0);
    EXPECT_DOUBLE_EQ(q.undersegmentation, 0.0);
    EXPECT_DOUBLE_EQ(q.matched_surfel_share, 1.0);
    EXPECT_DOUBLE_EQ(q.coverage, 1.0);
    EXPECT_EQ(q.segments, 2u);
    ASSERT_EQ(q.instances.size(), 2u);
    EXPECT_EQ(q.instances[1].class_id, 4);
}

TEST(SegmentQualityTest, MixedSegmentIsUnderSegmentedAndUnmatched) {
    const GtSurface gt = TwoPlanes();
    // Segment 10: 300 surfels on instance 1 and 200 on instance 2 (a 60/40 mix);
    // segment 20: 500 surfels on instance 2 only.
    std::vector<Eigen::Vector3f> p;
    std::vector<std::int64_t> seg;
    for (int i = 0; i < 300; ++i) p.push_back({0.002f * i, 0.1f, 0}), seg.push_back(10);
    for (int i = 0; i < 200; ++i) p.push_back({2.0f + 0.002f * i, 0.1f, 0}), seg.push_back(10);
    for (int i = 0; i < 500; ++i) p.push_back({2.0f + 0.001f * i, 0.3f, 0}), seg.push_back(20);
    p.push_back({0.5f, 0.2f, 1.0f}), seg.push_back(20);  // a floater 1 m off the surface
    p.push_back({0.5f, 0.2f, 0.0f}), seg.push_back(0);   // unlabelled: ignored
    const SegmentQuality q = EvaluateSegments(gt, p, seg);
    EXPECT_EQ(q.surfels, 1001u);
    EXPECT_NEAR(q.unassigned_share, 1.0 / 1001.0, 1e-12);
    EXPECT_EQ(q.unlabelled, 1u);  // reported, outside the other figures
    EXPECT_NEAR(q.unlabelled_share, 1.0 / 1002.0, 1e-12);
    EXPECT_NEAR(q.purity, (300.0 + 500.0) / 1000.0, 1e-12);
    EXPECT_NEAR(q.undersegmentation, 0.5, 1e-12);
    EXPECT_NEAR(q.matched_surfel_share, 500.0 / 1000.0, 1e-12);
    // Coverage is local: only GT samples within 4 cm of a surfel count.
    EXPECT_GT(q.coverage, 0.0);
    EXPECT_LT(q.coverage, 0.5);
}

TEST(SegmentQualityTest, CombineWeightsBySurfelsAndSegments) {
    SegmentQuality a, b;
    a.purity = 1.0, a.surfels = 100, a.segments = 1, a.matched_surfel_share = 1.0;
    b.purity = 0.5, b.surfels = 300, b.segments = 3, b.undersegmentation = 1.0 / 3.0;
    b.unlabelled = 100;
    const SegmentQuality all = Combine({a, b});
    EXPECT_EQ(all.unlabelled, 100u);
    EXPECT_NEAR(all.unlabelled_share, 100.0 / 500.0, 1e-12);
    EXPECT_NEAR(all.purity, (100 * 1.0 + 300 * 0.5) / 400.0, 1e-12);
    EXPECT_NEAR(all.matched_surfel_share, 100.0 / 400.0, 1e-12);
    EXPECT_NEAR(all.undersegmentation, 1.0 / 4.0, 1e-12);
    EXPECT_EQ(all.surfels, 400u);
}

// The mixed segments of several scenes, counted by the classes they join: a table (class 6)
// with a chair (4) in two scenes, a table with a table in one.
TEST(SegmentQualityTest, MixedSegmentsAreCountedByTheClassesTheyJoin) {
    const GtSurface gt = TwoPlanes();
    std::vector<Eigen::Vector3f> p;
    std::vector<std::int64_t> seg;
    // Segment 10: 300 surfels on instance 1 (table), 200 on instance 2 (chair).
    for (int i = 0; i < 300; ++i) p.push_back({0.002f * i, 0.1f, 0}), seg.push_back(10);
    for (int i = 0; i < 200; ++i) p.push_back({2.0f + 0.002f * i, 0.1f, 0}), seg.push_back(10);
    const SegmentQuality mixed = EvaluateSegments(gt, p, seg);
    ASSERT_EQ(mixed.mixed.size(), 1u);
    SegmentQuality two_tables;  // as EvaluateSegments reports one, largest instance first
    two_tables.mixed.push_back({7, 90, {{5, 6, 60}, {8, 6, 30}}});
    const SegmentQuality pure = EvaluateSegments(gt, {{0.1f, 0.1f, 0}}, {3});
    ASSERT_TRUE(pure.mixed.empty());

    const std::vector<MixedClassPair> pairs = MixedByClasses({mixed, pure, two_tables, mixed});
    ASSERT_EQ(pairs.size(), 2u);
    EXPECT_EQ(pairs[0].class_a, 4);  // chair + table, the smaller id first
    EXPECT_EQ(pairs[0].class_b, 6);
    EXPECT_EQ(pairs[0].segments, 2u);
    EXPECT_EQ(pairs[0].surfels, 1000u);
    EXPECT_EQ(pairs[1].class_a, 6);
    EXPECT_EQ(pairs[1].class_b, 6);
    EXPECT_EQ(pairs[1].segments, 1u);
    EXPECT_EQ(pairs[1].surfels, 90u);
    EXPECT_TRUE(MixedByClasses({pure}).empty());
}

}  // namespace
}  // namespace sgf::eval
