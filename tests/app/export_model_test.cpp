// Export of real predictions: a tiny model trained for a few steps (its quality is irrelevant,
// its output format is the point) predicts on the kitchen sample through `sgfusion run` and the
// batch; graph.json must match the schema and every glb must pass the Khronos validator.
#include <unistd.h>

#include <tiny_gltf.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/cli.h"
#include "tests/support/validators.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sgf::testing::RunSgfusion;
using Result = sgf::testing::CliResult;

std::string ReadFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class ExportModelTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        // ctest runs each test in a process of its own, several at once: one folder each.
        dir_ = new fs::path(
            sgf::testing::FreshTempDir("export-model", "suite-" + std::to_string(::getpid())));
        const Result synth = RunSgfusion("synth --out " + (*dir_ / "data").string() +
                                         " --scenes 1 --seed 3 --frames 60");
        std::ofstream(*dir_ / "tiny.json")
            << R"({"network": {"name": "tiny", "points": 64, "node_dim": 32, "edge_dim": 32,
                  "hidden_dim": 32, "heads": 2}, "max_nodes": 24})";
        const Result train = RunSgfusion("train --data " + (*dir_ / "data").string() + " --out " +
                                         (*dir_ / "tiny").string() + " --config " +
                                         (*dir_ / "tiny.json").string() + " --max-steps 5");
        setup_ =
            new std::string(synth.status == 0 && train.status == 0 ? "" : synth.out + train.out);
    }
    static void TearDownTestSuite() {
        std::error_code ec;
        fs::remove_all(*dir_, ec);
        delete dir_;
        delete setup_;
    }
    static fs::path Model() { return *dir_ / "tiny.pt"; }
    static fs::path* dir_;
    static std::string* setup_;
};
fs::path* ExportModelTest::dir_ = nullptr;
std::string* ExportModelTest::setup_ = nullptr;

TEST_F(ExportModelTest, RunWithAModelExportsValidPredictions) {
    ASSERT_EQ(*setup_, "");
    ASSERT_EQ(sgf::testing::ValidatorsMissing(), "");
    const fs::path out = *dir_ / "run";
    const Result run = RunSgfusion("run " + sgf::testing::kRealSample + " --out " + out.string() +
                                   " --stride 5 --model " + Model().string());
    ASSERT_EQ(run.status, 0) << run.out;
    const json graph = json::parse(ReadFile(out / "graph.json"));
    ASSERT_TRUE(graph.contains("model"));
    ASSERT_FALSE(graph.at("instances").empty());

    const sgf::testing::ValidatorResult schema =
        sgf::testing::ValidateJsonSchema(sgf::testing::GraphSchemaPath(), {out / "graph.json"});
    EXPECT_EQ(schema.status, 0) << schema.out;

    const Result discs = RunSgfusion("export " + out.string() + " --glb " +
                                     (out / "discs.glb").string() + " --surfels-as-discs");
    ASSERT_EQ(discs.status, 0) << discs.out;
    const sgf::testing::ValidatorResult glb =
        sgf::testing::ValidateGltf({(out / "scene.glb").string(), (out / "discs.glb").string()});
    EXPECT_EQ(glb.status, 0) << glb.out;
    EXPECT_EQ(sgf::testing::CountLines(glb.out), 2) << glb.out;  // summaries only, no issues

    // Every predicted instance is a node `<class>_<id>` with its segments as children.
    const std::string bytes = ReadFile(out / "scene.glb");
    tinygltf::TinyGLTF loader;
    tinygltf::Model m;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadBinaryFromMemory(&m, &err, &warn,
                                            reinterpret_cast<const unsigned char*>(bytes.data()),
                                            static_cast<unsigned int>(bytes.size())))
        << err;
    std::map<std::string, std::size_t> children;
    for (const tinygltf::Node& n : m.nodes) children[n.name] = n.children.size();
    for (const auto& inst : graph.at("instances")) {
        const std::string name =
            inst.at("class").get<std::string>() + "_" + std::to_string(inst.at("id").get<int>());
        ASSERT_TRUE(children.count(name)) << name;
        EXPECT_EQ(children[name], inst.at("segments").size()) << name;
    }
    EXPECT_EQ(m.scenes.at(0).extras.Get("model").Get<std::string>(),
              graph.at("model").get<std::string>());
    // predictions.json holds every predicted segment.
    const json predictions = json::parse(ReadFile(out / "predictions.json"));
    std::size_t predicted = 0;
    for (const auto& s : graph.at("segments")) predicted += s.contains("class_probs");
    EXPECT_EQ(predictions.at(graph.at("scan_id").get<std::string>()).at("nodes").size(), predicted);
}

TEST_F(ExportModelTest, BatchPredictsWithTheModel) {
    ASSERT_EQ(*setup_, "");
    const fs::path dir = *dir_ / "batch";
    fs::create_directories(dir);
    fs::create_symlink(sgf::testing::kRealSample, dir / "kitchen");
    std::ofstream(dir / "scans.txt") << (dir / "kitchen").string() << "\n";
    const Result r = RunSgfusion("export --list " + (dir / "scans.txt").string() + " --out " +
                                 (dir / "out").string() + " --last 9 --model " + Model().string());
    ASSERT_EQ(r.status, 0) << r.out;
    const json graph = json::parse(ReadFile(dir / "out" / "kitchen" / "graph.json"));
    EXPECT_TRUE(graph.contains("model"));
    EXPECT_TRUE(graph.contains("instances"));
    EXPECT_TRUE(fs::exists(dir / "out" / "kitchen" / "export.done"));
}

}  // namespace
