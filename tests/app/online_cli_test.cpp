// The online pipeline end to end: `sgfusion run` with the GNN thread and with --sync (the same
// output for the same input), per-frame graphs (--graph-every), per-segment history, fusion
// weights, and `sgfusion bench` with the network (the per-update table and the full-recompute
// comparison).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli.h"

namespace {

namespace fs = std::filesystem;

using sgf::testing::RunSgfusion;
using Result = sgf::testing::CliResult;

const std::string& kSample = sgf::testing::kRealSample;

fs::path TempDir(const std::string& name) { return sgf::testing::FreshTempDir("online", name); }

std::string ReadFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

nlohmann::json ReadJson(const fs::path& p) { return nlohmann::json::parse(ReadFile(p)); }

std::string GraphFileName(int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "graph_%06d.json", frame);
    return name;
}

TEST(OnlineCliTest, SyncRunsAreIdenticalAndWriteGraphsEveryKFrames) {
    const fs::path dir = TempDir("sync");
    for (const char* name : {"a", "b"}) {
        const Result r = RunSgfusion("run " + kSample + " --out " + (dir / name).string() +
                                     " --sync --history --graph-every 10");
        ASSERT_EQ(r.status, 0) << r.out;
    }
    for (const char* file : {"graph.json", "predictions.json", "objects.json", "segments.ply"}) {
        EXPECT_EQ(ReadFile(dir / "a" / file), ReadFile(dir / "b" / file)) << file;
    }
    // graphs/graph_000010.json ... graph_000050.json, each the graph after that many frames.
    for (int f = 10; f <= 50; f += 10) {
        const fs::path p = dir / "a" / "graphs" / GraphFileName(f);
        ASSERT_TRUE(fs::exists(p)) << p;
        const nlohmann::json g = ReadJson(p);
        EXPECT_EQ(g.at("frames").get<int>(), f);
        EXPECT_EQ(ReadFile(p), ReadFile(dir / "b" / "graphs" / GraphFileName(f))) << p;
    }
    const nlohmann::json g = ReadJson(dir / "a" / "graph.json");
    int fused = 0, with_history = 0;
    for (const auto& s : g.at("segments")) {
        if (!s.contains("class_probs")) continue;
        fused += s.at("fusion_weight").get<double>() > 1.0;
        ASSERT_TRUE(s.contains("history")) << s.at("id");
        ++with_history;
        // Weights grow with each fused prediction. A segment that leaves the network's nodes
        // (as when it falls under 512 surfels) is forgotten and starts again at one prediction's
        // weight.
        int last = -1;
        double weight = 0.0;
        for (const auto& h : s.at("history")) {
            EXPECT_GE(h.at("frame").get<int>(), last);
            const double w = h.at("fusion_weight").get<double>();
            if (w < weight) {
                EXPECT_EQ(w, 1.0) << "segment " << s.at("id") << " frame " << h.at("frame");
            }
            last = h.at("frame").get<int>();
            weight = w;
        }
        EXPECT_LE(last, 50);
        EXPECT_EQ(s.at("last_predicted_frame").get<int>(), last);
    }
    EXPECT_GE(with_history, 3);
    EXPECT_GE(fused, 1) << "some segment was predicted more than once and fused";
    const nlohmann::json t = ReadJson(dir / "a" / "timing.json");
    EXPECT_EQ(t.at("gnn").at("mode"), "sync");
    EXPECT_GT(t.at("gnn").at("updates").get<int>(), 5);
    EXPECT_EQ(t.at("gnn").at("discarded_stale").get<int>(), 0);
}

TEST(OnlineCliTest, TheGnnThreadPredictsEverySegmentTheNetworkSees) {
    const fs::path dir = TempDir("thread");
    const Result r = RunSgfusion("run " + kSample + " --out " + dir.string());
    ASSERT_EQ(r.status, 0) << r.out;
    const nlohmann::json g = ReadJson(dir / "graph.json");
    const int min_surfels = g.at("params").at("graph").at("min_surfels").get<int>();
    int eligible = 0;
    std::set<int> instance_ids;
    for (const auto& s : g.at("segments")) {
        if (s.at("surfels").get<int>() < min_surfels) continue;
        ++eligible;
        EXPECT_TRUE(s.contains("class_probs")) << s.at("id");
        instance_ids.insert(s.at("instance").get<int>());
    }
    EXPECT_GE(eligible, 5);
    std::set<int> listed;
    for (const auto& inst : g.at("instances")) listed.insert(inst.at("id").get<int>());
    EXPECT_EQ(listed, instance_ids);
    const nlohmann::json t = ReadJson(dir / "timing.json");
    EXPECT_EQ(t.at("gnn").at("mode"), "thread");
    EXPECT_GT(t.at("gnn").at("updates").get<int>(), 0);
    EXPECT_GE(t.at("gnn").at("update_p95_ms").get<double>(),
              t.at("gnn").at("update_median_ms").get<double>());
}

