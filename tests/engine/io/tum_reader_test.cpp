#include "engine/io/tum_reader.h"

#include <cstdio>
#include <filesystem>
#include <regex>

#include <gtest/gtest.h>

#include "engine/io/frame_source.h"
#include "engine/io/image_io.h"
#include "tests/support/fixtures.h"
#include "tests/support/frame_checks.h"
#include "tests/support/input_error_matchers.h"

namespace sgf::io {
namespace {
namespace fs = std::filesystem;
using test::kNoFrame;
using test::ThrowsInputError;

class TumReaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        spec_.frames = 4;
        spec_.depth_scale = 5000.0;
        dir_ = tmp_ / "rgbd_dataset_fixture";
        test::WriteTum(dir_, spec_);
    }
    // Removes the lines of `file` that contain `needle`.
    void DropLines(const std::string& file, const std::string& needle) {
        const std::string path = dir_ + "/" + file;
        std::string text = ReadTextFile(path), out;
        std::size_t pos = 0;
        while (pos < text.size()) {
            const std::size_t end = text.find('\n', pos);
            const std::string line = text.substr(pos, end - pos);
            if (line.find(needle) == std::string::npos) out += line + "\n";
            pos = end == std::string::npos ? text.size() : end + 1;
        }
        test::WriteText(path, out);
    }
    std::string Stamp(int f) const {
        char s[64];
        std::snprintf(s, sizeof(s), "%.6f", test::TumDepthTime(f));
        return s;
    }
    test::TempDir tmp_;
    std::string dir_;
    test::FixtureSpec spec_;
};

TEST_F(TumReaderTest, DescribesSequence) {
    EXPECT_EQ(DetectFormat(dir_), SequenceFormat::kTum);
    auto src = OpenFrameSource(dir_);
    const SequenceInfo& info = src->Info();
    EXPECT_EQ(info.format, SequenceFormat::kTum);
    EXPECT_EQ(info.raw_frame_count, 4u);
    EXPECT_EQ(info.depth_width, 64);
    EXPECT_EQ(info.color_height, 48);
    EXPECT_EQ(info.depth_scale, 5000.0);
    // No calibration file, no freiburgN in the name: the TUM default.
    EXPECT_EQ(info.depth_intrinsics.fx, 525.0);
    EXPECT_EQ(info.depth_intrinsics.fy, 525.0);
    EXPECT_EQ(info.depth_intrinsics.cx, 319.5);
    EXPECT_EQ(info.depth_intrinsics.cy, 239.5);
    EXPECT_TRUE(info.color_intrinsics == info.depth_intrinsics);
}

TEST_F(TumReaderTest, DepthColourTimestampsAndInterpolatedPoses) {
    auto src = OpenFrameSource(dir_, test::PosesAsStored());
    for (int f = 0; f < 4; ++f) {
        const RgbdFrame fr = src->Read(static_cast<std::size_t>(f));
        EXPECT_EQ(fr.index, FrameIndex(f));
        EXPECT_NEAR(fr.timestamp_s, test::TumDepthTime(f), 1e-6);
        EXPECT_TRUE(test::DepthMatches(fr.depth_m, test::FixtureDepthFn(f)));
        EXPECT_TRUE(test::ColorMatches(fr.color, test::FixtureColorFn(spec_, f), 0.51));
        // Depth times fall between ground-truth samples (3 ms offset): interpolated.
        const Eigen::Matrix4d want = test::FixturePoseAt(test::TumFrameTime(fr.timestamp_s));
        EXPECT_LT(test::MaxDiff(fr.T_camera_to_world.matrix(), want), 1e-8) << f;
        EXPECT_LT(test::MaxDiff(fr.T_camera_to_world.matrix(), test::FixturePose(f)), 1e-4);
    }
    // 5000 units per metre: stored 5 * mm.
    EXPECT_FLOAT_EQ(src->Read(1).depth_m.at(2, 3), (1000 + 16 + 12 + 50) / 1000.0f);
}

TEST_F(TumReaderTest, StrideAndDepthMax) {
    SourceOptions o;
    o.stride = 3;
    o.depth_max_m = 1.2f;
    auto src = OpenFrameSource(dir_, o);
    ASSERT_EQ(src->Size(), 2u);  // raw 0 and 3
    const RgbdFrame fr = src->Read(1);
    EXPECT_EQ(fr.index, FrameIndex(3));
    EXPECT_NEAR(fr.timestamp_s, test::TumDepthTime(3), 1e-6);
    EXPECT_TRUE(test::DepthMatches(fr.depth_m, [](int u, int v) {
        const double mm = test::FixtureDepthMm(u, v, 3);
        return mm > 1200.0 ? 0.0 : mm;
    }));
}

