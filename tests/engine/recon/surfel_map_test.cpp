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

// A wall at z = `wall_m` seen by a camera at `eye` looking along +z: every pixel usable.
FrameGeometry WallView(const Eigen::Vector3d& eye, float wall_m) {
    FrameGeometry g;
    g.intrinsics.width = 80;
    g.intrinsics.height = 60;
    g.intrinsics.fx = g.intrinsics.fy = 60.0;
    g.intrinsics.cx = 39.5;
    g.intrinsics.cy = 29.5;
    g.T_camera_to_world.translation() = eye;
    const float z = wall_m - static_cast<float>(eye.z());
    g.depth_m = DepthImage(80, 60, z);
    g.color = ColorImage(80, 60);
    g.vertex_camera = Image<Eigen::Vector3f>(80, 60, Eigen::Vector3f::Zero());
    g.vertex_world = Image<Eigen::Vector3f>(80, 60, Eigen::Vector3f::Zero());
    g.normal_camera = Image<Eigen::Vector3f>(80, 60, Eigen::Vector3f(0.0f, 0.0f, -1.0f));
    g.normal_world = g.normal_camera;
    for (int y = 0; y < 60; ++y) {
        for (int x = 0; x < 80; ++x) {
            const Eigen::Vector3f v((x - 39.5f) / 60.0f * z, (y - 29.5f) / 60.0f * z, z);
            g.vertex_camera.at(x, y) = v;
            g.vertex_world.at(x, y) = v + eye.cast<float>();
        }
    }
    return g;
}

// Views of one wall from about the same distance keep adding surfels where the map's centres
// leave a pixel's index cells empty; with the cover rule they do not, and a view from half the
// distance still adds the finer surfels it sees.
TEST(SurfelFusionTest, CoveredPixelsMakeNoNewSurfelsUnlessTheViewIsFiner) {
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> shift(-0.05, 0.05), depth(-0.08, 0.08);
    std::vector<Eigen::Vector3d> eyes;
    for (int k = 0; k < 60; ++k) eyes.emplace_back(shift(rng), shift(rng), depth(rng));
    auto surfels_after = [&](float cover_ratio, SurfelMap* map) {
        FusionParams params;
        params.cover_radius_ratio = cover_ratio;
        SurfelFusion fusion(params);
        PixelSurfels pixels;
        int covered = 0;
        for (std::size_t k = 0; k < eyes.size(); ++k) {
            const FusionStats stats =
                fusion.Process(WallView(eyes[k], 2.0f), static_cast<std::int32_t>(k), map, &pixels);
            covered += stats.covered_px;
            // Every usable pixel is fused, covered or new.
            EXPECT_EQ(stats.associated_px + stats.covered_px + stats.new_surfels, 80 * 60);
        }
        return covered;
    };
    SurfelMap dense, sparse;
    EXPECT_EQ(surfels_after(0.0f, &dense), 0);
    EXPECT_GT(surfels_after(1.5f, &sparse), 0);
    const double px = 80.0 * 60.0;
    EXPECT_GT(static_cast<double>(dense.size()), 1.5 * px);
    EXPECT_LT(static_cast<double>(sparse.size()), 1.3 * px);
    EXPECT_LT(static_cast<double>(sparse.size()), 0.8 * static_cast<double>(dense.size()));

    // From 0.8 m instead of about 2 the new disks are 2.4 times smaller (at most 1.84 cm times
    // 1.5 even at the slanted corners), the map's at least 0.71 * 1.92 m / 60 = 2.27 cm: none
    // covers a pixel.
    FusionParams params;
    params.cover_radius_ratio = 1.5f;
    SurfelFusion fusion(params);
    PixelSurfels pixels;
    const std::size_t before = sparse.size();
    const FusionStats close = fusion.Process(WallView({0.0, 0.0, 1.2}, 2.0f), 70, &sparse, &pixels);
    EXPECT_EQ(close.covered_px, 0);
    EXPECT_GT(close.new_surfels, 80 * 60 / 2);
    EXPECT_EQ(sparse.size(),
              before + static_cast<std::size_t>(close.new_surfels - close.removed_surfels));
    // Every covered pixel names a surfel whose disk, as the frame found the map, holds its
    // point (no surfel is removed in that frame, so the indices stay).
    FusionParams keep = params;
    keep.unstable_timeout_frames = 1000;
    SurfelFusion again(keep);
    const FrameGeometry g = WallView({0.02, -0.01, 0.05}, 2.0f);
    const std::vector<Eigen::Vector3f> positions = sparse.positions();
    const std::vector<float> radii = sparse.radii_m();
    const FusionStats stats = again.Process(g, 71, &sparse, &pixels);
    EXPECT_EQ(stats.removed_surfels, 0);
    EXPECT_GT(stats.covered_px, 0);
    for (int y = 0; y < 60; ++y) {
        for (int x = 0; x < 80; ++x) {
            if (!pixels.covered.at(x, y)) continue;
            const auto i = static_cast<std::size_t>(pixels.surfel.at(x, y));
            const Eigen::Vector3f d = g.vertex_world.at(x, y) - positions[i];
            EXPECT_LE(d.head<2>().norm(), radii[i] * 1.0001f);
        }
    }
}

}  // namespace
}  // namespace sgf::recon
