// The network end to end: `sgfusion train` on a generated scene (a tiny model, a few hundred
// steps), `sgfusion eval` of the shipped model on a small fixed generated set against bounds,
// `sgfusion run` writing the shipped model's predictions into graph.json, and the shipped
// model's classes for the large surfaces of the real kitchen sample.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/image_io.h"
#include "tests/support/cli.h"

namespace {

namespace fs = std::filesystem;

using sgf::testing::RunSgfusion;
using Result = sgf::testing::CliResult;

fs::path TempDir(const std::string& name) { return sgf::testing::FreshTempDir("gnn-cli", name); }

nlohmann::json ReadJson(const fs::path& p) {
    return nlohmann::json::parse(sgf::io::ReadTextFile(p.string()));
}

std::vector<std::vector<std::string>> ReadCsv(const fs::path& p) {
    std::ifstream in(p);
    std::vector<std::vector<std::string>> rows;
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> row;
        std::size_t start = 0;
        for (std::size_t k = 0; k <= line.size(); ++k) {
            if (k == line.size() || line[k] == ',') {
                row.push_back(line.substr(start, k - start));
                start = k + 1;
            }
        }
        rows.push_back(row);
    }
    return rows;
}

// A small network (the shipped one is trained by the command in docs/NETWORK.md).
constexpr const char* kTinyConfig = R"({"network": {"name": "tiny", "points": 64, "node_dim": 64,
  "edge_dim": 64, "hidden_dim": 96, "heads": 2}, "max_nodes": 24})";

