// `sgfusion snapshot RESULT_DIR`: the saved last state of a run drawn without running the
// pipeline, the same picture as a snapshot of the sequence; its defaults and its usage errors.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/image_io.h"
#include "tests/support/cli.h"

namespace {

namespace fs = std::filesystem;
using sgf::testing::CountLines;
using sgf::testing::FreshTempDir;
using sgf::testing::RunSgfusion;

// Mean absolute difference per channel, 0-255.
double MeanDiff(const sgf::ColorImage& a, const sgf::ColorImage& b) {
    long long sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const sgf::Rgb8 x = a.pixels()[i], y = b.pixels()[i];
        sum += std::abs(x.r - y.r) + std::abs(x.g - y.g) + std::abs(x.b - y.b);
    }
    return static_cast<double>(sum) / (3.0 * static_cast<double>(a.size()));
}

// Share of pixels that are not the background colour of the 3D view.
double Covered(const sgf::ColorImage& a) {
    std::size_t n = 0;
    for (const sgf::Rgb8& p : a.pixels()) n += (p.r != 24 || p.g != 26 || p.b != 32) ? 1 : 0;
    return static_cast<double>(n) / static_cast<double>(a.size());
}

// Adds graph.json's optional `trajectory` from the scene's pose files (frames 0..frames-1).
void AddTrajectory(const fs::path& result, const fs::path& scene, int frames) {
    const fs::path graph = result / "graph.json";
    nlohmann::json j = nlohmann::json::parse(sgf::io::ReadTextFile(graph.string()));
    nlohmann::json trajectory = nlohmann::json::array();
    for (int k = 0; k < frames; ++k) {
        std::istringstream in(
            sgf::io::ReadTextFile((scene / "pose" / (std::to_string(k) + ".txt")).string()));
        nlohmann::json rows = nlohmann::json::array();
        for (int r = 0; r < 4; ++r) {
            nlohmann::json row = nlohmann::json::array();
            for (int c = 0; c < 4; ++c) {
                double v = 0.0;
                in >> v;
                row.push_back(v);
            }
            rows.push_back(row);
        }
        trajectory.push_back(rows);
    }
    j["trajectory"] = trajectory;
    std::ofstream(graph) << j.dump();
}

TEST(SnapshotSavedCliTest, AResultFolderDrawsWhatTheSequenceSnapshotDraws) {
    const fs::path dir = FreshTempDir("snapshot", "saved");
    const fs::path data = dir / "data";
    ASSERT_EQ(RunSgfusion("synth --out " + data.string() +
                          " --scenes 1 --seed 3 --frames 30 --width 320 --height 240")
                  .status,
              0);
    const fs::path scene = data / "scene_0000";
    const fs::path result = dir / "result";
    const auto run = RunSgfusion("run " + scene.string() + " --sync --out " + result.string());
    ASSERT_EQ(run.status, 0) << run.out;

    // Without --mode a run with predictions is drawn by class; without a trajectory in
    // graph.json, from the orbit view. Nothing is run: the run's 30 frames are as saved.
    const fs::path semantic = dir / "saved_semantic.png";
    const auto saved =
        RunSgfusion("snapshot " + result.string() + " --size 200x150 --out " + semantic.string());
    ASSERT_EQ(saved.status, 0) << saved.out;
    EXPECT_NE(saved.out.find("semantic mode"), std::string::npos) << saved.out;
    EXPECT_NE(saved.out.find("saved after 30 frames"), std::string::npos) << saved.out;
    const sgf::ColorImage orbit = sgf::io::ReadColorImage(semantic.string());
    ASSERT_EQ(orbit.width(), 200);
    EXPECT_GT(Covered(orbit), 0.1);
    // --no-gnn leaves the predictions out: by segment.
    const auto plain =
        RunSgfusion("snapshot " + result.string() + " --no-gnn --size 200x150 --out " +
                    (dir / "plain.png").string());
    ASSERT_EQ(plain.status, 0) << plain.out;
    EXPECT_NE(plain.out.find("segment mode"), std::string::npos) << plain.out;
    EXPECT_GT(MeanDiff(orbit, sgf::io::ReadColorImage((dir / "plain.png").string())), 3.0);

    // With the trajectory saved, the default camera view is the one a snapshot of the sequence
    // takes, and the two pictures are the same: the files hold the whole state that is drawn.
    AddTrajectory(result, scene, 30);
    for (const char* mode : {"semantic", "segment", "instance"}) {
        const fs::path live = dir / (std::string("live_") + mode + ".png");
        const fs::path from_files = dir / (std::string("files_") + mode + ".png");
        const std::string common = std::string(" --mode ") + mode + " --no-overlays --size 200x150";
        ASSERT_EQ(
            RunSgfusion("snapshot " + scene.string() + common + " --out " + live.string()).status,
            0);
        const auto r =
            RunSgfusion("snapshot " + result.string() + common + " --out " + from_files.string());
        ASSERT_EQ(r.status, 0) << r.out;
        const sgf::ColorImage a = sgf::io::ReadColorImage(live.string());
        const sgf::ColorImage b = sgf::io::ReadColorImage(from_files.string());
        EXPECT_GT(Covered(a), 0.1) << mode;
        EXPECT_EQ(MeanDiff(a, b), 0.0) << mode;
    }

    // What a result folder cannot do is a one-line usage error.
    for (const std::string& bad : {std::string(" --mode points"), std::string(" --mode updated"),
                                   std::string(" --every 5"), std::string(" --frame 10")}) {
        const auto r =
            RunSgfusion("snapshot " + result.string() + bad + " --out " + (dir / "x.png").string());
        EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
        EXPECT_EQ(CountLines(r.out), 1) << r.out;
    }
    EXPECT_FALSE(fs::exists(dir / "x.png"));

    // Predictions under another label set would be drawn in the wrong colours: refused.
    const fs::path graph = result / "graph.json";
    nlohmann::json j = nlohmann::json::parse(sgf::io::ReadTextFile(graph.string()));
    std::swap(j["labels"]["predicates"][0], j["labels"]["predicates"][1]);
    std::ofstream(graph) << j.dump();
    const auto labels =
        RunSgfusion("snapshot " + result.string() + " --out " + (dir / "x.png").string());
    EXPECT_EQ(labels.status, 3) << labels.out;
    EXPECT_EQ(CountLines(labels.out), 1) << labels.out;
    EXPECT_NE(labels.out.find("graph.json"), std::string::npos) << labels.out;
    EXPECT_NE(labels.out.find("label set"), std::string::npos) << labels.out;
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

}  // namespace
