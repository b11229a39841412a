// The per-layer feature cache against a full forward pass of the same graph, for every
// attention variant: feeding one node, feeding it again unchanged, removing a node and an
// edge, adding a node.
#include "engine/gnn/incremental.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <numeric>

#include <gtest/gtest.h>

#include "tests/engine/gnn/toy_graphs.h"
#include "tests/support/update_outputs.h"

namespace sgf::gnn {
namespace {

using graph::SegmentPair;
using sgf::test::MaxDifference;
using sgf::testing::TinyConfig;
using sgf::testing::ToyGraph;

/// Nodes 1..n (rows of ToyGraph(n, ...)) joined when their indices differ by at most 2: a
/// chain, so that two hops from one node stay a part of the graph.
struct ChainGraph {
    graph::GraphSample nodes;
    std::vector<SegmentPair> edges;
};

ChainGraph MakeChain(int n, std::uint64_t seed) {
    ChainGraph c{ToyGraph(n, 40, seed), {}};
    for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
            if (a != b && std::abs(a - b) <= 2)
                c.edges.push_back({SegmentId(a + 1), SegmentId(b + 1)});
        }
    }
    return c;
}

/// The sample of the rows `rows` of `g` (nodes only).
graph::GraphSample Rows(const graph::GraphSample& g, const std::vector<int>& rows) {
    graph::GraphSample s;
    s.points_per_node = g.points_per_node;
    const std::size_t pc = static_cast<std::size_t>(g.points_per_node) * graph::kPointChannels;
    for (int r : rows) {
        const auto i = static_cast<std::size_t>(r);
        s.node_ids.push_back(g.node_ids[i]);
        s.node_surfels.push_back(g.node_surfels[i]);
        s.points.insert(s.points.end(), g.points.begin() + static_cast<long>(i * pc),
                        g.points.begin() + static_cast<long>((i + 1) * pc));
        const auto geo = g.node_geometry.begin() + static_cast<long>(i * graph::kNodeGeometrySize);
        s.node_geometry.insert(s.node_geometry.end(), geo, geo + graph::kNodeGeometrySize);
    }
    return s;
}

/// An update over `nodes` and the chain's edges between them; descriptors from the ids.
UpdateInput Input(const std::vector<SegmentId>& nodes, const std::vector<SegmentPair>& edges,
                  graph::GraphSample fed) {
    UpdateInput in;
    in.nodes = nodes;
    in.fed = std::move(fed);
    for (const auto& e : edges) {
        if (!std::binary_search(nodes.begin(), nodes.end(), e.first) ||
            !std::binary_search(nodes.begin(), nodes.end(), e.second)) {
            continue;
        }
        in.edges.push_back(e);
        for (int k = 0; k < graph::kEdgeDescriptorSize; ++k) {
            const float d =
                static_cast<float>(e.first.value()) - static_cast<float>(e.second.value());
            in.descriptors.push_back(k == 0 ? d : 0.1f * static_cast<float>(k));
        }
    }
    return in;
}

class IncrementalAttentionTest : public ::testing::TestWithParam<Attention> {};

