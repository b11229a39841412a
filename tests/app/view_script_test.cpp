// The viewer as a person uses it: the real window (under the X server `make test` provides)
// runs a scripted session; the test checks the screenshots and the selected node's shown state
// against the pipeline's own result for the same frame (`sgfusion run`).
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/image_io.h"
#include "tests/support/cli.h"

namespace {

namespace fs = std::filesystem;
using sgf::testing::CountLines;
using sgf::testing::FreshTempDir;
using sgf::testing::RunSgfusion;

int CountHighlight(const sgf::ColorImage& image) {
    int n = 0;
    for (const sgf::Rgb8 c : image.pixels()) {
        n += (c.r > 60 && c.b > 60 && std::abs(c.r - c.b) < 24 && c.g < 20) ? 1 : 0;
    }
    return n;
}

double MeanDiff(const sgf::ColorImage& a, const sgf::ColorImage& b) {
    long long sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const sgf::Rgb8 x = a.pixels()[i], y = b.pixels()[i];
        sum += std::abs(x.r - y.r) + std::abs(x.g - y.g) + std::abs(x.b - y.b);
    }
    return static_cast<double>(sum) / (3.0 * static_cast<double>(a.size()));
}

nlohmann::json ReadJson(const fs::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

TEST(ViewScriptTest, BadScriptLinesAreOneLineErrorsNamingFileAndLine) {
    const fs::path dir = FreshTempDir("view", "bad-script");
    const fs::path script = dir / "bad.txt";
    std::ofstream(script) << "# a comment\npause\nfrobnicate 3\n";
    const auto r =
        RunSgfusion("view " + sgf::testing::kRealSample + " --no-gnn --script " + script.string());
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_EQ(CountLines(r.out), 1) << r.out;
    EXPECT_NE(r.out.find(script.string() + ":3: unknown command 'frobnicate'"), std::string::npos)
        << r.out;
    std::ofstream(script) << "step x\n";
    const auto r2 =
        RunSgfusion("view " + sgf::testing::kRealSample + " --no-gnn --script " + script.string());
    EXPECT_EQ(r2.status, 3) << r2.out;
    EXPECT_NE(r2.out.find(":1: step: expects one frame count"), std::string::npos) << r2.out;
}

TEST(ViewScriptTest, AScriptedSessionShowsTheSelectedNodeAsThePipelineSeesIt) {
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display) GTEST_SKIP() << "no DISPLAY: run under xvfb-run (make test does)";
    const fs::path dir = FreshTempDir("view", "script");
    const std::string data = (dir / "data").string();
    ASSERT_EQ(RunSgfusion("synth --out " + data +
                          " --scenes 1 --seed 3 --frames 40 --width 320 --height 240")
                  .status,
              0);
    const std::string scene = data + "/scene_0000";
    const fs::path script = dir / "session.txt";
    std::ofstream(script) << "step 20\n"
                             "seek 39\n"
                             "mode semantic\n"
                             "screenshot "
                          << (dir / "plain.png").string()
                          << " view\n"
                             "select largest\n"
                             "dump-selection "
                          << (dir / "selection.json").string()
                          << "\n"
                             "screenshot "
                          << (dir / "selected.png").string()
                          << " view\n"
                             "screenshot "
                          << (dir / "window.png").string()
                          << "\n"
                             "export gltf\n"
                             "export json\n"
                             "export view\n"
                             "export window\n"
                             "mode segment\n"
                             "screenshot "
                          << (dir / "segment.png").string()
                          << " view\n"
                             "camera orbit 180 0\n"
                             "screenshot "
                          << (dir / "behind.png").string()
                          << " view\n"
                             "back-faces hide\n"
                             "screenshot "
                          << (dir / "behind_culled.png").string()
                          << " view\n"
                             "quit\n";
    const auto r = RunSgfusion("view " + scene + " --size 960x600 --export-dir " +
                               (dir / "exports").string() + " --script " + script.string());
    ASSERT_EQ(r.status, 0) << r.out;
    // The export buttons: labelled glTF with the export set, graph JSON, both PNGs.
    for (const char* name : {"scene.glb", "graph.json", "segments.ply", "graph.svg",
                             "view-000039.png", "window-000039.png"}) {
        EXPECT_TRUE(fs::exists(dir / "exports" / name)) << name;
    }
    EXPECT_EQ(sgf::io::ReadColorImage((dir / "exports" / "window-000039.png").string()).width(),
              960);

    const sgf::ColorImage plain = sgf::io::ReadColorImage((dir / "plain.png").string());
    const sgf::ColorImage selected = sgf::io::ReadColorImage((dir / "selected.png").string());
    const sgf::ColorImage segment = sgf::io::ReadColorImage((dir / "segment.png").string());
    const sgf::ColorImage window = sgf::io::ReadColorImage((dir / "window.png").string());
    EXPECT_EQ(window.width(), 960);
    EXPECT_EQ(window.height(), 600);
    EXPECT_LT(plain.width(), 960);  // the 3D view alone
    EXPECT_LT(CountHighlight(plain), 10);
    EXPECT_GT(CountHighlight(selected), 300);
    EXPECT_GT(CountHighlight(window), 300);
    EXPECT_GT(MeanDiff(plain, segment), 5.0);
    // Seen from the other side, the walls the camera saw face away; hiding back faces leaves
    // them out and shows what they hid.
    EXPECT_GT(MeanDiff(sgf::io::ReadColorImage((dir / "behind.png").string()),
                       sgf::io::ReadColorImage((dir / "behind_culled.png").string())),
              3.0);

    // The shown state of the selection is the pipeline's: `sgfusion run --sync` (the viewer runs
    // the online pipeline inline too) on the same 40 frames
    // reports the same segment with the same surfels and the same predicted class.
    const nlohmann::json sel = ReadJson(dir / "selection.json");
    EXPECT_EQ(sel["frame"], 39);
    EXPECT_EQ(sel["predicted_frame"], 39);
    EXPECT_EQ(sel["mode"], "semantic");
    ASSERT_TRUE(sel["selected"].is_object()) << sel.dump();
    ASSERT_EQ(RunSgfusion("run " + scene + " --sync --out " + (dir / "run").string()).status, 0);
    const nlohmann::json graph = ReadJson(dir / "run" / "graph.json");
    int largest_id = 0, largest_surfels = 0;
    nlohmann::json match;
    for (const auto& s : graph["segments"]) {
        if (s["surfels"].get<int>() > largest_surfels) {
            largest_surfels = s["surfels"];
            largest_id = s["id"];
            match = s;
        }
    }
    EXPECT_EQ(sel["selected"]["id"], largest_id);
    EXPECT_EQ(sel["selected"]["surfels"], largest_surfels);
    EXPECT_EQ(sel["selected"]["class"], match["class"]);
    EXPECT_EQ(sel["selected"]["last_changed_frame"], match["last_changed_frame"]);
    for (int k = 0; k < 20; ++k) {
        EXPECT_NEAR(sel["selected"]["class_probs"][k].get<double>(),
                    match["class_probs"][k].get<double>(), 1e-4);
    }
    int edges = 0;
    for (const auto& e : graph["edges"]) {
        edges += (e["from"] == largest_id || e["to"] == largest_id) ? 1 : 0;
    }
    EXPECT_EQ(sel["selected"]["edges"].size(), static_cast<std::size_t>(edges));
}

}  // namespace
