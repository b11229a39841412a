#include "engine/io/image_io.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "tests/support/fixtures.h"
#include "tests/support/input_error_matchers.h"

namespace sgf::io {
namespace {
namespace fs = std::filesystem;
using test::TempDir;
using test::ThrowsInputError;

ColorImage Pattern(int w, int h) {
    ColorImage img(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            img.at(x, y) = {static_cast<std::uint8_t>(x * 10), static_cast<std::uint8_t>(y * 20),
                            static_cast<std::uint8_t>(200 - x - y)};
        }
    }
    return img;
}

bool HasTempFiles(const std::string& dir) {
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
    }
    return false;
}

TEST(ImageIoTest, ColorPngRoundTripKeepsRgbOrder) {
    TempDir tmp;
    const ColorImage img = Pattern(9, 7);
    WritePng(tmp / "c.png", img);
    const ColorImage back = ReadColorImage(tmp / "c.png");
    ASSERT_EQ(back.width(), 9);
    ASSERT_EQ(back.height(), 7);
    EXPECT_EQ(back.pixels(), img.pixels());
    EXPECT_EQ(back.at(3, 2), (Rgb8{30, 40, 195}));
    EXPECT_FALSE(HasTempFiles(tmp.path()));
}

TEST(ImageIoTest, ColorFromGrayBgraAnd16BitPng) {
    // Gray: r = g = b.
    ColorImage gray = DecodeColorImage(test::EncodeTestPng(5, 4, 1, 8), "gray.png");
    ASSERT_EQ(gray.width(), 5);
    const int v = test::TestPngValue(3, 2, 0);
    EXPECT_EQ(gray.at(3, 2), (Rgb8{std::uint8_t(v), std::uint8_t(v), std::uint8_t(v)}));
    // BGRA file channels 0..3: RGB = (c2, c1, c0), alpha dropped.
    ColorImage bgra = DecodeColorImage(test::EncodeTestPng(5, 4, 4, 8), "bgra.png");
    EXPECT_EQ(bgra.at(4, 1).r, test::TestPngValue(4, 1, 2));
    EXPECT_EQ(bgra.at(4, 1).g, test::TestPngValue(4, 1, 1));
    EXPECT_EQ(bgra.at(4, 1).b, test::TestPngValue(4, 1, 0));
    // 16-bit colour is scaled to 8 bits.
    ColorImage c16 = DecodeColorImage(test::EncodeTestPng(5, 4, 3, 16), "c16.png");
    EXPECT_EQ(c16.at(2, 3).r, test::TestPngValue(2, 3, 2));
    EXPECT_EQ(c16.at(2, 3).b, test::TestPngValue(2, 3, 0));
}

TEST(ImageIoTest, JpegFromMemoryBuffer) {
    ColorImage img(16, 16, Rgb8{200, 40, 90});
    const auto bytes = test::EncodeColor(img, ".jpg");
    const ColorImage back = DecodeColorImage(bytes, "mem.jpg");
    ASSERT_EQ(back.width(), 16);
    EXPECT_NEAR(back.at(8, 8).r, 200, 4);
    EXPECT_NEAR(back.at(8, 8).g, 40, 4);
    EXPECT_NEAR(back.at(8, 8).b, 90, 4);
}

TEST(ImageIoTest, Depth16PngRoundTrip) {
    TempDir tmp;
    Depth16Image d(6, 5);
    for (std::size_t i = 0; i < d.size(); ++i)
        d.data()[i] = static_cast<std::uint16_t>(i * 1000 + 7);
    d.at(5, 4) = 65535;
    WritePng16(tmp / "d.png", d);
    const Depth16Image back = ReadDepthImage16(tmp / "d.png");
    ASSERT_EQ(back.width(), 6);
    ASSERT_EQ(back.height(), 5);
    EXPECT_EQ(back.pixels(), d.pixels());
    EXPECT_EQ(back.at(1, 1), 7007);
}

