// End-to-end tests of `sgfusion run --no-gnn` and `sgfusion bench`: output files, their formats
// and the exit statuses.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "tests/support/cli.h"

namespace {

namespace fs = std::filesystem;

using sgf::testing::CountLines;
using sgf::testing::RunSgfusion;
using Result = sgf::testing::CliResult;

const std::string& kSample = sgf::testing::kRealSample;

fs::path TempDir(const std::string& name) { return sgf::testing::FreshTempDir("run-cli", name); }

std::string ReadFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Ply {
    std::size_t vertices = 0;
    std::vector<std::string> properties;  // "type name"
    std::size_t header_bytes = 0;
    std::string format;
};

Ply ParsePlyHeader(const std::string& bytes) {
    Ply ply;
    std::size_t pos = 0;
    for (;;) {
        const std::size_t end = bytes.find('\n', pos);
        if (end == std::string::npos) return ply;
        const std::string line = bytes.substr(pos, end - pos);
        pos = end + 1;
        std::istringstream s(line);
        std::string word;
        s >> word;
        if (word == "format") {
            std::getline(s, ply.format);
        } else if (word == "element") {
            std::string what;
            s >> what >> ply.vertices;
        } else if (word == "property") {
            std::string type, name;
            s >> type >> name;
            ply.properties.push_back(type + " " + name);
        } else if (word == "end_header") {
            ply.header_bytes = pos;
            return ply;
        }
    }
}

TEST(RunCliTest, NoGnnWritesSegmentsAndGraph) {
    const fs::path out = TempDir("ok") / "result";
    const Result r = RunSgfusion("run " + kSample + " --out " + out.string() + " --no-gnn --sync");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("segments.ply"), std::string::npos) << r.out;

    const std::string ply_bytes = ReadFile(out / "segments.ply");
    ASSERT_EQ(ply_bytes.rfind("ply\n", 0), 0u);
    const Ply ply = ParsePlyHeader(ply_bytes);
    EXPECT_EQ(ply.format, " binary_little_endian 1.0");
    const std::vector<std::string> expected = {
        "float x",  "float y",   "float z",     "int label",  "float nx",         "float ny",
        "float nz", "uchar red", "uchar green", "uchar blue", "float confidence", "float radius"};
    EXPECT_EQ(ply.properties, expected);
    EXPECT_GT(ply.vertices, 30000u);
    ASSERT_GT(ply.header_bytes, 0u);
    constexpr std::size_t kVertexBytes = 39;  // 3 float, int, 3 float, 3 uchar, 2 float
    ASSERT_EQ(ply_bytes.size(), ply.header_bytes + ply.vertices * kVertexBytes);
    // Labels are segment ids (0 = none), confidences at least the stable threshold.
    std::size_t unlabelled = 0;
    for (std::size_t v = 0; v < ply.vertices; ++v) {
        const char* p = ply_bytes.data() + ply.header_bytes + v * kVertexBytes;
        std::int32_t label = 0;
        float confidence = 0.0f, radius = 0.0f;
        std::memcpy(&label, p + 12, 4);
        std::memcpy(&confidence, p + 31, 4);
        std::memcpy(&radius, p + 35, 4);
        ASSERT_GE(label, 0) << v;
        unlabelled += label == 0;
        ASSERT_GE(confidence, 2.0f) << v;
        ASSERT_GT(radius, 0.0f) << v;
        ASSERT_LT(radius, 0.1f) << v;
    }
    EXPECT_LT(unlabelled, ply.vertices / 10);

    const nlohmann::json graph = nlohmann::json::parse(ReadFile(out / "graph.json"));
    EXPECT_EQ(graph["scan_id"], "7scenes-redkitchen-50");
    EXPECT_EQ(graph["frames"], 50);
    EXPECT_EQ(graph["params"]["graph"]["neighbour_inflation_m"], 0.5);
    ASSERT_GE(graph["segments"].size(), 15u);
    ASSERT_GE(graph["edges"].size(), graph["segments"].size());
    const auto& seg = graph["segments"][0];
    for (const char* key : {"id", "surfels", "centroid_m", "std_m", "bbox_min_m", "bbox_max_m",
                            "bbox_size_m", "max_length_m", "volume_m3", "last_changed_frame"}) {
        EXPECT_TRUE(seg.contains(key)) << key;
    }
    // Segments count exactly the labelled stable surfels of the PLY.
    std::size_t in_segments = 0;
    for (const auto& s : graph["segments"]) in_segments += s["surfels"].get<std::size_t>();
    EXPECT_EQ(in_segments, ply.vertices - unlabelled);
    const auto& edge = graph["edges"][0];
    EXPECT_LT(edge["from"].get<int>(), edge["to"].get<int>());
    EXPECT_EQ(edge["descriptor"].size(), 11u);

