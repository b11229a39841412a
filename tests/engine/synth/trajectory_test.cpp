// The walk: a camera whose start falls in a pocket of free space must still walk; it goes
// through passages a person would take, uses its budget in a room larger than the walk, and
// spreads its waypoints over the free space of furnished rooms. The view picker can be told
// what furniture hides.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <tuple>

#include "engine/synth/dataset_writer.h"
#include "engine/synth/path_planner.h"
#include "engine/synth/random.h"
#include "engine/synth/scene.h"
#include "engine/synth/shapes.h"
#include "engine/synth/trajectory.h"
#include "engine/synth/view_picker.h"

namespace sgf::synth {
namespace {

/// A 6 x 3 m room: furniture leaves a corridor 1.5 m wide along one side and, behind a low
/// shelf across its mouth, a 1.4 x 1.4 m pocket as roomy as the corridor is.
Scene CorridorAndPocket() {
    Scene scene;
    scene.floor_polygon = {{0, 0}, {6, 0}, {6, 3}, {0, 3}};
    scene.wall_height_m = 2.6f;
    std::uint32_t id = 1;
    for (const auto& [lo, hi] :
         {std::tuple{Eigen::Vector3f(0, 1.5f, 0), Eigen::Vector3f(4.3f, 3, 1)},
          std::tuple{Eigen::Vector3f(5.7f, 1.5f, 0), Eigen::Vector3f(6, 3, 1)},
          std::tuple{Eigen::Vector3f(4.3f, 1.5f, 0), Eigen::Vector3f(5.7f, 1.6f, 0.5f)}}) {
        SceneObject o;
        o.id = id++;
        o.class_id = 2;  // cabinet
        MeshBuilder b(0.1f);
        b.Box(Eigen::AlignedBox3f(lo, hi), Material{});
        o.parts.push_back({"body", b.Take(), b.Solids()});
        o.bounds.extend(Eigen::AlignedBox3f(lo, hi));
        scene.objects.push_back(std::move(o));
    }
    return scene;
}

void AddSolidBox(Scene* scene, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
    SceneObject o;
    o.id = static_cast<std::uint32_t>(scene->objects.size() + 1);
    o.class_id = 2;
    MeshBuilder b(0.1f);
    b.Box(Eigen::AlignedBox3f(lo, hi), Material{});
    std::vector<Solid> solids = b.Solids();  // before Take, which empties them
    o.parts.push_back({"body", b.Take(), std::move(solids)});
    o.bounds = Eigen::AlignedBox3f(lo, hi);
    scene->objects.push_back(std::move(o));
}

TEST(TrajectoryTest, AStartInAPocketOfFreeSpaceStillWalksTheRoom) {
    const Scene scene = CorridorAndPocket();
    TrajectoryParams params;
    params.frames = 300;
    int in_pocket = 0;
    for (std::uint64_t seed = 1; seed <= 24; ++seed) {
        const std::vector<Pose> poses = GenerateTrajectory(scene, params, seed);
        ASSERT_EQ(poses.size(), 300u);
        double reach = 0.0;
        for (const Pose& p : poses) {
            reach = std::max(reach, (p.translation() - poses.front().translation()).norm());
        }
        // 10 s at up to 0.5 m/s: the camera covers a good part of the 5 m corridor.
        EXPECT_GT(reach, 1.5) << "seed " << seed;
        const Eigen::Vector3d first = poses.front().translation();
        in_pocket += first.x() > 4.3 && first.x() < 5.7 && first.y() > 1.6 ? 1 : 0;
    }
    // Every walk starts in the corridor, the area with room to walk.
    EXPECT_EQ(in_pocket, 0);
}

// A 6 x 3 m room halved by a cabinet run from one wall that leaves a way 0.75 m wide at the
// other: narrower than the planning margin allows (0.4 m from each side), wide enough for the
// clearance and the shake (0.33 m). A camera operator walks through it; up to generator
// version 6 no walk did, so each scan saw one half of the room.
TEST(TrajectoryTest, AWalkGoesThroughAPassageNarrowerThanItsMargin) {
    Scene scene;
    scene.floor_polygon = {{0, 0}, {6, 0}, {6, 3}, {0, 3}};
    scene.wall_height_m = 2.6f;
    SceneObject run;
    run.id = 1;
    run.class_id = 2;  // cabinet
    const Eigen::AlignedBox3f box(Eigen::Vector3f(3.0f, 0, 0), Eigen::Vector3f(3.4f, 2.25f, 2.0f));
    MeshBuilder b(0.1f);
    b.Box(box, Material{});
    run.parts.push_back({"body", b.Take(), b.Solids()});
    run.bounds = box;
    scene.objects.push_back(std::move(run));
    TrajectoryParams params;
    int both_halves = 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        const std::vector<Pose> poses = GenerateTrajectory(scene, params, seed);
        bool left = false, right = false;
        for (const Pose& p : poses) {
            left = left || p.translation().x() < 2.6;
            right = right || p.translation().x() > 3.8;
            EXPECT_TRUE(IsFreePosition(scene, p.translation(), 0.28f))
                << "seed " << seed << " at " << p.translation().transpose();
        }
        both_halves += left && right ? 1 : 0;
    }
    EXPECT_GE(both_halves, 10);
}

// An empty 12 x 12 m hall is larger than a 30 s walk (budget 0.8 x 0.5 m/s x 29 s = 11.6 m).
// The waypoints that do not fit are left out, and the nearer ones that still fit are walked.
// Up to generator version 6 the first waypoint that did not fit ended the planning: the walk
// went from the start to one far waypoint and stopped there.
TEST(TrajectoryTest, AWalkLongerThanTheBudgetStillUsesTheBudget) {
    Scene scene;
    scene.floor_polygon = {{0, 0}, {12, 0}, {12, 12}, {0, 12}};
    scene.wall_height_m = 3.0f;
    const TrajectoryParams params;
    const double budget = 0.8 * params.max_speed_mps * (params.frames / params.fps - 1.0);
    double shortest = 1e9;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        shortest = std::min(shortest, WalkLength(GenerateTrajectory(scene, params, seed)));
    }
    std::printf("hall walks: shortest %.1f m of a budget of %.1f m\n", shortest, budget);
    EXPECT_GT(shortest, 0.8 * budget);
}

