#include "engine/io/seven_scenes_reader.h"

#include <cstdio>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "engine/io/frame_source.h"
#include "engine/io/image_io.h"
#include "engine/io/text_parse.h"
#include "tests/support/fixtures.h"
#include "tests/support/frame_checks.h"
#include "tests/support/input_error_matchers.h"

namespace sgf::io {
namespace {
namespace fs = std::filesystem;
using test::ThrowsInputError;

class SevenScenesReaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        spec_.first_number = 150;
        spec_.frames = 4;
        test::WriteSevenScenes(dir_.path(), spec_);
    }
    std::string Frame(long long n, const char* suffix) const {
        char name[64];
        std::snprintf(name, sizeof(name), "frame-%06lld.%s", n, suffix);
        return dir_ / name;
    }
    test::TempDir dir_;
    test::FixtureSpec spec_;
};

TEST_F(SevenScenesReaderTest, DetectsAndDescribes) {
    EXPECT_EQ(DetectFormat(dir_.path()), SequenceFormat::kSevenScenes);
    auto src = OpenFrameSource(dir_.path());
    const SequenceInfo& info = src->Info();
    EXPECT_EQ(info.format, SequenceFormat::kSevenScenes);
    EXPECT_EQ(info.path, dir_.path());
    EXPECT_EQ(info.raw_frame_count, 4u);
    EXPECT_EQ(src->Size(), 4u);
    EXPECT_EQ(info.depth_width, 64);
    EXPECT_EQ(info.depth_height, 48);
    EXPECT_EQ(info.color_width, 64);
    EXPECT_EQ(info.color_height, 48);
    EXPECT_TRUE(info.depth_intrinsics == spec_.depth_intrinsics);
    EXPECT_TRUE(info.color_intrinsics == spec_.depth_intrinsics);
    EXPECT_EQ(info.depth_scale, 1000.0);
}

TEST_F(SevenScenesReaderTest, ReadsKnownFrameContent) {
    auto src = OpenFrameSource(dir_.path(), test::PosesAsStored());
    for (std::size_t i = 0; i < src->Size(); ++i) {
        const RgbdFrame f = src->Read(i);
        const int fi = static_cast<int>(i);
        EXPECT_EQ(f.index, FrameIndex(150 + fi));  // the number in the file name
        EXPECT_EQ(src->RawIndex(i), fi);
        EXPECT_TRUE(f.intrinsics == spec_.depth_intrinsics);
        ASSERT_EQ(f.depth_m.width(), 64);
        EXPECT_TRUE(test::DepthMatches(f.depth_m, test::FixtureDepthFn(fi, true)));
        EXPECT_TRUE(test::ColorMatches(f.color, test::FixtureColorFn(spec_, fi), 0.51));
        EXPECT_LT(test::MaxDiff(f.T_camera_to_world.matrix(), test::FixturePose(fi)), 1e-12);
    }
    const RgbdFrame f = src->Read(2);
    EXPECT_FLOAT_EQ(f.depth_m.at(10, 20), (1000 + 80 + 80 + 100) / 1000.0f);
    EXPECT_EQ(f.depth_m.at(5, 7), 0.0f);  // stored 0
    EXPECT_EQ(f.depth_m.at(1, 2), 0.0f);  // stored 65535
    EXPECT_EQ(f.timestamp_s, 0.0);
}

TEST_F(SevenScenesReaderTest, StrideRangeAndDepthLimits) {
    SourceOptions o;
    o.stride = 2;
    o.first = 1;
    o.last = 3;
    o.depth_min_m = 1.2f;
    o.depth_max_m = 1.4f;
    auto src = OpenFrameSource(dir_.path(), test::PosesAsStored(o));
    ASSERT_EQ(src->Size(), 2u);
    EXPECT_EQ(src->RawIndex(0), 1);
    EXPECT_EQ(src->RawIndex(1), 3);
    const RgbdFrame f = src->Read(1);
    EXPECT_EQ(f.index, FrameIndex(153));
    EXPECT_TRUE(test::DepthMatches(f.depth_m, [](int u, int v) {
        const double mm = test::FixtureIs65535(u, v) ? 0.0 : test::FixtureDepthMm(u, v, 3);
        return (mm < 1200.0 || mm > 1400.0) ? 0.0 : mm;
    }));
    EXPECT_EQ(f.depth_m.at(0, 0), 0.0f);          // 1.15 m < min
    EXPECT_FLOAT_EQ(f.depth_m.at(10, 5), 1.25f);  // kept
    EXPECT_EQ(f.depth_m.at(40, 40), 0.0f);        // 1.63 m > max
    EXPECT_LT(test::MaxDiff(f.T_camera_to_world.matrix(), test::FixturePose(3)), 1e-12);

    // Without limits the same pixels are valid.
    auto all = OpenFrameSource(dir_.path());
    EXPECT_FLOAT_EQ(all->Read(3).depth_m.at(40, 40), 1.63f);
}

