// The network's forward pass, persistence and the checks on loading a model file.
#include "engine/gnn/model.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/io/image_io.h"
#include "tests/engine/gnn/toy_graphs.h"
#include "tests/support/cli.h"
#include "tests/support/fixtures.h"

namespace sgf::gnn {
namespace {

namespace fs = std::filesystem;
using sgf::testing::TinyConfig;
using sgf::testing::ToyGraph;

class AttentionTest : public ::testing::TestWithParam<Attention> {};

TEST_P(AttentionTest, ProbabilitiesAreDistributionsOfTheRightShape) {
    const Model model = Model::Create(TinyConfig(GetParam()), 3);
    const graph::GraphSample g = ToyGraph(6, 48, 1);
    const Prediction p = model.Predict(g);
    ASSERT_EQ(p.nodes, 6u);
    ASSERT_EQ(p.edges, 30u);
    ASSERT_EQ(p.class_probs.size(), 6u * io::kNumClasses);
    ASSERT_EQ(p.predicate_probs.size(), 30u * io::kNumPredicates);
    for (std::size_t i = 0; i < p.nodes; ++i) {
        double sum = 0;
        for (int k = 0; k < io::kNumClasses; ++k) {
            ASSERT_TRUE(std::isfinite(p.ClassRow(i)[k]));
            sum += p.ClassRow(i)[k];
        }
        EXPECT_NEAR(sum, 1.0, 1e-4);
    }
    for (float v : p.predicate_probs) {
        EXPECT_GT(v, 0.0f);
        EXPECT_LT(v, 1.0f);
    }
}

// Message passing must not depend on the order in which nodes are stored: permuting the nodes
// (and renumbering the edges) permutes the outputs.
TEST_P(AttentionTest, NodeOrderDoesNotMatter) {
    const Model model = Model::Create(TinyConfig(GetParam()), 5);
    const graph::GraphSample g = ToyGraph(5, 40, 2);
    graph::GraphSample r = g;
    const std::vector<int> perm = {3, 0, 4, 1, 2};  // new index of old node k is perm[k]
    const std::size_t pc = static_cast<std::size_t>(g.points_per_node) * graph::kPointChannels;
    for (std::size_t k = 0; k < g.nodes(); ++k) {
        const auto to = static_cast<std::size_t>(perm[k]);
        r.node_ids[to] = g.node_ids[k];
        std::copy_n(g.points.begin() + static_cast<long>(k * pc), pc,
                    r.points.begin() + static_cast<long>(to * pc));
        std::copy_n(g.node_geometry.begin() + static_cast<long>(k * graph::kNodeGeometrySize),
                    graph::kNodeGeometrySize,
                    r.node_geometry.begin() + static_cast<long>(to * graph::kNodeGeometrySize));
    }
    for (std::size_t e = 0; e < g.edges(); ++e) {
        r.edge_from[e] = perm[static_cast<std::size_t>(g.edge_from[e])];
        r.edge_to[e] = perm[static_cast<std::size_t>(g.edge_to[e])];
    }
    const Prediction a = model.Predict(g), b = model.Predict(r);
    for (std::size_t k = 0; k < g.nodes(); ++k) {
        for (int c = 0; c < io::kNumClasses; ++c) {
            EXPECT_NEAR(a.ClassRow(k)[c], b.ClassRow(static_cast<std::size_t>(perm[k]))[c], 1e-5);
        }
    }
    for (std::size_t e = 0; e < g.edges(); ++e) {
        for (int p = 0; p < io::kNumPredicates; ++p) {
            EXPECT_NEAR(a.PredicateRow(e)[p], b.PredicateRow(e)[p], 1e-5);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AllAttentions, AttentionTest,
                         ::testing::Values(Attention::kFat, Attention::kNone, Attention::kSdpa,
                                           Attention::kGat),
                         [](const auto& info) { return AttentionName(info.param); });

TEST(ModelTest, AttentionVariantsDiffer) {
    const graph::GraphSample g = ToyGraph(4, 40, 3);
    const Prediction fat = Model::Create(TinyConfig(Attention::kFat), 1).Predict(g);
    const Prediction none = Model::Create(TinyConfig(Attention::kNone), 1).Predict(g);
    double diff = 0;
    for (std::size_t k = 0; k < fat.class_probs.size(); ++k) {
        diff += std::abs(fat.class_probs[k] - none.class_probs[k]);
    }
    EXPECT_GT(diff, 1e-3);
}

TEST(ModelTest, CreateIsDeterministicInTheSeed) {
    const graph::GraphSample g = ToyGraph(4, 40, 3);
    const Prediction a = Model::Create(TinyConfig(), 11).Predict(g);
    const Prediction b = Model::Create(TinyConfig(), 11).Predict(g);
    const Prediction c = Model::Create(TinyConfig(), 12).Predict(g);
    EXPECT_EQ(a.class_probs, b.class_probs);
    EXPECT_NE(a.class_probs, c.class_probs);
}

TEST(ModelTest, EmptyGraphGivesEmptyPrediction) {
    const Model model = Model::Create(TinyConfig(), 1);
    graph::GraphSample g;
    g.points_per_node = 8;
    const Prediction p = model.Predict(g);
    EXPECT_EQ(p.nodes, 0u);
    EXPECT_TRUE(p.class_probs.empty());
}

TEST(ModelTest, CompactConfigFitsTheSizeBudget) {
    const Model model = Model::Create(CompactConfig(), 1);
    // 4 bytes per parameter; the issue allows 40 MB for the shipped file.
    EXPECT_LT(model.ParameterCount() * 4, 40'000'000);
    EXPECT_GT(model.ParameterCount(), 1'000'000);
}

class ModelFileTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = sgf::testing::FreshTempDir(
            "gnn-model", ::testing::UnitTest::GetInstance()->current_test_info()->name());
        path_ = (dir_ / "m").string();
        Model::Create(TinyConfig(), 4).Save(path_, R"({"id": "toy-model", "note": "test"})");
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string Weights() const { return path_ + ".pt"; }
    std::string Meta() const { return path_ + ".json"; }
    nlohmann::json ReadMeta() const { return nlohmann::json::parse(io::ReadTextFile(Meta())); }
    void WriteMeta(const nlohmann::json& j) const { sgf::test::WriteText(Meta(), j.dump()); }
    std::string LoadError(const std::string& path) const {
        try {
            Model::Load(path);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    }
    fs::path dir_;
    std::string path_;
};

TEST_F(ModelFileTest, SaveAndLoadGiveTheSamePredictions) {
    const Model original = Model::Create(TinyConfig(), 4);
    const Model loaded = Model::Load(Weights());
    EXPECT_EQ(loaded.id(), "toy-model");
    EXPECT_EQ(loaded.config().node_dim, TinyConfig().node_dim);
    const nlohmann::json meta = nlohmann::json::parse(loaded.metadata());
    EXPECT_EQ(meta.at("note"), "test");
    EXPECT_EQ(meta.at("labels").at("classes").size(), 20u);
    const graph::GraphSample g = ToyGraph(5, 40, 9);
    const Prediction a = original.Predict(g), b = Model::Load(Meta()).Predict(g);
    ASSERT_EQ(a.class_probs.size(), b.class_probs.size());
    for (std::size_t k = 0; k < a.class_probs.size(); ++k) {
        EXPECT_FLOAT_EQ(a.class_probs[k], b.class_probs[k]);
    }
    EXPECT_EQ(loaded.Predict(g).predicate_probs, b.predicate_probs);
}

TEST_F(ModelFileTest, TruncatedWeightsAreNamed) {
    sgf::test::TruncateFile(Weights(), sgf::test::FileSize(Weights()) / 2);
    const std::string e = LoadError(path_);
    EXPECT_NE(e.find(Weights()), std::string::npos) << e;
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
}

TEST_F(ModelFileTest, CorruptWeightsFailTheChecksum) {
    std::vector<std::uint8_t> bytes;
    {
        std::ifstream in(Weights(), std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    bytes[bytes.size() / 2] ^= 0x5a;
    sgf::test::WriteFileBytes(Weights(), bytes);
    const std::string e = LoadError(path_);
    EXPECT_NE(e.find("checksum"), std::string::npos) << e;
}

TEST_F(ModelFileTest, WrongArchitectureIsReported) {
    nlohmann::json meta = ReadMeta();
    meta["network"]["node_dim"] = 48;  // weights were saved for 40
    WriteMeta(meta);
    const std::string e = LoadError(path_);
    EXPECT_NE(e.find("do not fit the architecture"), std::string::npos) << e;
}

TEST_F(ModelFileTest, ForeignLabelSetsAreRefused) {
    nlohmann::json meta = ReadMeta();
    meta["labels"]["classes"][14] = "fridge";
    WriteMeta(meta);
    EXPECT_NE(LoadError(path_).find("label sets differ"), std::string::npos);
}

TEST_F(ModelFileTest, MissingAndMalformedMetadata) {
    EXPECT_NE(LoadError((dir_ / "nothing").string()).find("cannot open"), std::string::npos);
    sgf::test::WriteText(Meta(), "{\"format\": \"sgfusion-mo");
    EXPECT_NE(LoadError(path_).find("not valid JSON"), std::string::npos);
    sgf::test::WriteText(Meta(), "{\"format\": \"something else\"}");
    EXPECT_NE(LoadError(path_).find("not a SceneGraphFusion model"), std::string::npos);
}

TEST(ModelFilesTest, AcceptsEitherName) {
    EXPECT_EQ(ModelFiles("a/b.pt"), std::make_pair(std::string("a/b.pt"), std::string("a/b.json")));
    EXPECT_EQ(ModelFiles("a/b.json"),
              std::make_pair(std::string("a/b.pt"), std::string("a/b.json")));
    EXPECT_EQ(ModelFiles("a/b"), std::make_pair(std::string("a/b.pt"), std::string("a/b.json")));
}

}  // namespace
}  // namespace sgf::gnn
