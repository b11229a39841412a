// `sgfusion snapshot RESULT_DIR`: the saved last state of a run drawn without running the
// pipeline, the same picture as a snapshot of the sequence; its defaults and its usage errors.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/image_io.h"
#include "tests/support/cli.h"
#include "tests/support/result_fixture.h"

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

// The 16 numbers of a pose file (4x4, row by row).
std::vector<double> PoseFile(const fs::path& file) {
    std::istringstream in(sgf::io::ReadTextFile(file.string()));
    std::vector<double> v(16);
    for (double& x : v) in >> x;
    return v;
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

    // run saves every processed frame's camera pose in graph.json (and so in scene.glb).
    const fs::path graph = result / "graph.json";
    nlohmann::json j = nlohmann::json::parse(sgf::io::ReadTextFile(graph.string()));
    ASSERT_TRUE(j.contains("trajectory"));
    ASSERT_EQ(j["trajectory"].size(), 30u);
    const std::vector<double> last = PoseFile(scene / "pose" / "29.txt");
    for (int k = 0; k < 16; ++k) {
        EXPECT_NEAR(j["trajectory"][29][k / 4][k % 4].get<double>(), last[k], 1e-6) << k;
    }
    EXPECT_NE(sgf::io::ReadTextFile((result / "scene.glb").string()).find("camera_trajectory"),
              std::string::npos);

    // Without --mode a run with predictions is drawn by class, from the orbit framed on the whole
    // map as a snapshot of the sequence is; the two pictures are the same, pixel for pixel: the
    // files hold the whole state that is drawn. Nothing is run: the run's 30 frames are as saved.
    for (const char* mode : {"semantic", "segment", "instance"}) {
        const fs::path live = dir / (std::string("live_") + mode + ".png");
        const fs::path from_files = dir / (std::string("files_") + mode + ".png");
        const std::string size = " --size 200x150 --no-overlays";  // the frustum needs intrinsics
        ASSERT_EQ(RunSgfusion("snapshot " + scene.string() + " --mode " + mode + size + " --out " +
                              live.string())
                      .status,
                  0);
        const std::string mode_option =
            std::string(mode) == "semantic" ? "" : " --mode " + std::string(mode);
        const auto r = RunSgfusion("snapshot " + result.string() + mode_option + size + " --out " +
                                   from_files.string());
        ASSERT_EQ(r.status, 0) << r.out;
        EXPECT_NE(r.out.find(std::string(mode) + " mode"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("saved after 30 frames"), std::string::npos) << r.out;
        const sgf::ColorImage a = sgf::io::ReadColorImage(live.string());
        const sgf::ColorImage b = sgf::io::ReadColorImage(from_files.string());
        ASSERT_EQ(b.width(), 200);
        EXPECT_GT(Covered(a), 0.1) << mode;
        EXPECT_EQ(MeanDiff(a, b), 0.0) << mode;
    }
    // From behind the first camera (--view camera), the saved trajectory gives the same picture
    // too; the orbit, the default, is another view.
    for (const auto& [path, png] :
         {std::pair{scene, dir / "live_camera.png"}, std::pair{result, dir / "files_camera.png"}}) {
        const auto r = RunSgfusion("snapshot " + path.string() +
                                   " --mode semantic --view camera --size 200x150 --no-overlays "
                                   "--out " +
                                   png.string());
        ASSERT_EQ(r.status, 0) << r.out;
    }
    const sgf::ColorImage live_camera = sgf::io::ReadColorImage((dir / "live_camera.png").string());
    EXPECT_GT(Covered(live_camera), 0.1);
    EXPECT_EQ(MeanDiff(live_camera, sgf::io::ReadColorImage((dir / "files_camera.png").string())),
              0.0);
    EXPECT_GT(MeanDiff(live_camera, sgf::io::ReadColorImage((dir / "files_semantic.png").string())),
              3.0);

    // --no-gnn leaves the predictions out: by segment.
    const auto plain =
        RunSgfusion("snapshot " + result.string() +
                    " --no-gnn --no-overlays --size 200x150 --out " + (dir / "plain.png").string());
    ASSERT_EQ(plain.status, 0) << plain.out;
    EXPECT_NE(plain.out.find("segment mode"), std::string::npos) << plain.out;
    EXPECT_EQ(MeanDiff(sgf::io::ReadColorImage((dir / "files_segment.png").string()),
                       sgf::io::ReadColorImage((dir / "plain.png").string())),
              0.0);

    // A graph.json without the trajectory (older runs, other tools) is drawn from an orbit that
    // does not know where the first camera was: another view.
    j.erase("trajectory");
    std::ofstream(graph) << j.dump();
    const fs::path orbit_png = dir / "orbit.png";
    const auto orbit =
        RunSgfusion("snapshot " + result.string() + " --size 200x150 --out " + orbit_png.string());
    ASSERT_EQ(orbit.status, 0) << orbit.out;
    EXPECT_GT(Covered(sgf::io::ReadColorImage(orbit_png.string())), 0.1);
    EXPECT_GT(MeanDiff(sgf::io::ReadColorImage(orbit_png.string()),
                       sgf::io::ReadColorImage((dir / "files_semantic.png").string())),
              3.0);
    const auto camera = RunSgfusion("snapshot " + result.string() + " --view camera --out " +
                                    (dir / "x.png").string());
    EXPECT_EQ(camera.status, 2) << camera.out;
    EXPECT_NE(camera.out.find("trajectory"), std::string::npos) << camera.out;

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

// From the orbit, outside the room, surfels facing away are left out, so near walls do not hide
// the room; --back-faces draws them. The fixture's wall faces +x, away from the orbit that a
// result without trajectory is seen from (from -x -y).
TEST(SnapshotSavedCliTest, TheOrbitLeavesOutWallsFacingAway) {
    const fs::path dir = FreshTempDir("snapshot", "cull");
    sgf::test::WriteResultFixture((dir / "result").string(),
                                  {.predictions = true, .trajectory = false});
    const std::string base = "snapshot " + (dir / "result").string() + " --mode segment";
    ASSERT_EQ(RunSgfusion(base + " --size 200x150 --out " + (dir / "culled.png").string()).status,
              0);
    ASSERT_EQ(
        RunSgfusion(base + " --back-faces --size 200x150 --out " + (dir / "walls.png").string())
            .status,
        0);
    const sgf::ColorImage culled = sgf::io::ReadColorImage((dir / "culled.png").string());
    const sgf::ColorImage walls = sgf::io::ReadColorImage((dir / "walls.png").string());
    EXPECT_GT(MeanDiff(walls, culled), 0.3);  // equal when nothing is left out
}

}  // namespace