TEST_F(SevenScenesReaderTest, JpegColourAndGapsInNumbering) {
    test::TempDir dir;
    test::FixtureSpec spec;
    spec.jpeg_color = true;
    spec.first_number = 10;
    spec.frames = 3;
    test::WriteSevenScenes(dir.path(), spec);
    // Remove frame 11 entirely: frames 10 and 12 remain, in order.
    for (const char* name :
         {"frame-000011.depth.png", "frame-000011.color.jpg", "frame-000011.pose.txt"}) {
        fs::remove(dir / name);
    }
    auto src = OpenFrameSource(dir.path());
    ASSERT_EQ(src->Size(), 2u);
    const RgbdFrame f = src->Read(1);
    EXPECT_EQ(f.index, FrameIndex(12));
    EXPECT_TRUE(test::DepthMatches(f.depth_m, test::FixtureDepthFn(2, true)));
    EXPECT_TRUE(test::ColorMatches(f.color, test::FixtureColorFn(spec, 2), 6.0));
}

TEST_F(SevenScenesReaderTest, DefaultIntrinsicsWithWarning) {
    fs::remove(dir_ / "camera-intrinsics.txt");
    testing::internal::CaptureStderr();
    auto src = OpenFrameSource(dir_.path());
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("no camera-intrinsics.txt"), std::string::npos) << err;
    const CameraIntrinsics& k = src->Info().depth_intrinsics;
    EXPECT_EQ(k.fx, 585.0);
    EXPECT_EQ(k.fy, 585.0);
    EXPECT_EQ(k.cx, 320.0);
    EXPECT_EQ(k.cy, 240.0);
    EXPECT_EQ(k.width, 64);
}

TEST_F(SevenScenesReaderTest, MalformedIntrinsics) {
    test::WriteText(dir_ / "camera-intrinsics.txt", "-585 0 320\n0 585 240\n0 0 1\n");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "camera-intrinsics.txt",
                                 test::kNoFrame, "malformed intrinsics"));
    test::WriteText(dir_ / "camera-intrinsics.txt", "585 0 320\n0 five 240\n0 0 1\n");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "camera-intrinsics.txt",
                                 test::kNoFrame, "non-numeric token 'five'"));
    test::WriteText(dir_ / "camera-intrinsics.txt", "585 0 320\n0 585 nan\n0 0 1\n");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "camera-intrinsics.txt",
                                 test::kNoFrame, "non-finite"));
}

TEST_F(SevenScenesReaderTest, MissingAndBrokenFrameFiles) {
    auto src = OpenFrameSource(dir_.path());
    fs::remove(Frame(152, "pose.txt"));
    EXPECT_TRUE(
        ThrowsInputError([&] { src->Read(2); }, "frame-000152.pose.txt", 152, "cannot open"));
    fs::remove(Frame(151, "color.png"));
    EXPECT_TRUE(
        ThrowsInputError([&] { src->Read(1); }, "frame-000151.color.png", 151, "cannot open"));
    test::TruncateFile(Frame(153, "depth.png"), 100);
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(3); }, "frame-000153.depth.png", 153,
                                 "truncated or corrupt PNG"));
    // Frame 150 still reads.
    EXPECT_EQ(src->Read(0).index, FrameIndex(150));
}

TEST_F(SevenScenesReaderTest, WrongImageSizes) {
    test::FixtureSpec small = spec_;
    small.depth_intrinsics = spec_.depth_intrinsics.Resized(32, 24);
    test::WriteDepthPng(Frame(151, "depth.png"), test::FixtureDepthImage(small, 1));
    test::WriteColor(Frame(152, "color.png"), test::FixtureColorImage(small, 2));
    auto src = OpenFrameSource(dir_.path());
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(1); }, "frame-000151.depth.png", 151,
                                 "wrong image size: 32x24, expected 64x48"));
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(2); }, "frame-000152.color.png", 152,
                                 "wrong image size: 32x24, expected 64x48"));
}

TEST_F(SevenScenesReaderTest, BadPoses) {
    Eigen::Matrix4d nan_pose = test::FixturePose(0);
    nan_pose(1, 3) = std::numeric_limits<double>::quiet_NaN();
    test::WriteText(Frame(150, "pose.txt"), "1 0 0 nan\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
    Eigen::Matrix4d scaled = test::FixturePose(1);
    scaled.topLeftCorner<3, 3>() *= 1.5;
    test::WriteMatrixFile(Frame(151, "pose.txt"), scaled);
    test::WriteMatrixFile(Frame(152, "pose.txt"), Eigen::Matrix4d::Zero());
    test::WriteText(Frame(153, "pose.txt"), "1 0 0 0\n0 1 0 0\n0 0 1\n");
    auto src = OpenFrameSource(dir_.path());
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(0); }, "frame-000150.pose.txt", 150,
                                 "pose has non-finite values"));
    EXPECT_TRUE(
        ThrowsInputError([&] { src->Read(1); }, "frame-000151.pose.txt", 151, "not orthonormal"));
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(2); }, "frame-000152.pose.txt", 152, "all zeros"));
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(3); }, "frame-000153.pose.txt", 153,
                                 "too few numbers: expected 16, found 11"));
}

