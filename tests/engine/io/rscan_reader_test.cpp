#include "engine/io/rscan_reader.h"

#include <filesystem>
#include <random>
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

class RScanReaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        spec_.frames = 3;
        spec_.color_scale = 2;
        test::WriteRScan(dir_.path(), spec_);
    }
    SourceOptions Raw() const {
        SourceOptions o = test::PosesAsStored();
        o.rotate_3rscan = false;
        return o;
    }
    void EditInfo(const std::string& key, const std::string& value) {
        const std::string path = dir_ / "sequence/_info.txt";
        const std::string text = ReadTextFile(path);
        test::WriteText(
            path, std::regex_replace(text, std::regex(key + " = [^\n]*"), key + " = " + value));
    }
    test::TempDir dir_;
    test::FixtureSpec spec_;
};

TEST_F(RScanReaderTest, RawFramesAsStored) {
    auto src = OpenFrameSource(dir_.path(), Raw());
    const SequenceInfo& info = src->Info();
    EXPECT_EQ(info.format, SequenceFormat::kRScan);
    EXPECT_EQ(info.path, dir_.path());
    EXPECT_EQ(info.raw_frame_count, 3u);
    EXPECT_EQ(info.color_width, 128);
    EXPECT_EQ(info.color_height, 96);
    EXPECT_EQ(info.depth_width, 64);
    EXPECT_EQ(info.depth_height, 48);
    EXPECT_TRUE(info.depth_intrinsics == spec_.depth_intrinsics);
    EXPECT_TRUE(info.color_intrinsics == test::FixtureColorIntrinsics(spec_));
    EXPECT_EQ(info.depth_scale, 1000.0);
    for (int f = 0; f < 3; ++f) {
        const RgbdFrame fr = src->Read(static_cast<std::size_t>(f));
        EXPECT_TRUE(test::DepthMatches(fr.depth_m, test::FixtureDepthFn(f)));
        EXPECT_TRUE(test::ColorMatches(fr.color, test::FixtureColorFn(spec_, f), 6.0));
        EXPECT_LT(test::MaxDiff(fr.T_camera_to_world.matrix(), test::FixturePose(f)), 1e-12);
    }
}

TEST_F(RScanReaderTest, RotatedIntrinsicsAndImages) {
    auto src = OpenFrameSource(dir_.path());  // rotate_3rscan defaults to true
    ASSERT_TRUE(src->Options().rotate_3rscan);
    const CameraIntrinsics& k = src->Info().depth_intrinsics;
    EXPECT_EQ(k.width, 48);
    EXPECT_EQ(k.height, 64);
    EXPECT_EQ(k.fx, 62.0);
    EXPECT_EQ(k.fy, 60.0);
    EXPECT_EQ(k.cx, 48 - 1 - 23.5);
    EXPECT_EQ(k.cy, 31.5);
    // Stored sizes are reported as stored.
    EXPECT_EQ(src->Info().depth_width, 64);
    const RgbdFrame rot = src->Read(1);
    ASSERT_EQ(rot.depth_m.width(), 48);
    ASSERT_EQ(rot.depth_m.height(), 64);
    ASSERT_EQ(rot.color.width(), 48);
    EXPECT_TRUE(rot.intrinsics == k);
    auto raw_src = OpenFrameSource(dir_.path(), Raw());
    const RgbdFrame raw = raw_src->Read(1);
    for (int v = 0; v < 48; ++v) {
        for (int u = 0; u < 64; ++u) {
            ASSERT_EQ(rot.depth_m.at(48 - 1 - v, u), raw.depth_m.at(u, v));
            ASSERT_EQ(rot.color.at(48 - 1 - v, u), raw.color.at(u, v));
        }
    }
    // The top-left raw pixel is now at the top-right.
    EXPECT_FLOAT_EQ(rot.depth_m.at(47, 0), test::FixtureDepthMm(0, 0, 1) / 1000.0f);
}

// Raw sideways frames and upright ones see the same world, so they give the same gravity
// estimate: the raw camera's image "up" is its -x.
TEST_F(RScanReaderTest, RawAndUprightFramesGiveTheSameUp) {
    SourceOptions raw = Raw(), upright;
    raw.gravity = upright.gravity = GravityMode::kEstimate;
    const GravityEstimate a = OpenFrameSource(dir_.path(), raw)->Gravity().estimate;
    const GravityEstimate b = OpenFrameSource(dir_.path(), upright)->Gravity().estimate;
    EXPECT_EQ(a.frames, 3);
    EXPECT_EQ(a.from_surfaces, b.from_surfaces);
    EXPECT_LT((a.up_in_input - b.up_in_input).norm(), 1e-6)
        << a.up_in_input.transpose() << " vs " << b.up_in_input.transpose();
}

TEST_F(RScanReaderTest, RotationPreservesWorldPoints) {
    auto rot_src = OpenFrameSource(dir_.path(), test::PosesAsStored());
    auto raw_src = OpenFrameSource(dir_.path(), Raw());
    for (std::size_t i = 0; i < 3; ++i) {
        const RgbdFrame rot = rot_src->Read(i);
        const RgbdFrame raw = raw_src->Read(i);
        const int H = raw.depth_m.height();
        double max_err = 0.0;
        int checked = 0;
        for (int v = 0; v < H; ++v) {
            for (int u = 0; u < raw.depth_m.width(); ++u) {
                const double z = raw.depth_m.at(u, v);
                if (z <= 0.0) continue;
                const Eigen::Vector3d w_raw =
                    raw.T_camera_to_world * raw.intrinsics.Backproject(u, v, z);
                const int ur = H - 1 - v, vr = u;
                const double zr = rot.depth_m.at(ur, vr);
                const Eigen::Vector3d w_rot =
                    rot.T_camera_to_world * rot.intrinsics.Backproject(ur, vr, zr);
                max_err = std::max(max_err, (w_raw - w_rot).cwiseAbs().maxCoeff());
                ++checked;
            }
        }
        EXPECT_GT(checked, 3000);
        EXPECT_LT(max_err, 1e-6) << "frame " << i;
    }
}

