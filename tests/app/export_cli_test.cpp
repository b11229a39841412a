// End-to-end tests of `sgfusion export` and of the export set `sgfusion run` writes: the Khronos
// glTF-Validator on every glb variant, exit statuses, and the batch mode (skip on re-run,
// failures reported, shards a disjoint cover).
#include <unistd.h>

#include <tiny_gltf.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/cli.h"
#include "tests/support/result_fixture.h"
#include "tests/support/validators.h"

namespace {

namespace fs = std::filesystem;

using sgf::testing::CountLines;
using sgf::testing::RunSgfusion;
using Result = sgf::testing::CliResult;

const std::string& kSample = sgf::testing::kRealSample;

const std::vector<std::string> kExportSet = {
    "scene.glb",    "graph.dot",          "graph.svg",        "graph.png",
    "objects.json", "relationships.json", "predictions.json", "semantic.ply"};

fs::path TempDir(const std::string& name) { return sgf::testing::FreshTempDir("export", name); }

std::string ReadFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

tinygltf::Model LoadGlb(const fs::path& path) {
    const std::string bytes = ReadFile(path);
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    EXPECT_TRUE(loader.LoadBinaryFromMemory(&model, &err, &warn,
                                            reinterpret_cast<const unsigned char*>(bytes.data()),
                                            static_cast<unsigned int>(bytes.size())))
        << path << ": " << err;
    return model;
}

// The kitchen sample through `sgfusion run`, once for the suite.
class ExportCliTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        // ctest runs each test in a process of its own, several at once: one folder each.
        run_dir_ = new fs::path(TempDir("suite-" + std::to_string(::getpid())) / "run");
        run_ = new Result(
            RunSgfusion("run " + kSample + " --out " + run_dir_->string() + " --no-gnn"));
    }
    static void TearDownTestSuite() {
        std::error_code ec;
        fs::remove_all(run_dir_->parent_path(), ec);
        delete run_dir_;
        delete run_;
    }
    static fs::path* run_dir_;
    static Result* run_;
};
fs::path* ExportCliTest::run_dir_ = nullptr;
Result* ExportCliTest::run_ = nullptr;

