// Bad-input corpus, part 2: broken sequence-level files of every reader: intrinsics, TUM lists
// and associations, ScanNet .sens headers and frames, 3RScan _info.txt and PGM depth, empty and
// missing folders.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/bad_input/bad_input_util.h"
#include "tests/support/fixtures.h"

namespace sgf::test::bad_input {
namespace {

constexpr int kBadInput = 3;

std::string ReadText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// ---------------------------------------------------------------------------------------------
// Intrinsics
// ---------------------------------------------------------------------------------------------

TEST(BadSequenceFilesTest, IntrinsicsNotNumbers) {
    const fs::path dir = CaseDir("intrinsics-text");
    WriteSevenScenes((dir / "seq").string(), FixtureSpec{});
    WriteText((dir / "seq" / "camera-intrinsics.txt").string(), "fx fy cx cy\n");
    EXPECT_TRUE(FailsWith(RunArgs(dir / "seq", dir / "out"), kBadInput,
                          {"camera-intrinsics.txt", "'fx'"}, dir / "out"));
}

TEST(BadSequenceFilesTest, IntrinsicsTooFewNumbers) {
    const fs::path dir = CaseDir("intrinsics-few");
    WriteSevenScenes((dir / "seq").string(), FixtureSpec{});
    WriteText((dir / "seq" / "camera-intrinsics.txt").string(), "525 0 319.5\n0 525 239.5\n");
    EXPECT_TRUE(FailsWith(RunArgs(dir / "seq", dir / "out"), kBadInput,
                          {"camera-intrinsics.txt", "found 6 numbers"}, dir / "out"));
}

TEST(BadSequenceFilesTest, IntrinsicsWithZeroFocalLength) {
    const fs::path dir = CaseDir("intrinsics-zero-f");
    WriteSevenScenes((dir / "seq").string(), FixtureSpec{});
    WriteText((dir / "seq" / "camera-intrinsics.txt").string(), "0 0 31.5\n0 0 23.5\n0 0 1\n");
    EXPECT_TRUE(FailsWith(RunArgs(dir / "seq", dir / "out"), kBadInput,
                          {"camera-intrinsics.txt", "malformed intrinsics: focal lengths"},
                          dir / "out"));
}

TEST(BadSequenceFilesTest, ScanNetIntrinsicsMissing) {
    const fs::path dir = CaseDir("intrinsics-missing");
    WriteScanNetFolder((dir / "seq").string(), FixtureSpec{});
    fs::remove(dir / "seq" / "intrinsic" / "intrinsic_depth.txt");
    EXPECT_TRUE(FailsWith(RunArgs(dir / "seq", dir / "out"), kBadInput,
                          {"intrinsic_depth.txt", "cannot open: no such file"}, dir / "out"));
}

TEST(BadSequenceFilesTest, ScanNetIntrinsicsNan) {
    const fs::path dir = CaseDir("intrinsics-nan");
    WriteScanNetFolder((dir / "seq").string(), FixtureSpec{});
    WriteText((dir / "seq" / "intrinsic" / "intrinsic_depth.txt").string(),
              "nan 0 31.5 0\n0 62 23.5 0\n0 0 1 0\n0 0 0 1\n");
    EXPECT_TRUE(FailsWith(RunArgs(dir / "seq", dir / "out"), kBadInput,
                          {"intrinsic_depth.txt", "nan"}, dir / "out"));
}

// ---------------------------------------------------------------------------------------------
// TUM lists
// ---------------------------------------------------------------------------------------------

fs::path Tum(const fs::path& dir) {
    FixtureSpec spec;
    spec.depth_scale = 5000;
    WriteTum((dir / "seq").string(), spec);
    return dir / "seq";
}

TEST(BadSequenceFilesTest, TumAssociationsOffByASecond) {
    // rgb.txt from another recording: every image a second later than its depth frame.
    const fs::path dir = CaseDir("tum-associations");
    const fs::path seq = Tum(dir);
    std::istringstream in(ReadText(seq / "rgb.txt"));
    std::string out, line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') {
            out += line + "\n";
            continue;
        }
        std::istringstream s(line);
        double t = 0;
        std::string name;
        s >> t >> name;
        out += std::to_string(t + 1.0) + " " + name + "\n";
    }
    WriteText((seq / "rgb.txt").string(), out);
    EXPECT_TRUE(FailsWith(RunArgs(seq, dir / "out"), kBadInput,
                          {"no depth frame has an rgb image and a ground-truth pose within"},
                          dir / "out"));
}

