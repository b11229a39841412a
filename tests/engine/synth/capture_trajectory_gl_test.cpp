// Trajectory and coverage on a hand-made room: the walk stays free and smooth, and the frames
// it renders observe most of every object's visible surface.
#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "engine/synth/coverage.h"
#include "engine/synth/dataset_writer.h"
#include "engine/synth/lighting.h"
#include "engine/synth/shapes.h"
#include "engine/synth/trajectory.h"
#include "tests/engine/synth/capture_test_scene.h"
#include "tests/support/gl_fixture.h"

namespace sgf::testing {
namespace {

using synth::TrajectoryParams;

TEST(CaptureTrajectoryTest, StaysInsideTheRoomAndTheHeightBand) {
    const synth::Scene scene = MakeTestRoom();
    for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
        const std::vector<Pose> poses = synth::GenerateTrajectory(scene, {}, seed);
        ASSERT_EQ(poses.size(), static_cast<std::size_t>(TrajectoryParams{}.frames));
        for (std::size_t i = 0; i < poses.size(); ++i) {
            const Eigen::Vector3d p = poses[i].translation();
            // 0.3 m clearance is planned with a 0.1 m margin; spline and shake take < 2 cm.
            EXPECT_TRUE(synth::IsFreePosition(scene, p, 0.28f))
                << "seed " << seed << " frame " << i << ": " << p.transpose();
            EXPECT_GE(p.z(), 1.0);
            EXPECT_LE(p.z(), 1.8);
        }
    }
}

TEST(CaptureTrajectoryTest, IsSmoothWithinTheSpeedLimits) {
    const synth::Scene scene = MakeTestRoom();
    const TrajectoryParams params;
    double max_step_m = 0.0, max_turn_deg = 0.0;
    const std::vector<Pose> poses = synth::GenerateTrajectory(scene, params, 5);
    synth::MaxFrameStep(poses, &max_step_m, &max_turn_deg);
    // Limits per frame at 30 Hz, with 15% for the hand shake on top of the planned motion.
    EXPECT_LE(max_step_m, 1.15 * params.max_speed_mps / params.fps);
    EXPECT_LE(max_turn_deg, 1.15 * params.max_angular_speed_dps / params.fps);
    // It does move and turn: not a static camera.
    const double walked = (poses.back().translation() - poses.front().translation()).norm();
    EXPECT_GT(walked + max_turn_deg, 0.5);
    double mean_forward_z = 0.0;
    for (const Pose& p : poses) mean_forward_z += (p.linear() * Eigen::Vector3d::UnitZ()).z();
    EXPECT_LT(mean_forward_z / poses.size(), 0.0) << "the camera should look slightly down";
}

TEST(CaptureTrajectoryTest, IsDeterministicPerSeed) {
    const synth::Scene scene = MakeTestRoom();
    const std::vector<Pose> a = synth::GenerateTrajectory(scene, {}, 9);
    const std::vector<Pose> b = synth::GenerateTrajectory(scene, {}, 9);
    const std::vector<Pose> c = synth::GenerateTrajectory(scene, {}, 10);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].matrix(), b[i].matrix());
    EXPECT_NE(a[100].matrix(), c[100].matrix());
    TrajectoryParams none;
    none.frames = 0;
    EXPECT_TRUE(synth::GenerateTrajectory(scene, none, 9).empty());
}

TEST(CaptureTrajectoryTest, CoverageLeavesOutSurfacesAgainstWallsAndFloor) {
    const synth::Scene scene = MakeTestRoom();
    const synth::CoverageCounter counter(scene, {}, 1);
    const std::vector<synth::ObjectCoverage> report = counter.Report();
    ASSERT_EQ(report.size(), scene.objects.size());
    // Cabinet 1.0 x 0.6 x 1.0 m: bottom (0.6 m^2) on the floor and back (1.0 m^2) at the wall
    // are left out; 2.8 of 4.4 m^2 remain. 1320 samples: binomial spread ~1.3%.
    const synth::ObjectCoverage& cabinet = report[7];
    const double kept = cabinet.samples / (4.4 * 300.0);
    EXPECT_NEAR(kept, 2.8 / 4.4, 0.05);
    // The 0.3 x 0.3 x 0.2 m box on the table loses only its bottom: 0.33 of 0.42 m^2 remain.
    const synth::ObjectCoverage& box = report[6];
    EXPECT_NEAR(box.samples / (0.42 * 300.0), 0.33 / 0.42, 0.12);
    for (const synth::ObjectCoverage& c : report) EXPECT_EQ(c.observed, 0);
}

