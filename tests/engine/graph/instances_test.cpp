// Instances from `same part`: union-find over confident edges between same-class ends.
#include "engine/graph/instances.h"

#include <gtest/gtest.h>

namespace sgf::graph {
namespace {

std::vector<SegmentId> Ids(std::initializer_list<int> v) {
    std::vector<SegmentId> out;
    for (int x : v) out.push_back(SegmentId(x));
    return out;
}

TEST(InstancesTest, JoinsConfidentSameClassEdgesAndNamesBySmallestId) {
    const auto ids = Ids({9, 4, 7, 2, 5});
    const std::vector<int> cls = {3, 3, 3, 6, 6};
    const std::vector<SamePartEdge> edges = {
        {0, 1, 0.9f},   // 9-4 same class, confident
        {1, 2, 0.6f},   // 4-7 confident
        {2, 3, 0.99f},  // 7-2 different classes: never joined
        {3, 4, 0.3f},   // 2-5 not confident
    };
    const auto inst = InstancesFromSamePart(ids, cls, edges, 0.5f);
    EXPECT_EQ(inst, Ids({4, 4, 4, 2, 5}));
}

TEST(InstancesTest, ThresholdMatters) {
    const auto ids = Ids({1, 2});
    const std::vector<int> cls = {0, 0};
    EXPECT_EQ(InstancesFromSamePart(ids, cls, {{0, 1, 0.7f}}, 0.5f), Ids({1, 1}));
    EXPECT_EQ(InstancesFromSamePart(ids, cls, {{0, 1, 0.7f}}, 0.8f), Ids({1, 2}));
}

TEST(InstancesTest, ChainsMergeTransitively) {
    const auto ids = Ids({50, 40, 30, 20, 10});
    const std::vector<int> cls(5, 2);
    std::vector<SamePartEdge> edges;
    for (int k = 0; k + 1 < 5; ++k) edges.push_back({k, k + 1, 1.0f});
    EXPECT_EQ(InstancesFromSamePart(ids, cls, edges), Ids({10, 10, 10, 10, 10}));
}

}  // namespace
}  // namespace sgf::graph
