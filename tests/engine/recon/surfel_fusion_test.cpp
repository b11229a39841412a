#include "engine/recon/surfel_fusion.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "engine/recon/surfel_map.h"

namespace sgf::recon {
namespace {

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