// `--fusion-weight size`: a segment's fusion weight adds up its surfels over 512 per prediction
// (capped at 100) instead of counting predictions, so large segments weigh more than with
// `count`, and no weight is below the count's.
TEST(OnlineCliTest, FusionWeightBySizeWeighsLargeSegmentsMore) {
    const fs::path dir = TempDir("fusion-weight");
    std::map<std::string, std::map<int, double>> weight;
    std::map<int, int> surfels;
    for (const std::string w : {"count", "size"}) {
        const Result r = RunSgfusion("run " + kSample + " --out " + (dir / w).string() +
                                     " --sync --fusion-weight " + w);
        ASSERT_EQ(r.status, 0) << r.out;
        const nlohmann::json graph = ReadJson(dir / w / "graph.json");
        for (const auto& s : graph.at("segments")) {
            if (!s.contains("fusion_weight")) continue;
            weight[w][s.at("id").get<int>()] = s.at("fusion_weight").get<double>();
            surfels[s.at("id").get<int>()] = s.at("surfels").get<int>();
        }
    }
    ASSERT_GE(weight["count"].size(), 5u);
    ASSERT_EQ(weight["count"].size(), weight["size"].size());
    int heavier = 0;
    for (const auto& [id, w] : weight["count"]) {
        EXPECT_GE(weight["size"].at(id), w - 1e-6) << id;
        EXPECT_LE(weight["size"].at(id), 100.0 + 1e-6) << id;
        heavier += surfels[id] >= 2048 && weight["size"].at(id) > w + 1.0;
    }
    EXPECT_GE(heavier, 3);
    EXPECT_NE(
        RunSgfusion("run " + kSample + " --out " + (dir / "x").string() + " --fusion-weight area")
            .status,
        0);
}

TEST(OnlineCliTest, BenchWithTheNetworkComparesUpdatesWithFullRecomputes) {
    const fs::path dir = TempDir("bench");
    const Result r = RunSgfusion("bench " + kSample + " --json " + (dir / "b.json").string() +
                                 " --plot " + (dir / "b.png").string());
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("full recompute"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(dir / "b.png"));
    const nlohmann::json j = ReadJson(dir / "b.json");
    const nlohmann::json& gnn = j.at("gnn");
    EXPECT_GT(gnn.at("updates").get<int>(), 5);
    EXPECT_GT(gnn.at("update_median_ms").get<double>(), 0.0);
    EXPECT_GT(gnn.at("full_median_ms").get<double>(), 0.0);
    for (const char* key : {"full_vs_update_median", "full_vs_update_steady_median",
                            "full_vs_update_total", "full_vs_update_steady_total"}) {
        EXPECT_GT(gnn.at(key).get<double>(), 0.0) << key;
    }
    ASSERT_EQ(gnn.at("update_ms_thirds").size(), 3u);
    for (const auto& ms : gnn.at("update_ms_thirds")) EXPECT_GT(ms.get<double>(), 0.0);
    for (const char* row :
         {"node_features", "edge_features", "gnn_layer_1", "gnn_layer_2", "predictions"}) {
        ASSERT_TRUE(gnn.at("per_update").contains(row)) << row;
        EXPECT_GE(gnn.at("per_update").at(row).at("computed_mean").get<double>(), 0.0) << row;
    }
    // The matrix products: an update multiplies less than a full recompute of its graph.
    const double update_products = gnn.at("update_multiply_adds_mean").get<double>();
    EXPECT_GT(update_products, 0.0);
    EXPECT_GT(gnn.at("full_multiply_adds_mean").get<double>(), update_products);
    EXPECT_GT(gnn.at("full_vs_update_products_median").get<double>(), 1.0);
    EXPECT_GT(gnn.at("full_vs_update_products_steady_median").get<double>(), 1.0);
    EXPECT_NE(r.out.find("matrix products"), std::string::npos) << r.out;
    // Feature reuse: fewer node features per update than nodes in the graph.
    EXPECT_LT(gnn.at("per_update").at("node_features").at("computed_mean").get<double>(),
              gnn.at("graph_nodes_median").get<double>());
    EXPECT_GT(gnn.at("thread").at("fps").get<double>(), 0.0);
    EXPECT_EQ(j.at("fps"), gnn.at("thread").at("fps"));
    EXPECT_GT(j.at("processing_fps").get<double>(), 0.0);
}