    const nlohmann::json timing = nlohmann::json::parse(ReadFile(out / "timing.json"));
    EXPECT_EQ(timing["frames"], 50);
    EXPECT_GT(timing["stages"]["processing"]["median_ms"].get<double>(), 0.0);
    // The run's own three files and the export set (tests/app/export_cli_test.cpp checks those).
    const std::vector<std::string> names = {
        "segments.ply",       "graph.json",       "timing.json", "scene.glb",
        "graph.dot",          "graph.svg",        "graph.png",   "objects.json",
        "relationships.json", "predictions.json", "semantic.ply"};
    for (const auto& entry : fs::directory_iterator(out)) {
        const std::string name = entry.path().filename().string();
        EXPECT_NE(std::find(names.begin(), names.end(), name), names.end())
            << "stray file " << name;
    }
}

// The 7-Scenes world is the tracker's (y roughly down): `run` turns it upright and graph.json
// says by which rotation, the one `info` reports; `--gravity keep` leaves the poses as stored.
TEST(RunCliTest, GraphJsonSaysHowTheWorldWasTurned) {
    const Result info = RunSgfusion("info " + kSample + " --json");
    ASSERT_EQ(info.status, 0) << info.out;
    const nlohmann::json gravity = nlohmann::json::parse(info.out)["gravity"];
    EXPECT_TRUE(gravity["turned"].get<bool>());
    EXPECT_GT(gravity["tilt_deg"].get<double>(), 90.0);

    const fs::path dir = TempDir("gravity");
    for (const std::string mode : {"auto", "keep"}) {
        const fs::path out = dir / mode;
        const Result r = RunSgfusion("run " + kSample + " --out " + out.string() +
                                     " --no-gnn --sync --gravity " + mode);
        ASSERT_EQ(r.status, 0) << r.out;
        const nlohmann::json world = nlohmann::json::parse(ReadFile(out / "graph.json"))["world"];
        EXPECT_EQ(world["gravity"], mode);
        EXPECT_EQ(world["turned"].get<bool>(), mode == "auto");
        const auto& m = world["world_from_input"];
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) {
                const double expected = mode == "auto"
                                            ? gravity["world_from_input"][r][c].get<double>()
                                            : (r == c ? 1.0 : 0.0);
                EXPECT_NEAR(m[r][c].get<double>(), expected, 1e-9) << mode << " " << r << c;
            }
        }
    }
    EXPECT_NE(
        RunSgfusion("run " + kSample + " --out " + (dir / "x").string() + " --gravity up").status,
        0);
}

TEST(RunCliTest, Help) {
    for (const char* cmd : {"run", "bench"}) {
        const Result help = RunSgfusion(std::string(cmd) + " --help");
        EXPECT_EQ(help.status, 0) << cmd;
        EXPECT_NE(help.out.find("--no-gnn"), std::string::npos) << help.out;
        EXPECT_NE(help.out.find("--working-level"), std::string::npos) << help.out;
        EXPECT_NE(help.out.find("--skip-bad-frames"), std::string::npos) << help.out;
    }
    const Result usage = RunSgfusion("run x --out y --no-gnn --model m");
    EXPECT_EQ(usage.status, 2) << usage.out;
}