TEST(GnnCliTest, TrainsATinyModelWhoseLossFalls) {
    const fs::path dir = TempDir("train");
    const Result synth = RunSgfusion("synth --out " + (dir / "train").string() +
                                     " --scenes 2 --seed 21 --frames 150");
    ASSERT_EQ(synth.status, 0) << synth.out;
    const Result val =
        RunSgfusion("synth --out " + (dir / "val").string() + " --scenes 1 --seed 22 --frames 150");
    ASSERT_EQ(val.status, 0) << val.out;
    std::ofstream(dir / "tiny.json") << kTinyConfig;
    const fs::path model = dir / "models" / "tiny";
    // Validated on its own training scenes, so the kept epoch is the one that fits them best
    // (see below for why not on the separate scene).
    const Result train =
        RunSgfusion("train --data " + (dir / "train").string() + " --val " +
                    (dir / "train").string() + " --out " + model.string() + " --config " +
                    (dir / "tiny.json").string() + " --epochs 40 --max-steps 320");
    ASSERT_EQ(train.status, 0) << train.out;
    for (const char* ext : {".pt", ".json", ".train.csv", ".train.png"}) {
        EXPECT_TRUE(fs::exists(model.string() + ext)) << ext;
    }
    const auto csv = ReadCsv(model.string() + ".train.csv");
    ASSERT_GE(csv.size(), 6u);
    EXPECT_EQ(csv[0][2], "train_loss");
    const double first = std::stod(csv[1][2]), last = std::stod(csv.back()[2]);
    EXPECT_LT(last, 0.8 * first) << "first epoch " << first << ", last " << last;
    const nlohmann::json meta = ReadJson(model.string() + ".json");
    EXPECT_EQ(meta.at("network").at("node_dim"), 64);
    EXPECT_EQ(meta.at("training").at("steps"), 320);
    EXPECT_EQ(meta.at("training").at("train_scenes"), 2);
    EXPECT_NE(meta.at("training").at("command_line").get<std::string>().find("train --data"),
              std::string::npos);
    // A separate validation scene would choose the epoch by noise: the one scene of seed 22 has
    // about 40 nodes over its 4 graphs, and its object R@1 swings between 0.0 and 0.29 from one
    // epoch to the next. With it, epoch 4 was kept once the segmentation changed, a model that
    // called everything a toilet. The bounds are on what the model learnt of its own training
    // scenes, scored by `eval` (54 labelled segments, 225 pairs). Chance is 0.05 over 20
    // classes. Measured: object R@1 0.222, predicate R@1 0.613 (best epoch 31; deterministic:
    // one thread, fixed seeds).
    RecordProperty("val_object_r1",
                   std::to_string(meta.at("validation").at("object_r1").get<double>()));
    RecordProperty("val_predicate_r1",
                   std::to_string(meta.at("validation").at("predicate_r1").get<double>()));
    const fs::path fit_json = dir / "fit.json";
    const Result fit = RunSgfusion("eval --data " + (dir / "train").string() + " --model " +
                                   model.string() + " --modes full --json " + fit_json.string());
    ASSERT_EQ(fit.status, 0) << fit.out;
    const nlohmann::json full = ReadJson(fit_json.string()).at("modes").at("full");
    const double object_r1 = full.at("object_r1").get<double>();
    const double predicate_r1 = full.at("predicate_r1").get<double>();
    RecordProperty("object_r1", std::to_string(object_r1));
    RecordProperty("predicate_r1", std::to_string(predicate_r1));
    EXPECT_GT(object_r1, 0.15) << fit.out;
    EXPECT_GT(predicate_r1, 0.3) << fit.out;

    // A second run loads the cached graphs instead of re-running the reconstruction.
    const Result again =
        RunSgfusion("train --data " + (dir / "train").string() + " --val " +
                    (dir / "val").string() + " --out " + (dir / "models" / "again").string() +
                    " --config " + (dir / "tiny.json").string() + " --max-steps 10");
    ASSERT_EQ(again.status, 0) << again.out;
    EXPECT_NE(again.out.find("train: 2 scenes (2 from the cache)"), std::string::npos) << again.out;

    // --init continues from the weights of the best validation epoch: its first epoch starts
    // near that epoch's training loss, not near a fresh start's (measured: 0.425 against 0.418
    // at best epoch 24; a fresh start gives 1.051). The training loss moves by a few hundredths
    // from one epoch to the next, so the bound is halfway between the two.
    const Result resumed =
        RunSgfusion("train --data " + (dir / "train").string() + " --val " +
                    (dir / "val").string() + " --out " + (dir / "models" / "resumed").string() +
                    " --init " + model.string() + " --epochs 1");
    ASSERT_EQ(resumed.status, 0) << resumed.out;
    const auto resumed_csv = ReadCsv((dir / "models" / "resumed").string() + ".train.csv");
    ASSERT_EQ(resumed_csv.size(), 2u);
    const int best_epoch = meta.at("training").at("best_epoch").get<int>();
    ASSERT_GE(best_epoch, 1);
    ASSERT_LT(static_cast<std::size_t>(best_epoch), csv.size());
    const double best_loss = std::stod(csv[static_cast<std::size_t>(best_epoch)][2]);
    EXPECT_LT(std::stod(resumed_csv[1][2]), 0.5 * (best_loss + first)) << resumed.out;
    EXPECT_EQ(ReadJson((dir / "models" / "resumed").string() + ".json").at("training").at("init"),
              meta.at("id"));
    fs::remove_all(dir);
}

// Bounds for the shipped model on this set, below the figures measured for it
// (sgf-compact-fat-s8-16320): full mode object R@1 0.939, predicate R@1 1.000, relationship
// R@1 0.912, surfel mIoU 0.674, PQ 65.4; and, for predicates, above those of the models shipped
// before it (measured on the segments of their time: sgf-compact-fat-s5-12224 1.000 / 1.000 /
// 1.000, PQ 68.3; sgf-compact-fat-s4-7704: 1.000 / 0.952 / 0.952, PQ 68.3;
// sgf-compact-fat-s2-2744: 0.750 / 0.841 / 0.651, PQ 43.9).
constexpr double kMinObjectR1 = 0.85;
constexpr double kMinPredicateR1 = 0.96;
constexpr double kMinMiou = 0.6;

