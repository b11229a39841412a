// Training: the loss falls and the classes become separable on toy graphs; runs are
// deterministic for a seed; configurations round-trip through JSON.
#include "engine/gnn/trainer.h"

#include <numeric>

#include <gtest/gtest.h>

#include "tests/engine/gnn/toy_graphs.h"

namespace sgf::gnn {
namespace {

using sgf::testing::TinyConfig;
using sgf::testing::ToyGraph;

TrainConfig ToyTraining(int steps, std::uint64_t seed) {
    TrainConfig c;
    c.network = TinyConfig();
    c.epochs = 1000;
    c.max_steps = steps;
    c.seed = seed;
    c.max_nodes = 9;
    return c;
}

std::vector<graph::GraphSample> ToySet(int graphs, std::uint64_t seed) {
    std::vector<graph::GraphSample> set;
    for (int k = 0; k < graphs; ++k) set.push_back(ToyGraph(6 + k % 4, 48, seed + k));
    return set;
}

double Mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
    return std::accumulate(v.begin() + static_cast<long>(from), v.begin() + static_cast<long>(to),
                           0.0) /
           static_cast<double>(to - from);
}

TEST(TrainerTest, LossFallsAndAccuracyBeatsChance) {
    const auto train = ToySet(8, 100), val = ToySet(3, 900);
    const TrainResult r = Train(train, val, ToyTraining(300, 1));
    ASSERT_EQ(r.step_loss.size(), 300u);
    const double first = Mean(r.step_loss, 0, 30), last = Mean(r.step_loss, 270, 300);
    EXPECT_LT(last, 0.5 * first) << "first " << first << " last " << last;
    const EpochLog v = Validate(r.model, val, ToyTraining(300, 1), CountLabels(train));
    // Three classes: chance is 1/3 for objects; same part vs none for predicates.
    EXPECT_GT(v.val_object_r1, 0.9);
    EXPECT_GT(v.val_predicate_r1, 0.9);
    EXPECT_FALSE(r.log.empty());
    EXPECT_GE(r.best_epoch, 1);
}

TEST(TrainerTest, SameSeedSameRun) {
    const auto train = ToySet(4, 7);
    const TrainResult a = Train(train, {}, ToyTraining(25, 3));
    const TrainResult b = Train(train, {}, ToyTraining(25, 3));
    const TrainResult c = Train(train, {}, ToyTraining(25, 4));
    EXPECT_EQ(a.step_loss, b.step_loss);
    EXPECT_NE(a.step_loss, c.step_loss);
    const graph::GraphSample g = ToyGraph(5, 48, 77);
    EXPECT_EQ(a.model.Predict(g).class_probs, b.model.Predict(g).class_probs);
}

TEST(TrainerTest, WithoutPredicateLossOnlyClassesLearn) {
    const auto train = ToySet(6, 300);
    TrainConfig c = ToyTraining(300, 2);
    c.predicate_loss = false;
    const TrainResult r = Train(train, {}, c);
    const EpochLog v = Validate(r.model, ToySet(2, 901), c, CountLabels(train));
    EXPECT_GT(v.val_object_r1, 0.9);
}

TEST(TrainerTest, InitStartsFromTheGivenWeights) {
    const auto train = ToySet(6, 500);
    const TrainResult first = Train(train, {}, ToyTraining(200, 5));
    TrainConfig other = ToyTraining(20, 6);
    other.network.node_dim = 64;  // ignored: the init model's architecture is used
    const TrainResult resumed = Train(train, {}, other, {}, {}, &first.model);
    const TrainResult fresh = Train(train, {}, ToyTraining(20, 6));
    EXPECT_EQ(resumed.model.config().node_dim, TinyConfig().node_dim);
    EXPECT_LT(Mean(resumed.step_loss, 0, 10), 0.5 * Mean(fresh.step_loss, 0, 10));

    // The same from a model file (the way `sgfusion train --init` starts).
    const std::string path = ::testing::TempDir() + "/sgf-trainer-init";
    first.model.Save(path, "{}");
    const Model loaded = Model::Load(path);
    const TrainResult from_file = Train(train, {}, other, {}, {}, &loaded);
    EXPECT_LT(Mean(from_file.step_loss, 0, 10), 0.5 * Mean(fresh.step_loss, 0, 10));
}

TEST(TrainerTest, RefusesUnlabelledData) {
    graph::GraphSample g = ToyGraph(4, 48, 1);
    g.node_class.assign(g.nodes(), graph::kUnknownClass);
    EXPECT_THROW(Train({g}, {}, ToyTraining(5, 1)), std::invalid_argument);
}

TEST(TrainerTest, CountLabelsSkipsIgnoredEdges) {
    graph::GraphSample g = ToyGraph(3, 8, 1);  // 6 directed edges, none same part
    g.edge_predicates[0] = graph::kEdgeIgnored;
    const LabelCounts c = CountLabels({g});
    EXPECT_EQ(c.nodes, 3);
    EXPECT_EQ(c.edges, 6);
    EXPECT_EQ(c.labelled_edges, 5);
    EXPECT_EQ(c.classes[io::kFloorClass], 1);
    EXPECT_EQ(c.predicates[io::kSamePart], 0);
}

TEST(TrainConfigTest, JsonRoundTripAndErrors) {
    TrainConfig c;
    c.network = PaperConfig();
    c.network.attention = Attention::kGat;
    c.epochs = 7;
    c.predicate_loss = false;
    const TrainConfig back = TrainConfigFromJson(TrainConfigToJson(c));
    EXPECT_EQ(back.network.attention, Attention::kGat);
    EXPECT_EQ(back.network.node_dim, PaperConfig().node_dim);
    EXPECT_EQ(back.epochs, 7);
    EXPECT_FALSE(back.predicate_loss);
    EXPECT_THROW(TrainConfigFromJson(R"({"epochz": 3})"), std::invalid_argument);
    EXPECT_THROW(TrainConfigFromJson(R"({"network": {"heads": 3}})"), std::invalid_argument);
    EXPECT_THROW(TrainConfigFromJson(R"({"network": {"attention": "lstm"}})"),
                 std::invalid_argument);
    EXPECT_EQ(TrainConfigFromJson(R"({"network": {"name": "paper"}})").network.heads, 8);
}

}  // namespace
}  // namespace sgf::gnn
