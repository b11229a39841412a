// graph.json against docs/graph.schema.json (Ajv, JSON Schema 2020-12, strict): the real output
// of `sgfusion run`, the prediction fixture with and without predictions, and files that break
// the schema, which must fail.
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/cli.h"
#include "tests/support/result_fixture.h"
#include "tests/support/validators.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sgf::testing::GraphSchemaPath;
using sgf::testing::ValidateJsonSchema;

fs::path TempDir(const std::string& name) { return sgf::testing::FreshTempDir("schema", name); }

json ReadJson(const fs::path& path) {
    std::ifstream in(path);
    return json::parse(in);
}

TEST(GraphSchemaTest, RealOutputsAndFixturesAreValid) {
    ASSERT_EQ(sgf::testing::ValidatorsMissing(), "");
    const fs::path dir = TempDir("valid");
    const sgf::testing::CliResult run =
        sgf::testing::RunSgfusion("run " + sgf::testing::kRealSample + " --out " +
                                  (dir / "run").string() + " --no-gnn --stride 5");
    ASSERT_EQ(run.status, 0) << run.out;
    sgf::test::WriteResultFixture((dir / "predicted").string());
    sgf::test::WriteResultFixture((dir / "plain").string(), {.predictions = false});
    const std::vector<std::string> files = {(dir / "run/graph.json").string(),
                                            (dir / "predicted/graph.json").string(),
                                            (dir / "plain/graph.json").string()};
    const sgf::testing::ValidatorResult v = ValidateJsonSchema(GraphSchemaPath(), files);
    EXPECT_EQ(v.status, 0) << v.out;
    for (const std::string& f : files) {
        EXPECT_NE(v.out.find(f + ": valid"), std::string::npos) << v.out;
    }
    // The fixture really carries every optional field the schema documents.
    const json predicted = ReadJson(dir / "predicted/graph.json");
    for (const char* key : {"model", "labels", "instances", "trajectory"}) {
        EXPECT_TRUE(predicted.contains(key)) << key;
    }
}

TEST(GraphSchemaTest, ViolationsFail) {
    ASSERT_EQ(sgf::testing::ValidatorsMissing(), "");
    const fs::path dir = TempDir("invalid");
    sgf::test::WriteResultFixture((dir / "base").string());
    const json base = ReadJson(dir / "base/graph.json");
    const std::vector<std::pair<std::string, std::function<void(json&)>>> cases = {
        {"no-frames", [](json& g) { g.erase("frames"); }},
        {"prob-above-one", [](json& g) { g["segments"][0]["class_probs"][0] = 1.5; }},
        {"typo-field", [](json& g) { g["segments"][1]["clas"] = "chair"; }},
        {"short-centroid",
         [](json& g) {
             g["segments"][2]["centroid_m"] = {0.0, 1.0};
         }},
        {"predicates-not-list", [](json& g) { g["edges"][0]["predicates"] = "standing on"; }},
        {"descriptor-10", [](json& g) { g["edges"][0]["descriptor"].erase(0); }},
        {"empty-instance", [](json& g) { g["instances"][0]["segments"] = json::array(); }},
        {"model-number", [](json& g) { g["model"] = 3; }},
        {"segment-id-zero", [](json& g) { g["segments"][0]["id"] = 0; }},
        {"pose-3-rows", [](json& g) { g["trajectory"][0].erase(3); }},
    };
    std::vector<std::string> files;
    for (const auto& [name, edit] : cases) {
        json g = base;
        edit(g);
        files.push_back((dir / (name + ".json")).string());
        std::ofstream(files.back()) << g.dump();
    }
    // One validator run for all: each file must be reported with a violation, none as valid.
    const sgf::testing::ValidatorResult v = ValidateJsonSchema(GraphSchemaPath(), files);
    EXPECT_EQ(v.status, 1) << v.out;
    EXPECT_EQ(v.out.find(": valid"), std::string::npos) << v.out;
    for (const std::string& f : files) {
        EXPECT_NE(v.out.find(f + ": /"), std::string::npos) << f << " passed:\n" << v.out;
    }
}

}  // namespace