TEST_F(ExportCliTest, RunWritesTheExportSet) {
    ASSERT_EQ(run_->status, 0) << run_->out;
    EXPECT_NE(run_->out.find("scene.glb"), std::string::npos) << run_->out;
    for (const std::string& name : kExportSet) {
        ASSERT_TRUE(fs::exists(*run_dir_ / name)) << name;
        EXPECT_GT(fs::file_size(*run_dir_ / name), 50u) << name;
    }
    // One instance node per graph segment, each named unknown_<id> (no predictions yet).
    const nlohmann::json graph = nlohmann::json::parse(ReadFile(*run_dir_ / "graph.json"));
    const tinygltf::Model m = LoadGlb(*run_dir_ / "scene.glb");
    std::set<std::string> names;
    for (const tinygltf::Node& n : m.nodes) names.insert(n.name);
    for (const auto& s : graph["segments"]) {
        EXPECT_TRUE(names.count("unknown_" + std::to_string(s["id"].get<int>()))) << s["id"];
        EXPECT_TRUE(names.count("segment_" + std::to_string(s["id"].get<int>()))) << s["id"];
    }
    EXPECT_EQ(m.scenes.at(0).extras.Get("frames").Get<int>(), 50);
    const std::string svg = ReadFile(*run_dir_ / "graph.svg");
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST_F(ExportCliTest, EveryGlbPassesTheKhronosValidator) {
    ASSERT_EQ(sgf::testing::ValidatorsMissing(), "");
    ASSERT_EQ(run_->status, 0) << run_->out;
    const fs::path dir = TempDir("validator");
    sgf::test::WriteResultFixture((dir / "predicted").string());
    sgf::test::WriteResultFixture((dir / "plain").string(), {.predictions = false});

    std::vector<std::string> glbs = {(*run_dir_ / "scene.glb").string()};
    const auto run = [&](const std::string& args) {
        const Result r = RunSgfusion("export " + args);
        EXPECT_EQ(r.status, 0) << args << ": " << r.out;
    };
    run(run_dir_->string() + " --glb " + (dir / "run-discs.glb").string() + " --surfels-as-discs");
    run((dir / "predicted").string() + " --out " + (dir / "predicted-set").string());
    run((dir / "predicted").string() + " --glb " + (dir / "predicted-discs.glb").string() +
        " --surfels-as-discs --disc-sides 8");
    run((dir / "plain").string() + " --glb " + (dir / "plain-points.glb").string());
    run((dir / "plain").string() + " --glb " + (dir / "plain-discs.glb").string() +
        " --surfels-as-discs");
    for (const char* name : {"run-discs.glb", "predicted-set/scene.glb", "predicted-discs.glb",
                             "plain-points.glb", "plain-discs.glb"}) {
        glbs.push_back((dir / name).string());
    }
    const sgf::testing::ValidatorResult v = sgf::testing::ValidateGltf(glbs);
    EXPECT_EQ(v.status, 0) << v.out;
    EXPECT_EQ(CountLines(v.out), static_cast<int>(glbs.size())) << v.out;  // no issues listed
    for (const std::string& glb : glbs) {
        EXPECT_NE(v.out.find(glb + ": 0 errors, 0 warnings"), std::string::npos) << v.out;
    }

    // The validator is not a rubber stamp: a glb cut short fails.
    const std::string bytes = ReadFile(dir / "predicted-discs.glb");
    std::ofstream(dir / "cut.glb", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    const sgf::testing::ValidatorResult cut =
        sgf::testing::ValidateGltf({(dir / "cut.glb").string()});
    EXPECT_EQ(cut.status, 1) << cut.out;
}

TEST_F(ExportCliTest, ExportOfTheFixtureNamesInstancesByClass) {
    const fs::path dir = TempDir("names");
    sgf::test::WriteResultFixture((dir / "result").string());
    const Result r = RunSgfusion("export " + (dir / "result").string());
    ASSERT_EQ(r.status, 0) << r.out;
    for (const std::string& name : kExportSet) EXPECT_TRUE(fs::exists(dir / "result" / name));
    const tinygltf::Model m = LoadGlb(dir / "result" / "scene.glb");
    std::vector<std::string> top;
    for (int c : m.nodes.at(m.scenes.at(0).nodes.at(0)).children) top.push_back(m.nodes[c].name);
    EXPECT_EQ(top, (std::vector<std::string>{"floor_1", "wall_2", "chair_3", "table_5",
                                             "unassigned_surfels", "camera_trajectory"}));
    const std::string dot = ReadFile(dir / "result" / "graph.dot");
    EXPECT_NE(dot.find("standing on 0.90"), std::string::npos);
    // The same folder exported again gives the same bytes, pictures included.
    const Result again =
        RunSgfusion("export " + (dir / "result").string() + " --out " + (dir / "again").string());
    ASSERT_EQ(again.status, 0) << again.out;
    for (const std::string& name : kExportSet) {
        EXPECT_EQ(ReadFile(dir / "again" / name), ReadFile(dir / "result" / name)) << name;
    }
    const Result capped = RunSgfusion("export " + (dir / "result").string() + " --out " +
                                      (dir / "capped").string() + " --graph-max-edges 1");
    ASSERT_EQ(capped.status, 0) << capped.out;
    EXPECT_NE(ReadFile(dir / "capped" / "graph.dot")
                  .find("the 1 most probable of 4 edges with predicates drawn"),
              std::string::npos);
}

TEST(ExportCliStatusTest, UsageBadInputAndOutputErrors) {
    const fs::path dir = TempDir("status");
    sgf::test::WriteResultFixture((dir / "result").string());
    std::ofstream(dir / "a-file") << "x";
    const std::vector<std::pair<std::string, int>> cases = {
        {"", 2},
        {(dir / "result").string() + " --list x.txt --out y", 2},
        {(dir / "result").string() + " --shard 0/2", 2},
        {"--list " + (dir / "list.txt").string(), 2},  // no --out
        {"--list x.txt --out y --shard 3/2", 2},
        {"--list x.txt --out y --shard one", 2},
        {"--list x.txt --out y --model m.pt --no-gnn", 2},
        {(dir / "result").string() + " --no-gnn", 2},
        {(dir / "missing").string(), 3},
        {"--list " + (dir / "missing.txt").string() + " --out " + (dir / "o").string(), 3},
        {(dir / "result").string() + " --out " + (dir / "a-file" / "sub").string(), 4},
        {(dir / "result").string() + " --glb " + (dir / "a-file" / "x.glb").string(), 4},
    };
    for (const auto& [args, status] : cases) {
        const Result r = RunSgfusion("export " + args);
        EXPECT_EQ(r.status, status) << args << ": " << r.out;
        EXPECT_EQ(CountLines(r.out), 1) << args << ": " << r.out;
        EXPECT_EQ(r.out.rfind("sgfusion: error: ", 0), 0u) << r.out;
    }
    const Result missing = RunSgfusion("export " + (dir / "missing").string());
    EXPECT_NE(missing.out.find("graph.json"), std::string::npos) << missing.out;
}

// ---------------------------------------------------------------------------------------------
// Batch
// ---------------------------------------------------------------------------------------------

struct CsvRow {
    std::string scan, status, error;
    int frames = 0;
};

std::vector<CsvRow> ReadSummary(const fs::path& path) {
    std::istringstream in(ReadFile(path));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "scan,status,frames,segments,instances,edges,time_s,path,error");
    std::vector<CsvRow> rows;
    while (std::getline(in, line)) {
        std::vector<std::string> f;
        std::string field;
        std::istringstream s(line);
        while (std::getline(s, field, ',')) f.push_back(field);
        EXPECT_GE(f.size(), 8u) << line;
        if (f.size() < 8) continue;
        rows.push_back({f[0], f[1], f.size() > 8 ? f[8] : "", std::stoi(f[2])});
    }
    return rows;
}

// Scans a and b are the kitchen sample (symlinks, distinct scan ids), `missing` does not exist.
TEST(ExportBatchTest, FailuresAreReportedAndFinishedScansSkippedOnRerun) {
    const fs::path dir = TempDir("batch");
    fs::create_symlink(kSample, dir / "a");
    fs::create_symlink(kSample, dir / "b");
    std::ofstream(dir / "scans.txt") << "# two good scans and a missing one\n"
                                     << (dir / "a").string() << "\n\n"
                                     << (dir / "missing").string() << "\n"
                                     << "  " << (dir / "b").string() << "  \n";
    const std::string args = "export --list " + (dir / "scans.txt").string() + " --out " +
                             (dir / "out").string() + " --jobs 2 --last 9 --no-gnn";
    const Result first = RunSgfusion(args);
    EXPECT_EQ(first.status, 3) << first.out;  // the missing scan's status
    EXPECT_NE(first.out.find("scan failed"), std::string::npos) << first.out;
    EXPECT_NE(first.out.find("1 of 3 scans failed"), std::string::npos) << first.out;
    for (const char* scan : {"a", "b"}) {
        EXPECT_TRUE(fs::exists(dir / "out" / scan / "export.done")) << scan;
        for (const std::string& name : kExportSet) {
            EXPECT_TRUE(fs::exists(dir / "out" / scan / name)) << scan << " " << name;
        }
    }
    EXPECT_FALSE(fs::exists(dir / "out" / "missing"));
    std::vector<CsvRow> rows = ReadSummary(dir / "out" / "summary.csv");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].scan, "a");
    EXPECT_EQ(rows[0].status, "done");
    EXPECT_EQ(rows[0].frames, 10);
    EXPECT_EQ(rows[1].status, "failed");
    EXPECT_NE(rows[1].error.find("does not exist"), std::string::npos);
    EXPECT_EQ(rows[2].status, "done");

    const auto glb_time = fs::last_write_time(dir / "out" / "a" / "scene.glb");
    const Result second = RunSgfusion(args);
    EXPECT_EQ(second.status, 3) << second.out;
    EXPECT_NE(second.out.find("2 finished earlier (skipped), 1 to run"), std::string::npos)
        << second.out;
    EXPECT_EQ(fs::last_write_time(dir / "out" / "a" / "scene.glb"), glb_time);
    rows = ReadSummary(dir / "out" / "summary.csv");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].status, "skipped");
    EXPECT_EQ(rows[0].frames, 10);  // from the marker
    EXPECT_EQ(rows[2].status, "skipped");

    // Without the bad line the batch succeeds.
    std::ofstream(dir / "good.txt") << (dir / "a").string() << "\n" << (dir / "b").string() << "\n";
    const Result good = RunSgfusion("export --list " + (dir / "good.txt").string() + " --out " +
                                    (dir / "out").string() + " --no-gnn");
    EXPECT_EQ(good.status, 0) << good.out;
}