TEST(RunCliTest, MissingOrBrokenModelIsAnErrorNotAnEmptyGraph) {
    const fs::path dir = TempDir("gnn");
    const fs::path out = dir / "result";
    Result r = RunSgfusion("run " + kSample + " --out " + out.string() + " --model " +
                           (dir / "nothing").string());
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_NE(r.out.find((dir / "nothing.json").string()), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("cannot open model file"), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(fs::exists(out / "graph.json"));

    std::ofstream(dir / "broken.json") << "{\"format\": \"sgfusion-model\", \"format_ver";
    r = RunSgfusion("run " + kSample + " --out " + out.string() + " --model " +
                    (dir / "broken.pt").string());
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_NE(r.out.find("not valid JSON"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out / "graph.json"));
}

TEST(RunCliTest, BadInputAndUnwritableOutput) {
    const fs::path dir = TempDir("bad");
    Result r = RunSgfusion("run " + (dir / "missing").string() + " --out " +
                           (dir / "out").string() + " --no-gnn");
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_EQ(r.out.rfind("sgfusion: error: ", 0), 0u) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;

    std::ofstream(dir / "a-file") << "x";
    r = RunSgfusion("run " + kSample + " --out " + (dir / "a-file" / "sub").string() +
                    " --no-gnn --stride 25");
    EXPECT_EQ(r.status, 4) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
    EXPECT_EQ(files, 1u) << "nothing but the blocking file";
}

TEST(RunCliTest, BenchJsonHasEveryKey) {
    const fs::path json = TempDir("bench") / "bench.json";
    const Result r =
        RunSgfusion("bench " + kSample + " --no-gnn --stride 5 --json " + json.string());
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("peak RSS"), std::string::npos) << r.out;
    const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
    EXPECT_EQ(j["frames"], 10);
    EXPECT_GT(j["fps"].get<double>(), 0.0);
    for (const char* stage : {"read_decode", "preprocess", "segmentation", "association_fusion",
                              "label_propagation", "properties", "neighbour_graph", "processing"}) {
        ASSERT_TRUE(j["stages"].contains(stage)) << stage;
        EXPECT_GE(j["stages"][stage]["median_ms"].get<double>(), 0.0) << stage;
        EXPECT_GE(j["stages"][stage]["p95_ms"].get<double>(),
                  j["stages"][stage]["median_ms"].get<double>())
            << stage;
    }
    EXPECT_GT(j["stages"]["read_decode"]["median_ms"].get<double>(), 0.0);
    EXPECT_GT(j["peak_rss_mb"].get<double>(), 1.0);
    EXPECT_GT(j["surfels"].get<int>(), 1000);
    EXPECT_GT(j["segments"].get<int>(), 3);
    EXPECT_EQ(j["working_size"], nlohmann::json::array({160, 120}));
    ASSERT_EQ(j["frame_ms_thirds"].size(), 3u);
    EXPECT_GT(j["frame_ms_thirds"][0].get<double>(), 0.0);
}

// --params FILE sets pipeline parameters by their JSON keys; a bad file is a one-line input
// error naming it, before any output.
TEST(RunCliTest, PipelineParamsComeFromAFileAndABadOneIsNamed) {
    const fs::path dir = TempDir("params");
    const auto bench_segments = [&](const std::string& extra) {
        const fs::path json = dir / "bench.json";
        const Result r = RunSgfusion("bench " + kSample + " --no-gnn --stride 5 --json " +
                                     json.string() + extra);
        EXPECT_EQ(r.status, 0) << r.out;
        return nlohmann::json::parse(ReadFile(json))["segments"].get<int>();
    };
    const int defaults = bench_segments("");
    const fs::path coarse = dir / "coarse.json";
    std::ofstream(coarse) << R"({"recon": {"segmentation": {"min_region_px": 400}}})";
    const int with_file = bench_segments(" --params " + coarse.string());
    EXPECT_GT(defaults, 3);
    EXPECT_LT(with_file, defaults);  // regions under 400 working pixels start no segment

    const fs::path bad = dir / "bad.json";
    std::ofstream(bad) << R"({"recon": {"segmentation": {"min_region_pixels": 400}}})";
    const fs::path out = dir / "out";
    const Result r = RunSgfusion("run " + kSample + " --out " + out.string() +
                                 " --no-gnn --params " + bad.string());
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_EQ(CountLines(r.out), 1) << r.out;
    EXPECT_NE(r.out.find(bad.string() + ": unknown key recon.segmentation.min_region_pixels"),
              std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(out));
}

}  // namespace
