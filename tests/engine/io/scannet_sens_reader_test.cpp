#include "engine/io/scannet_sens_reader.h"

#include <cstring>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "engine/io/frame_source.h"
#include "tests/support/fixtures.h"
#include "tests/support/frame_checks.h"
#include "tests/support/input_error_matchers.h"

namespace sgf::io {
namespace {
using test::kNoFrame;
using test::ThrowsInputError;

// Header size of the fixture file: version, name length + "fixture-sensor", 4 matrices,
// 2 compression codes, 4 sizes, depth shift, frame count.
constexpr std::size_t kHeaderBytes = 4 + 8 + 14 + 4 * 64 + 2 * 4 + 4 * 4 + 4 + 8;

class ScanNetSensReaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        spec_.frames = 4;
        spec_.color_scale = 2;
        path_ = dir_ / "scene0000_00.sens";
        offsets_ = test::WriteSens(path_, spec_);
    }
    void Patch(std::size_t offset, const void* bytes, std::size_t n) {
        std::fstream f(path_, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(offset));
        f.write(static_cast<const char*>(bytes), static_cast<std::streamsize>(n));
    }
    test::TempDir dir_;
    test::FixtureSpec spec_;
    std::string path_;
    std::vector<std::size_t> offsets_;
};

TEST_F(ScanNetSensReaderTest, HeaderAndInfo) {
    ASSERT_EQ(offsets_.front(), kHeaderBytes);
    EXPECT_EQ(DetectFormat(path_), SequenceFormat::kScanNetSens);
    auto src = OpenFrameSource(path_);
    const SequenceInfo& info = src->Info();
    EXPECT_EQ(info.format, SequenceFormat::kScanNetSens);
    EXPECT_EQ(info.raw_frame_count, 4u);
    EXPECT_EQ(info.color_width, 128);
    EXPECT_EQ(info.color_height, 96);
    EXPECT_EQ(info.depth_width, 64);
    EXPECT_EQ(info.depth_height, 48);
    EXPECT_EQ(info.depth_scale, 1000.0);
    // Stored as float: equal to float precision.
    EXPECT_NEAR(info.depth_intrinsics.fx, 60.0, 1e-5);
    EXPECT_NEAR(info.depth_intrinsics.fy, 62.0, 1e-5);
    EXPECT_NEAR(info.depth_intrinsics.cx, 31.5, 1e-5);
    EXPECT_NEAR(info.depth_intrinsics.cy, 23.5, 1e-5);
    EXPECT_NEAR(info.color_intrinsics.fx, 120.0, 1e-5);
    EXPECT_NEAR(info.color_intrinsics.cx, 63.5, 1e-5);
}

TEST_F(ScanNetSensReaderTest, ZlibDepthJpegColourPosesTimestamps) {
    auto src = OpenFrameSource(path_, test::PosesAsStored());
    for (int f = 0; f < 4; ++f) {
        const RgbdFrame fr = src->Read(static_cast<std::size_t>(f));
        EXPECT_EQ(fr.index, FrameIndex(f));
        EXPECT_TRUE(test::DepthMatches(fr.depth_m, test::FixtureDepthFn(f)));
        EXPECT_TRUE(test::ColorMatches(fr.color, test::FixtureColorFn(spec_, f), 6.0));
        EXPECT_LT(test::MaxDiff(fr.T_camera_to_world.matrix(), test::FixturePose(f)), 1e-6);
        EXPECT_DOUBLE_EQ(fr.timestamp_s, f + 0.5);  // depth timestamp, microseconds -> s
    }
    EXPECT_FLOAT_EQ(src->Read(3).depth_m.at(30, 40), (1000 + 240 + 160 + 150) / 1000.0f);
    EXPECT_EQ(src->Read(3).depth_m.at(37, 31), 0.0f);
}

TEST_F(ScanNetSensReaderTest, RawDepthAndRawOrPngColour) {
    test::SensOptions o;
    o.depth_compression = 0;
    o.color_compression = 0;
    test::WriteSens(dir_ / "raw.sens", spec_, o);
    o.color_compression = 1;
    test::WriteSens(dir_ / "png.sens", spec_, o);
    for (const char* name : {"raw.sens", "png.sens"}) {
        auto src = OpenFrameSource(dir_ / name);
        const RgbdFrame fr = src->Read(2);
        EXPECT_TRUE(test::DepthMatches(fr.depth_m, test::FixtureDepthFn(2))) << name;
        EXPECT_TRUE(test::ColorMatches(fr.color, test::FixtureColorFn(spec_, 2), 1.0)) << name;
    }
}

