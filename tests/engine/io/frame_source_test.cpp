#include "engine/io/frame_source.h"

#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "tests/support/fixtures.h"
#include "tests/support/input_error_matchers.h"

namespace sgf::io {
namespace {
namespace fs = std::filesystem;
using test::kNoFrame;
using test::TempDir;
using test::ThrowsInputError;

TEST(FrameSourceTest, FormatNames) {
    EXPECT_STREQ(FormatName(SequenceFormat::kScanNetSens), "scannet-sens");
    EXPECT_STREQ(FormatName(SequenceFormat::kScanNetFolder), "scannet");
    EXPECT_STREQ(FormatName(SequenceFormat::kRScan), "3rscan");
    EXPECT_STREQ(FormatName(SequenceFormat::kSevenScenes), "7scenes");
    EXPECT_STREQ(FormatName(SequenceFormat::kTum), "tum");
    EXPECT_STREQ(FormatName(SequenceFormat::kSynthetic), "synthetic");
}

TEST(FrameSourceTest, DetectsEveryFormat) {
    TempDir tmp;
    test::FixtureSpec spec;
    spec.frames = 2;
    test::WriteSevenScenes(tmp / "7s", spec);
    test::WriteScanNetFolder(tmp / "scannet", spec);
    test::WriteScanNetFolder(tmp / "synth", spec, true);
    test::WriteRScan(tmp / "3rscan", spec);
    test::WriteSens(tmp / "scene.sens", spec);
    test::FixtureSpec tum = spec;
    tum.depth_scale = 5000.0;
    test::WriteTum(tmp / "tum", tum);
    EXPECT_EQ(DetectFormat(tmp / "7s"), SequenceFormat::kSevenScenes);
    EXPECT_EQ(DetectFormat(tmp / "scannet"), SequenceFormat::kScanNetFolder);
    EXPECT_EQ(DetectFormat(tmp / "synth"), SequenceFormat::kSynthetic);
    EXPECT_EQ(DetectFormat(tmp / "3rscan"), SequenceFormat::kRScan);
    EXPECT_EQ(DetectFormat(tmp / "3rscan/sequence"), SequenceFormat::kRScan);
    EXPECT_EQ(DetectFormat(tmp / "scene.sens"), SequenceFormat::kScanNetSens);
    EXPECT_EQ(DetectFormat(tmp / "tum"), SequenceFormat::kTum);
    // Synthetic is recognised by scene.json alone too.
    fs::remove_all(tmp / "synth/gt");
    EXPECT_EQ(DetectFormat(tmp / "synth"), SequenceFormat::kSynthetic);
    // Each opens with its own reader and reports its format.
    for (const char* name : {"7s", "scannet", "synth", "3rscan", "scene.sens", "tum"}) {
        auto src = OpenFrameSource(tmp / name);
        EXPECT_EQ(src->Info().format, DetectFormat(tmp / name)) << name;
        EXPECT_EQ(src->Size(), 2u) << name;
    }
}

TEST(FrameSourceTest, DetectionErrors) {
    TempDir tmp;
    EXPECT_TRUE(
        ThrowsInputError([&] { DetectFormat(tmp / "nope"); }, "nope", kNoFrame, "does not exist"));
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(tmp / "nope"); }, "nope", kNoFrame,
                                 "does not exist"));
    fs::create_directories(tmp / "empty");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(tmp / "empty"); }, "empty", kNoFrame,
                                 "folder is empty: no known RGB-D sequence layout (expected"));
    test::WriteText(tmp / "other/readme.txt", "hello");
    EXPECT_TRUE(ThrowsInputError([&] { DetectFormat(tmp / "other"); }, "other", kNoFrame,
                                 "no known RGB-D sequence layout"));
    test::WriteText(tmp / "file.txt", "hello");
    EXPECT_TRUE(ThrowsInputError([&] { DetectFormat(tmp / "file.txt"); }, "file.txt", kNoFrame,
                                 "not a ScanNet .sens file"));
    // Only rgb.txt: not TUM.
    test::WriteText(tmp / "halftum/rgb.txt", "# nothing\n");
    EXPECT_TRUE(ThrowsInputError([&] { DetectFormat(tmp / "halftum"); }, "halftum", kNoFrame,
                                 "no known RGB-D sequence layout"));
}

