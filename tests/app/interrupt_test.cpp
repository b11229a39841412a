// Ctrl-C (SIGINT) during `run` and `export`: the process ends soon (within a second is the aim;
// asserted with slack as "within 5 s", the measured time is printed), with exit status 130 and
// one `sgfusion: error: interrupted by SIGINT ...` line; complete outputs stay, no file is left
// half-written at a final path and no temporary file is left behind.
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/cli.h"
#include "tests/support/fixtures.h"
#include "tests/support/result_fixture.h"

namespace {

namespace fs = std::filesystem;

using sgf::testing::ProcessEnd;
using sgf::testing::SpawnSgfusion;
using sgf::testing::WaitForExit;

constexpr double kStopLimitS = 5.0;  // "ends" (the aim, and the usual figure, is < 1 s)

std::string ReadFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Waits up to 30 s for `ready`; false on timeout.
template <typename Ready>
bool WaitUntil(Ready ready) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!ready()) {
        if (std::chrono::steady_clock::now() > deadline) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
}

// Every file under `dir` (recursively), relative names.
std::vector<std::string> FilesUnder(const fs::path& dir) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
        if (e.is_regular_file()) names.push_back(fs::relative(e.path(), dir).string());
    }
    return names;
}

// Temporary files of the atomic writers (NAME.partial-PID, NAME.tmp-XXXXXX) under `dir`.
std::vector<std::string> Temporaries(const fs::path& dir) {
    std::vector<std::string> found;
    for (const std::string& name : FilesUnder(dir)) {
        if (name.find(".partial-") != std::string::npos ||
            name.find(".tmp-") != std::string::npos ||
            name.find(".sgf-probe-") != std::string::npos) {
            found.push_back(name);
        }
    }
    return found;
}

// Sends SIGINT to `pid` and waits for it; prints the time it took.
ProcessEnd Interrupt(pid_t pid, const std::string& what) {
    kill(pid, SIGINT);
    const ProcessEnd end = WaitForExit(pid, kStopLimitS);
    std::printf("[ measured ] %s: ended %.3f s after SIGINT\n", what.c_str(), end.seconds);
    return end;
}

void ExpectInterruptedLine(const fs::path& stderr_path, const std::string& where) {
    const std::string err = ReadFile(stderr_path);
    EXPECT_EQ(sgf::testing::CountLines(err), 1) << err;
    EXPECT_NE(err.find("sgfusion: error: interrupted by SIGINT"), std::string::npos) << err;
    EXPECT_NE(err.find(where), std::string::npos) << err;
}

TEST(InterruptTest, RunStopsBetweenFramesAndWritesNothing) {
    const fs::path dir = sgf::testing::FreshTempDir("interrupt", "run");
    const fs::path out = dir / "out";
    const pid_t pid =
        SpawnSgfusion({"run", sgf::testing::kRealSample, "--out", out.string(), "--no-gnn"},
                      (dir / "stderr.txt").string());
    ASSERT_GT(pid, 0);
    // The output folder is made after the handler is installed and before the first frame.
    ASSERT_TRUE(WaitUntil([&] { return fs::exists(out); }));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const ProcessEnd end = Interrupt(pid, "run");
    ASSERT_TRUE(end.exited) << "did not end within " << kStopLimitS << " s (signal " << end.signal
                            << ")";
    EXPECT_EQ(end.status, 130);
    ExpectInterruptedLine(dir / "stderr.txt", "frames of " + sgf::testing::kRealSample);
    // Nothing finished: no result file and no temporary.
    EXPECT_EQ(FilesUnder(out), std::vector<std::string>{});
}

TEST(InterruptTest, ExportMidWriteRemovesTheTemporaryAndKeepsTheOldSet) {
    const fs::path dir = sgf::testing::FreshTempDir("interrupt", "export");
    const fs::path result = dir / "result";
    sgf::test::WriteResultFixture(result.string());
    ASSERT_EQ(sgf::testing::RunSgfusion("export " + result.string()).status, 0);
    const std::string glb_before = ReadFile(result / "scene.glb");

    // Every write pauses half-way for 4 s: the signal lands while a file is half-written.
    sgf::test::WriteResultFixture(result.string(), {.predictions = false});
    const pid_t pid = SpawnSgfusion({"export", result.string()}, (dir / "stderr.txt").string(),
                                    {"SGF_TEST_WRITE_PAUSE_MS=4000"});
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(WaitUntil([&] { return !Temporaries(result).empty(); }));
    const ProcessEnd end = Interrupt(pid, "export mid-write");
    ASSERT_TRUE(end.exited) << "did not end within " << kStopLimitS << " s";
    EXPECT_EQ(end.status, 130);
    EXPECT_LT(end.seconds, 4.0) << "the writer slept through the signal";
    ExpectInterruptedLine(dir / "stderr.txt", "writing");
    EXPECT_EQ(Temporaries(result), std::vector<std::string>{});
    EXPECT_EQ(ReadFile(result / "scene.glb"), glb_before) << "a final file changed";
}

TEST(InterruptTest, BatchKeepsFinishedScansAndLeavesNoPartialOnes) {
    const fs::path dir = sgf::testing::FreshTempDir("interrupt", "batch");
    // A tiny scan that finishes at once, then two long ones (the real sample, twice).
    sgf::test::FixtureSpec spec;
    spec.frames = 3;
    sgf::test::WriteScanNetFolder((dir / "tiny").string(), spec);
    fs::create_directory_symlink(sgf::testing::kRealSample, dir / "long_a");
    fs::create_directory_symlink(sgf::testing::kRealSample, dir / "long_b");
    sgf::test::WriteText((dir / "scans.txt").string(), (dir / "tiny").string() + "\n" +
                                                           (dir / "long_a").string() + "\n" +
                                                           (dir / "long_b").string() + "\n");
    const fs::path out = dir / "out";
    const pid_t pid = SpawnSgfusion({"export", "--list", (dir / "scans.txt").string(), "--out",
                                     out.string(), "--jobs", "2", "--no-gnn"},
                                    (dir / "stderr.txt").string());
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(WaitUntil([&] { return fs::exists(out / "tiny" / "export.done"); }));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const ProcessEnd end = Interrupt(pid, "export --list --jobs 2");
    ASSERT_TRUE(end.exited) << "did not end within " << kStopLimitS << " s";
    EXPECT_EQ(end.status, 130);
    ExpectInterruptedLine(dir / "stderr.txt", "after 1 of 3 scans had finished");
    EXPECT_EQ(Temporaries(out), std::vector<std::string>{});
    EXPECT_TRUE(fs::exists(out / "tiny" / "scene.glb"));
    for (const char* scan : {"long_a", "long_b"}) {
        EXPECT_FALSE(fs::exists(out / scan / "graph.json")) << scan;
        EXPECT_FALSE(fs::exists(out / scan / "export.done")) << scan;
    }
    EXPECT_FALSE(fs::exists(out / "summary.csv")) << "a summary of an unfinished batch";

    // The batch resumes: the finished scan is skipped, the others run.
    const sgf::testing::CliResult again =
        sgf::testing::RunSgfusion("export --list " + (dir / "scans.txt").string() + " --out " +
                                  out.string() + " --jobs 2 --no-gnn --last 2");
    ASSERT_EQ(again.status, 0) << again.out;
    EXPECT_NE(again.out.find("1 finished earlier (skipped)"), std::string::npos) << again.out;
}

}  // namespace