TEST_P(IncrementalAttentionTest, UpdatesEqualAFullForwardPassOfTheSameGraph) {
    const Model model = Model::Create(TinyConfig(GetParam()), 11);
    const bool kept_messages = GetParam() == Attention::kFat || GetParam() == Attention::kNone;
    EXPECT_EQ(model.PerEdgeMessages(), kept_messages);
    const int n = 12;
    ChainGraph chain = MakeChain(n, 4);
    IncrementalPredictor predictor(model);
    std::vector<SegmentId> ids = chain.nodes.node_ids;

    // 1. Everything new.
    std::vector<int> all(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
    UpdateOutput out = predictor.Update(Input(ids, chain.edges, Rows(chain.nodes, all)));
    EXPECT_EQ(out.nodes.size(), static_cast<std::size_t>(n));
    EXPECT_LE(MaxDifference(predictor.Current(), predictor.Recompute()), 1e-5);
    // Every node has edges, so the pieces multiply exactly what a full forward pass does.
    const std::int64_t full_products = predictor.Recompute().stats.multiply_adds;
    EXPECT_GT(full_products, 0);
    EXPECT_EQ(out.stats.multiply_adds, full_products);

    // 2. Node 5 (row 4) seen again with other points: only what lies within two hops changes.
    const graph::GraphSample other = ToyGraph(n, 40, 99);
    out = predictor.Update(Input(ids, chain.edges, Rows(other, {4})));
    EXPECT_EQ(out.stats.node_features, 1);
    EXPECT_EQ(out.stats.edge_features, 8);  // the 2 x 4 edges touching node 5
    for (SegmentId id : out.nodes) EXPECT_LE(std::abs(static_cast<int>(id.value()) - 5), 4) << id;
    EXPECT_LT(out.nodes.size(), static_cast<std::size_t>(n));
    EXPECT_LE(MaxDifference(predictor.Current(), predictor.Recompute()), 1e-5);
    EXPECT_GT(out.stats.multiply_adds, 0);
    EXPECT_LT(out.stats.multiply_adds, full_products / 2);
    // The first layer's node half needs the messages of every incoming edge of nodes 3-7;
    // those from nodes outside 3-7 did not change and come from the cache.
    ASSERT_EQ(out.stats.layer_messages_reused.size(), 2u);
    if (kept_messages) {
        EXPECT_GT(out.stats.layer_messages_reused[0], 0);
    } else {
        EXPECT_EQ(out.stats.layer_messages_reused[0], 0);
    }
    // Each layer multiplies only the nodes whose features changed: the first layer node 5,
    // the second the nodes the first recomputed; their neighbours' terms come from the cache.
    ASSERT_EQ(out.stats.layer_node_terms.size(), 2u);
    if (kept_messages) {
        EXPECT_EQ(out.stats.layer_node_terms[0], 1);
        EXPECT_EQ(out.stats.layer_node_terms[1], out.stats.layer_nodes[0]);
        EXPECT_LT(out.stats.layer_node_terms[1], out.stats.layer_nodes[1]);
    } else {
        EXPECT_EQ(out.stats.layer_node_terms, std::vector<int>(2, 0));
    }

    // 2b. Node 5 fed again with the points it was encoded from (the scheduler's refeed of a
    // segment that did not change, its edges' descriptors the same): nothing is encoded or
    // recomputed, and what the feed reaches is output again from the cache, as in step 2.
    const UpdateOutput step2 = out;
    out = predictor.Update(Input(ids, chain.edges, Rows(other, {4})));
    EXPECT_EQ(out.stats.unchanged_fed, 1);
    EXPECT_EQ(out.stats.node_features, 0);
    EXPECT_EQ(out.stats.edge_features, 0);
    EXPECT_EQ(out.stats.layer_nodes, std::vector<int>(2, 0));
    EXPECT_EQ(out.stats.class_predictions, 0);
    EXPECT_EQ(out.stats.multiply_adds, 0);
    EXPECT_EQ(out.nodes, step2.nodes);
    EXPECT_EQ(out.edges, step2.edges);
    EXPECT_EQ(MaxDifference(out, step2), 0.0);
    // With node 10 changed in the same update, only node 10 is encoded.
    out = predictor.Update(Input(ids, chain.edges, Rows(other, {4, 9})));
    EXPECT_EQ(out.stats.unchanged_fed, 1);
    EXPECT_EQ(out.stats.node_features, 1);
    EXPECT_EQ(out.stats.edge_features, 8);  // the edges touching node 10
    for (SegmentId id : out.nodes) {
        const int v = static_cast<int>(id.value());
        EXPECT_TRUE(std::abs(v - 5) <= 4 || std::abs(v - 10) <= 4) << id;
    }
    EXPECT_LE(MaxDifference(predictor.Current(), predictor.Recompute()), 1e-5);

    // 3. Node 8 leaves, the edges 1 <-> 2 go, node 13 arrives next to nodes 11 and 12.
    std::vector<SegmentPair> edges;
    for (const auto& e : chain.edges) {
        if (std::min(e.first.value(), e.second.value()) == 1 &&
            std::max(e.first.value(), e.second.value()) == 2) {
            continue;
        }
        edges.push_back(e);
    }
    const SegmentId added(13);
    for (SegmentId near : {SegmentId(11), SegmentId(12)}) {
        edges.push_back({added, near});
        edges.push_back({near, added});
    }
    std::sort(edges.begin(), edges.end());
    std::vector<SegmentId> present;
    for (SegmentId id : ids) {
        if (id != SegmentId(8)) present.push_back(id);
    }
    present.push_back(added);
    graph::GraphSample fed = Rows(other, {0});  // the new node's points: another row's
    fed.node_ids[0] = added;
    out = predictor.Update(Input(present, edges, std::move(fed)));
    EXPECT_EQ(predictor.nodes(), present.size());
    EXPECT_EQ(out.stats.node_features, 1);
    EXPECT_LE(MaxDifference(predictor.Current(), predictor.Recompute()), 1e-5);
    const UpdateOutput now = predictor.Current();
    EXPECT_TRUE(std::find(now.nodes.begin(), now.nodes.end(), SegmentId(8)) == now.nodes.end());
    EXPECT_TRUE(std::find(now.edges.begin(), now.edges.end(),
                          SegmentPair{SegmentId(1), SegmentId(2)}) == now.edges.end());
}

// Checkpoints copy the predictor, whose entries link to each other by pointer: a copy must link
// its own. After the original is gone, a copy (and an assigned one) update as it would have.
TEST_P(IncrementalAttentionTest, ACopyUpdatesAsTheOriginalWould) {
    const Model model = Model::Create(TinyConfig(GetParam()), 11);
    const int n = 10;
    const ChainGraph chain = MakeChain(n, 4);
    const std::vector<SegmentId> ids = chain.nodes.node_ids;
    std::vector<int> all(static_cast<std::size_t>(n));
    std::iota(all.begin(), all.end(), 0);
    const UpdateInput first = Input(ids, chain.edges, Rows(chain.nodes, all));
    IncrementalPredictor reference(model);
    (void)reference.Update(first);
    auto original = std::make_unique<IncrementalPredictor>(model);
    (void)original->Update(first);
    IncrementalPredictor copy(*original);
    IncrementalPredictor assigned(model);
    assigned = *original;
    original.reset();

    // Node 5 changes (the layers walk the links), then node 9 leaves (the edges change).
    std::vector<SegmentId> present;
    for (SegmentId id : ids) {
        if (id != SegmentId(9)) present.push_back(id);
    }
    const graph::GraphSample other = ToyGraph(n, 40, 99);
    const std::vector<UpdateInput> steps = {Input(ids, chain.edges, Rows(other, {4})),
                                            Input(present, chain.edges, Rows(other, {2}))};
    for (const UpdateInput& step : steps) {
        const UpdateOutput expected = reference.Update(step);
        ASSERT_GT(expected.nodes.size(), 1u);
        for (IncrementalPredictor* p : {&copy, &assigned}) {
            const UpdateOutput out = p->Update(step);
            EXPECT_EQ(out.nodes, expected.nodes);
            EXPECT_EQ(out.edges, expected.edges);
            EXPECT_EQ(out.stats.multiply_adds, expected.stats.multiply_adds);
            EXPECT_EQ(MaxDifference(out, expected), 0.0);
            EXPECT_EQ(p->nodes(), step.nodes.size());
            EXPECT_LE(MaxDifference(p->Current(), p->Recompute()), 1e-5);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AllAttentions, IncrementalAttentionTest,
                         ::testing::Values(Attention::kFat, Attention::kNone, Attention::kSdpa,
                                           Attention::kGat),
                         [](const auto& info) { return AttentionName(info.param); });

}  // namespace
}  // namespace sgf::gnn