class FrameSourceOptionsTest : public ::testing::Test {
protected:
    void SetUp() override {
        spec_.frames = 5;
        test::WriteSevenScenes(dir_.path(), spec_);
    }
    SourceOptions With(int stride, long long first, long long last) {
        SourceOptions o;
        o.stride = stride;
        o.first = first;
        o.last = last;
        return o;
    }
    TempDir dir_;
    test::FixtureSpec spec_;
};

TEST_F(FrameSourceOptionsTest, SizeAndRawIndex) {
    EXPECT_EQ(OpenFrameSource(dir_.path(), With(1, 0, -1))->Size(), 5u);
    EXPECT_EQ(OpenFrameSource(dir_.path(), With(2, 0, -1))->Size(), 3u);  // 0 2 4
    EXPECT_EQ(OpenFrameSource(dir_.path(), With(3, 0, -1))->Size(), 2u);  // 0 3
    EXPECT_EQ(OpenFrameSource(dir_.path(), With(10, 0, -1))->Size(), 1u);
    auto s = OpenFrameSource(dir_.path(), With(2, 1, 4));
    ASSERT_EQ(s->Size(), 2u);  // 1 3
    EXPECT_EQ(s->RawIndex(0), 1);
    EXPECT_EQ(s->RawIndex(1), 3);
    EXPECT_EQ(s->Read(1).index, FrameIndex(3));
    auto one = OpenFrameSource(dir_.path(), With(1, 2, 2));
    ASSERT_EQ(one->Size(), 1u);
    EXPECT_EQ(one->Read(0).index, FrameIndex(2));
    // last past the end reads to the end.
    auto clamp = OpenFrameSource(dir_.path(), With(1, 3, 100));
    EXPECT_EQ(clamp->Size(), 2u);
    EXPECT_EQ(clamp->RawIndex(1), 4);
    EXPECT_EQ(clamp->Options().last, 100);
}

TEST_F(FrameSourceOptionsTest, InvalidOptionsNameThePath) {
    const std::string p = dir_.path();
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(p, With(0, 0, -1)); }, p, kNoFrame,
                                 "invalid options: stride must be >= 1, got 0"));
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(p, With(1, -1, -1)); }, p, kNoFrame,
                                 "first must be >= 0, got -1"));
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(p, With(1, 3, 2)); }, p, kNoFrame,
                                 "last (2) must be >= first (3) or -1"));
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(p, With(1, 5, -1)); }, p, kNoFrame,
                                 "first (5) is beyond the last frame (4)"));
    SourceOptions o;
    o.depth_min_m = 2.0f;
    o.depth_max_m = 1.0f;
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(p, o); }, p, kNoFrame,
                                 "depth_max_m must be greater than depth_min_m"));
    o = {};
    o.depth_min_m = -1.0f;
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(p, o); }, p, kNoFrame, "depth_min_m"));
    o = {};
    o.tum_max_dt_s = -0.1;
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(p, o); }, p, kNoFrame, "tum_max_dt_s"));
}

TEST_F(FrameSourceOptionsTest, ForcedFormat) {
    auto s = OpenFrameSource(dir_.path(), SequenceFormat::kSevenScenes);
    EXPECT_EQ(s->Size(), 5u);
    // Forcing the wrong reader gives that reader's error, naming what is missing.
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path(), SequenceFormat::kTum); },
                                 "rgb.txt", kNoFrame, "cannot open"));
}

}  // namespace
}  // namespace sgf::io
