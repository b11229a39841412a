#include "engine/export/graph_layout.h"

#include <cmath>

#include <gtest/gtest.h>

namespace sgf::exporter {
namespace {

// A ring of `n` nodes with a few chords, hints on a small circle.
void Ring(int n, std::vector<LayoutNode>* nodes, std::vector<std::pair<int, int>>* edges) {
    for (int i = 1; i <= n; ++i) {
        const float a = static_cast<float>(i) * 0.7f;
        nodes->push_back({i, Eigen::Vector2f(50.0f * std::cos(a), 50.0f * std::sin(a))});
        edges->push_back({i, i % n + 1});
        if (i % 4 == 0) edges->push_back({i, (i + n / 2) % n + 1});
    }
}

TEST(GraphLayoutTest, PlacesEveryNodeApartAndDeterministically) {
    std::vector<LayoutNode> nodes;
    std::vector<std::pair<int, int>> edges;
    Ring(16, &nodes, &edges);
    const auto a = LayoutGraph(nodes, edges, {});
    const auto b = LayoutGraph(nodes, edges, {});
    ASSERT_EQ(a.size(), 16u);
    for (const auto& [id, p] : a) {
        EXPECT_EQ(p, b.at(id)) << id;
        for (const auto& [other, q] : a) {
            if (other != id) {
                EXPECT_GT((p - q).norm(), 10.0f) << id << " " << other;
            }
        }
    }
    EXPECT_TRUE(LayoutGraph({}, {}, {}).empty());
}

TEST(GraphLayoutTest, AddingANodeSeededByThePreviousLayoutMovesTheOthersLittle) {
    std::vector<LayoutNode> nodes;
    std::vector<std::pair<int, int>> edges;
    Ring(16, &nodes, &edges);
    const auto before = LayoutGraph(nodes, edges, {});
    float extent = 0.0f;
    for (const auto& [id, p] : before) extent = std::max(extent, p.norm());
    // Other hints for the old nodes: only the previous positions can keep them in place.
    for (LayoutNode& n : nodes) n.hint_pt = Eigen::Vector2f(-n.hint_pt.y(), 3.0f * n.hint_pt.x());
    nodes.push_back({17, Eigen::Vector2f::Zero()});
    edges.push_back({17, 3});
    const auto seeded = LayoutGraph(nodes, edges, before);
    ASSERT_EQ(seeded.size(), 17u);
    // Graphviz may translate the whole picture: compare positions relative to node 1.
    float moved = 0.0f;
    for (const auto& [id, p] : before) {
        moved = std::max(moved, ((seeded.at(id) - seeded.at(1)) - (p - before.at(1))).norm());
    }
    EXPECT_LT(moved, 0.35f * extent) << "the layout jumped";
}

}  // namespace
}  // namespace sgf::exporter
