// All-or-nothing writing of a set of output files.
#include "engine/io/output_files.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/support/fixtures.h"

namespace sgf::io {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(OutputFilesTest, WritesEveryFileAndLeavesNoTemporaries) {
    test::TempDir dir;
    WriteFilesAtomic({{dir / "a.txt", TextBytes("alpha")}, {dir / "b.bin", {1, 2, 3}}});
    EXPECT_EQ(Slurp(dir / "a.txt"), "alpha");
    EXPECT_EQ(test::FileSize(dir / "b.bin"), 3u);
    int entries = 0;
    for (const auto& e : fs::directory_iterator(dir.path())) entries += e.is_regular_file();
    EXPECT_EQ(entries, 2);
}

TEST(OutputFilesTest, AFailingFileLeavesTheOldSetInPlace) {
    test::TempDir dir;
    WriteFilesAtomic({{dir / "a.txt", TextBytes("old")}});
    // The second file's folder does not exist: nothing of the new set may land.
    EXPECT_THROW(WriteFilesAtomic({{dir / "a.txt", TextBytes("new")},
                                   {dir / "missing/b.txt", TextBytes("new")}}),
                 OutputError);
    EXPECT_EQ(Slurp(dir / "a.txt"), "old");
    int entries = 0;
    for (const auto& e : fs::directory_iterator(dir.path())) entries += e.is_regular_file();
    EXPECT_EQ(entries, 1);
}

TEST(OutputFilesTest, PrepareOutputDirCreatesAndRefuses) {
    test::TempDir dir;
    PrepareOutputDir(dir / "x/y");
    EXPECT_TRUE(fs::is_directory(dir / "x/y"));
    std::ofstream(dir / "file") << "not a folder";
    EXPECT_THROW(PrepareOutputDir(dir / "file"), OutputError);
}

}  // namespace
}  // namespace sgf::io
