// Bad-input corpus, part 3: broken model files, broken result folders for `export`, and outputs
// that cannot be written (a folder under a file, a full disk simulated with RLIMIT_FSIZE).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/io/image_io.h"
#include "tests/bad_input/bad_input_util.h"
#include "tests/support/fixtures.h"
#include "tests/support/result_fixture.h"

namespace sgf::test::bad_input {
namespace {

constexpr int kBadInput = 3;
constexpr int kOutputError = 4;

const fs::path kShippedModel = fs::path(SGF_SOURCE_DIR) / "assets" / "models" / "sgfusion";

std::string ReadText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// A tiny sequence and a copy of the shipped model in `dir`; returns the model's .pt path.
fs::path SequenceAndModel(const fs::path& dir) {
    WriteSevenScenes((dir / "seq").string(), FixtureSpec{});
    fs::create_directories(dir / "model");
    fs::copy_file(kShippedModel.string() + ".pt", dir / "model" / "m.pt");
    fs::copy_file(kShippedModel.string() + ".json", dir / "model" / "m.json");
    return dir / "model" / "m.pt";
}

std::string RunWithModel(const fs::path& dir, const fs::path& model) {
    return "run " + (dir / "seq").string() + " --out " + (dir / "out").string() + " --model " +
           model.string();
}

// ---------------------------------------------------------------------------------------------
// Models
// ---------------------------------------------------------------------------------------------

TEST(BadModelTest, TruncatedWeights) {
    const fs::path dir = CaseDir("model-truncated");
    const fs::path model = SequenceAndModel(dir);
    TruncateFile(model.string(), FileSize(model.string()) / 3);
    EXPECT_TRUE(FailsWith(RunWithModel(dir, model), kBadInput,
                          {"m.pt", "metadata says 11640868 (truncated or replaced)"}, dir / "out"));
}

TEST(BadModelTest, CorruptWeights) {
    const fs::path dir = CaseDir("model-corrupt");
    const fs::path model = SequenceAndModel(dir);
    std::string bytes = ReadText(model);
    for (std::size_t i = 1000; i < 1100; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x33);
    WriteText(model.string(), bytes);
    EXPECT_TRUE(FailsWith(RunWithModel(dir, model), kBadInput,
                          {"m.pt", "weights checksum mismatch"}, dir / "out"));
}

TEST(BadModelTest, TruncatedMetadata) {
    const fs::path dir = CaseDir("model-meta-truncated");
    const fs::path model = SequenceAndModel(dir);
    TruncateFile((dir / "model" / "m.json").string(), 200);
    EXPECT_TRUE(FailsWith(RunWithModel(dir, model), kBadInput,
                          {"m.json", "model metadata is not valid JSON"}, dir / "out"));
}

TEST(BadModelTest, MetadataWithFieldsOfTheWrongType) {
    // json::value() would throw a type error (exit status 1) on these: they must be bad input.
    const fs::path dir = CaseDir("model-meta-types");
    const fs::path model = SequenceAndModel(dir);
    nlohmann::json meta = nlohmann::json::parse(ReadText(dir / "model" / "m.json"));
    meta["format"] = 7;
    WriteText((dir / "model" / "m.json").string(), meta.dump());
    EXPECT_TRUE(FailsWith(RunWithModel(dir, model), kBadInput,
                          {"m.json", "not a SceneGraphFusion model metadata file"}, dir / "out"));
    meta["format"] = "sgfusion-model";
    meta["weights"]["bytes"] = "many";
    WriteText((dir / "model" / "m.json").string(), meta.dump());
    EXPECT_TRUE(
        FailsWith(RunWithModel(dir, model), kBadInput, {"m.json", "weights section"}, dir / "out"));
}

TEST(BadModelTest, WeightsOfAnotherArchitecture) {
    // The metadata describes a wider network than the weights were trained as.
    const fs::path dir = CaseDir("model-architecture");
    const fs::path model = SequenceAndModel(dir);
    nlohmann::json meta = nlohmann::json::parse(ReadText(dir / "model" / "m.json"));
    meta["network"]["hidden_dim"] = 64;
    WriteText((dir / "model" / "m.json").string(), meta.dump());
    EXPECT_TRUE(FailsWith(RunWithModel(dir, model), kBadInput,
                          {"m.pt", "weights do not fit the architecture in the metadata"},
                          dir / "out"));
}

TEST(BadModelTest, ModelMissing) {
    const fs::path dir = CaseDir("model-missing");
    SequenceAndModel(dir);
    EXPECT_TRUE(FailsWith(RunWithModel(dir, dir / "model" / "other.pt"), kBadInput,
                          {"other.json", "cannot open model file"}, dir / "out"));
}

// ---------------------------------------------------------------------------------------------
// Result folders (export)
// ---------------------------------------------------------------------------------------------

const std::vector<std::string> kExportSet = {
    "scene.glb",    "graph.dot",          "graph.svg",        "graph.png",
    "objects.json", "relationships.json", "predictions.json", "semantic.ply"};

TEST(BadResultTest, TruncatedGraphJson) {
    const fs::path dir = CaseDir("result-graph-truncated");
    WriteResultFixture((dir / "result").string());
    TruncateFile((dir / "result" / "graph.json").string(), 300);
    EXPECT_TRUE(
        FailsWith("export " + (dir / "result").string() + " --out " + (dir / "out").string(),
                  kBadInput, {"graph.json", "malformed JSON"}, dir / "out"));
}

// Found by the graph_json fuzzer: a number too large for a double is a JSON error of its own
// (nlohmann's out_of_range), not a syntax error, and ended the process.
TEST(BadResultTest, GraphJsonNumberOutOfRange) {
    const fs::path dir = CaseDir("result-graph-number-overflow");
    WriteResultFixture((dir / "result").string());
    const std::string path = (dir / "result" / "graph.json").string();
    std::string text = sgf::io::ReadTextFile(path);
    const std::size_t at = text.find("\"frames\":");
    ASSERT_NE(at, std::string::npos);
    text.insert(at, "\"huge\": 1e400, ");
    std::ofstream(path, std::ios::trunc) << text;
    EXPECT_TRUE(
        FailsWith("export " + (dir / "result").string() + " --out " + (dir / "out").string(),
                  kBadInput, {"graph.json", "malformed JSON", "out_of_range"}, dir / "out"));
}

TEST(BadResultTest, TruncatedSegmentsPly) {
    const fs::path dir = CaseDir("result-ply-truncated");
    WriteResultFixture((dir / "result").string());
    const std::string ply = (dir / "result" / "segments.ply").string();
    TruncateFile(ply, FileSize(ply) - 100);
    EXPECT_TRUE(
        FailsWith("export " + (dir / "result").string() + " --out " + (dir / "out").string(),
                  kBadInput, {"segments.ply"}, dir / "out"));
}

// ---------------------------------------------------------------------------------------------
// Outputs
// ---------------------------------------------------------------------------------------------

TEST(BadOutputTest, OutputFolderUnderAFile) {
    // A path through a regular file cannot be created, even by root (CI runs as root, so a
    // read-only folder would not do).
    const fs::path dir = CaseDir("output-under-file");
    WriteSevenScenes((dir / "seq").string(), FixtureSpec{});
    WriteText((dir / "file").string(), "x\n");
    EXPECT_TRUE(FailsWith(RunArgs(dir / "seq", dir / "file" / "out"), kOutputError,
                          {(dir / "file" / "out").string()}));
}

// The runs below limit the file size with `ulimit -f` (dash counts 512-byte blocks) and ignore
// SIGXFSZ: a write past the limit fails with EFBIG, as on a full disk.

TEST(BadOutputTest, FullDiskDuringRun) {
    const fs::path dir = CaseDir("full-disk-run");
    WriteSevenScenes((dir / "seq").string(), FixtureSpec{});
    // `ulimit -f` counts 512-byte blocks in dash: 2 blocks, below the size of segments.ply.
    const testing::CliResult r = testing::RunShell("sh -c \"trap '' XFSZ; ulimit -f 2; exec " +
                                                   std::string(SGF_SGFUSION_EXE) + " " +
                                                   RunArgs(dir / "seq", dir / "out") + "\"");
    EXPECT_EQ(r.status, kOutputError) << r.out;
    const std::vector<std::string> lines = ErrorLines(r.out);
    ASSERT_EQ(lines.size(), 1u) << r.out;
    EXPECT_NE(lines[0].find("File too large"), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find((dir / "out").string()), std::string::npos) << lines[0];
    EXPECT_EQ(FilesUnder(dir / "out"), std::vector<std::string>{}) << "a partial output";
}

TEST(BadOutputTest, FullDiskDuringExport) {
    const fs::path dir = CaseDir("full-disk-export");
    WriteResultFixture((dir / "result").string());
    fs::create_directories(dir / "out");
    const testing::CliResult r = testing::RunShell(
        "sh -c \"trap '' XFSZ; ulimit -f 8; exec " + std::string(SGF_SGFUSION_EXE) + " export " +
        (dir / "result").string() + " --out " + (dir / "out").string() + "\"");
    EXPECT_EQ(r.status, kOutputError) << r.out;
    const std::vector<std::string> lines = ErrorLines(r.out);
    ASSERT_EQ(lines.size(), 1u) << r.out;
    EXPECT_NE(lines[0].find("File too large"), std::string::npos) << lines[0];
    // All or nothing: not one file of the set, and no temporary.
    EXPECT_EQ(FilesUnder(dir / "out"), std::vector<std::string>{}) << "a partial output";
}

TEST(BadOutputTest, FullDiskKeepsThePreviousResult) {
    const fs::path dir = CaseDir("full-disk-rewrite");
    WriteResultFixture((dir / "result").string());
    ASSERT_EQ(testing::RunSgfusion("export " + (dir / "result").string()).status, 0);
    const std::string glb = ReadText(dir / "result" / "scene.glb");
    const testing::CliResult r = testing::RunShell("sh -c \"trap '' XFSZ; ulimit -f 8; exec " +
                                                   std::string(SGF_SGFUSION_EXE) + " export " +
                                                   (dir / "result").string() + "\"");
    EXPECT_EQ(r.status, kOutputError) << r.out;
    EXPECT_EQ(ReadText(dir / "result" / "scene.glb"), glb);
    for (const std::string& name : FilesUnder(dir / "result")) {
        EXPECT_EQ(name.find(".partial-"), std::string::npos) << name;
        EXPECT_EQ(name.find(".tmp-"), std::string::npos) << name;
    }
}

}  // namespace
}  // namespace sgf::test::bad_input