TEST(BadSequenceFilesTest, TumListLineWithoutFileName) {
    const fs::path dir = CaseDir("tum-line");
    const fs::path seq = Tum(dir);
    WriteText((seq / "depth.txt").string(), ReadText(seq / "depth.txt") + "1305031453.5\n");
    EXPECT_TRUE(
        FailsWith(RunArgs(seq, dir / "out"), kBadInput, {"depth.txt", "line 8"}, dir / "out"));
}

TEST(BadSequenceFilesTest, TumGroundTruthNotNumbers) {
    const fs::path dir = CaseDir("tum-gt");
    const fs::path seq = Tum(dir);
    WriteText((seq / "groundtruth.txt").string(), "# ground truth\n1305031453.0 a b c d e f g\n");
    EXPECT_TRUE(
        FailsWith(RunArgs(seq, dir / "out"), kBadInput, {"groundtruth.txt", "'a'"}, dir / "out"));
}

TEST(BadSequenceFilesTest, TumDepthImageListedButMissing) {
    const fs::path dir = CaseDir("tum-missing-depth");
    const fs::path seq = Tum(dir);
    for (const auto& e : fs::directory_iterator(seq / "depth")) {
        fs::remove(e.path());
        break;
    }
    EXPECT_TRUE(FailsWith(RunArgs(seq, dir / "out"), kBadInput,
                          {"depth/", "cannot open: no such file"}, dir / "out"));
}

// ---------------------------------------------------------------------------------------------
// ScanNet .sens
// ---------------------------------------------------------------------------------------------

TEST(BadSequenceFilesTest, SensTruncatedHeader) {
    const fs::path dir = CaseDir("sens-header");
    const std::string sens = (dir / "scan.sens").string();
    WriteSens(sens, FixtureSpec{});
    TruncateFile(sens, 40);
    EXPECT_TRUE(FailsWith(RunArgs(sens, dir / "out"), kBadInput, {"scan.sens", "truncated .sens"},
                          dir / "out"));
}

TEST(BadSequenceFilesTest, SensTruncatedInAFrame) {
    const fs::path dir = CaseDir("sens-frame");
    const std::string sens = (dir / "scan.sens").string();
    const std::vector<std::size_t> offsets = WriteSens(sens, FixtureSpec{});
    TruncateFile(sens, offsets[2] + 100);
    EXPECT_TRUE(FailsWith(RunArgs(sens, dir / "out"), kBadInput,
                          {"scan.sens", "frame 2", "truncated .sens"}, dir / "out"));
}

TEST(BadSequenceFilesTest, SensOtherVersion) {
    const fs::path dir = CaseDir("sens-version");
    const std::string sens = (dir / "scan.sens").string();
    SensOptions options;
    options.version = 3;
    WriteSens(sens, FixtureSpec{}, options);
    EXPECT_TRUE(FailsWith(RunArgs(sens, dir / "out"), kBadInput, {"scan.sens", ".sens version"},
                          dir / "out"));
}

TEST(BadSequenceFilesTest, SensCorruptDepthData) {
    const fs::path dir = CaseDir("sens-zlib");
    const std::string sens = (dir / "scan.sens").string();
    const std::vector<std::size_t> offsets = WriteSens(sens, FixtureSpec{});
    // Frame 1: 64-byte pose, 4 x 8-byte timestamps and sizes, then the JPEG colour and the
    // zlib depth; flip bytes near the end of the frame (inside the depth stream).
    std::vector<std::uint8_t> bytes(FileSize(sens));
    std::ifstream(sens, std::ios::binary)
        .read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    for (std::size_t i = offsets[2] - 40; i < offsets[2] - 8; ++i) bytes[i] ^= 0xa5;
    WriteFileBytes(sens, bytes);
    EXPECT_TRUE(FailsWith(RunArgs(sens, dir / "out"), kBadInput, {"scan.sens", "frame 1", "depth"},
                          dir / "out"));
}

TEST(BadSequenceFilesTest, SensNonFinitePoseSkippedWhenAsked) {
    // ScanNet marks frames without tracking with -inf poses: skipped with --skip-bad-frames.
    const fs::path dir = CaseDir("sens-inf-pose");
    const std::string sens = (dir / "scan.sens").string();
    SensOptions options;
    for (int f = 0; f < 4; ++f) options.pose_override.push_back(FixturePose(f));
    options.pose_override[1].setConstant(-std::numeric_limits<double>::infinity());
    WriteSens(sens, FixtureSpec{}, options);
    EXPECT_TRUE(FailsWith(RunArgs(sens, dir / "out"), kBadInput,
                          {"scan.sens", "frame 1", "pose has non-finite values"}, dir / "out"));
    const testing::CliResult r =
        testing::RunSgfusion(RunArgs(sens, dir / "out", "--skip-bad-frames"));
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("3 frames, 1 skipped"), std::string::npos) << r.out;
}