// The first 24 rooms of `synth --seed 4000 --room-order seed` with the trajectories `synth`
// gives them. Their far free cells are mostly aisles between furniture, which the waypoint
// spread scores low for their little room. Up to generator version 6 the spread then stopped as
// soon as its best-scoring cell lay within 0.8 m of a waypoint, however much of the room was
// left: 4 of these 24 cameras walked 1.1-1.2 m in 30 s (a bedroom whose L-shaped wing it never
// saw among them) and 10 under 3 m.
TEST(TrajectoryTest, WaypointsOfFurnishedRoomsSpreadOverTheirFreeSpace) {
    CaptureParams params;
    params.room_order = RoomOrder::kSeed;
    int short_walks = 0;
    double shortest = 1e9;
    for (int i = 0; i < 24; ++i) {
        const SceneIdentity id{SceneFolderName(i), 4000, i, SceneSeed(4000, i)};
        const Scene scene = GenerateScene(DatasetSceneParams(params, id), id.scene_seed);
        const std::vector<Pose> poses =
            GenerateTrajectory(scene, params.trajectory, Rng(id.scene_seed).Fork(11).NextU64());
        const double length = WalkLength(poses);
        // Passages narrower than the planning margin still keep the camera clear of the walls
        // and of every object's box.
        int close = 0;
        for (const Pose& p : poses) close += IsFreePosition(scene, p.translation(), 0.28f) ? 0 : 1;
        EXPECT_EQ(close, 0) << "scene " << i;
        shortest = std::min(shortest, length);
        short_walks += length < 3.0 ? 1 : 0;
        EXPECT_GT(length, 1.5) << "scene " << i;
    }
    std::printf("walks of the 24 rooms: shortest %.1f m, %d under 3 m\n", shortest, short_walks);
    EXPECT_LE(short_walks, 3);
}

