// The dataset writer on a hand-made room: the folder loads through the readers as `synthetic`,
// ground truth matches the scene, reruns are byte-identical, and stats and the contact sheet
// read it back.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/frame_source.h"
#include "engine/io/image_io.h"
#include "engine/render/orbit_camera.h"
#include "engine/synth/contact_sheet.h"
#include "engine/synth/dataset_writer.h"
#include "engine/synth/jpeg_encoder.h"
#include "engine/synth/lighting.h"
#include "engine/synth/shapes.h"
#include "engine/synth/stats.h"
#include "tests/engine/synth/capture_test_scene.h"
#include "tests/support/gl_fixture.h"

namespace sgf::testing {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
    const fs::path dir = fs::path(::testing::TempDir()) / ("sgf-capture-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

synth::CaptureParams SmallParams(int frames) {
    synth::CaptureParams p;
    p.width = 160;
    p.height = 120;
    p.trajectory.frames = frames;
    return p;
}

std::map<std::string, std::vector<std::uint8_t>> AllFiles(const fs::path& root) {
    std::map<std::string, std::vector<std::uint8_t>> files;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (e.is_regular_file()) {
            files[fs::relative(e.path(), root).string()] = io::ReadBinaryFile(e.path().string());
        }
    }
    return files;
}

class CaptureWriterTest : public GlTest {
protected:
    static synth::SceneWriteResult Write(const fs::path& folder, const synth::CaptureParams& p,
                                         std::uint64_t seed = 77) {
        const synth::SceneIdentity id{folder.filename().string(), 1, 0, seed};
        return synth::WriteSceneFolder(MakeTestRoom(), p, id, folder.string(), &renderer());
    }
};

TEST_F(CaptureWriterTest, OutputLoadsAsSyntheticWithPosesAndIntrinsics) {
    const fs::path scene = TempDir("load") / "scene_0000";
    const synth::SceneWriteResult result = Write(scene, SmallParams(8));
    ASSERT_EQ(result.frames, 8);
    EXPECT_FALSE(fs::exists(scene.parent_path() / ".scene_0000.partial"));
    EXPECT_TRUE(synth::IsFinishedScene(scene.string()));
    auto source = io::OpenFrameSource(scene.string());
    EXPECT_EQ(source->Info().format, io::SequenceFormat::kSynthetic);
    ASSERT_EQ(source->Size(), 8u);
    const CameraIntrinsics k = synth::KinectIntrinsics(160, 120);
    EXPECT_NEAR(k.fx, 525.0 / 4.0, 1e-9);
    EXPECT_NEAR(k.cx, 79.5, 1e-9);
    EXPECT_NEAR(source->Info().depth_intrinsics.fx, k.fx, 1e-6);
    EXPECT_NEAR(source->Info().depth_intrinsics.cy, k.cy, 1e-6);
    for (std::size_t i = 0; i < source->Size(); ++i) {
        const RgbdFrame frame = source->Read(i);
        EXPECT_EQ(frame.depth_m.width(), 160);
        EXPECT_TRUE(frame.T_camera_to_world.matrix().isApprox(result.poses[i].matrix(), 1e-6))
            << "frame " << i;
    }
}

TEST_F(CaptureWriterTest, InstanceImagesMatchTheRenderedIds) {
    const fs::path scene = TempDir("ids") / "scene_0000";
    const synth::SceneWriteResult result = Write(scene, SmallParams(5));
    const synth::Scene room = MakeTestRoom();
    render::Mesh mesh = synth::BakeLighting(room);
    std::set<std::uint32_t> seen;
    for (int f = 0; f < 5; ++f) {
        const io::Depth16Image ids = io::ReadDepthImage16(
            (scene / "gt" / "instance" / (std::to_string(f) + ".png")).string());
        render::RenderView view;
        view.intrinsics = synth::KinectIntrinsics(160, 120);
        view.T_camera_to_world = result.poses[f];
        view.far_m = 50.0f;
        renderer().BeginFrame(view);
        renderer().Draw(mesh, {.shaded = false});
        const IdImage expected = renderer().ReadIds();
        for (std::size_t i = 0; i < ids.size(); ++i) {
            ASSERT_EQ(ids.data()[i], expected.data()[i]) << "frame " << f << " pixel " << i;
            ASSERT_TRUE(ids.data()[i] == 0 || room.Find(ids.data()[i]));
            seen.insert(ids.data()[i]);
        }
    }
    EXPECT_GE(seen.size(), 4u);
}

TEST_F(CaptureWriterTest, CleanDepthIsTheRenderedDepth) {
    const fs::path scene = TempDir("clean") / "scene_0000";
    synth::CaptureParams p = SmallParams(2);
    p.sensor.clean = true;
    const synth::SceneWriteResult result = Write(scene, p);
    render::Mesh mesh = synth::BakeLighting(MakeTestRoom());
    render::RenderView view;
    view.intrinsics = synth::KinectIntrinsics(160, 120);
    view.T_camera_to_world = result.poses[1];
    view.far_m = 50.0f;
    renderer().BeginFrame(view);
    renderer().Draw(mesh, {.shaded = false});
    const DepthImage depth = renderer().ReadDepth();
    const io::Depth16Image mm = io::ReadDepthImage16((scene / "depth" / "1.png").string());
    for (std::size_t i = 0; i < mm.size(); ++i) {
        ASSERT_EQ(mm.data()[i], static_cast<std::uint16_t>(std::lround(depth.data()[i] * 1000.0f)));
    }
}

TEST_F(CaptureWriterTest, RerunsAreByteIdentical) {
    const fs::path root = TempDir("determinism");
    Write(root / "a" / "scene_0000", SmallParams(6));
    Write(root / "b" / "scene_0000", SmallParams(6));
    Write(root / "c" / "scene_0000", SmallParams(6), 78);
    const auto a = AllFiles(root / "a"), b = AllFiles(root / "b"), c = AllFiles(root / "c");
    ASSERT_EQ(a.size(), 6u + 6u * 4u);  // intrinsics x2, gt x3, scene.json; 4 per frame
    ASSERT_EQ(a.size(), b.size());
    for (const auto& [name, bytes] : a) {
        ASSERT_TRUE(b.count(name)) << name;
        EXPECT_TRUE(bytes == b.at(name)) << name << " differs between identical runs";
    }
    EXPECT_FALSE(a.at("scene_0000/color/3.jpg") == c.at("scene_0000/color/3.jpg"))
        << "another scene seed gives another sequence";
}

// Four walks planned for one scene, each scored from all its frames (stride 1, so the score is
// the coverage the written walk reports): the one written covers the room better than the
// single walk does, and scene.json says which it was.
TEST_F(CaptureWriterTest, WalkChoiceWritesTheCandidateThatCoversMost) {
    const fs::path root = TempDir("walks");
    const synth::CaptureParams one = SmallParams(90);
    synth::CaptureParams four = one;
    four.walk_candidates = 4;
    four.walk_score_stride = 1;
    const synth::SceneWriteResult a = Write(root / "one" / "scene_0000", one);
    const synth::SceneWriteResult b = Write(root / "four" / "scene_0000", four);
    auto poor = [](const synth::SceneWriteResult& r) {
        return std::count_if(r.coverage.begin(), r.coverage.end(),
                             [](const auto& c) { return c.Fraction() < synth::kPoorCoverage; });
    };
    const double mean_a = synth::MeanCoverage(a.coverage), mean_b = synth::MeanCoverage(b.coverage);
    EXPECT_EQ(a.chosen_walk, 0);
    EXPECT_GT(b.chosen_walk, 0) << "the first walk is the best of four here";
    EXPECT_LE(poor(b), poor(a));
    EXPECT_GT(mean_b, mean_a + 0.005);
    ASSERT_EQ(a.poses.size(), b.poses.size());
    EXPECT_NE(a.poses[45].matrix(), b.poses[45].matrix());
    EXPECT_GE(b.choice_seconds, 0.0);
    const auto meta_a = nlohmann::json::parse(
        io::ReadTextFile((root / "one" / "scene_0000" / "scene.json").string()));
    const auto meta_b = nlohmann::json::parse(
        io::ReadTextFile((root / "four" / "scene_0000" / "scene.json").string()));
    EXPECT_FALSE(meta_a.contains("walk_choice"));
    ASSERT_TRUE(meta_b.contains("walk_choice"));
    EXPECT_EQ(meta_b["walk_choice"]["candidates"], 4);
    EXPECT_EQ(meta_b["walk_choice"]["chosen"], b.chosen_walk);
    EXPECT_EQ(meta_b["walk_choice"]["chosen_picker_occlusion"], b.chosen_walk % 2 == 1);
    EXPECT_FALSE(meta_b["trajectory_params"].contains("picker_occlusion"));
    EXPECT_NEAR(meta_b["coverage"]["mean"].get<double>(), mean_b, 1e-5);
}

// The test room with a shelf of solid boards against the y = 0 wall, a small box on its bottom
// board and a bench in front of it (ids 9, 10, 11). The view picker's coarse samples leave out what
// lies inside another object's box, so an unfocused walk looks at the box only by chance.
synth::Scene MakeRoomWithShelf() {
    synth::Scene s = MakeTestRoom();
    auto add = [&](const std::vector<Eigen::AlignedBox3f>& boxes, int class_id) {
        synth::SceneObject o;
        o.id = static_cast<std::uint32_t>(s.objects.size() + 1);
        o.class_id = class_id;
        synth::MeshBuilder b(0.1f);
        for (const Eigen::AlignedBox3f& box : boxes) {
            b.Box(box, synth::Material{});
            o.bounds.extend(box);
        }
        std::vector<synth::Solid> solids = b.Solids();  // before Take, which empties them
        o.parts.push_back({"body", b.Take(), std::move(solids)});
        s.objects.push_back(std::move(o));
    };
    using V = Eigen::Vector3f;
    add({{V(0.4f, 0.0f, 0.0f), V(1.4f, 0.4f, 0.04f)},    // bottom board
         {V(0.4f, 0.0f, 0.45f), V(1.4f, 0.4f, 0.48f)},   // middle board
         {V(0.4f, 0.0f, 0.86f), V(1.4f, 0.4f, 0.9f)},    // top board
         {V(0.4f, 0.0f, 0.04f), V(0.44f, 0.4f, 0.86f)},  // sides
         {V(1.36f, 0.0f, 0.04f), V(1.4f, 0.4f, 0.86f)}},
        9);                                                  // bookshelf
    add({{V(0.8f, 0.1f, 0.04f), V(1.0f, 0.3f, 0.2f)}}, 19);  // otherfurniture
    add({{V(0.3f, 0.5f, 0.0f), V(1.5f, 0.9f, 0.5f)}}, 19);   // a bench in front of the shelf
    s.relationships.push_back({9, 1, io::kStandingOn});
    s.relationships.push_back({10, 9, io::kSupportedBy});
    s.relationships.push_back({11, 1, io::kStandingOn});
    return s;
}

// Walks focused on what the best of two walks leaves below half (the box on the shelf's bottom
// board, which the unfocused walks hardly see, among them): a focused walk, which passes where
// those objects are in sight and looks at them, leaves fewer below half. scene.json names the
// objects it was focused on.
TEST_F(CaptureWriterTest, FocusedWalksLookAtWhatTheBestWalkMissed) {
    const fs::path root = TempDir("focus");
    synth::CaptureParams two = SmallParams(300);
    two.walk_candidates = 2;
    two.walk_score_stride = 1;
    two.walk_score_coverage = synth::kPoorCoverage;  // scored as written: every frame, full size
    two.walk_focus_candidates = 0;
    synth::CaptureParams focused = two;
    focused.walk_focus_candidates = 2;
    const synth::Scene scene = MakeRoomWithShelf();
    auto write = [&](const fs::path& folder, const synth::CaptureParams& p) {
        const synth::SceneIdentity id{folder.filename().string(), 1, 0, 77};
        return synth::WriteSceneFolder(scene, p, id, folder.string(), &renderer());
    };
    const synth::SceneWriteResult a = write(root / "two" / "scene_0000", two);
    const synth::SceneWriteResult b = write(root / "focused" / "scene_0000", focused);
    auto poor = [](const synth::SceneWriteResult& r) {
        return std::count_if(r.coverage.begin(), r.coverage.end(),
                             [](const auto& c) { return c.Fraction() < synth::kPoorCoverage; });
    };
    ASSERT_EQ(a.coverage.size(), 11u);
    std::printf(
        "below half: %d with two walks, %d with focused walks (walk %d of %d focused); "
        "the box on the bottom board %.2f and %.2f\n",
        static_cast<int>(poor(a)), static_cast<int>(poor(b)), b.chosen_walk, b.focus_walks,
        a.coverage[9].Fraction(), b.coverage[9].Fraction());
    ASSERT_LT(a.coverage[9].Fraction(), synth::kPoorCoverage) << "the box is too easy to see";
    EXPECT_EQ(a.focus_walks, 0);
    EXPECT_GE(b.focus_walks, 1);
    EXPECT_GE(b.chosen_walk, 2) << "a focused walk is the best";
    EXPECT_FALSE(b.chosen_focus.empty());
    // Scored on every frame at the capture size, the choice is on the written coverage.
    EXPECT_LT(poor(b), poor(a));
    const auto meta = nlohmann::json::parse(
        io::ReadTextFile((root / "focused" / "scene_0000" / "scene.json").string()));
    EXPECT_EQ(meta["walk_choice"]["focus_candidates"], 2);
    EXPECT_EQ(meta["walk_choice"]["focus_walks"], b.focus_walks);
    EXPECT_EQ(meta["walk_choice"]["chosen"], b.chosen_walk);
    EXPECT_EQ(meta["walk_choice"]["chosen_focus_objects"].get<std::vector<std::uint32_t>>(),
              b.chosen_focus);
}

// With glass_no_depth, depth is missing wherever glass is the nearest surface, and only
// scene.json of such a capture names the option. The table of the test room is made of glass.
TEST_F(CaptureWriterTest, GlassReturnsNoDepthWhenAsked) {
    const fs::path root = TempDir("glass");
    synth::Scene room = MakeTestRoom();
    room.objects[5].parts[0].name = "glass";
    const synth::CaptureParams off = SmallParams(30);
    synth::CaptureParams on = off;
    on.sensor.glass_no_depth = true;
    const synth::SceneIdentity id{"scene_0000", 1, 0, 77};
    const synth::SceneWriteResult a =
        synth::WriteSceneFolder(room, off, id, (root / "off" / "scene_0000").string(), &renderer());
    synth::WriteSceneFolder(room, on, id, (root / "on" / "scene_0000").string(), &renderer());
    const render::Mesh mesh = synth::BakeLighting(room);
    const render::Mesh glass = room.PartsMesh("glass");
    ASSERT_FALSE(glass.indices.empty());
    std::size_t glass_px = 0, measured_off = 0, measured_on = 0;
    for (std::size_t f = 0; f < a.poses.size(); ++f) {
        render::RenderView view;
        view.intrinsics = synth::KinectIntrinsics(160, 120);
        view.T_camera_to_world = a.poses[f];
        view.far_m = 50.0f;
        renderer().BeginFrame(view);
        renderer().Draw(mesh, {.shaded = false});
        const IdImage ids = renderer().ReadIds();
        const std::string name = std::to_string(f) + ".png";
        const io::Depth16Image d_off =
            io::ReadDepthImage16((root / "off" / "scene_0000" / "depth" / name).string());
        const io::Depth16Image d_on =
            io::ReadDepthImage16((root / "on" / "scene_0000" / "depth" / name).string());
        for (std::size_t i = 0; i < ids.size(); ++i) {
            if (ids.data()[i] != room.objects[5].id) continue;
            ++glass_px;
            measured_off += d_off.data()[i] > 0 ? 1 : 0;
            measured_on += d_on.data()[i] > 0 ? 1 : 0;
        }
    }
    ASSERT_GT(glass_px, 500u) << "the walk looks at the glass table";
    EXPECT_GT(measured_off, glass_px * 8 / 10) << "without the option glass has depth";
    EXPECT_EQ(measured_on, 0u);
    const auto meta_off = nlohmann::json::parse(
        io::ReadTextFile((root / "off" / "scene_0000" / "scene.json").string()));
    const auto meta_on = nlohmann::json::parse(
        io::ReadTextFile((root / "on" / "scene_0000" / "scene.json").string()));
    EXPECT_FALSE(meta_off["sensor_params"].contains("glass_no_depth"));
    EXPECT_EQ(meta_on["sensor_params"]["glass_no_depth"], true);
}

TEST_F(CaptureWriterTest, GroundTruthFilesDescribeTheScene) {
    const fs::path scene = TempDir("gt") / "scene_0000";
    Write(scene, SmallParams(3));
    const auto objects =
        nlohmann::json::parse(io::ReadTextFile((scene / "gt" / "objects.json").string()));
    const auto& list = objects["scans"][0]["objects"];
    ASSERT_EQ(list.size(), 8u);
    EXPECT_EQ(objects["scans"][0]["scan"], "scene_0000");
    EXPECT_EQ(list[5]["id"], "6");
    EXPECT_EQ(list[5]["label"], "table");
    EXPECT_EQ(list[5]["class_id"], 6);
    const auto rels =
        nlohmann::json::parse(io::ReadTextFile((scene / "gt" / "relationships.json").string()));
    EXPECT_EQ(rels["scans"][0]["objects"]["7"], "otherfurniture");
    ASSERT_EQ(rels["scans"][0]["relationships"].size(), 3u);
    EXPECT_EQ(rels["scans"][0]["relationships"][1],
              nlohmann::json({7, 6, io::kSupportedBy, "supported by"}));
    const auto meta = nlohmann::json::parse(io::ReadTextFile((scene / "scene.json").string()));
    EXPECT_EQ(meta["generator_version"], synth::kGeneratorVersion);
    EXPECT_EQ(meta["frames"], 3);
    EXPECT_EQ(meta["room_type"], "office");
    EXPECT_EQ(meta["coverage"]["objects"].size(), 8u);
    EXPECT_EQ(meta["sensor_params"]["max_range_m"], 4.5);
    const std::string ply = io::ReadTextFile((scene / "gt" / "mesh.ply").string());
    EXPECT_EQ(ply.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
    EXPECT_NE(ply.find("element vertex 192\n"), std::string::npos);  // 8 boxes x 24 vertices
    EXPECT_NE(ply.find("property ushort objectId\nproperty ushort classId\n"), std::string::npos);
}

TEST_F(CaptureWriterTest, ZeroFramesWritesGroundTruthOnly) {
    const fs::path scene = TempDir("gt-only") / "scene_0000";
    const synth::SceneWriteResult result = synth::WriteSceneFolder(
        MakeTestRoom(), SmallParams(0), {"scene_0000", 1, 0, 5}, scene.string(), nullptr);
    EXPECT_EQ(result.frames, 0);
    EXPECT_TRUE(fs::exists(scene / "gt" / "objects.json"));
    EXPECT_TRUE(fs::exists(scene / "scene.json"));
    EXPECT_FALSE(fs::exists(scene / "color"));
}

TEST_F(CaptureWriterTest, StaleTemporaryFolderIsReplaced) {
    const fs::path root = TempDir("stale");
    fs::create_directories(root / ".scene_0000.partial" / "color");
    io::WriteFileAtomic((root / ".scene_0000.partial" / "color" / "99.jpg").string(), "junk");
    Write(root / "scene_0000", SmallParams(2));
    EXPECT_FALSE(fs::exists(root / ".scene_0000.partial"));
    EXPECT_FALSE(fs::exists(root / "scene_0000" / "color" / "99.jpg"));
    EXPECT_EQ(synth::ListSceneFolders(root.string()).size(), 1u);
}

TEST_F(CaptureWriterTest, StatsAndContactSheetReadTheDataset) {
    const fs::path root = TempDir("stats");
    Write(root / "scene_0000", SmallParams(4));
    Write(root / "scene_0001", SmallParams(4), 99);
    const synth::DatasetStats stats = synth::CollectStats(root.string());
    EXPECT_EQ(stats.scenes, 2);
    EXPECT_EQ(stats.frames, 8);
    EXPECT_EQ(stats.instances_per_class[io::kWallClass], 8);
    EXPECT_EQ(stats.instances_per_class[6], 2);
    EXPECT_EQ(stats.relationships_per_predicate[io::kStandingOn], 4);
    const std::string table = synth::FormatStats(stats);
    EXPECT_NE(table.find("| wall | 8 |"), std::string::npos) << table;
    EXPECT_NE(table.find("| supported by | 2 |"), std::string::npos) << table;

    // Coverage, recounted from the scenes' scene.json: objects under half, the lowest five in
    // order, and the mean per class in the class table.
    std::vector<double> fractions;
    double wall_sum = 0.0;
    for (const char* name : {"scene_0000", "scene_0001"}) {
        const auto meta =
            nlohmann::json::parse(io::ReadTextFile((root / name / "scene.json").string()));
        for (const auto& o : meta["coverage"]["objects"]) {
            fractions.push_back(o["fraction"].get<double>());
            if (o["label"] == "wall") wall_sum += o["fraction"].get<double>();
        }
    }
    ASSERT_EQ(fractions.size(), 16u);
    EXPECT_EQ(stats.objects_with_coverage, 16);
    EXPECT_EQ(stats.objects_below_half,
              std::count_if(fractions.begin(), fractions.end(), [](double f) { return f < 0.5; }));
    std::sort(fractions.begin(), fractions.end());
    ASSERT_EQ(stats.least_covered.size(), 5u);
    for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_DOUBLE_EQ(stats.least_covered[i].fraction, fractions[i]);
    }
    EXPECT_DOUBLE_EQ(stats.least_covered[0].fraction, stats.min_coverage);
    EXPECT_EQ(stats.coverage_count_per_class[io::kWallClass], 8);
    char wall_row[64];
    std::snprintf(wall_row, sizeof(wall_row), "| wall | 8 | %.3f |", wall_sum / 8.0);
    EXPECT_NE(table.find(wall_row), std::string::npos) << table;
    EXPECT_NE(table.find("objects below half coverage: " +
                         std::to_string(stats.objects_below_half) + " of 16"),
              std::string::npos)
        << table;

    synth::ContactSheetParams sheet_params;
    sheet_params.per_scene = 2;
    sheet_params.thumb_width = 80;
    const ColorImage sheet = synth::MakeContactSheet(root.string(), sheet_params);
    EXPECT_EQ(sheet.width(), 6 + 2 * (3 * 80 + 6));
    EXPECT_EQ(sheet.height(), 6 + 2 * (60 + 6));
    std::set<std::uint32_t> colours;
    for (const Rgb8& c : sheet.pixels()) colours.insert(c.r << 16 | c.g << 8 | c.b);
    EXPECT_GT(colours.size(), 50u);
}

TEST_F(CaptureWriterTest, JpegDecodesCloseToTheRenderedColour) {
    render::RenderView view;
    view.intrinsics = synth::KinectIntrinsics(160, 120);
    view.T_camera_to_world = render::LookAt({1, 1, 1.5}, {2.5, 2, 0.5}, {0, 0, 1});
    renderer().BeginFrame(view);
    renderer().Draw(synth::BakeLighting(MakeTestRoom()), {.shaded = false});
    const ColorImage color = renderer().ReadColor();
    const ColorImage decoded = io::DecodeColorImage(synth::EncodeJpeg(color, 90), "test.jpg");
    ASSERT_EQ(decoded.width(), color.width());
    double se = 0.0;
    for (std::size_t i = 0; i < color.size(); ++i) {
        const Rgb8 a = color.data()[i], b = decoded.data()[i];
        se += (a.r - b.r) * (a.r - b.r) + (a.g - b.g) * (a.g - b.g) + (a.b - b.b) * (a.b - b.b);
    }
    const double psnr = 10.0 * std::log10(255.0 * 255.0 / (se / (3.0 * color.size())));
    EXPECT_GT(psnr, 30.0) << "quality 90 of flat-shaded boxes";
}

}  // namespace
}  // namespace sgf::testing