TEST(RScanRotationTest, HelpersAreConsistentForRandomCameras) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
        const CameraIntrinsics k{
            224, 172, 150 + 50 * U(rng), 150 + 50 * U(rng), 100 + 20 * U(rng), 80 + 20 * U(rng)};
        const CameraIntrinsics kr = RotateIntrinsics90Clockwise(k);
        EXPECT_EQ(kr.width, 172);
        EXPECT_EQ(kr.height, 224);
        EXPECT_EQ(RotateIntrinsics90Clockwise(RotateIntrinsics90Clockwise(kr)).width, 172);
        Eigen::Matrix4d T = test::FixturePoseAt(10 * U(rng));
        const Eigen::Matrix4d Tr = RotatePose90Clockwise(T);
        EXPECT_FALSE(CheckRigid(Tr).has_value());
        const double u = 223 * U(rng), v = 171 * U(rng), z = 0.5 + 3 * U(rng);
        const Eigen::Vector4d p(k.Backproject(u, v, z).x(), k.Backproject(u, v, z).y(), z, 1.0);
        const Eigen::Vector3d pr = kr.Backproject(172 - 1 - v, u, z);
        const Eigen::Vector4d w = T * p;
        const Eigen::Vector4d wr = Tr * Eigen::Vector4d(pr.x(), pr.y(), pr.z(), 1.0);
        EXPECT_LT((w - wr).cwiseAbs().maxCoeff(), 1e-9);
        // Four rotations are the identity.
        EXPECT_LT(test::MaxDiff(RotatePose90Clockwise(RotatePose90Clockwise(
                                    RotatePose90Clockwise(RotatePose90Clockwise(T)))),
                                T),
                  1e-12);
    }
}

TEST_F(RScanReaderTest, RangeAndDepthLimitsOnRotatedFrames) {
    SourceOptions o;
    o.first = 1;
    o.last = 1;
    o.depth_max_m = 1.4f;
    auto src = OpenFrameSource(dir_.path(), o);
    ASSERT_EQ(src->Size(), 1u);
    const RgbdFrame fr = src->Read(0);
    EXPECT_EQ(fr.index, FrameIndex(1));
    EXPECT_TRUE(test::DepthMatches(fr.depth_m, [](int ur, int vr) {
        const int u = vr, v = 48 - 1 - ur;  // back to the stored pixel
        const double mm = test::FixtureDepthMm(u, v, 1);
        return mm > 1400.0 ? 0.0 : mm;
    }));
}

TEST_F(RScanReaderTest, OpensTheSequenceFolderItself) {
    auto src = OpenFrameSource(dir_ / "sequence");
    EXPECT_EQ(src->Info().format, SequenceFormat::kRScan);
    EXPECT_EQ(src->Size(), 3u);
    EXPECT_NO_THROW(src->Read(2));
}

TEST_F(RScanReaderTest, InfoFileErrors) {
    EditInfo("m_depthWidth", "abc");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "_info.txt", kNoFrame,
                                 "non-numeric token 'abc'"));
    EditInfo("m_depthWidth", "-64");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "_info.txt", kNoFrame,
                                 "'m_depthWidth' must be a positive integer"));
    EditInfo("m_depthWidth", "64");
    EditInfo("m_calibrationDepthIntrinsic", "60 0 31.5 0 0 -62 23.5 0 0 0 1 0 0 0 0 1");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "_info.txt", kNoFrame,
                                 "m_calibrationDepthIntrinsic: malformed intrinsics"));
    EditInfo("m_calibrationDepthIntrinsic", "60 0 31.5 0 0 62 23.5");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "_info.txt", kNoFrame,
                                 "must have 16 numbers (4x4) or 9 (3x3), found 7"));
    test::WriteText(dir_ / "sequence/_info.txt", "m_colorWidth = 128\n");
    EXPECT_TRUE(ThrowsInputError([&] { OpenFrameSource(dir_.path()); }, "_info.txt", kNoFrame,
                                 "missing key 'm_colorHeight'"));
}

TEST_F(RScanReaderTest, FrameErrors) {
    EditInfo("m_frames.size", "4");  // one more than written
    fs::remove(dir_ / "sequence/frame-000001.pose.txt");
    test::WriteText(dir_ / "sequence/frame-000002.depth.pgm",
                    "P5 64 48 255\n" + std::string(64 * 48, 'x'));
    auto src = OpenFrameSource(dir_.path());
    EXPECT_EQ(src->Size(), 4u);
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(1); }, "frame-000001.pose.txt", 1, "cannot open"));
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(2); }, "frame-000002.depth.pgm", 2,
                                 "expected 16-bit depth, got 8-bit"));
    EXPECT_TRUE(
        ThrowsInputError([&] { src->Read(3); }, "frame-000003.depth.pgm", 3, "cannot open"));
    Eigen::Matrix4d mirror = test::FixturePose(0);
    mirror.col(0) *= -1.0;
    test::WriteMatrixFile(dir_ / "sequence/frame-000000.pose.txt", mirror);
    EXPECT_TRUE(ThrowsInputError([&] { src->Read(0); }, "frame-000000.pose.txt", 0, "reflection"));
}

}  // namespace
}  // namespace sgf::io