TEST_F(ScanNetSensReaderTest, OptionsApply) {
    SourceOptions o;
    o.first = 1;
    o.stride = 2;
    o.depth_min_m = 1.5f;
    auto src = OpenFrameSource(path_, o);
    ASSERT_EQ(src->Size(), 2u);
    const RgbdFrame fr = src->Read(1);
    EXPECT_EQ(fr.index, FrameIndex(3));
    EXPECT_TRUE(test::DepthMatches(fr.depth_m, [](int u, int v) {
        const double mm = test::FixtureDepthMm(u, v, 3);
        return mm < 1500.0 ? 0.0 : mm;
    }));
}

TEST_F(ScanNetSensReaderTest, LostTrackingPose) {
    test::SensOptions o;
    Eigen::Matrix4d lost = Eigen::Matrix4d::Constant(-std::numeric_limits<double>::infinity());
    o.pose_override = {test::FixturePose(0), lost};
    test::WriteSens(path_, spec_, o);
    auto src = OpenFrameSource(path_);
    EXPECT_NO_THROW(src->Read(0));
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(1); }, "scene0000_00.sens", 1,
                                 "pose has non-finite values"));
    SourceOptions skip;
    skip.skip_bad_frames = true;
    auto lenient = OpenFrameSource(path_, skip);
    testing::internal::CaptureStderr();
    EXPECT_FALSE(lenient->TryRead(1).has_value());
    testing::internal::GetCapturedStderr();
    EXPECT_TRUE(lenient->TryRead(2).has_value());
    EXPECT_EQ(lenient->SkippedFrames(), 1);
}

TEST_F(ScanNetSensReaderTest, TruncatedHeader) {
    test::TruncateFile(path_, 100);  // inside the colour extrinsics
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(path_); }, "scene0000_00.sens", kNoFrame,
                                 "truncated .sens file: header (colour extrinsics)"));
    test::TruncateFile(path_, 2);
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(path_); }, "scene0000_00.sens", kNoFrame,
                                 "truncated .sens file: header (version)"));
}

TEST_F(ScanNetSensReaderTest, TruncatedFrame) {
    // Cut inside frame 2's header, then inside frame 3's data.
    test::TruncateFile(path_, offsets_[2] + 70);
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(path_); }, "scene0000_00.sens", 2,
                                 "truncated .sens file: frame header"));
    offsets_ = test::WriteSens(path_, spec_);
    test::TruncateFile(path_, test::FileSize(path_) - 10);
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(path_); }, "scene0000_00.sens", 3,
                                 "truncated .sens file: frame data"));
}

TEST_F(ScanNetSensReaderTest, BadVersionAndCompression) {
    const std::uint32_t v3 = 3;
    Patch(0, &v3, 4);
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(path_); }, "scene0000_00.sens", kNoFrame,
                                 "unsupported .sens version 3 (expected 4)"));
    offsets_ = test::WriteSens(path_, spec_);
    const std::int32_t occi = 2;
    Patch(4 + 8 + 14 + 4 * 64 + 4, &occi, 4);
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(path_); }, "scene0000_00.sens", kNoFrame,
                                 "unsupported depth compression 'occi'"));
}

TEST_F(ScanNetSensReaderTest, CorruptFrameData) {
    auto src = OpenFrameSource(path_);
    // Frame 1's depth (zlib) is its last bytes; overwrite them with garbage.
    const std::size_t frame2 = offsets_[2];
    const std::uint8_t junk[8] = {0xde, 0xad, 0xbe, 0xef, 0xde, 0xad, 0xbe, 0xef};
    Patch(frame2 - 8, junk, 8);
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(1); }, "scene0000_00.sens", 1, "zlib depth"));
    // Frame 0's JPEG start is damaged.
    Patch(offsets_[0] + 96, junk, 4);
    EXPECT_TRUE(
        ThrowsInputError([&] { src->Read(0); }, "scene0000_00.sens", 0, "not a PNG or JPEG image"));
}

TEST_F(ScanNetSensReaderTest, MalformedIntrinsics) {
    const float zero = 0.0f;
    Patch(4 + 8 + 14 + 2 * 64, &zero, 4);  // depth intrinsics fx
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(path_); }, "depth intrinsics", kNoFrame,
                                 "malformed intrinsics"));
}

}  // namespace
}  // namespace sgf::io
