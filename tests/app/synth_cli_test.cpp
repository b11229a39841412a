// End-to-end tests of `sgfusion synth`: a small generated scene loads through `info`, reruns
// skip finished scenes and give identical files, stats and the contact sheet read the output,
// and bad arguments and unwritable outputs give one-line errors with documented statuses.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/image_io.h"
#include "engine/io/text_parse.h"
#include "engine/synth/dataset_writer.h"
#include "engine/synth/generate.h"
#include "engine/synth/scene.h"
#include "tests/support/cli.h"
#include "tests/support/fixtures.h"

namespace {

namespace fs = std::filesystem;

using sgf::testing::CountLines;
using sgf::testing::RunSgfusion;
using Result = sgf::testing::CliResult;

fs::path TempDir(const std::string& name) { return sgf::testing::FreshTempDir("synth-cli", name); }

std::map<std::string, std::vector<std::uint8_t>> AllFiles(const fs::path& root) {
    std::map<std::string, std::vector<std::uint8_t>> files;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (e.is_regular_file()) {
            files[fs::relative(e.path(), root).string()] =
                sgf::io::ReadBinaryFile(e.path().string());
        }
    }
    return files;
}

const char* kSmall = " --scenes 1 --seed 3 --frames 5 --width 160 --height 120";

TEST(SynthCliTest, WritesASceneThatInfoReads) {
    const fs::path out = TempDir("info") / "data";
    const Result r = RunSgfusion("synth --out " + out.string() + kSmall);
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("frames/s"), std::string::npos) << r.out;
    const Result info = RunSgfusion("info " + (out / "scene_0000").string());
    ASSERT_EQ(info.status, 0) << info.out;
    EXPECT_NE(info.out.find("format:            synthetic"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("frames:            5"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("depth size:        160x120"), std::string::npos) << info.out;
}

// scene.json's walk_length_m is the horizontal path of the written poses, and synth prints the
// shortest walk (a stalled walk leaves most of the room unseen).
TEST(SynthCliTest, SceneJsonRecordsTheWalkOfItsPoses) {
    const fs::path out = TempDir("walk") / "data";
    const Result r = RunSgfusion("synth --out " + out.string() +
                                 " --scenes 1 --seed 3 --frames 90 --width 64 --height 48");
    ASSERT_EQ(r.status, 0) << r.out;
    const fs::path scene = out / "scene_0000";
    double walked = 0.0;
    std::array<double, 2> last{};
    for (int i = 0; i < 90; ++i) {
        const Eigen::Matrix4d m =
            sgf::io::ReadMatrix4((scene / "pose" / (std::to_string(i) + ".txt")).string());
        if (i > 0) walked += std::hypot(m(0, 3) - last[0], m(1, 3) - last[1]);
        last = {m(0, 3), m(1, 3)};
    }
    const nlohmann::json j =
        nlohmann::json::parse(sgf::io::ReadTextFile((scene / "scene.json").string()));
    const double recorded = j.at("walk_length_m").get<double>();
    // 3 s at up to 0.5 m/s with a 1 s ease at each end: a few decimetres at least.
    EXPECT_GT(walked, 0.3);
    EXPECT_NEAR(recorded, walked, 1e-4 * walked + 1e-6);
    char line[64];
    std::snprintf(line, sizeof(line), "camera walks: shortest %.1f m (scene_0000)", recorded);
    EXPECT_NE(r.out.find(line), std::string::npos) << r.out;
    // Generator version 8: by default the written walk is the best of eight and of up to four
    // focused ones (docs/DATASET.md, "Focused walks").
    EXPECT_EQ(j.at("generator_version"), "8");
    ASSERT_TRUE(j.contains("walk_choice")) << j.dump();
    EXPECT_EQ(j["walk_choice"]["candidates"], 8);
    EXPECT_EQ(j["walk_choice"]["focus_candidates"], 4);
}

TEST(SynthCliTest, RerunsSkipFinishedScenesAndAreByteIdentical) {
    const fs::path root = TempDir("rerun");
    ASSERT_EQ(RunSgfusion("synth --out " + (root / "a").string() + kSmall).status, 0);
    ASSERT_EQ(RunSgfusion("synth --out " + (root / "b").string() + kSmall).status, 0);
    const auto a = AllFiles(root / "a"), b = AllFiles(root / "b");
    ASSERT_EQ(a.size(), b.size());
    for (const auto& [name, bytes] : a) EXPECT_TRUE(b.count(name) && bytes == b.at(name)) << name;
    const Result again = RunSgfusion("synth --out " + (root / "a").string() + kSmall);
    ASSERT_EQ(again.status, 0) << again.out;
    EXPECT_NE(again.out.find("wrote 0 scene(s)"), std::string::npos) << again.out;
    EXPECT_NE(again.out.find("1 already there"), std::string::npos) << again.out;
}

TEST(SynthCliTest, StatsAndContactSheet) {
    const fs::path root = TempDir("stats");
    const std::string data = (root / "data").string();
    const Result written = RunSgfusion("synth --out " + data +
                                       " --scenes 2 --seed 4 --frames 3 --width 160 --height 120");
    ASSERT_EQ(written.status, 0) << written.out;
    ASSERT_EQ(RunSgfusion("synth --out " + data + " --scenes 3 --seed 4 --frames 0").status, 0);
    const Result stats = RunSgfusion("synth --stats " + data);
    ASSERT_EQ(stats.status, 0) << stats.out;
    EXPECT_NE(stats.out.find("scenes: 3"), std::string::npos) << stats.out;
    EXPECT_NE(stats.out.find("frames: 6"), std::string::npos) << stats.out;
    EXPECT_NE(stats.out.find("| wall |"), std::string::npos) << stats.out;
    EXPECT_NE(stats.out.find("| standing on |"), std::string::npos) << stats.out;
    // synth counts the objects below half coverage as it writes; --stats from the files.
    const std::string key = "objects below half coverage: ";
    const std::size_t at_synth = written.out.find(key), at_stats = stats.out.find(key);
    ASSERT_NE(at_synth, std::string::npos) << written.out;
    ASSERT_NE(at_stats, std::string::npos) << stats.out;
    auto count_after = [&](const std::string& text, std::size_t at) {
        const std::size_t from = at + key.size();
        return text.substr(from, text.find_first_of(" \n(", text.find(" of ", from) + 4) - from);
    };
    EXPECT_EQ(count_after(written.out, at_synth), count_after(stats.out, at_stats));
    EXPECT_NE(count_after(stats.out, at_stats).find(" of "), std::string::npos);
    const std::string png = (root / "sheet.png").string();
    const Result sheet =
        RunSgfusion("synth --contact-sheet " + data + " --out " + png + " --per-scene 2");
    ASSERT_EQ(sheet.status, 0) << sheet.out;
    const sgf::ColorImage image = sgf::io::ReadColorImage(png);
    EXPECT_EQ(image.width(), 6 + 2 * (3 * 256 + 6));
    EXPECT_EQ(image.height(), 6 + 2 * (192 + 6));  // two scenes have frames
}

TEST(SynthCliTest, RoomOrderBalancesEverySixScenesOrLeavesTypesToTheSeeds) {
    const fs::path root = TempDir("rooms");
    const std::string balanced = (root / "balanced").string();
    const std::string seeded = (root / "seed").string();
    ASSERT_EQ(RunSgfusion("synth --out " + balanced + " --scenes 12 --seed 1 --frames 0").status,
              0);
    ASSERT_EQ(
        RunSgfusion("synth --out " + seeded + " --scenes 12 --seed 1 --frames 0 --room-order seed")
            .status,
        0);
    const Result stats = RunSgfusion("synth --stats " + balanced);
    ASSERT_EQ(stats.status, 0) << stats.out;
    EXPECT_NE(stats.out.find("rooms: bedroom 2, living_room 2, office 2, kitchen 2, bathroom 4\n"),
              std::string::npos)
        << stats.out;
    int kept = 0;
    for (int i = 0; i < 12; ++i) {
        const std::string name = sgf::synth::SceneFolderName(i);
        const auto b = nlohmann::json::parse(
            sgf::io::ReadTextFile((fs::path(balanced) / name / "scene.json").string()));
        const auto s = nlohmann::json::parse(
            sgf::io::ReadTextFile((fs::path(seeded) / name / "scene.json").string()));
        EXPECT_EQ(b["room_order"], "balanced");
        EXPECT_EQ(s["room_order"], "seed");
        EXPECT_EQ(s["room_type"], sgf::synth::RoomTypeName(sgf::synth::RoomTypeForSeed(
                                      s["scene_seed"].get<std::uint64_t>())));
        EXPECT_EQ(b["scene_seed"], s["scene_seed"]);
        kept += b["room_type"] == s["room_type"];
    }
    EXPECT_GE(kept, 2);   // at least the first scene of each block
    EXPECT_LT(kept, 12);  // by seed, these 12 scenes hold one bathroom and five kitchens
    EXPECT_EQ(RunSgfusion("synth --out " + (root / "x").string() +
                          " --scenes 1 --room office --room-order seed")
                  .status,
              2);
}

// --walk-candidates K plans K walks and writes the one that covers its objects best; scene.json
// says which, and synth prints what the choice cost.
TEST(SynthCliTest, WalkCandidatesAreRecordedInSceneJson) {
    const fs::path out = TempDir("walks") / "data";
    const Result r = RunSgfusion("synth --out " + out.string() +
                                 " --scenes 1 --seed 3 --frames 60 --width 64 --height 48"
                                 " --walk-candidates 3 --walk-focus 2");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("choice of walk"), std::string::npos) << r.out;
    const nlohmann::json j =
        nlohmann::json::parse(sgf::io::ReadTextFile((out / "scene_0000" / "scene.json").string()));
    ASSERT_TRUE(j.contains("walk_choice")) << j.dump();
    EXPECT_EQ(j["walk_choice"]["candidates"], 3);
    EXPECT_EQ(j["walk_choice"]["score_stride_frames"], 3);
    EXPECT_EQ(j["walk_choice"]["score_width"], 64);  // 160 or the capture width if smaller
    EXPECT_DOUBLE_EQ(j["walk_choice"]["score_coverage"].get<double>(), 0.6);
    EXPECT_EQ(j["walk_choice"]["focus_candidates"], 2);
    const int focus_walks = j["walk_choice"]["focus_walks"].get<int>();
    EXPECT_GE(focus_walks, 0);
    EXPECT_LE(focus_walks, 2);
    const int chosen = j["walk_choice"]["chosen"].get<int>();
    EXPECT_GE(chosen, 0);
    EXPECT_LT(chosen, 3 + focus_walks);
    // Focused walks (numbered after the others) name their objects; the others none.
    EXPECT_EQ(j["walk_choice"]["chosen_focus_objects"].empty(), chosen < 3);
    if (chosen < 3) {
        EXPECT_EQ(j["walk_choice"]["chosen_picker_occlusion"].get<bool>(), chosen % 2 == 1);
    }
}