TEST(ImageIoTest, DepthRejects8BitAndMultiChannel) {
    EXPECT_TRUE(
        ThrowsInputError([] { DecodeDepthImage16(test::EncodeTestPng(4, 4, 1, 8), "d8.png"); },
                         "d8.png", test::kNoFrame, "expected 16-bit depth, got 8-bit"));
    EXPECT_TRUE(
        ThrowsInputError([] { DecodeDepthImage16(test::EncodeTestPng(4, 4, 3, 16), "d3.png", 4); },
                         "d3.png", 4, "expected single-channel depth, got 3 channels"));
}

std::vector<std::uint8_t> Bytes(const std::string& s) { return {s.begin(), s.end()}; }

TEST(ImageIoTest, PgmBinaryIsBigEndian) {
    std::vector<std::uint8_t> b = Bytes("P5\n# a comment\n2 2\n65535\n");
    for (std::uint8_t x : {0x01, 0x02, 0xFF, 0x00, 0x00, 0x00, 0x12, 0x34}) b.push_back(x);
    const Depth16Image d = DecodeDepthImage16(b, "x.pgm");
    ASSERT_EQ(d.width(), 2);
    ASSERT_EQ(d.height(), 2);
    EXPECT_EQ(d.at(0, 0), 0x0102);
    EXPECT_EQ(d.at(1, 0), 0xFF00);
    EXPECT_EQ(d.at(0, 1), 0);
    EXPECT_EQ(d.at(1, 1), 0x1234);
}

TEST(ImageIoTest, PgmAsciiAndFileWriter) {
    const Depth16Image a = DecodeDepthImage16(Bytes("P2 3 1 65535 # c\n 5 1000\n65535\n"), "a.pgm");
    ASSERT_EQ(a.width(), 3);
    EXPECT_EQ(a.at(0, 0), 5);
    EXPECT_EQ(a.at(1, 0), 1000);
    EXPECT_EQ(a.at(2, 0), 65535);
    TempDir tmp;
    Depth16Image d(4, 3);
    for (std::size_t i = 0; i < d.size(); ++i)
        d.data()[i] = static_cast<std::uint16_t>(300 * i + 1);
    test::WritePgm16(tmp / "b.pgm", d, true);
    test::WritePgm16(tmp / "t.pgm", d, false);
    EXPECT_EQ(ReadDepthImage16(tmp / "b.pgm").pixels(), d.pixels());
    EXPECT_EQ(ReadDepthImage16(tmp / "t.pgm").pixels(), d.pixels());
}

TEST(ImageIoTest, PgmErrors) {
    std::vector<std::uint8_t> eight = Bytes("P5 2 1 255\n");
    eight.push_back(1);
    eight.push_back(2);
    EXPECT_TRUE(ThrowsInputError([&] { DecodeDepthImage16(eight, "e.pgm"); }, "e.pgm",
                                 test::kNoFrame, "expected 16-bit depth, got 8-bit"));
    std::vector<std::uint8_t> shortdata = Bytes("P5 2 2 65535\n");
    shortdata.insert(shortdata.end(), 5, 0);
    EXPECT_TRUE(ThrowsInputError([&] { DecodeDepthImage16(shortdata, "s.pgm", 3); }, "s.pgm", 3,
                                 "truncated PGM"));
    EXPECT_TRUE(ThrowsInputError([&] { DecodeDepthImage16(Bytes("P5 2"), "h.pgm"); }, "h.pgm",
                                 test::kNoFrame, "truncated PGM header"));
    EXPECT_TRUE(ThrowsInputError([&] { DecodeDepthImage16(Bytes("P2 2 1 65535\n4 x"), "t.pgm"); },
                                 "t.pgm", test::kNoFrame, "corrupt PGM"));
}

