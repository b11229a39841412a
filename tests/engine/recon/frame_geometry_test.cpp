#include "engine/recon/frame_geometry.h"

#include <cmath>

#include <gtest/gtest.h>

namespace sgf::recon {
namespace {

const CameraIntrinsics kVga{640, 480, 525.0, 525.0, 319.5, 239.5};

// A frame of the plane n.X = d (camera space), seen from a camera rotated about world z.
RgbdFrame PlaneFrame(const Eigen::Vector3d& n, double d) {
    RgbdFrame f;
    f.intrinsics = kVga;
    f.T_camera_to_world = Pose(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
    f.depth_m = DepthImage(640, 480);
    f.color = ColorImage(640, 480, {10, 20, 30});
    for (int v = 0; v < 480; ++v) {
        for (int u = 0; u < 640; ++u) {
            const Eigen::Vector3d ray((u - kVga.cx) / kVga.fx, (v - kVga.cy) / kVga.fy, 1.0);
            f.depth_m.at(u, v) = static_cast<float>(d / n.dot(ray));
        }
    }
    return f;
}

TEST(ReconPyramidTest, DownsampleKeepsMedianLayerAndSkipsInvalid) {
    DepthImage depth(4, 2, 2.0f);
    ColorImage color(4, 2, {100, 100, 100});
    depth.at(1, 1) = 3.0f;  // outlier in the first block
    color.at(1, 1) = {0, 0, 0};
    depth.at(2, 0) = depth.at(3, 0) = depth.at(2, 1) = depth.at(3, 1) = 0.0f;  // invalid block
    DepthImage out;
    ColorImage out_color;
    DownsampleDepthColor(depth, color, 0.03f, &out, &out_color);
    ASSERT_EQ(out.width(), 2);
    ASSERT_EQ(out.height(), 1);
    EXPECT_FLOAT_EQ(out.at(0, 0), 2.0f);
    EXPECT_EQ(out_color.at(0, 0).r, 100);  // the outlier's colour is left out too
    EXPECT_FLOAT_EQ(out.at(1, 0), 0.0f);
}

TEST(ReconPyramidTest, WorkingLevelSizesAndIntrinsics) {
    for (int level : {0, 1, 2, 3}) {
        PyramidParams params;
        params.working_level = level;
        FramePreprocessor pre(params);
        FrameGeometry g;
        // Level 0 of LevelDepth is the frame itself: it must outlive the call (a temporary here
        // was a stack-use-after-scope, found by make sanitize).
        const RgbdFrame frame = PlaneFrame({0.0, 0.0, -1.0}, -2.0);
        pre.Process(frame, &g);
        EXPECT_EQ(g.width(), 640 >> level);
        EXPECT_EQ(g.height(), 480 >> level);
        EXPECT_NEAR(g.intrinsics.fx, 525.0 / (1 << level), 1e-9);
        EXPECT_NEAR(g.depth_m.at(g.width() / 2, g.height() / 2), 2.0f, 1e-4f);
        EXPECT_EQ(pre.LevelDepth(level).width(), 640 >> level);
    }
}

TEST(ReconNormalsTest, PlaneNormalsAndVerticesAreExact) {
    const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, -1.0).normalized();
    FramePreprocessor pre(PyramidParams{});
    FrameGeometry g;
    const RgbdFrame frame = PlaneFrame(n, -2.0);
    pre.Process(frame, &g);
    const Eigen::Vector3f n_world = (frame.T_camera_to_world.rotation() * n).cast<float>();
    int usable = 0;
    for (std::size_t i = 0; i < g.depth_m.size(); ++i) {
        if (!g.Usable(i)) continue;
        ++usable;
        ASSERT_GT(g.normal_camera.data()[i].dot(n.cast<float>()), std::cos(0.5f * M_PI / 180.0f));
        ASSERT_GT(g.normal_world.data()[i].dot(n_world), std::cos(0.5f * M_PI / 180.0f));
        // Vertices lie on the plane (the pyramid averages, so allow 2 mm).
        ASSERT_NEAR(g.vertex_camera.data()[i].cast<double>().dot(n), -2.0, 2e-3);
    }
    EXPECT_EQ(usable, 160 * 120);
}

TEST(ReconNormalsTest, BilateralFilterKeepsPlanesAndHoles) {
    PyramidParams params;
    params.bilateral_filter = true;
    FramePreprocessor pre(params);
    RgbdFrame frame = PlaneFrame({0.0, 0.0, -1.0}, -1.5);
    for (int v = 0; v < 480; ++v) frame.depth_m.at(100, v) = frame.depth_m.at(101, v) = 0.0f;
    for (int v = 0; v < 480; ++v) frame.depth_m.at(102, v) = frame.depth_m.at(103, v) = 0.0f;
    FrameGeometry g;
    pre.Process(frame, &g);
    EXPECT_FLOAT_EQ(g.depth_m.at(25, 60), 0.0f);  // the hole column stays a hole
    EXPECT_NEAR(g.depth_m.at(80, 60), 1.5f, 1e-4f);
}

}  // namespace
}  // namespace sgf::recon