TEST(SynthCliTest, BadArgumentsAreOneLineWithStatus2) {
    const std::string out = (TempDir("bad") / "x").string();
    for (const std::string& args :
         {std::string("synth"), "synth --out " + out + " --scenes 0",
          "synth --out " + out + " --room garage", "synth --out " + out + " --frames -1",
          "synth --out " + out + " --width 8", std::string("synth --stats a --contact-sheet b"),
          "synth --contact-sheet " + out, "synth --out " + out + " --bogus",
          "synth --out " + out + " --walk-candidates 0",
          "synth --out " + out + " --walk-focus -1"}) {
        const Result r = RunSgfusion(args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.out;
        EXPECT_EQ(CountLines(r.out), 1) << args << ": " << r.out;
        EXPECT_EQ(r.out.rfind("sgfusion: error: ", 0), 0u) << r.out;
    }
}

TEST(SynthCliTest, UnwritableOutputIsStatus4AndMissingStatsInputIs3) {
    const Result r = RunSgfusion("synth --out /dev/null/data" + std::string(kSmall));
    EXPECT_EQ(r.status, 4) << r.out;
    EXPECT_EQ(CountLines(r.out), 1) << r.out;
    const Result missing = RunSgfusion("synth --stats " + (TempDir("missing") / "none").string());
    EXPECT_EQ(missing.status, 3) << missing.out;
}

TEST(SynthCliTest, MalformedCoverageInSceneJsonIsNamedInOneLine) {
    const fs::path data = TempDir("bad_coverage");
    ASSERT_EQ(RunSgfusion("synth --out " + data.string() + std::string(kSmall)).status, 0);
    const fs::path scene_json = data / "scene_0000" / "scene.json";
    auto meta = nlohmann::json::parse(sgf::io::ReadTextFile(scene_json.string()));
    const auto good = meta;
    for (const auto& [change, reason] :
         {std::pair{"label", "unknown label"}, std::pair{"id", "non-integer id"},
          std::pair{"fraction", "without a fraction"}, std::pair{"frames", "frames is not"},
          std::pair{"room_type", "room_type is not a room type"}}) {
        meta = good;
        if (std::string(change) == "frames") {
            meta["frames"] = "five";
        } else if (std::string(change) == "room_type") {
            meta["room_type"] = "spaceship";
        } else {
            meta["coverage"]["objects"][0][change] = "spaceship";
        }
        sgf::io::WriteFileAtomic(scene_json.string(), meta.dump());
        const Result r = RunSgfusion("synth --stats " + data.string());
        EXPECT_EQ(r.status, 3) << change << ": " << r.out;
        EXPECT_EQ(CountLines(r.out), 1) << r.out;
        EXPECT_NE(r.out.find(scene_json.string()), std::string::npos) << r.out;
        EXPECT_NE(r.out.find(reason), std::string::npos) << change << ": " << r.out;
    }
}

// `--sensor FILE` sets the sensor model from scene.json's sensor_params keys; a bad file is a
// one-line error that names it, before any output folder exists.
TEST(SynthCliTest, SensorFileSetsTheSensorModelAndABadOneIsNamed) {
    const fs::path root = TempDir("sensor");
    const std::string good = (root / "sensor.json").string();
    sgf::test::WriteText(
        good,
        R"({"noise_base_m": 0.004, "blur": true, "edge_width_px": 3, "glass_no_depth": true})");
    const fs::path out = root / "data";
    const Result r = RunSgfusion("synth --out " + out.string() + kSmall + " --sensor " + good);
    ASSERT_EQ(r.status, 0) << r.out;
    const auto scene =
        nlohmann::json::parse(sgf::io::ReadTextFile((out / "scene_0000" / "scene.json").string()));
    const auto& sensor = scene.at("sensor_params");
    EXPECT_DOUBLE_EQ(sensor.at("noise_base_m").get<double>(), 0.004);
    EXPECT_EQ(sensor.at("blur"), true);
    EXPECT_EQ(sensor.at("edge_width_px"), 3);
    EXPECT_DOUBLE_EQ(sensor.at("max_range_m").get<double>(), 4.5);  // not in the file: default
    EXPECT_EQ(sensor.at("clean"), false);
    EXPECT_EQ(sensor.at("glass_no_depth"), true);  // listed only when on
    // The same file with --clean: clean wins, the file's other values are kept.
    const fs::path clean = root / "clean";
    ASSERT_EQ(
        RunSgfusion("synth --out " + clean.string() + kSmall + " --sensor " + good + " --clean")
            .status,
        0);
    const auto clean_scene = nlohmann::json::parse(
        sgf::io::ReadTextFile((clean / "scene_0000" / "scene.json").string()));
    EXPECT_EQ(clean_scene.at("sensor_params").at("clean"), true);
    EXPECT_EQ(clean_scene.at("sensor_params").at("blur"), true);

    for (const auto& [text, reason] :
         {std::pair<std::string, std::string>{R"({"noise_bse_m": 0.1})", "unknown key noise_bse_m"},
          {R"({"max_range_m": 0.2})", "needs 0 < min_range_m < max_range_m"},
          {R"({"edge_drop_probability": 1.5})", "edge_drop_probability must be within [0, 1]"},
          {R"({"blur": "yes"})", "type must be boolean"},
          {"[1, 2]", "not a JSON object"}}) {
        const std::string bad = (root / "bad.json").string();
        sgf::test::WriteText(bad, text);
        const fs::path none = root / "none";
        const Result b = RunSgfusion("synth --out " + none.string() + kSmall + " --sensor " + bad);
        EXPECT_EQ(b.status, 3) << text << ": " << b.out;
        EXPECT_NE(b.out.find(bad + ": "), std::string::npos) << text << ": " << b.out;
        EXPECT_NE(b.out.find(reason), std::string::npos) << text << ": " << b.out;
        EXPECT_EQ(CountLines(b.out), 1) << b.out;
        EXPECT_FALSE(fs::exists(none)) << text;
    }
}

}  // namespace