// "m<k>"; appended, since `"m" + std::to_string(k)` trips GCC 12's -Wrestrict false positive.
std::string MissingScan(int k) {
    std::string name = "m";
    name += std::to_string(k);
    return name;
}

TEST(ExportBatchTest, ShardsAreADisjointRoundRobinCover) {
    const fs::path dir = TempDir("shards");
    std::ofstream list(dir / "scans.txt");
    for (int k = 0; k < 7; ++k) list << (dir / MissingScan(k)).string() << "\n";
    list.close();
    std::map<std::string, int> shard_of;
    for (int i = 0; i < 3; ++i) {
        const Result r =
            RunSgfusion("export --list " + (dir / "scans.txt").string() + " --out " +
                        (dir / "out").string() + " --no-gnn --shard " + std::to_string(i) + "/3");
        EXPECT_EQ(r.status, 3) << r.out;  // every listed path is missing: fast failures
        const fs::path csv = dir / "out" / ("summary-" + std::to_string(i) + "-of-3.csv");
        for (const CsvRow& row : ReadSummary(csv)) {
            EXPECT_EQ(shard_of.count(row.scan), 0u) << row.scan << " in two shards";
            shard_of[row.scan] = i;
        }
    }
    ASSERT_EQ(shard_of.size(), 7u);
    for (int k = 0; k < 7; ++k) EXPECT_EQ(shard_of[MissingScan(k)], k % 3) << k;
}

TEST(ExportBatchTest, RepeatedScanIdsAreRefused) {
    const fs::path dir = TempDir("dupes");
    std::ofstream(dir / "scans.txt") << "/x/scene0001/\n/y/scene0001\n";
    const Result r = RunSgfusion("export --list " + (dir / "scans.txt").string() + " --out " +
                                 (dir / "out").string() + " --no-gnn");
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_NE(r.out.find("line 2: scan id 'scene0001' repeats line 1"), std::string::npos) << r.out;
    // A missing model is one error before any scan runs.
    std::ofstream(dir / "one.txt") << sgf::testing::kRealSample << "\n";
    const Result model =
        RunSgfusion("export --list " + (dir / "one.txt").string() + " --out " +
                    (dir / "out2").string() + " --model " + (dir / "none.pt").string());
    EXPECT_EQ(model.status, 3) << model.out;
    EXPECT_EQ(CountLines(model.out), 1) << model.out;
    EXPECT_FALSE(fs::exists(dir / "out2" / "7scenes-redkitchen-50"));
}

}  // namespace
