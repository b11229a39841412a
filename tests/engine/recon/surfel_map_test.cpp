#include "engine/recon/surfel_map.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/recon/surfel_fusion.h"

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

// Chunks: each surfel's chunk counts it, and the chunk's bounds hold every position the surfel
// has had, through fusion and swap-removal.
TEST(SurfelMapTest, ChunksCountTheirSurfelsAndBoundTheirPositions) {
    SurfelMap map;
    const SegmentId a = map.NewSegment();
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> coord(-3.0f, 3.0f);
    for (int i = 0; i < 2000; ++i) {
        Surfel s = MakeSurfel(0.0f, a, i % 3 == 0, i % 50);
        s.position = {coord(rng), coord(rng), coord(rng)};
        map.Add(s);
    }
    for (std::size_t i = 0; i < map.size(); i += 7) {
        const Eigen::Vector3f moved = map.positions()[i] + Eigen::Vector3f(0.3f, -0.2f, 0.1f);
        map.Fuse(i, moved, {0, 0, -1}, Rgb8{1, 2, 3}, 0.01f, 5.0f, 60, 100.0f, 2.0f);
    }
    const std::size_t removed = map.RemoveStale(60, 20);  // unstable, last seen before 40
    EXPECT_GT(removed, 300u);
    ASSERT_EQ(map.chunk_of().size(), map.size());
    std::vector<std::uint32_t> counted(map.chunks().size(), 0);
    for (std::size_t i = 0; i < map.size(); ++i) {
        const std::uint32_t c = map.chunk_of()[i];
        ASSERT_LT(c, map.chunks().size());
        ++counted[c];
        EXPECT_TRUE(map.chunks()[c].bounds.contains(map.positions()[i])) << i;
    }
    std::size_t total = 0;
    for (std::size_t c = 0; c < counted.size(); ++c) {
        EXPECT_EQ(map.chunks()[c].surfels, counted[c]) << "chunk " << c;
        total += counted[c];
    }
    EXPECT_EQ(total, map.size());
    EXPECT_GT(map.chunks().size(), 100u);  // 6 m cube in 0.5 m chunks
}

// The index map skips chunks out of view: exactly the surfels a full pass would splat (in front,
// inside the index map, facing the camera) are splatted, from views inside and outside a map.
TEST(SurfelMapTest, SplattingSkipsOnlyChunksOutOfView) {
    SurfelMap map;
    const SegmentId a = map.NewSegment();
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> coord(-6.0f, 6.0f), unit(-1.0f, 1.0f);
    for (int i = 0; i < 20000; ++i) {
        Surfel s = MakeSurfel(0.0f, a, true, 0);
        s.position = {coord(rng), coord(rng), 0.5f * coord(rng)};
        s.normal = Eigen::Vector3f(unit(rng), unit(rng), unit(rng)).normalized();
        map.Add(s);
    }
    FrameGeometry g;
    g.intrinsics.width = 80;
    g.intrinsics.height = 60;
    g.intrinsics.fx = g.intrinsics.fy = 60.0;
    g.intrinsics.cx = 39.5;
    g.intrinsics.cy = 29.5;
    g.depth_m = DepthImage(80, 60);  // no usable pixel: the frame only splats
    g.normal_camera = Image<Eigen::Vector3f>(80, 60, Eigen::Vector3f::Zero());
    const FusionParams params;
    SurfelFusion fusion(params);
    int views = 0, culled_some = 0;
    for (int k = 0; k < 24; ++k) {
        const Eigen::Vector3d eye(0.5 * k - 6.0, 8.0 * std::sin(k), 0.3 * std::cos(3.0 * k));
        g.T_camera_to_world = Pose::Identity();
        g.T_camera_to_world.linear() =
            Eigen::AngleAxisd(0.7 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
            Eigen::AngleAxisd(1.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
        g.T_camera_to_world.translation() = eye;
        PixelSurfels pixels;
        const FusionStats stats = fusion.Process(g, 1, &map, &pixels);
        // The full pass, written out.
        const Pose T = g.T_camera_to_world.inverse();
        const int s = params.index_map_scale;
        int expected = 0;
        for (std::size_t i = 0; i < map.size(); ++i) {
            const Eigen::Vector3f pc = T.cast<float>() * map.positions()[i];
            if (pc.z() <= 0.0f) continue;
            const float u = static_cast<float>(g.intrinsics.fx) * s * pc.x() / pc.z() +
                            (static_cast<float>(g.intrinsics.cx) + 0.5f) * s;
            const float v = static_cast<float>(g.intrinsics.fy) * s * pc.y() / pc.z() +
                            (static_cast<float>(g.intrinsics.cy) + 0.5f) * s;
            if (!(u >= 0.0f && v >= 0.0f && u < 80.0f * s && v < 60.0f * s)) continue;
            if (map.normals()[i].dot(map.positions()[i] - eye.cast<float>()) >= 0.0f) continue;
            ++expected;
        }
        EXPECT_EQ(stats.splatted_surfels, expected) << "view " << k;
        ++views;
        culled_some += expected < static_cast<int>(map.size()) / 2 ? 1 : 0;
    }
    EXPECT_EQ(views, 24);
    EXPECT_GT(culled_some, 12);  // most views see less than half of the map
}

}  // namespace
}  // namespace sgf::recon
