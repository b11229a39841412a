// End-to-end tests of the sgfusion executable: exit statuses, one-line errors, info, snapshot.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "engine/io/image_io.h"
#include "tests/support/cli.h"

namespace {

namespace fs = std::filesystem;

using sgf::testing::CountLines;
using sgf::testing::RunSgfusion;
using Result = sgf::testing::CliResult;

const std::string& kSample = sgf::testing::kRealSample;

fs::path TempDir(const std::string& name) { return sgf::testing::FreshTempDir("cli", name); }

TEST(CliTest, VersionAndHelp) {
    const Result version = RunSgfusion("--version");
    EXPECT_EQ(version.status, 0);
    EXPECT_NE(version.out.find("sgfusion 0."), std::string::npos) << version.out;
    for (const char* cmd : {"info", "snapshot"}) {
        const Result help = RunSgfusion(std::string(cmd) + " --help");
        EXPECT_EQ(help.status, 0) << cmd;
        EXPECT_NE(help.out.find("--stride"), std::string::npos) << help.out;
    }
}

TEST(CliTest, UsageErrorsAreOneLineWithStatus2) {
    for (const char* args :
         {"", "frobnicate", "info", "snapshot x", "info a --stride 0",
          "eval --data a --fusion-cap 0", "eval --data a --fusion-weight area"}) {
        const Result r = RunSgfusion(args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.out;
        EXPECT_EQ(CountLines(r.out), 1) << args << ": " << r.out;
        EXPECT_EQ(r.out.rfind("sgfusion: error: ", 0), 0u) << r.out;
    }
    // Numeric checks state the rule instead of a range up to DBL_MAX.
    const Result stride = RunSgfusion("info a --stride 0");
    EXPECT_NE(stride.out.find("--stride: must be greater than 0, not 0"), std::string::npos)
        << stride.out;
    const Result first = RunSgfusion("info a --first -2");
    EXPECT_NE(first.out.find("--first: must be 0 or more, not -2"), std::string::npos) << first.out;
    for (const Result& r : {stride, first}) EXPECT_LT(r.out.size(), 100u) << r.out;
}

TEST(CliTest, InfoOnTheRealSample) {
    const Result r = RunSgfusion("info " + kSample);
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("format:            7scenes"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("frames:            50"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("depth size:        640x480"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("fx 585"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("first pose (frame 150)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("last pose (frame 199)"), std::string::npos) << r.out;
    const Result strided = RunSgfusion("info " + kSample + " --stride 2 --first 10");
    ASSERT_EQ(strided.status, 0) << strided.out;
    EXPECT_NE(strided.out.find("frames:            20 (of 50"), std::string::npos) << strided.out;
}

TEST(CliTest, InfoOnBadInputIsOneLineWithStatus3) {
    const fs::path empty = TempDir("empty");
    const Result missing = RunSgfusion("info " + (empty / "nothing-here").string());
    EXPECT_EQ(missing.status, 3) << missing.out;
    EXPECT_EQ(CountLines(missing.out), 1) << missing.out;
    EXPECT_NE(missing.out.find("nothing-here"), std::string::npos) << missing.out;
    EXPECT_NE(missing.out.find("does not exist"), std::string::npos) << missing.out;
    const Result none = RunSgfusion("info " + empty.string());
    EXPECT_EQ(none.status, 3) << none.out;
    EXPECT_EQ(CountLines(none.out), 1) << none.out;
    EXPECT_NE(none.out.find("no known RGB-D sequence layout"), std::string::npos) << none.out;
}

TEST(CliTest, SnapshotShowsTheKitchen) {
    const fs::path dir = TempDir("snapshot");
    const fs::path png = dir / "kitchen.png";
    const Result r = RunSgfusion("snapshot " + kSample + " --out " + png.string() +
                                 " --width 320 --height 240 --frames 4");
    ASSERT_EQ(r.status, 0) << r.out;
    const sgf::ColorImage image = sgf::io::ReadColorImage(png.string());
    ASSERT_EQ(image.width(), 320);
    ASSERT_EQ(image.height(), 240);
    // Most of the centre is covered by the scan, and the kitchen's red cabinets show.
    int covered = 0, red = 0;
    for (int y = 60; y < 180; ++y) {
        for (int x = 80; x < 240; ++x) {
            const sgf::Rgb8 c = image.at(x, y);
            covered += (c.r != 24 || c.g != 26 || c.b != 32) ? 1 : 0;
            red += (c.r > 100 && c.r > 2 * c.g && c.r > 2 * c.b) ? 1 : 0;
        }
    }
    EXPECT_GT(covered, 0.7 * 160 * 120);
    EXPECT_GT(red, 0.1 * 160 * 120);
}

TEST(CliTest, SnapshotToAnUnwritablePlaceFailsWithStatus4AndNoFile) {
    const fs::path dir = TempDir("unwritable");
    const fs::path png = dir / "no-such-folder" / "out.png";
    const Result r = RunSgfusion("snapshot " + kSample + " --out " + png.string() + " --frames 1");
    EXPECT_EQ(r.status, 4) << r.out;
    EXPECT_EQ(CountLines(r.out), 1) << r.out;
    EXPECT_NE(r.out.find(png.string()), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(png));
    EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