TEST_F(TumReaderTest, IntrinsicsFromFolderNameOrFile) {
    const std::string fr1 = tmp_ / "rgbd_dataset_freiburg1_xyz";
    const std::string fr2 = tmp_ / "rgbd_dataset_freiburg2_desk";
    const std::string fr3 = tmp_ / "rgbd_dataset_freiburg3_office";
    for (const auto& d : {fr1, fr2, fr3}) test::WriteTum(d, spec_);
    EXPECT_EQ(OpenFrameSource(fr1)->Info().depth_intrinsics.fx, 517.3);
    EXPECT_EQ(OpenFrameSource(fr1)->Info().depth_intrinsics.cy, 255.3);
    EXPECT_EQ(OpenFrameSource(fr2)->Info().depth_intrinsics.fy, 521.0);
    EXPECT_EQ(OpenFrameSource(fr3)->Info().depth_intrinsics.cx, 320.1);
    test::WriteMatrixFile(fr1 + "/camera-intrinsics.txt", spec_.depth_intrinsics.K());
    EXPECT_TRUE(OpenFrameSource(fr1)->Info().depth_intrinsics == spec_.depth_intrinsics);
    test::WriteText(fr2 + "/intrinsics.txt", "50 0 30 0 0 51 20 0 0 0 1 0 0 0 0 1");
    EXPECT_EQ(OpenFrameSource(fr2)->Info().depth_intrinsics.fy, 51.0);
    test::WriteText(fr3 + "/intrinsics.txt", "50 0 30\n0 inf 20\n0 0 1\n");
    EXPECT_TRUE(
        ThrowsInputError([&] { OpenFrameSource(fr3); }, "intrinsics.txt", kNoFrame, "non-finite"));
}

TEST_F(TumReaderTest, UnassociatedDepthFramesAreDropped) {
    char rgb_stamp[64];
    std::snprintf(rgb_stamp, sizeof(rgb_stamp), "%.6f", test::TumDepthTime(2) + 0.004);
    DropLines("rgb.txt", rgb_stamp);  // the rgb image of frame 2
    testing::internal::CaptureStderr();
    auto src = OpenFrameSource(dir_);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("dropped 1 of 4 depth frames"), std::string::npos) << err;
    ASSERT_EQ(src->Size(), 3u);
    EXPECT_NEAR(src->Read(1).timestamp_s, test::TumDepthTime(1), 1e-6);
    EXPECT_NEAR(src->Read(2).timestamp_s, test::TumDepthTime(3), 1e-6);
    EXPECT_EQ(src->Read(2).index, FrameIndex(2));  // raw index among associated frames
}

TEST_F(TumReaderTest, ToleranceControlsAssociation) {
    SourceOptions tight;
    tight.tum_max_dt_s = 0.002;  // rgb is 4 ms after depth
    EXPECT_TRUE(
        ThrowsInputError([&] { OpenFrameSource(dir_, tight); }, "rgbd_dataset_fixture", kNoFrame,
                         "no depth frame has an rgb image and a ground-truth pose within 0.002 s"));
    tight.tum_max_dt_s = 0.005;
    EXPECT_EQ(OpenFrameSource(dir_, tight)->Size(), 4u);
}

TEST_F(TumReaderTest, ShiftedListsHaveNoAssociation) {
    // Ground truth from another recording (one hour later).
    std::string gt = ReadTextFile(dir_ + "/groundtruth.txt");
    gt = std::regex_replace(gt, std::regex("\n13050"), "\n13060");
    test::WriteText(dir_ + "/groundtruth.txt", gt);
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_); }, "rgbd_dataset_fixture", kNoFrame,
                                 "(4 depth, 4 rgb,"));
}

TEST_F(TumReaderTest, MalformedLists) {
    test::WriteText(dir_ + "/rgb.txt", "# header\n1305031102.0 rgb/a.png\nbroken\n");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_); }, "rgb.txt", kNoFrame,
                                 "line 3: expected 'timestamp filename'"));
    test::WriteText(dir_ + "/rgb.txt", "12x.5 rgb/a.png\n");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_); }, "rgb.txt", kNoFrame,
                                 "line 1: bad timestamp '12x.5'"));
    test::WriteTum(dir_, spec_);
    test::WriteText(dir_ + "/groundtruth.txt", "# c\n1305031102.0 1 2 3 0 0 0\n");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_); }, "groundtruth.txt", kNoFrame,
                                 "line 2: too few numbers: expected 8, found 7"));
    fs::remove(dir_ + "/groundtruth.txt");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_); }, "groundtruth.txt", kNoFrame,
                                 "cannot open"));
}

TEST_F(TumReaderTest, BadQuaternionAndMissingImage) {
    // Zero quaternions everywhere: each frame's pose is not a rotation.
    std::string gt = ReadTextFile(dir_ + "/groundtruth.txt");
    gt = std::regex_replace(gt, std::regex("^(\\S+ \\S+ \\S+ \\S+) .*$", std::regex::multiline),
                            "$1 0 0 0 0");
    test::WriteText(dir_ + "/groundtruth.txt", gt);
    auto src = OpenFrameSource(dir_);
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(1); }, "groundtruth.txt", 1, "not orthonormal"));

    test::WriteTum(dir_, spec_);
    fs::remove(dir_ + "/depth/" + Stamp(3) + ".png");
    auto src2 = OpenFrameSource(dir_);
    EXPECT_TRUE(ThrowsInputError([&] { src2->Read(3); }, Stamp(3) + ".png", 3, "cannot open"));
}

}  // namespace
}  // namespace sgf::io