// A bed of two boxes (frame 1 x 2 x 0.3 m, mattress 0.2 m on top) in an empty room: the frame's
// top lies under the mattress and counts as unseeable like the bottoms; sides and the mattress
// top remain: 1.8 + 1.2 + 2.0 = 5.0 of 11.0 m^2 (3000 samples: binomial spread ~0.9%).
TEST(CaptureTrajectoryTest, CoverageLeavesOutFacesHiddenInsideTheSameObject) {
    synth::Scene scene;
    scene.floor_polygon = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
    scene.wall_height_m = 2.6f;
    synth::SceneObject bed;
    bed.id = 1;
    bed.class_id = 3;  // bed
    for (const auto& [name, lo, hi] :
         {std::tuple{"frame", Eigen::Vector3f(1, 1, 0), Eigen::Vector3f(2, 3, 0.3f)},
          std::tuple{"mattress", Eigen::Vector3f(1, 1, 0.3f), Eigen::Vector3f(2, 3, 0.5f)}}) {
        synth::MeshBuilder b(0.1f);
        b.Box(Eigen::AlignedBox3f(lo, hi), synth::Material{});
        std::vector<synth::Solid> solids = b.Solids();
        ASSERT_EQ(solids.size(), 1u);
        bed.parts.push_back({name, b.Take(), std::move(solids)});
        bed.bounds.extend(Eigen::AlignedBox3f(lo, hi));
    }
    scene.objects.push_back(bed);
    const synth::ObjectCoverage c = synth::CoverageCounter(scene, {}, 1).Report().at(0);
    EXPECT_NEAR(c.samples / 3000.0, 5.0 / 11.0, 0.03);
}

class CaptureCoverageTest : public GlTest {};

TEST_F(CaptureCoverageTest, TrajectoryObservesMostOfEveryObject) {
    const synth::Scene scene = MakeTestRoom();
    render::Mesh mesh = synth::BakeLighting(scene);
    mesh.normals.clear();
    const CameraIntrinsics k = synth::KinectIntrinsics(160, 120);
    const std::vector<Pose> poses = synth::GenerateTrajectory(scene, {}, 3);
    synth::CoverageCounter counter(scene, {}, 1);
    for (const Pose& pose : poses) {
        render::RenderView view;
        view.intrinsics = k;
        view.T_camera_to_world = pose;
        renderer().BeginFrame(view);
        renderer().Draw(mesh, {.shaded = false});
        counter.AddFrame(k, pose, renderer().ReadDepth(), renderer().ReadIds(), 4.5f);
    }
    const std::vector<synth::ObjectCoverage> report = counter.Report();
    for (const synth::ObjectCoverage& c : report) {
        // "Most of every object": the floor under the table and far corners may stay unseen.
        EXPECT_GT(c.Fraction(), 0.6) << "object " << c.id << " class " << c.class_id;
    }
    EXPECT_GT(synth::MeanCoverage(report), 0.8);
}

// Two 0.4 m cubes on the floor of the test room: one 8 cm from the y = 0 wall, one in the open.
// Without reachable views both keep their top and four sides (0.8 m^2: 240 samples at
// 300 / m^2); with them the near-wall cube loses its back, which only a camera in the 8 cm gap
// could see (0.64 m^2: 192), and the open one keeps all five.
TEST_F(CaptureCoverageTest, ReachableViewsLeaveOutFacesNoCameraPositionSees) {
    synth::Scene scene = MakeTestRoom();
    scene.objects.resize(5);  // floor and walls only
    AddBoxObject(&scene, {1.0f, 0.08f, 0.0f}, {1.4f, 0.48f, 0.4f}, 19);
    AddBoxObject(&scene, {3.0f, 2.0f, 0.0f}, {3.4f, 2.4f, 0.4f}, 19);
    render::Mesh mesh = synth::BakeLighting(scene);
    mesh.normals.clear();
    const synth::CoverageParams params;
    const std::vector<Eigen::Vector3d> eyes = synth::ReachableViewpoints(scene, params);
    ASSERT_FALSE(eyes.empty());
    for (const Eigen::Vector3d& eye : eyes) {
        EXPECT_TRUE(synth::IsFreePosition(scene, eye, params.reach_clearance_m));
        EXPECT_GE(eye.z(), params.min_camera_height_m - 1e-6);
        EXPECT_LE(eye.z(), params.max_camera_height_m + 1e-6);
    }
    const synth::CoverageCounter plain(scene, params, 1);
    synth::CoverageCounter reach(scene, params, 1);
    EXPECT_EQ(reach.MarkReachable(renderer(), mesh, 4.5f), static_cast<int>(eyes.size()) * 5);
    const auto near_wall = 5u, open = 6u;
    const std::vector<synth::ObjectCoverage> a = plain.Report(), b = reach.Report();
    EXPECT_NEAR(a[near_wall].samples, 240, 25);
    EXPECT_NEAR(a[open].samples, 240, 25);
    EXPECT_NEAR(b[near_wall].samples, 192, 20);
    EXPECT_GE(b[open].samples, a[open].samples - 3);
    EXPECT_LT(b[near_wall].samples, a[near_wall].samples - 30);
    // Nothing was observed, so reachable views only remove samples.
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_LE(b[i].samples, a[i].samples);
        EXPECT_EQ(b[i].observed, 0);
    }
}

}  // namespace
}  // namespace sgf::testing