// `bench` names the BLAS kernels its products ran on: those OPENBLAS_CORETYPE names, or
// OpenBLAS's own choice without it. Whichever they are, the predictions agree to rounding.
TEST(OnlineCliTest, BenchNamesTheBlasKernelsAndTheyDoNotChangeThePredictions) {
    const fs::path dir = TempDir("blas");
    const std::string exe = SGF_SGFUSION_EXE;
    const auto bench = [&](const std::string& env, const std::string& name) {
        const Result r = sgf::testing::RunShell(env + " " + exe + " bench " + kSample +
                                                " --last 9 --json " + (dir / name).string());
        EXPECT_EQ(r.status, 0) << r.out;
        return std::make_pair(r.out, ReadJson(dir / name).at("gnn").at("blas"));
    };
    const auto [named_text, named] = bench("env OPENBLAS_CORETYPE=Haswell", "named.json");
    EXPECT_EQ(named.at("library").get<std::string>().rfind("OpenBLAS ", 0), 0u) << named;
    EXPECT_EQ(named.at("core"), "Haswell");
    EXPECT_EQ(named.at("coretype_env"), "Haswell");
    EXPECT_NE(named_text.find("Haswell kernels (OPENBLAS_CORETYPE=Haswell)"), std::string::npos)
        << named_text;
    const auto [own_text, own] = bench("env -u OPENBLAS_CORETYPE", "own.json");
    EXPECT_FALSE(own.at("core").get<std::string>().empty());
    EXPECT_EQ(own.at("coretype_env"), "");
    EXPECT_NE(own_text.find(own.at("core").get<std::string>() + " kernels (detected)"),
              std::string::npos)
        << own_text;

    // The two kernel sets' predictions on the whole sample (--sync: one thread, same order).
    std::map<std::string, nlohmann::json> predictions;
    for (const char* env : {"env OPENBLAS_CORETYPE=Haswell", "env -u OPENBLAS_CORETYPE"}) {
        const fs::path out = dir / (predictions.empty() ? "a" : "b");
        const Result r = sgf::testing::RunShell(std::string(env) + " " + exe + " run " + kSample +
                                                " --sync --out " + out.string());
        ASSERT_EQ(r.status, 0) << r.out;
        predictions[out.filename().string()] = ReadJson(out / "predictions.json");
    }
    const nlohmann::json& a = predictions["a"].begin().value();
    const nlohmann::json& b = predictions["b"].begin().value();
    double max_diff = 0.0;
    int values = 0;
    for (const char* part : {"nodes", "edges"}) {
        ASSERT_EQ(a.at(part).size(), b.at(part).size()) << part;
        ASSERT_GT(a.at(part).size(), 10u) << part;
        for (const auto& [key, value] : a.at(part).items()) {
            for (const auto& [label, log_p] : value.items()) {
                const double other = b.at(part).at(key).at(label).get<double>();
                max_diff = std::max(max_diff, std::abs(log_p.get<double>() - other));
                ++values;
            }
        }
    }
    EXPECT_GT(values, 500);
    EXPECT_LT(max_diff, 1e-3);
}

TEST(OnlineCliTest, OnlineOptionsNeedTheNetwork) {
    const fs::path dir = TempDir("opts");
    for (const char* opt : {"--no-fusion", "--fusion-cap 5", "--instances components"}) {
        const Result r =
            RunSgfusion("run " + kSample + " --out " + dir.string() + " --no-gnn " + opt);
        EXPECT_NE(r.status, 0) << opt;
    }
    const Result bad =
        RunSgfusion("run " + kSample + " --out " + dir.string() + " --graph-every 0");
    EXPECT_NE(bad.status, 0);
}

}  // namespace