TEST(ImageIoTest, TruncatedAndCorruptPng) {
    TempDir tmp;
    WritePng(tmp / "c.png", Pattern(20, 20));
    const std::size_t full = test::FileSize(tmp / "c.png");
    test::TruncateFile(tmp / "c.png", full / 2);
    EXPECT_TRUE(ThrowsInputError([&] { ReadColorImage(tmp / "c.png", 7); }, "c.png", 7,
                                 "truncated or corrupt PNG"));

    Depth16Image d(20, 20, 1234);
    WritePng16(tmp / "d.png", d);
    test::TruncateFile(tmp / "d.png", test::FileSize(tmp / "d.png") - 20);
    EXPECT_TRUE(ThrowsInputError([&] { ReadDepthImage16(tmp / "d.png"); }, "d.png", test::kNoFrame,
                                 "truncated or corrupt PNG"));

    // Garbage in the image data with an intact end: libpng's CRC check fails.
    std::vector<std::uint8_t> bytes = EncodePng(Pattern(20, 20));
    for (std::size_t i = 40; i < 60; ++i) bytes[i] ^= 0x5A;
    EXPECT_TRUE(ThrowsInputError([&] { DecodeColorImage(bytes, "g.png"); }, "g.png", test::kNoFrame,
                                 "truncated or corrupt PNG"));
}

TEST(ImageIoTest, TruncatedJpeg) {
    TempDir tmp;
    test::WriteColor(tmp / "c.jpg", Pattern(24, 24));
    ASSERT_EQ(ReadColorImage(tmp / "c.jpg").width(), 24);
    test::TruncateFile(tmp / "c.jpg", test::FileSize(tmp / "c.jpg") - 30);
    EXPECT_TRUE(ThrowsInputError([&] { ReadColorImage(tmp / "c.jpg", 2); }, "c.jpg", 2,
                                 "truncated or corrupt JPEG"));
}

TEST(ImageIoTest, MissingEmptyAndNonImageFiles) {
    TempDir tmp;
    EXPECT_TRUE(ThrowsInputError([&] { ReadColorImage(tmp / "none.png", 1); }, "none.png", 1,
                                 "cannot open"));
    EXPECT_TRUE(ThrowsInputError([&] { ReadDepthImage16(tmp / "none.png"); }, "none.png",
                                 test::kNoFrame, "cannot open"));
    EXPECT_TRUE(ThrowsInputError([&] { ReadTextFile(tmp.path()); }, tmp.path(), test::kNoFrame,
                                 "cannot open"));
    test::WriteText(tmp / "empty.png", "");
    EXPECT_TRUE(ThrowsInputError([&] { ReadColorImage(tmp / "empty.png"); }, "empty.png",
                                 test::kNoFrame, "empty image file"));
    test::WriteText(tmp / "text.png", "hello world, not an image");
    EXPECT_TRUE(ThrowsInputError([&] { ReadColorImage(tmp / "text.png"); }, "text.png",
                                 test::kNoFrame, "not a PNG or JPEG image"));
    EXPECT_TRUE(ThrowsInputError([&] { ReadDepthImage16(tmp / "text.png"); }, "text.png",
                                 test::kNoFrame, "not a PNG or PGM depth image"));
}

TEST(ImageIoTest, WriteFileAtomicReplacesAndCleansUp) {
    TempDir tmp;
    WriteFileAtomic(tmp / "a.txt", std::string("first"));
    WriteFileAtomic(tmp / "a.txt", std::string("second"));
    EXPECT_EQ(ReadTextFile(tmp / "a.txt"), "second");
    EXPECT_FALSE(HasTempFiles(tmp.path()));
    EXPECT_EQ(fs::status(tmp / "a.txt").permissions() & fs::perms::owner_read,
              fs::perms::owner_read);
}

