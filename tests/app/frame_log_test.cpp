// `sgfusion run --frame-log FILE`: one CSV row per frame with times, map size and memory (the
// long-run check of docs/BENCHMARKS.md reads it).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/cli.h"
#include "tests/support/fixtures.h"

namespace {

namespace fs = std::filesystem;

std::vector<std::vector<std::string>> ReadCsv(const fs::path& path) {
    std::ifstream in(path);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::istringstream s(line);
        std::string cell;
        while (std::getline(s, cell, ',')) cells.push_back(cell);
        rows.push_back(cells);
    }
    return rows;
}

TEST(FrameLogTest, OneRowPerFrameWithGrowingMapAndMemory) {
    const fs::path dir = sgf::testing::FreshTempDir("frame-log", "run");
    sgf::test::FixtureSpec spec;
    spec.frames = 6;
    sgf::test::WriteSevenScenes((dir / "seq").string(), spec);
    const sgf::testing::CliResult r = sgf::testing::RunSgfusion(
        "run " + (dir / "seq").string() + " --out " + (dir / "out").string() +
        " --no-gnn --frame-log " + (dir / "frames.csv").string());
    ASSERT_EQ(r.status, 0) << r.out;
    const auto rows = ReadCsv(dir / "frames.csv");
    ASSERT_EQ(rows.size(), 7u);
    EXPECT_EQ(rows[0], (std::vector<std::string>{"frame", "frame_ms", "frame_cpu_ms", "surfels",
                                                 "stable_surfels", "segments", "graph_nodes",
                                                 "graph_edges", "rss_mb", "peak_rss_mb"}));
    for (std::size_t k = 1; k < rows.size(); ++k) {
        ASSERT_EQ(rows[k].size(), 10u);
        EXPECT_EQ(std::stoul(rows[k][0]), k);
        EXPECT_GT(std::stod(rows[k][1]), 0.0);
        EXPECT_GE(std::stod(rows[k][2]), 0.0);
        EXPECT_GT(std::stod(rows[k][8]), 10.0) << "resident memory in MiB";
        EXPECT_GE(std::stod(rows[k][9]), std::stod(rows[k][8]));
    }
    EXPECT_GT(std::stoul(rows.back()[3]), 0u) << "the map has surfels after 6 frames";
    EXPECT_GE(std::stoul(rows.back()[3]), std::stoul(rows[1][3]));
}

}  // namespace
