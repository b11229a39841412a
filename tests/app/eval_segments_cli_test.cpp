// End-to-end segmentation quality: `sgfusion synth` generates a small scene with ground truth,
// `sgfusion eval --segments --json` scores InSeg's segments on it (default parameters).
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/image_io.h"
#include "tests/support/cli.h"

namespace {

namespace fs = std::filesystem;

using sgf::testing::CountLines;
using sgf::testing::RunSgfusion;
using Result = sgf::testing::CliResult;

// One generated scene (seed 5), 120 frames at 320x240 (working level 2: 80x60).
// Measured when this test was written: purity 0.944, under-segmentation 0.143 (2 of 14
// segments), coverage 0.844, matched surfel share 0.930; before the robust normals and the
// label-propagation rules of docs/PIPELINE.md: purity 0.663, matched 0.304. The bounds leave
// margin for small numeric changes, not for the old leaks (walls merged with windows, floor).
TEST(EvalSegmentsCliTest, SmallGeneratedSceneMeetsLooseBounds) {
    const fs::path dir = fs::path(::testing::TempDir()) / "sgf-eval-segments";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string data = (dir / "data").string();
    const Result synth = RunSgfusion("synth --out " + data +
                                     " --scenes 1 --seed 5 --frames 120 --width 320 --height 240");
    ASSERT_EQ(synth.status, 0) << synth.out;
    const std::string json_path = (dir / "quality.json").string();
    const Result eval = RunSgfusion("eval --segments --data " + data + " --json " + json_path);
    ASSERT_EQ(eval.status, 0) << eval.out;
    EXPECT_NE(eval.out.find("purity"), std::string::npos) << eval.out;
    const nlohmann::json j = nlohmann::json::parse(sgf::io::ReadTextFile(json_path));
    ASSERT_EQ(j.at("scenes").size(), 1u) << j.dump(2);
    const double purity = j.at("purity").get<double>();
    const double under = j.at("undersegmentation").get<double>();
    const double coverage = j.at("coverage").get<double>();
    const double matched = j.at("matched_surfel_share").get<double>();
    RecordProperty("purity", std::to_string(purity));
    RecordProperty("undersegmentation", std::to_string(under));
    RecordProperty("matched_surfel_share", std::to_string(matched));
    EXPECT_GE(purity, 0.88) << eval.out;
    EXPECT_GE(matched, 0.80) << eval.out;
    EXPECT_LE(under, 0.30) << eval.out;
    EXPECT_GE(coverage, 0.70) << eval.out;
    EXPECT_GE(j.at("segments").get<int>(), 5) << eval.out;
    // The mixed segments by the classes they join add up to the under-segmented share.
    std::size_t mixed = 0, listed = 0;
    for (const auto& pair : j.at("mixed_by_classes")) {
        ASSERT_EQ(pair.at("classes").size(), 2u) << pair.dump();
        listed += pair.at("segments").get<std::size_t>();
    }
    for (const auto& scene : j.at("scenes")) mixed += scene.at("mixed_segments").size();
    EXPECT_EQ(listed, mixed) << j.dump(2);
    EXPECT_NEAR(under, static_cast<double>(mixed) / j.at("segments").get<double>(), 1e-9);
    EXPECT_EQ(eval.out.find("mixed segments by the classes") != std::string::npos, mixed > 0)
        << eval.out;
    fs::remove_all(dir);
}

}  // namespace
