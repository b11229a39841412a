#include "engine/io/gravity.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "engine/io/frame_source.h"
#include "tests/support/fixtures.h"
#include "tests/support/frame_checks.h"

namespace sgf::io {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

// A camera at 1.5 m looking along +x of a z-up room, pitched down by `pitch_deg` and rolled by
// `roll_deg`: a floor at z = 0 and a wall at x = 3, ray-cast exactly.
RgbdFrame RoomFrame(double pitch_deg, double roll_deg, double yaw_deg) {
    RgbdFrame f;
    f.intrinsics = CameraIntrinsics{160, 120, 120.0, 120.0, 79.5, 59.5};
    // OpenCV camera axes for a level camera looking along +x: x_cam = -y, y_cam = -z, z_cam = +x.
    Eigen::Matrix3d level;
    level.col(0) = -Eigen::Vector3d::UnitY();
    level.col(1) = -Eigen::Vector3d::UnitZ();
    level.col(2) = Eigen::Vector3d::UnitX();
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(yaw_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        level * Eigen::AngleAxisd(-pitch_deg * kPi / 180.0, Eigen::Vector3d::UnitX()) *
        Eigen::AngleAxisd(roll_deg * kPi / 180.0, Eigen::Vector3d::UnitZ());
    f.T_camera_to_world = Pose::Identity();
    f.T_camera_to_world.linear() = R;
    f.T_camera_to_world.translation() = Eigen::Vector3d(0.0, 0.0, 1.5);
    f.depth_m = DepthImage(f.intrinsics.width, f.intrinsics.height, 0.0f);
    f.color = ColorImage(f.intrinsics.width, f.intrinsics.height);
    const Eigen::Vector3d c = f.T_camera_to_world.translation();
    // Wall plane in the yaw-turned room: n . p = 3 with n the turned +x.
    const Eigen::Vector3d wall_n =
        Eigen::AngleAxisd(yaw_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()) *
        Eigen::Vector3d::UnitX();
    for (int v = 0; v < f.intrinsics.height; ++v) {
        for (int u = 0; u < f.intrinsics.width; ++u) {
            const Eigen::Vector3d ray_cam = f.intrinsics.Backproject(u, v, 1.0);  // z = 1
            const Eigen::Vector3d ray = R * ray_cam;
            double t = std::numeric_limits<double>::infinity();
            if (ray.z() < -1e-9) t = std::min(t, -c.z() / ray.z());
            if (ray.dot(wall_n) > 1e-9) t = std::min(t, (3.0 - c.dot(wall_n)) / ray.dot(wall_n));
            if (std::isfinite(t) && t < 8.0) f.depth_m.at(u, v) = static_cast<float>(t);
        }
    }
    return f;
}

std::vector<RgbdFrame> Turned(std::vector<RgbdFrame> frames, const Eigen::Matrix3d& Q) {
    for (RgbdFrame& f : frames) {
        Pose T = Pose::Identity();
        T.linear() = Q;
        f.T_camera_to_world = T * f.T_camera_to_world;
    }
    return frames;
}

TEST(GravityTest, UpFromTheFloorAndNotFromTheTiltedCamera) {
    // Cameras pitched 35 deg down: their image "up" is 35 deg off gravity, the floor is not.
    const std::vector<RgbdFrame> room = {RoomFrame(35, 3, 0), RoomFrame(30, -2, 40),
                                         RoomFrame(40, 0, -60)};
    const Eigen::Matrix3d Q =
        Eigen::AngleAxisd(1.9, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
    const std::vector<RgbdFrame> frames = Turned(room, Q);
    const Eigen::Vector3d truth = Q * Eigen::Vector3d::UnitZ();

    Eigen::Vector3d prior = Eigen::Vector3d::Zero();
    for (const RgbdFrame& f : frames) prior -= f.T_camera_to_world.linear().col(1);
    EXPECT_GT(AngleDeg(prior, truth), 25.0);  // the cameras alone would be far off

    const GravityEstimate e = EstimateUp(frames);
    EXPECT_TRUE(e.from_surfaces);
    EXPECT_EQ(e.frames, 3);
    EXPECT_LT(AngleDeg(e.up_in_input, truth), 0.5);
    EXPECT_NEAR(e.tilt_deg, AngleDeg(truth, Eigen::Vector3d::UnitZ()), 0.5);
    EXPECT_GT(e.support, 0.2);

    // Turning the input world by RotationUpToZ puts the floor's normal on +z again.
    const Pose T = RotationUpToZ(e.up_in_input);
    EXPECT_LT(AngleDeg(T.linear() * truth, Eigen::Vector3d::UnitZ()), 0.5);
    EXPECT_LT(T.translation().norm(), 1e-12);
}

TEST(GravityTest, WithoutUpwardSurfacesTheCamerasDecide) {
    // Camera looking straight at the wall and level: no floor in view.
    RgbdFrame f = RoomFrame(0, 0, 0);
    for (int v = 0; v < f.depth_m.height(); ++v) {
        for (int u = 0; u < f.depth_m.width(); ++u) {
            if (f.depth_m.at(u, v) > 3.2f) f.depth_m.at(u, v) = 0.0f;  // floor hits are farther
        }
    }
    const GravityEstimate e = EstimateUp({f});
    EXPECT_FALSE(e.from_surfaces);
    EXPECT_LT(AngleDeg(e.up_in_input, Eigen::Vector3d::UnitZ()), 1e-6);
    EXPECT_EQ(EstimateUp({}).frames, 0);
}

TEST(GravityTest, ModeNamesRoundTrip) {
    for (GravityMode m : {GravityMode::kAuto, GravityMode::kEstimate, GravityMode::kKeep}) {
        GravityMode back = GravityMode::kKeep;
        ASSERT_TRUE(ParseGravityMode(GravityModeName(m), &back));
        EXPECT_EQ(back, m);
    }
    GravityMode m = GravityMode::kAuto;
    EXPECT_FALSE(ParseGravityMode("up", &m));
}

// The real 7-Scenes sample: its world is the tracker's (y roughly down). `auto` turns it so that
// the hand-held camera is level about its optical axis, as a person holds it, and every pose is
// the stored one turned by the same rotation.
TEST(GravityRealSampleTest, SevenScenesKitchenIsTurnedUpright) {
    const std::string dir = test::SharedDataDir() + "/7scenes-redkitchen-50";
    if (!fs::exists(dir)) GTEST_SKIP() << "sample data not present: " << dir;
    auto stored = OpenFrameSource(dir, test::PosesAsStored());
    auto turned = OpenFrameSource(dir);
    const GravityAlignment& g = turned->Gravity();
    ASSERT_TRUE(g.turned);
    EXPECT_EQ(g.mode, GravityMode::kAuto);
    EXPECT_TRUE(g.estimate.from_surfaces);
    EXPECT_EQ(g.estimate.frames, 5);
    EXPECT_GT(g.estimate.tilt_deg, 90.0);  // the stored world has y (not z) roughly down
    EXPECT_FALSE(stored->Gravity().turned);
    EXPECT_NE(g.how.find("turned the world"), std::string::npos);

    double max_roll_deg = 0.0, max_roll_stored_deg = 0.0;
    for (std::size_t i = 0; i < turned->Size(); i += 7) {
        const RgbdFrame a = stored->Read(i);
        const RgbdFrame b = turned->Read(i);
        EXPECT_LT(test::MaxDiff((g.world_from_input * a.T_camera_to_world).matrix(),
                                b.T_camera_to_world.matrix()),
                  1e-9);
        // Roll: how far the camera's x axis leaves the horizontal plane.
        auto roll = [](const Pose& T) {
            return std::asin(std::abs(T.linear().col(0).z())) * 180.0 / kPi;
        };
        max_roll_deg = std::max(max_roll_deg, roll(b.T_camera_to_world));
        max_roll_stored_deg = std::max(max_roll_stored_deg, roll(a.T_camera_to_world));
    }
    EXPECT_LT(max_roll_deg, 6.0);
    EXPECT_GT(max_roll_stored_deg, 30.0);

    SourceOptions keep;
    keep.gravity = GravityMode::kKeep;
    EXPECT_EQ(OpenFrameSource(dir, keep)->Gravity().how, "kept the input world (--gravity keep)");
}

}  // namespace
}  // namespace sgf::io