// A box on the floor 2 m in front of the eye (+x) stands behind a cabinet 1.6 m high (its front
// a fifth of its surface); an equal
// box 2 m behind the eye (-x) stands in the open. Each object weighs the same, so looking along
// +x shows the cabinet's front and, to a picker that ignores furniture, the hidden box as well:
// more than the open box alone. Told what furniture hides, the picker looks at the open box.
TEST(ViewPickerTest, WithOcclusionItLooksAtWhatFurnitureDoesNotHide) {
    Scene scene;
    scene.floor_polygon = {{-4, -4}, {4, -4}, {4, 4}, {-4, 4}};
    scene.wall_height_m = 2.6f;
    AddSolidBox(&scene, {1.0f, -0.4f, 0.0f}, {1.8f, 0.4f, 1.6f});      // cabinet
    AddSolidBox(&scene, {2.0f, -0.15f, 0.0f}, {2.3f, 0.15f, 0.3f});    // hidden box
    AddSolidBox(&scene, {-2.3f, -0.15f, 0.0f}, {-2.0f, 0.15f, 0.3f});  // open box
    const Eigen::Vector3d eye(0.0, 0.0, 1.4);
    for (const bool occlusion : {false, true}) {
        TrajectoryParams params;
        params.picker_occlusion = occlusion;
        for (std::uint64_t seed = 1; seed <= 4; ++seed) {
            ViewPicker picker(scene, params, seed);
            Rng rng(seed);
            const LookKey look = picker.Pick(eye, nullptr, rng);
            const double forward = std::cos(look.yaw);  // +1 towards the cabinet, -1 away
            if (occlusion) {
                EXPECT_LT(forward, -0.9) << "seed " << seed << " yaw " << look.yaw;
            } else {
                EXPECT_GT(forward, 0.9) << "seed " << seed << " yaw " << look.yaw;
            }
        }
    }
}

// A box on the bottom board of a shelf against the far wall, with a bed-high block in front of
// the shelf's left half. The places from which to look at the box's front face are in front of
// the shelf, far enough back to see under the middle board, and never where the block is in the
// way, however near 1.2 m they are.
TEST(FocusPlacesTest, PlacesSeeTheTargetsPastTheFurnitureInFront) {
    Scene scene;
    scene.floor_polygon = {{0, 0}, {5, 0}, {5, 4}, {0, 4}};
    scene.wall_height_m = 2.6f;
    AddSolidBox(&scene, {1.5f, 3.6f, 0.0f}, {2.5f, 4.0f, 0.05f});   // bottom board
    AddSolidBox(&scene, {1.5f, 3.6f, 0.4f}, {2.5f, 4.0f, 0.43f});   // middle board
    AddSolidBox(&scene, {1.5f, 3.6f, 0.8f}, {2.5f, 4.0f, 0.83f});   // top board
    AddSolidBox(&scene, {1.45f, 3.6f, 0.0f}, {1.5f, 4.0f, 0.83f});  // sides
    AddSolidBox(&scene, {2.5f, 3.6f, 0.0f}, {2.55f, 4.0f, 0.83f});
    AddSolidBox(&scene, {1.9f, 3.75f, 0.05f}, {2.1f, 3.9f, 0.2f});  // the box
    const Eigen::AlignedBox3f block(Eigen::Vector3f(0.0f, 2.4f, 0.0f),
                                    Eigen::Vector3f(1.9f, 3.5f, 0.6f));
    AddSolidBox(&scene, block.min(), block.max());
    std::vector<SurfaceSample> targets;  // the box's front face
    for (int i = 0; i < 5; ++i) {
        for (int j = 0; j < 3; ++j) {
            targets.push_back({Eigen::Vector3f(1.92f + 0.04f * i, 3.75f, 0.07f + 0.05f * j),
                               Eigen::Vector3f(0, -1, 0), 5});
        }
    }
    const double eye_z = 1.4;
    const std::vector<Eigen::Vector2d> places = FocusPlaces(scene, targets, 0.4f, eye_z, 40);
    ASSERT_GE(places.size(), 10u);
    auto clear = [&](const Eigen::Vector2d& p) {  // targets the block does not hide from p
        const Eigen::Vector3f eye(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                  static_cast<float>(eye_z));
        int n = 0;
        for (const SurfaceSample& t : targets) n += SegmentHitsBox(eye, t.position, block) ? 0 : 1;
        return n;
    };
    EXPECT_EQ(clear(places.front()), static_cast<int>(targets.size()));
    for (const Eigen::Vector2d& p : places) {
        EXPECT_TRUE(IsFreePosition(scene, Eigen::Vector3d(p.x(), p.y(), 0.5), 0.4f));
        EXPECT_LT(p.y(), 3.1) << "too close to see under the middle board: " << p.transpose();
        EXPECT_GT(clear(p), 0) << "behind the block: " << p.transpose();
        EXPECT_LE((p - Eigen::Vector2d(2.0, 3.75)).norm(), 3.5);
    }
    EXPECT_TRUE(FocusPlaces(scene, {}, 0.4f, eye_z, 40).empty());
}

}  // namespace
}  // namespace sgf::synth
