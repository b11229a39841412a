#include "engine/io/text_parse.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/support/fixtures.h"
#include "tests/support/input_error_matchers.h"

namespace sgf::io {
namespace {
using test::kNoFrame;
using test::TempDir;
using test::ThrowsInputError;

TEST(TextParseTest, ParsesNumbersInAnyNotation) {
    const auto v = ParseNumbers(" 7.0352107e-001\t-3.4e+000\n 12 -0 1e-320 ", "f.txt");
    ASSERT_EQ(v.size(), 5u);
    EXPECT_DOUBLE_EQ(v[0], 0.70352107);
    EXPECT_DOUBLE_EQ(v[1], -3.4);
    EXPECT_DOUBLE_EQ(v[2], 12.0);
    EXPECT_EQ(v[3], 0.0);
    EXPECT_GT(v[4], 0.0);
    EXPECT_TRUE(ParseNumbers("  \n", "f.txt").empty());
}

TEST(TextParseTest, RejectsNonNumericTokens) {
    EXPECT_TRUE(ThrowsInputError([] { ParseNumbers("1 2 abc 4", "pose.txt"); }, "pose.txt",
                                 kNoFrame, "non-numeric token 'abc' at number 3"));
    EXPECT_TRUE(ThrowsInputError([] { ParseNumbers("1 2,5", "p.txt", 8); }, "p.txt", 8,
                                 "non-numeric token '2,5' at number 2"));
}

TEST(TextParseTest, NonFiniteRejectedOrAllowed) {
    EXPECT_TRUE(ThrowsInputError([] { ParseNumbers("1 nan 3", "k.txt"); }, "k.txt", kNoFrame,
                                 "non-finite value 'nan' at number 2"));
    EXPECT_TRUE(ThrowsInputError([] { ParseNumbers("-inf", "k.txt"); }, "k.txt", kNoFrame,
                                 "non-finite value '-inf'"));
    EXPECT_TRUE(
        ThrowsInputError([] { ParseNumbers("1e999", "k.txt"); }, "k.txt", kNoFrame, "non-finite"));
    const auto v = ParseNumbers("-inf nan 2", "pose.txt", 3, NonFinite::kAllow);
    ASSERT_EQ(v.size(), 3u);
    EXPECT_TRUE(std::isinf(v[0]) && v[0] < 0);
    EXPECT_TRUE(std::isnan(v[1]));
}

TEST(TextParseTest, ExactCountErrors) {
    EXPECT_TRUE(ThrowsInputError([] { ParseNumbersExactly("1 2 3", 4, "a.txt", 5); }, "a.txt", 5,
                                 "too few numbers: expected 4, found 3"));
    EXPECT_TRUE(ThrowsInputError([] { ParseNumbersExactly("1 2 3", 2, "a.txt"); }, "a.txt",
                                 kNoFrame, "too many numbers: expected 2, found 3"));
    EXPECT_EQ(ParseNumbersExactly("4 5", 2, "a.txt")[1], 5.0);
}

TEST(TextParseTest, ReadMatrixFiles) {
    TempDir tmp;
    test::WriteText(tmp / "pose.txt", "1 0 0 0.5\n0 1 0 -1\n0 0 1 2\n0 0 0 1\n");
    const Eigen::Matrix4d T = ReadMatrix4(tmp / "pose.txt");
    EXPECT_EQ(T(0, 3), 0.5);
    EXPECT_EQ(T(1, 3), -1.0);
    EXPECT_EQ(T(2, 3), 2.0);
    EXPECT_EQ(T(3, 3), 1.0);
    test::WriteText(
        tmp / "bad.txt",
        "-inf -inf -inf -inf\n-inf -inf -inf -inf\n-inf -inf -inf -inf\n-inf -inf -inf -inf\n");
    EXPECT_TRUE(
        std::isinf(ReadMatrix4(tmp / "bad.txt")(2, 1)));  // poses accept -inf (lost tracking)
    test::WriteText(tmp / "short.txt", "1 0 0 0\n0 1 0 0\n");
    EXPECT_TRUE(ThrowsInputError([&] { ReadMatrix4(tmp / "short.txt", 12); }, "short.txt", 12,
                                 "too few numbers: expected 16, found 8"));
    EXPECT_TRUE(ThrowsInputError([&] { ReadMatrix4(tmp / "missing.txt", 3); }, "missing.txt", 3,
                                 "cannot open"));

    test::WriteText(tmp / "k3.txt", "585 0 320\n0 586 240\n0 0 1\n");
    const Eigen::Matrix3d K3 = ReadMatrix3(tmp / "k3.txt");
    EXPECT_EQ(K3(1, 1), 586.0);
    EXPECT_EQ(K3(0, 2), 320.0);
    test::WriteText(tmp / "k4.txt", "577.5 0 319.5 0\n0 578.5 239.5 0\n0 0 1 0\n0 0 0 1\n");
    const Eigen::Matrix3d K4 = ReadCameraMatrix(tmp / "k4.txt");
    EXPECT_EQ(K4(0, 0), 577.5);
    EXPECT_EQ(K4(1, 2), 239.5);
    EXPECT_EQ(ReadCameraMatrix(tmp / "k3.txt")(0, 0), 585.0);
    test::WriteText(tmp / "k5.txt", "1 2 3 4 5");
    EXPECT_TRUE(ThrowsInputError([&] { ReadCameraMatrix(tmp / "k5.txt"); }, "k5.txt", kNoFrame,
                                 "expected a 3x3 or 4x4 camera matrix (9 or 16 numbers), found 5"));
    test::WriteText(tmp / "knan.txt", "nan 0 320 0 585 240 0 0 1");
    EXPECT_TRUE(ThrowsInputError([&] { ReadCameraMatrix(tmp / "knan.txt"); }, "knan.txt", kNoFrame,
                                 "non-finite value 'nan'"));
}

TEST(TextParseTest, IntrinsicsFromKValidates) {
    Eigen::Matrix3d K;
    K << 585, 0, 320, 0, 580, 240, 0, 0, 1;
    const CameraIntrinsics c = IntrinsicsFromK(K, 640, 480, "k.txt");
    EXPECT_EQ(c.width, 640);
    EXPECT_EQ(c.fx, 585.0);
    EXPECT_EQ(c.fy, 580.0);
    EXPECT_EQ(c.cy, 240.0);
    K(0, 0) = -585;
    EXPECT_TRUE(ThrowsInputError([&] { IntrinsicsFromK(K, 640, 480, "cam/k.txt"); }, "cam/k.txt",
                                 kNoFrame,
                                 "focal lengths must be finite and positive, got fx=-585"));
    K(0, 0) = 585;
    K(1, 1) = 0;
    EXPECT_TRUE(ThrowsInputError([&] { IntrinsicsFromK(K, 640, 480, "k.txt"); }, "k.txt", kNoFrame,
                                 "malformed intrinsics"));
    K(1, 1) = 580;
    EXPECT_TRUE(ThrowsInputError([&] { IntrinsicsFromK(K, 0, 480, "k.txt"); }, "k.txt", kNoFrame,
                                 "image size 0x480"));
}

TEST(TextParseTest, KeyValues) {
    const auto kv = ParseKeyValues(
        "# c\nm_colorWidth = 960\n\n  m_sensorName =Structure Sensor  \nempty =\n", "_info.txt");
    EXPECT_EQ(kv.at("m_colorWidth"), "960");
    EXPECT_EQ(kv.at("m_sensorName"), "Structure Sensor");
    EXPECT_EQ(kv.at("empty"), "");
    EXPECT_EQ(kv.size(), 3u);
    EXPECT_TRUE(ThrowsInputError([] { ParseKeyValues("a = 1\nbroken line\n", "_info.txt"); },
                                 "_info.txt", kNoFrame, "line 2: expected 'key = value'"));
    EXPECT_EQ(Trim("  a b \t\n"), "a b");
}

}  // namespace
}  // namespace sgf::io
