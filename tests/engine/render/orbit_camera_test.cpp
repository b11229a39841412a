#include "engine/render/orbit_camera.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace sgf::render {
namespace {

// Fit keeps the direction of view and frames the points: all inside the picture, and the
// outermost close to its edge on one axis, whatever the picture's shape.
TEST(OrbitCameraTest, FitFramesEveryPointTightly) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> x(2.0f, 8.0f), y(-1.0f, 0.5f), z(0.0f, 2.5f);
    std::vector<Eigen::Vector3f> points(2000);
    for (Eigen::Vector3f& p : points) p = {x(rng), y(rng), z(rng)};
    for (const auto& [width, height] : {std::pair{400, 300}, std::pair{200, 400}}) {
        OrbitCamera camera;
        camera.yaw_rad = 2.2;
        camera.pitch_rad = 0.6;
        camera.vertical_fov_rad = 0.9;
        const Eigen::Vector3d dir = (camera.Eye() - camera.target).normalized();
        camera.Fit(points, static_cast<double>(width) / height);
        EXPECT_LT(((camera.Eye() - camera.target).normalized() - dir).norm(), 1e-9);
        const RenderView view = camera.View(width, height);
        const Pose world_to_camera = view.T_camera_to_world.inverse();
        double widest = 0.0;
        for (const Eigen::Vector3f& p : points) {
            const Eigen::Vector3d c = world_to_camera * p.cast<double>();
            ASSERT_GT(c.z(), 0.0);
            const double u = view.intrinsics.fx * c.x() / c.z() + view.intrinsics.cx;
            const double v = view.intrinsics.fy * c.y() / c.z() + view.intrinsics.cy;
            EXPECT_GE(u, 0.0);
            EXPECT_LT(u, width);
            EXPECT_GE(v, 0.0);
            EXPECT_LT(v, height);
            widest = std::max({widest, std::abs(u - view.intrinsics.cx) / (0.5 * width),
                               std::abs(v - view.intrinsics.cy) / (0.5 * height)});
        }
        EXPECT_GT(widest, 0.85) << width << "x" << height;  // no wasted border
        EXPECT_LT(widest, 1.0 / 1.05 + 1e-6);               // the margin is kept
    }
    OrbitCamera unchanged;
    unchanged.Fit({}, 1.0);
    EXPECT_EQ(unchanged.distance_m, OrbitCamera().distance_m);
}

}  // namespace
}  // namespace sgf::render
