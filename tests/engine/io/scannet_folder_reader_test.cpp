#include "engine/io/scannet_folder_reader.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/io/frame_source.h"
#include "tests/support/fixtures.h"
#include "tests/support/frame_checks.h"
#include "tests/support/input_error_matchers.h"

namespace sgf::io {
namespace {
namespace fs = std::filesystem;
using test::kNoFrame;
using test::ThrowsInputError;

class ScanNetFolderReaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        spec_.frames = 5;
        spec_.color_scale = 2;  // colour 128x96, registered to the 64x48 depth
        spec_.jpeg_color = true;
        test::WriteScanNetFolder(dir_.path(), spec_);
    }
    std::string P(const std::string& rel) const { return dir_ / rel; }
    test::TempDir dir_;
    test::FixtureSpec spec_;
};

TEST_F(ScanNetFolderReaderTest, DescribesSequence) {
    auto src = OpenFrameSource(dir_.path());
    const SequenceInfo& info = src->Info();
    EXPECT_EQ(info.format, SequenceFormat::kScanNetFolder);
    EXPECT_EQ(info.raw_frame_count, 5u);
    EXPECT_EQ(info.depth_width, 64);
    EXPECT_EQ(info.depth_height, 48);
    EXPECT_EQ(info.color_width, 128);
    EXPECT_EQ(info.color_height, 96);
    EXPECT_TRUE(info.depth_intrinsics == spec_.depth_intrinsics);
    EXPECT_TRUE(info.color_intrinsics == test::FixtureColorIntrinsics(spec_));
    EXPECT_DOUBLE_EQ(info.color_intrinsics.fx, 120.0);
    EXPECT_EQ(info.depth_scale, 1000.0);
}

TEST_F(ScanNetFolderReaderTest, ReadsRegisteredFrames) {
    auto src = OpenFrameSource(dir_.path(), test::PosesAsStored());
    for (int f = 0; f < 5; ++f) {
        const RgbdFrame fr = src->Read(static_cast<std::size_t>(f));
        EXPECT_EQ(fr.index, FrameIndex(f));
        ASSERT_EQ(fr.color.width(), 64);
        ASSERT_EQ(fr.color.height(), 48);
        EXPECT_TRUE(test::DepthMatches(fr.depth_m, test::FixtureDepthFn(f)));
        // Colour sampled at (2u + 0.5, 2v + 0.5) of the JPEG gradient.
        EXPECT_TRUE(test::ColorMatches(fr.color, test::FixtureColorFn(spec_, f), 6.0));
        EXPECT_LT(test::MaxDiff(fr.T_camera_to_world.matrix(), test::FixturePose(f)), 1e-12);
    }
    const RgbdFrame fr = src->Read(4);
    EXPECT_FLOAT_EQ(fr.depth_m.at(63, 47), (1000 + 8 * 63 + 4 * 47 + 200) / 1000.0f);
    EXPECT_EQ(fr.depth_m.at(21, 19), 0.0f);
}

TEST_F(ScanNetFolderReaderTest, StrideAndDepthMax) {
    SourceOptions o;
    o.stride = 2;
    o.depth_max_m = 1.5f;
    auto src = OpenFrameSource(dir_.path(), o);
    ASSERT_EQ(src->Size(), 3u);
    const RgbdFrame fr = src->Read(2);
    EXPECT_EQ(fr.index, FrameIndex(4));
    EXPECT_TRUE(test::DepthMatches(fr.depth_m, [](int u, int v) {
        const double mm = test::FixtureDepthMm(u, v, 4);
        return mm > 1500.0 ? 0.0 : mm;
    }));
}