TEST_F(SevenScenesReaderTest, SkipBadFrames) {
    test::WriteMatrixFile(Frame(151, "pose.txt"), Eigen::Matrix4d::Zero());
    SourceOptions o;
    o.skip_bad_frames = true;
    auto src = OpenFrameSource(dir_.path(), o);
    testing::internal::CaptureStderr();
    EXPECT_TRUE(src->TryRead(0).has_value());
    EXPECT_FALSE(src->TryRead(1).has_value());
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("skipping bad frame"), std::string::npos);
    EXPECT_NE(err.find("frame-000151.pose.txt: frame 151"), std::string::npos) << err;
    EXPECT_EQ(src->TryRead(2)->index, FrameIndex(152));
    EXPECT_EQ(src->SkippedFrames(), 1);
    // Read still throws; and without the option TryRead throws too.
    EXPECT_THROW(src->Read(1), InputError);
    auto strict = OpenFrameSource(dir_.path());
    EXPECT_THROW(strict->TryRead(1), InputError);
}

// ---------------------------------------------------------------------------------------------
// The real sample: 7-Scenes redkitchen frames 150-199
// ---------------------------------------------------------------------------------------------

TEST(SevenScenesRealSampleTest, ReadsRedkitchen50) {
    const std::string dir = test::SharedDataDir() + "/7scenes-redkitchen-50";
    if (!fs::exists(dir)) GTEST_SKIP() << "sample data not present: " << dir;
    EXPECT_EQ(DetectFormat(dir), SequenceFormat::kSevenScenes);
    auto src = OpenFrameSource(dir, test::PosesAsStored());
    const SequenceInfo& info = src->Info();
    EXPECT_EQ(info.raw_frame_count, 50u);
    EXPECT_EQ(src->Size(), 50u);
    EXPECT_EQ(info.depth_width, 640);
    EXPECT_EQ(info.depth_height, 480);
    EXPECT_EQ(info.color_width, 640);
    EXPECT_EQ(info.color_height, 480);
    EXPECT_EQ(info.depth_intrinsics.fx, 585.0);
    EXPECT_EQ(info.depth_intrinsics.fy, 585.0);
    EXPECT_EQ(info.depth_intrinsics.cx, 320.0);
    EXPECT_EQ(info.depth_intrinsics.cy, 240.0);

    const RgbdFrame f = src->Read(0);
    EXPECT_EQ(f.index, FrameIndex(150));
    Eigen::Matrix4d expected;
    expected << 7.0352107e-001, 3.1905547e-001, -6.3492483e-001, -9.1287065e-001,  //
        -3.7097296e-001, 9.2696339e-001, 5.4754097e-002, -3.4388667e-001,          //
        6.0605687e-001, 1.9703214e-001, 7.7053267e-001, 7.5986093e-001,            //
        0, 0, 0, 1;
    const Eigen::Matrix4d& got = f.T_camera_to_world.matrix();
    // The translation is delivered as stored; the rotation is re-orthonormalised (ToPose), and
    // the KinectFusion rotations in the files are orthonormal only to about 6e-5.
    EXPECT_LT((got.topRightCorner<3, 1>() - expected.topRightCorner<3, 1>()).cwiseAbs().maxCoeff(),
              1e-12);
    EXPECT_LT(test::MaxDiff(got, expected), 1e-4);
    EXPECT_LT(test::MaxDiff(got, ReadMatrix4(dir + "/frame-000150.pose.txt")), 1e-4);

    const Depth16Image png = ReadDepthImage16(dir + "/frame-000150.depth.png");
    int valid = 0, checked = 0;
    for (int v = 0; v < 480; v += 7) {
        for (int u = 0; u < 640; u += 5) {
            const std::uint16_t raw = png.at(u, v);
            const float want = (raw == 0 || raw == 65535) ? 0.0f : static_cast<float>(raw / 1000.0);
            EXPECT_FLOAT_EQ(f.depth_m.at(u, v), want);
            valid += want > 0.0f;
            ++checked;
        }
    }
    EXPECT_GT(valid, checked / 2);  // a real depth map is mostly valid
    EXPECT_EQ(src->Read(49).index, FrameIndex(199));
}

}  // namespace
}  // namespace sgf::io