TEST(ImageIoTest, WriteFileAtomicFailures) {
    TempDir tmp;
    try {
        WriteFileAtomic(tmp / "no-such-dir/a.txt", std::string("x"));
        FAIL() << "no OutputError";
    } catch (const OutputError& e) {
        EXPECT_NE(std::string(e.what()).find("no-such-dir/a.txt: cannot write"), std::string::npos);
    }
    // The target is a non-empty folder: rename fails after the temp file was written.
    fs::create_directories(tmp / "target/inner");
    try {
        WritePng(tmp / "target", Pattern(3, 3));
        FAIL() << "no OutputError";
    } catch (const OutputError& e) {
        EXPECT_NE(std::string(e.what()).find("rename failed"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(HasTempFiles(tmp.path()));
}

TEST(ImageIoTest, DepthToMetres) {
    Depth16Image d(4, 1);
    d.at(0, 0) = 0;
    d.at(1, 0) = 1500;
    d.at(2, 0) = 65535;
    d.at(3, 0) = 2;
    const DepthImage m = DepthToMetres(d, 1000.0, 65535);
    EXPECT_EQ(m.at(0, 0), 0.0f);
    EXPECT_FLOAT_EQ(m.at(1, 0), 1.5f);
    EXPECT_EQ(m.at(2, 0), 0.0f);
    EXPECT_FLOAT_EQ(m.at(3, 0), 0.002f);
    EXPECT_FLOAT_EQ(DepthToMetres(d, 5000.0).at(2, 0), 13.107f);  // 65535 valid without the flag
}

TEST(ImageIoTest, RegisterColorIdentityAndScaled) {
    const CameraIntrinsics depth{8, 6, 10.0, 10.0, 3.5, 2.5};
    const ColorImage same = Pattern(8, 6);
    EXPECT_EQ(RegisterColorToDepth(same, depth, depth).pixels(), same.pixels());

    // Colour camera: twice the resolution; a linear ramp in u samples exactly at 2u + 0.5.
    const CameraIntrinsics color = depth.Resized(16, 12);
    ColorImage ramp(16, 12);
    for (int y = 0; y < 12; ++y) {
        for (int x = 0; x < 16; ++x) {
            ramp.at(x, y) = {static_cast<std::uint8_t>(x * 10), static_cast<std::uint8_t>(y * 10),
                             77};
        }
    }
    const ColorImage reg = RegisterColorToDepth(ramp, color, depth);
    ASSERT_EQ(reg.width(), 8);
    ASSERT_EQ(reg.height(), 6);
    for (int y = 0; y < 6; ++y) {
        for (int x = 0; x < 7; ++x) {
            EXPECT_NEAR(reg.at(x, y).r, (2 * x + 0.5) * 10, 1.0) << x << "," << y;
            EXPECT_NEAR(reg.at(x, y).g, (2 * y + 0.5) * 10, 1.0) << x << "," << y;
            EXPECT_EQ(reg.at(x, y).b, 77);
        }
    }
}

TEST(ImageIoTest, RegisterColorShiftedLeavesBlackBorder) {
    const CameraIntrinsics depth{8, 6, 10.0, 10.0, 3.5, 2.5};
    CameraIntrinsics color = depth;
    color.cx = depth.cx - 3.0;  // colour pixel u_c = u - 3: the left 3 columns see nothing
    const ColorImage img(8, 6, Rgb8{100, 150, 200});
    const ColorImage reg = RegisterColorToDepth(img, color, depth);
    EXPECT_EQ(reg.at(0, 3), (Rgb8{0, 0, 0}));
    EXPECT_EQ(reg.at(2, 3), (Rgb8{0, 0, 0}));
    EXPECT_EQ(reg.at(3, 3), (Rgb8{100, 150, 200}));
    EXPECT_EQ(reg.at(7, 5), (Rgb8{100, 150, 200}));
}

TEST(ImageIoTest, Rotate90Clockwise) {
    Image<int> img(3, 2);
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 3; ++x) img.at(x, y) = 10 * y + x;
    }
    const Image<int> r = Rotate90Clockwise(img);
    ASSERT_EQ(r.width(), 2);
    ASSERT_EQ(r.height(), 3);
    // Raw (u, v) -> (H - 1 - v, u): the top-left goes to the top-right.
    EXPECT_EQ(r.at(1, 0), 0);
    EXPECT_EQ(r.at(0, 0), 10);
    EXPECT_EQ(r.at(1, 2), 2);
    EXPECT_EQ(r.at(0, 2), 12);
}

}  // namespace
}  // namespace sgf::io