// The shipped model on scenes it never saw (dataset seed 5; the training set used seed 100).
TEST(GnnCliTest, ShippedModelMeetsBoundsOnAFixedGeneratedSet) {
    const fs::path dir = TempDir("eval");
    const Result synth =
        RunSgfusion("synth --out " + (dir / "data").string() + " --scenes 2 --seed 5 --frames 200");
    ASSERT_EQ(synth.status, 0) << synth.out;
    const fs::path json = dir / "eval.json";
    const Result eval =
        RunSgfusion("eval --data " + (dir / "data").string() + " --json " + json.string());
    ASSERT_EQ(eval.status, 0) << eval.out;
    EXPECT_NE(eval.out.find("object R@1"), std::string::npos) << eval.out;
    EXPECT_TRUE(fs::exists(dir / "eval.confusion.png"));
    const nlohmann::json j = ReadJson(json);
    const nlohmann::json& full = j.at("modes").at("full");
    for (const char* key : {"object_r1", "object_r3", "predicate_r1", "predicate_r2",
                            "relationship_r1", "relationship_r3", "miou", "pq", "sq", "rq"}) {
        ASSERT_TRUE(full.contains(key)) << key;
        RecordProperty(key, std::to_string(full.at(key).get<double>()));
    }
    EXPECT_EQ(full.at("scenes"), 2);
    EXPECT_GE(full.at("object_r3").get<double>(), full.at("object_r1").get<double>());
    EXPECT_GE(full.at("predicate_r2").get<double>(), full.at("predicate_r1").get<double>());
    EXPECT_GE(full.at("object_r1").get<double>(), kMinObjectR1) << eval.out;
    EXPECT_GE(full.at("predicate_r1").get<double>(), kMinPredicateR1) << eval.out;
    EXPECT_GE(full.at("miou").get<double>(), kMinMiou) << eval.out;
    // The online modes (measured: incremental 1.000 / 0.985 / surfel mIoU 0.698, PQ 68.0;
    // without fusion 1.000 / 1.000 / 0.698, PQ 68.0), scored on the same kind of final graph.
    for (const char* mode : {"incremental", "incremental_no_fusion"}) {
        const nlohmann::json& m = j.at("modes").at(mode);
        EXPECT_EQ(m.at("scenes"), 2) << mode;
        EXPECT_GE(m.at("object_r1").get<double>(), kMinObjectR1) << mode << eval.out;
        EXPECT_GE(m.at("predicate_r1").get<double>(), kMinPredicateR1) << mode << eval.out;
        EXPECT_GE(m.at("miou").get<double>(), kMinMiou) << mode << eval.out;
    }
    EXPECT_GT(j.at("scenes").at(0).at("updates").get<int>(), 5);
    EXPECT_EQ(j.at("scenes").at(0).at("unpredicted_nodes").get<int>(), 0);
    // Per-class panoptic figures: their mean is the PQ; walls and floors (stuff) all match.
    double class_pq_sum = 0;
    for (const auto& [name, c] : full.at("panoptic_class").items()) {
        class_pq_sum += c.at("pq").get<double>();
        EXPECT_NEAR(c.at("pq").get<double>(),
                    c.at("sq").get<double>() * c.at("rq").get<double>() / 100.0, 1e-6)
            << name;
    }
    EXPECT_NEAR(class_pq_sum / static_cast<double>(full.at("panoptic_class").size()),
                full.at("pq").get<double>(), 1e-6);
    EXPECT_EQ(full.at("panoptic_class").at("floor").at("tp"), 2);
    // Label completion: the labelled map scores at least the network's segments alone, and
    // labels more of the surfels.
    EXPECT_NEAR(j.at("completion_radius_m").get<double>(), 0.1, 1e-6);
    EXPECT_GE(full.at("pq").get<double>(), full.at("pq_network").get<double>()) << eval.out;
    EXPECT_GT(full.at("miou").get<double>(), full.at("miou_network").get<double>()) << eval.out;
    RecordProperty("pq_network", std::to_string(full.at("pq_network").get<double>()));
    // Nearest-neighbour mapping is scored on fresh graphs (they carry surfel positions).
    EXPECT_NEAR(j.at("pq_nn_radius_m").get<double>(), 0.1, 1e-6);
    EXPECT_GE(full.at("pq_nn").get<double>(), 0.0);
    EXPECT_LE(full.at("pq_nn").get<double>(), 100.0);
    // No same part edge can reach probability 1: every segment is its own instance, objects
    // made of several segments no longer match (the graphs come from the cache; measured PQ
    // 44.8 against 65.4). Under either instance rule; the JSON names the one used.
    const fs::path alone_json = dir / "alone.json";
    const Result alone =
        RunSgfusion("eval --data " + (dir / "data").string() +
                    " --modes full,oracle --same-part-threshold 1 --instances components"
                    " --pq-nn-radius 0 --json " +
                    alone_json.string());
    ASSERT_EQ(alone.status, 0) << alone.out;
    const nlohmann::json alone_all = ReadJson(alone_json);
    EXPECT_EQ(j.at("instance_rule"), "average");
    EXPECT_EQ(alone_all.at("instance_rule"), "components");
    EXPECT_DOUBLE_EQ(alone_all.at("same_part_threshold").get<double>(), 1.0);
    const nlohmann::json& a = alone_all.at("modes").at("full");
    EXPECT_EQ(a.at("object_r1"), full.at("object_r1"));
    EXPECT_LT(a.at("pq").get<double>(), full.at("pq").get<double>() - 5.0) << alone.out;
    EXPECT_DOUBLE_EQ(a.at("pq_nn").get<double>(), -1.0);  // --pq-nn-radius 0: off
    // The oracle (ground-truth classes, same part at probability 1) on the same segments:
    // perfect recalls, and its instances beat every segment alone (measured PQ 75.7; the
    // network 65.4, every segment alone 44.8).
    const nlohmann::json& o = alone_all.at("modes").at("oracle");
    EXPECT_DOUBLE_EQ(o.at("object_r1").get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(o.at("predicate_r1").get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(o.at("relationship_r1").get<double>(), 1.0);
    EXPECT_GT(o.at("pq").get<double>(), a.at("pq").get<double>() + 5.0) << alone.out;
    EXPECT_NE(alone.out.find("mode oracle"), std::string::npos) << alone.out;
    RecordProperty("oracle_pq", std::to_string(o.at("pq").get<double>()));
    fs::remove_all(dir);
}

TEST(GnnCliTest, RunWritesTheShippedModelsPredictions) {
    const fs::path out = TempDir("run") / "result";
    const Result r =
        RunSgfusion("run " + sgf::testing::kRealSample + " --out " + out.string() + " --stride 2");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("predicted by sgf-"), std::string::npos) << r.out;
    const nlohmann::json g = ReadJson(out / "graph.json");
    EXPECT_EQ(g.at("model").get<std::string>().rfind("sgf-", 0), 0u);
    EXPECT_EQ(g.at("labels").at("classes").size(), 20u);
    EXPECT_EQ(g.at("instance_rule"), "average");
    int predicted = 0, completed = 0;
    std::set<int> predicted_ids;
    for (const auto& s : g.at("segments")) {
        if (s.value("label_source", "") == "completion") {
            // Too small for the network: a class and an instance taken from a predicted
            // neighbour, no distribution.
            ++completed;
            EXPECT_FALSE(s.contains("class_probs"));
            EXPECT_LT(s.at("surfels").get<int>(), 512);
            EXPECT_NE(s.at("class").get<std::string>(), "unknown");
            EXPECT_GT(s.at("completed_share").get<double>(), 0.0);
            EXPECT_LE(s.at("completed_share").get<double>(), 1.0);
            continue;
        }
        if (!s.contains("class_probs")) continue;
        ++predicted;
        predicted_ids.insert(s.at("id").get<int>());
        EXPECT_EQ(s.at("label_source"), "network");
        double sum = 0;
        for (const auto& p : s.at("class_probs")) sum += p.get<double>();
        EXPECT_NEAR(sum, 1.0, 1e-3);
        EXPECT_GE(s.at("surfels").get<int>(), 512);
        EXPECT_TRUE(s.contains("instance"));
    }
    EXPECT_GE(predicted, 3) << "the sample has several large segments";
    int with_probs = 0;
    for (const auto& e : g.at("edges")) with_probs += e.contains("predicate_probs");
    EXPECT_GT(with_probs, 0);
    // Label completion (radius 0.1 m) labels most small segments of the kitchen.
    EXPECT_GE(completed, 10);
    EXPECT_NE(r.out.find(fmt::format("{} completed from them", completed)), std::string::npos)
        << r.out;
    EXPECT_NEAR(g.at("completion_radius_m").get<double>(), 0.1, 1e-6);
    for (const auto& s : g.at("segments")) {
        if (s.value("label_source", "") != "completion") continue;
        EXPECT_EQ(predicted_ids.count(s.at("completed_from").get<int>()), 1u) << s.dump();
    }
    std::size_t members = 0;
    for (const auto& inst : g.at("instances")) members += inst.at("segments").size();
    EXPECT_EQ(members, static_cast<std::size_t>(predicted + completed));
    // Off, the small segments stay unlabelled and the instances hold the network's alone.
    const fs::path off = TempDir("run") / "off";
    ASSERT_EQ(RunSgfusion("run " + sgf::testing::kRealSample + " --out " + off.string() +
                          " --stride 2 --completion-radius 0")
                  .status,
              0);
    const nlohmann::json h = ReadJson(off / "graph.json");
    std::size_t off_members = 0, off_predicted = 0;
    for (const auto& inst : h.at("instances")) off_members += inst.at("segments").size();
    for (const auto& s : h.at("segments")) {
        EXPECT_NE(s.value("label_source", ""), "completion");
        off_predicted += s.contains("class_probs");
    }
    EXPECT_EQ(off_members, off_predicted);
}

// The shipped model on real frames: the large surfaces of the 7-Scenes kitchen are cabinet
// fronts, walls and the floor (docs/RESULTS.md, "Real data", lists them by eye). A model that
// scores better on generated scenes can still get these wrong: the retrained stage 7 of
// 2026-12-20 called one cabinet front a wall and every wall patch bed or picture (1 cabinet,
// 1 wall among the ten largest), so it was not shipped. Stage 6 has 2 cabinets, 4 walls and
// the floor among them.
TEST(GnnCliTest, ShippedModelNamesTheLargeSurfacesOfTheRealKitchen) {
    const fs::path dir = TempDir("real");
    const Result run =
        RunSgfusion("run " + sgf::testing::kRealSample + " --out " + dir.string() + " --sync");
    ASSERT_EQ(run.status, 0) << run.out;
    const nlohmann::json graph = ReadJson(dir / "graph.json");
    std::vector<std::pair<int, std::string>> predicted;  // (surfels, class)
    for (const nlohmann::json& s : graph.at("segments")) {
        if (!s.contains("class") || s.at("class") == "unknown") continue;
        predicted.emplace_back(s.at("surfels").get<int>(), s.at("class").get<std::string>());
    }
    std::sort(predicted.begin(), predicted.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    ASSERT_GE(predicted.size(), 10u);
    int cabinets = 0, walls = 0, floors = 0;
    for (std::size_t i = 0; i < 10; ++i) {
        cabinets += predicted[i].second == "cabinet";
        walls += predicted[i].second == "wall";
        floors += predicted[i].second == "floor";
    }
    EXPECT_EQ(predicted[0].second, "cabinet");
    EXPECT_GE(cabinets, 2);
    EXPECT_GE(walls, 3);
    EXPECT_GE(floors, 1);
    fs::remove_all(dir);
}

}  // namespace