TEST_F(ScanNetFolderReaderTest, PngColourAndSyntheticLayout) {
    test::TempDir dir;
    test::FixtureSpec spec;
    spec.frames = 3;
    test::WriteScanNetFolder(dir.path(), spec, true);
    EXPECT_EQ(DetectFormat(dir.path()), SequenceFormat::kSynthetic);
    auto src = OpenFrameSource(dir.path());
    EXPECT_EQ(src->Info().format, SequenceFormat::kSynthetic);
    EXPECT_EQ(src->Size(), 3u);
    const RgbdFrame fr = src->Read(1);
    EXPECT_TRUE(test::DepthMatches(fr.depth_m, test::FixtureDepthFn(1)));
    EXPECT_TRUE(test::ColorMatches(fr.color, test::FixtureColorFn(spec, 1), 0.51));  // lossless
    EXPECT_LT(test::MaxDiff(fr.T_camera_to_world.matrix(), test::FixturePose(1)), 1e-12);
}

TEST_F(ScanNetFolderReaderTest, SyntheticLayoutBadInput) {
    test::TempDir dir;
    test::FixtureSpec spec;
    spec.frames = 4;
    test::WriteScanNetFolder(dir.path(), spec, true);
    const std::string root = dir.path();
    fs::remove(root + "/depth/1.png");  // a missing frame in the middle: the sequence has 3
    test::TruncateFile(root + "/depth/2.png", test::FileSize(root + "/depth/2.png") / 2);
    test::WriteText(root + "/pose/3.txt", "1 0 0 0\n0 2 0 0\n0 0 1 0\n0 0 0 1\n");
    auto src = OpenFrameSource(root);
    EXPECT_EQ(src->Info().format, SequenceFormat::kSynthetic);
    ASSERT_EQ(src->Size(), 3u);
    EXPECT_TRUE(
        ThrowsInputError([&] { src->Read(1); }, "depth/2.png", 2, "truncated or corrupt PNG"));
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(2); }, "pose/3.txt", 3,
                                 "pose rotation is not orthonormal"));
}

TEST_F(ScanNetFolderReaderTest, MissingFilesInTheMiddle) {
    fs::remove(P("color/2.jpg"));
    fs::remove(P("pose/3.txt"));
    auto src = OpenFrameSource(dir_.path());
    EXPECT_EQ(src->Size(), 5u);
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(2); }, "color/2.jpg", 2, "cannot open"));
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(3); }, "pose/3.txt", 3, "cannot open"));
    EXPECT_NO_THROW(src->Read(4));
}

TEST_F(ScanNetFolderReaderTest, LostTrackingPoseAndCorruptImages) {
    test::WriteText(
        P("pose/1.txt"),
        "-inf -inf -inf -inf\n-inf -inf -inf -inf\n-inf -inf -inf -inf\n-inf -inf -inf -inf\n");
    test::TruncateFile(P("color/2.jpg"), test::FileSize(P("color/2.jpg")) / 2);
    test::WriteColor(P("color/3.jpg"), ColorImage(64, 48));  // not the 128x96 of frame 0
    auto src = OpenFrameSource(dir_.path());
    EXPECT_TRUE(
        ThrowsInputError([&] { src->Read(1); }, "pose/1.txt", 1, "pose has non-finite values"));
    EXPECT_TRUE(
        ThrowsInputError([&] { src->Read(2); }, "color/2.jpg", 2, "truncated or corrupt JPEG"));
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(3); }, "color/3.jpg", 3,
                                 "wrong image size: 64x48, expected 128x96"));
}

TEST_F(ScanNetFolderReaderTest, OpenErrors) {
    fs::remove(P("intrinsic/intrinsic_depth.txt"));
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "intrinsic_depth.txt",
                                 kNoFrame, "cannot open"));
    test::WriteText(P("intrinsic/intrinsic_depth.txt"),
                    "0 0 31.5 0\n0 62 23.5 0\n0 0 1 0\n0 0 0 1\n");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "intrinsic_depth.txt",
                                 kNoFrame, "malformed intrinsics"));
    for (int f = 0; f < 5; ++f) fs::remove(P("depth/" + std::to_string(f) + ".png"));
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "depth", kNoFrame,
                                 "no depth images"));
}

TEST_F(ScanNetFolderReaderTest, EightBitDepthIsRejected) {
    test::WriteColor(P("depth/0.png"), ColorImage(64, 48));  // an 8-bit RGB PNG
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "depth/0.png", 0,
                                 "expected 16-bit depth, got 8-bit"));
}

}  // namespace
}  // namespace sgf::io
