// Bad-input corpus, part 1: broken frames in the middle of a sequence (7-Scenes and ScanNet
// folder layouts): images, poses and depth values. Frame 2 of 4 is broken in each case.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/bad_input/bad_input_util.h"
#include "tests/support/fixtures.h"

namespace sgf::test::bad_input {
namespace {

constexpr int kBadInput = 3;

// A 4-frame 7-Scenes sequence in `dir`/seq; returns its folder.
fs::path SevenScenes(const fs::path& dir, bool jpeg = false) {
    FixtureSpec spec;
    spec.jpeg_color = jpeg;
    WriteSevenScenes((dir / "seq").string(), spec);
    return dir / "seq";
}

// Runs the sequence and expects status 3 with the file and reason of frame 2.
::testing::AssertionResult FrameTwoFails(const fs::path& dir, const fs::path& seq,
                                         const std::string& file, const std::string& reason) {
    return FailsWith(RunArgs(seq, dir / "out"), kBadInput, {file, "frame 2", reason}, dir / "out");
}

// ---------------------------------------------------------------------------------------------
// Images
// ---------------------------------------------------------------------------------------------

TEST(BadFrameFilesTest, TruncatedDepthPng) {
    const fs::path dir = CaseDir("truncated-png");
    const fs::path seq = SevenScenes(dir);
    const std::string depth = (seq / "frame-000002.depth.png").string();
    TruncateFile(depth, FileSize(depth) / 2);
    EXPECT_TRUE(FrameTwoFails(dir, seq, "frame-000002.depth.png", "truncated or corrupt PNG"));
}

TEST(BadFrameFilesTest, CorruptPngData) {
    const fs::path dir = CaseDir("corrupt-png");
    const fs::path seq = SevenScenes(dir);
    const std::string color = (seq / "frame-000002.color.png").string();
    std::vector<std::uint8_t> bytes = EncodeColor(FixtureColorImage(FixtureSpec{}, 2), ".png");
    for (std::size_t i = 60; i + 20 < bytes.size(); i += 7) bytes[i] ^= 0x5a;  // the IDAT data
    WriteFileBytes(color, bytes);
    EXPECT_TRUE(FrameTwoFails(dir, seq, "frame-000002.color.png", "truncated or corrupt PNG"));
}

TEST(BadFrameFilesTest, TruncatedJpeg) {
    const fs::path dir = CaseDir("truncated-jpeg");
    const fs::path seq = SevenScenes(dir, /*jpeg=*/true);
    const std::string color = (seq / "frame-000002.color.jpg").string();
    TruncateFile(color, FileSize(color) / 2);
    EXPECT_TRUE(FrameTwoFails(dir, seq, "frame-000002.color.jpg", "truncated or corrupt JPEG"));
}

TEST(BadFrameFilesTest, TextInsteadOfImage) {
    const fs::path dir = CaseDir("not-an-image");
    const fs::path seq = SevenScenes(dir);
    WriteText((seq / "frame-000002.color.png").string(), "this is not an image\n");
    EXPECT_TRUE(FrameTwoFails(dir, seq, "frame-000002.color.png", "not a PNG or JPEG image"));
}

TEST(BadFrameFilesTest, DepthOfTheWrongSize) {
    const fs::path dir = CaseDir("wrong-size");
    const fs::path seq = SevenScenes(dir);
    WriteDepthPng((seq / "frame-000002.depth.png").string(), Image<std::uint16_t>(32, 24, 1000));
    EXPECT_TRUE(FrameTwoFails(dir, seq, "frame-000002.depth.png", "32x24, expected 64x48"));
}

TEST(BadFrameFilesTest, EightBitDepth) {
    const fs::path dir = CaseDir("8bit-depth");
    const fs::path seq = SevenScenes(dir);
    WriteFileBytes((seq / "frame-000002.depth.png").string(), EncodeTestPng(64, 48, 1, 8));
    EXPECT_TRUE(FrameTwoFails(dir, seq, "frame-000002.depth.png", "expected 16-bit depth"));
}

TEST(BadFrameFilesTest, FloatDepthInMetres) {
    // A sequence converted by hand: depth as 32-bit float metres (TIFF), not 16-bit units.
    const fs::path dir = CaseDir("float-depth");
    const fs::path seq = SevenScenes(dir);
    std::vector<std::uint8_t> tiff;
    cv::imencode(".tiff", cv::Mat(48, 64, CV_32FC1, cv::Scalar(1.5f)), tiff);
    WriteFileBytes((seq / "frame-000002.depth.png").string(), tiff);
    EXPECT_TRUE(FrameTwoFails(dir, seq, "frame-000002.depth.png", "not a PNG or PGM depth image"));
}

TEST(BadFrameFilesTest, MissingFrameInTheMiddle) {
    const fs::path dir = CaseDir("missing-frame");
    const fs::path seq = SevenScenes(dir);
    fs::remove(seq / "frame-000002.color.png");
    EXPECT_TRUE(FrameTwoFails(dir, seq, "frame-000002.color.png", "cannot open: no such file"));
}

TEST(BadFrameFilesTest, MissingDepthFileIsAGapInTheNumbers) {
    // 7-Scenes frames are found by their depth files: without one, the frame is not there and
    // the numbering has a gap, which is worth a warning but is not an error.
    const fs::path dir = CaseDir("missing-depth-gap");
    const fs::path seq = SevenScenes(dir);
    fs::remove(seq / "frame-000002.depth.png");
    const testing::CliResult r = testing::RunSgfusion(RunArgs(seq, dir / "out"));
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("frame numbers have gaps (first after frame 1)"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("(3 frames,"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(dir / "out" / "graph.json"));
}

TEST(BadFrameFilesTest, MissingFrameSkippedWhenAsked) {
    const fs::path dir = CaseDir("missing-frame-skip");
    const fs::path seq = SevenScenes(dir);
    fs::remove(seq / "frame-000002.color.png");
    const testing::CliResult r =
        testing::RunSgfusion(RunArgs(seq, dir / "out", "--skip-bad-frames"));
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("3 frames, 1 skipped"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("skipping bad frame"), std::string::npos) << "no warning: " << r.out;
    EXPECT_NE(r.out.find("frame-000002.color.png"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(dir / "out" / "graph.json"));
    EXPECT_TRUE(fs::exists(dir / "out" / "scene.glb"));
}

// ---------------------------------------------------------------------------------------------
// Poses
// ---------------------------------------------------------------------------------------------

struct PoseCase {
    const char* name;
    const char* text;  // the pose file of frame 2
    const char* reason;
};

class BadPoseTest : public ::testing::TestWithParam<PoseCase> {};

TEST_P(BadPoseTest, NamesFileFrameAndReason) {
    const PoseCase& c = GetParam();
    const fs::path dir = CaseDir(std::string("pose-") + c.name);
    const fs::path seq = SevenScenes(dir);
    WriteText((seq / "frame-000002.pose.txt").string(), c.text);
    EXPECT_TRUE(FrameTwoFails(dir, seq, "frame-000002.pose.txt", c.reason));
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, BadPoseTest,
    ::testing::Values(
        PoseCase{"nan", "1 0 0 0\n0 nan 0 0\n0 0 1 0\n0 0 0 1\n", "pose has non-finite values"},
        PoseCase{"inf", "1 0 0 inf\n0 1 0 0\n0 0 1 0\n0 0 0 1\n", "pose has non-finite values"},
        PoseCase{"minus-inf",
                 "-inf -inf -inf -inf\n-inf -inf -inf -inf\n-inf -inf -inf -inf\n"
                 "-inf -inf -inf -inf\n",
                 "pose has non-finite values"},
        PoseCase{"zeros", "0 0 0 0\n0 0 0 0\n0 0 0 0\n0 0 0 0\n", "pose is all zeros"},
        PoseCase{"scaled", "1.5 0 0 0\n0 1.5 0 0\n0 0 1.5 0\n0 0 0 1\n",
                 "pose rotation is not orthonormal"},
        PoseCase{"sheared", "1 0.3 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n",
                 "pose rotation is not orthonormal"},
        PoseCase{"reflection", "-1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n",
                 "pose rotation is a reflection"},
        PoseCase{"too-few", "1 0 0 0\n0 1 0 0\n0 0 1 0\n", "expected 16, found"},
        PoseCase{"not-numbers", "1 0 0 0\n0 one 0 0\n0 0 1 0\n0 0 0 1\n", "'one'"},
        PoseCase{"empty", "", "expected 16, found"}),
    [](const ::testing::TestParamInfo<PoseCase>& info) {
        std::string name = info.param.name;
        for (char& ch : name) ch = ch == '-' ? '_' : ch;
        return name;
    });

TEST(BadFrameFilesTest, NanPoseSkippedWhenAsked) {
    const fs::path dir = CaseDir("pose-nan-skip");
    const fs::path seq = SevenScenes(dir);
    WriteText((seq / "frame-000001.pose.txt").string(),
              "nan nan nan nan\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
    WriteText((seq / "frame-000003.pose.txt").string(), "0 0 0 0\n0 0 0 0\n0 0 0 0\n0 0 0 0\n");
    const testing::CliResult r =
        testing::RunSgfusion(RunArgs(seq, dir / "out", "--skip-bad-frames"));
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("2 frames, 2 skipped"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(dir / "out" / "graph.json"));
}

// ---------------------------------------------------------------------------------------------
// Depth values
// ---------------------------------------------------------------------------------------------

// Replaces the depth of every frame by `value` (stored units).
void FillDepth(const fs::path& seq, std::uint16_t value) {
    for (int f = 0; f < 4; ++f) {
        WriteDepthPng((seq / ("frame-00000" + std::to_string(f) + ".depth.png")).string(),
                      Image<std::uint16_t>(64, 48, value));
    }
}

TEST(BadDepthTest, AllZeroDepth) {
    const fs::path dir = CaseDir("depth-zero");
    const fs::path seq = SevenScenes(dir);
    FillDepth(seq, 0);
    EXPECT_TRUE(FailsWith(RunArgs(seq, dir / "out"), kBadInput,
                          {seq.string(), "no frame has valid depth"}, dir / "out"));
}

TEST(BadDepthTest, AllInvalidDepth) {
    // 7-Scenes marks "no reading" with 65535.
    const fs::path dir = CaseDir("depth-invalid");
    const fs::path seq = SevenScenes(dir);
    FillDepth(seq, 65535);
    EXPECT_TRUE(FailsWith(RunArgs(seq, dir / "out"), kBadInput,
                          {seq.string(), "no frame has valid depth"}, dir / "out"));
}

TEST(BadDepthTest, DepthOutsideTheRangeAsked) {
    const fs::path dir = CaseDir("depth-range");
    const fs::path seq = SevenScenes(dir);
    EXPECT_TRUE(FailsWith(RunArgs(seq, dir / "out", "--depth-min 20 --depth-max 30"), kBadInput,
                          {"no frame has valid depth"}, dir / "out"));
}

TEST(BadDepthTest, DepthInMetresStoredAsIntegers) {
    // Float metres written to a 16-bit PNG without scaling: values 0..4 instead of 0..4000.
    const fs::path dir = CaseDir("depth-metres");
    const fs::path seq = SevenScenes(dir);
    for (int f = 0; f < 4; ++f) {
        Image<std::uint16_t> depth(64, 48, 0);
        for (int v = 0; v < 48; ++v) {
            for (int u = 0; u < 64; ++u)
                depth.at(u, v) = static_cast<std::uint16_t>(1 + (u + v) % 3);
        }
        WriteDepthPng((seq / ("frame-00000" + std::to_string(f) + ".depth.png")).string(), depth);
    }
    EXPECT_TRUE(FailsWith(RunArgs(seq, dir / "out"), kBadInput,
                          {"frame-000000.depth.png", "frame 0", "depth in metres"}, dir / "out"));
}

TEST(BadDepthTest, OneEmptyDepthFrameIsFine) {
    // A single frame without valid depth (sensor covered) is not an error: it adds nothing.
    const fs::path dir = CaseDir("depth-one-empty");
    const fs::path seq = SevenScenes(dir);
    WriteDepthPng((seq / "frame-000001.depth.png").string(), Image<std::uint16_t>(64, 48, 0));
    const testing::CliResult r = testing::RunSgfusion(RunArgs(seq, dir / "out"));
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_TRUE(fs::exists(dir / "out" / "graph.json"));
}

}  // namespace
}  // namespace sgf::test::bad_input