// ---------------------------------------------------------------------------------------------
// 3RScan
// ---------------------------------------------------------------------------------------------

fs::path RScan(const fs::path& dir) {
    WriteRScan((dir / "scan").string(), FixtureSpec{});
    return dir / "scan";
}

TEST(BadSequenceFilesTest, RScanInfoLineWithoutEquals) {
    const fs::path dir = CaseDir("rscan-info-line");
    const fs::path scan = RScan(dir);
    const fs::path info = scan / "sequence" / "_info.txt";
    WriteText(info.string(), ReadText(info) + "garbage without an equals sign\n");
    EXPECT_TRUE(FailsWith(RunArgs(scan, dir / "out"), kBadInput,
                          {"_info.txt", "expected 'key = value'"}, dir / "out"));
}

TEST(BadSequenceFilesTest, RScanInfoMissingKey) {
    const fs::path dir = CaseDir("rscan-info-key");
    const fs::path scan = RScan(dir);
    const fs::path info = scan / "sequence" / "_info.txt";
    std::istringstream in(ReadText(info));
    std::string out, line;
    while (std::getline(in, line)) {
        if (line.rfind("m_depthWidth", 0) != 0) out += line + "\n";
    }
    WriteText(info.string(), out);
    EXPECT_TRUE(FailsWith(RunArgs(scan, dir / "out"), kBadInput, {"_info.txt", "m_depthWidth"},
                          dir / "out"));
}

TEST(BadSequenceFilesTest, RScanInfoNegativeFrameCount) {
    const fs::path dir = CaseDir("rscan-info-count");
    const fs::path scan = RScan(dir);
    const fs::path info = scan / "sequence" / "_info.txt";
    WriteText(info.string(), ReadText(info) + "m_frames.size = -4\n");
    EXPECT_TRUE(FailsWith(RunArgs(scan, dir / "out"), kBadInput, {"_info.txt", "m_frames.size"},
                          dir / "out"));
}

TEST(BadSequenceFilesTest, RScanCorruptPgm) {
    const fs::path dir = CaseDir("rscan-pgm");
    const fs::path scan = RScan(dir);
    const std::string pgm = (scan / "sequence" / "frame-000002.depth.pgm").string();
    TruncateFile(pgm, 30);
    EXPECT_TRUE(FailsWith(RunArgs(scan, dir / "out"), kBadInput,
                          {"frame-000002.depth.pgm", "frame 2", "truncated PGM"}, dir / "out"));
}

// ---------------------------------------------------------------------------------------------
// Layouts
// ---------------------------------------------------------------------------------------------

TEST(BadSequenceFilesTest, EmptyFolder) {
    const fs::path dir = CaseDir("empty");
    fs::create_directories(dir / "seq");
    EXPECT_TRUE(FailsWith(RunArgs(dir / "seq", dir / "out"), kBadInput,
                          {(dir / "seq").string(), "no known RGB-D sequence layout"}, dir / "out"));
}

TEST(BadSequenceFilesTest, EmptyFramesFolders) {
    // The ScanNet layout with its folders but not a single frame.
    const fs::path dir = CaseDir("empty-frames");
    WriteScanNetFolder((dir / "seq").string(), FixtureSpec{});
    for (const char* sub : {"color", "depth", "pose"}) {
        fs::remove_all(dir / "seq" / sub);
        fs::create_directories(dir / "seq" / sub);
    }
    EXPECT_TRUE(FailsWith(RunArgs(dir / "seq", dir / "out"), kBadInput, {(dir / "seq").string()},
                          dir / "out"));
}

TEST(BadSequenceFilesTest, MissingPath) {
    const fs::path dir = CaseDir("missing");
    EXPECT_TRUE(FailsWith(RunArgs(dir / "nothing-here", dir / "out"), kBadInput,
                          {"nothing-here", "does not exist"}, dir / "out"));
}

TEST(BadSequenceFilesTest, EmptySensFile) {
    const fs::path dir = CaseDir("sens-empty");
    WriteText((dir / "scan.sens").string(), "");
    EXPECT_TRUE(FailsWith(RunArgs(dir / "scan.sens", dir / "out"), kBadInput,
                          {"scan.sens", "truncated .sens"}, dir / "out"));
}

}  // namespace
}  // namespace sgf::test::bad_input
