// Instances from `same part`: edges between same-class ends join segments, by average linkage
// (the default) or union-find over the confident edges (the paper's components).
#include "engine/graph/instances.h"

#include <algorithm>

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

// Two objects of one class side by side, three segments each (two curtain panels on one rod):
// every edge inside an object is confident, and of the nine edges between them one is just
// above 0.5, the others low.
struct SideBySide {
    std::vector<SegmentId> ids = Ids({1, 2, 3, 4, 5, 6});
    std::vector<int> cls = std::vector<int>(6, 15);
    std::vector<SamePartEdge> edges;
    SideBySide() {
        for (int a : {0, 3}) {
            for (int k = 0; k < 3; ++k) {
                for (int l = k + 1; l < 3; ++l) edges.push_back({a + k, a + l, 0.9f});
            }
        }
        for (int k = 0; k < 3; ++k) {
            for (int l = 3; l < 6; ++l) edges.push_back({k, l, k == 2 && l == 3 ? 0.55f : 0.2f});
        }
    }
};

TEST(InstancesTest, AverageLinkageKeepsApartObjectsThatOneEdgeWouldJoin) {
    const SideBySide s;
    EXPECT_EQ(InstancesFromSamePart(s.ids, s.cls, s.edges, 0.5f, InstanceRule::kComponents),
              Ids({1, 1, 1, 1, 1, 1}));
    EXPECT_EQ(InstancesFromSamePart(s.ids, s.cls, s.edges, 0.5f, InstanceRule::kAverageLinkage),
              Ids({1, 1, 1, 4, 4, 4}));
    EXPECT_EQ(InstancesFromSamePart(s.ids, s.cls, s.edges), Ids({1, 1, 1, 4, 4, 4}))
        << "average linkage is the default";
}

TEST(InstancesTest, AverageLinkageJoinsGroupsWhenMostEdgesBetweenThemAgree) {
    SideBySide s;
    // Five of the nine edges between the two objects now say same part: mean (5 * 0.8 + 0.55 +
    // 3 * 0.2) / 9 = 0.57.
    for (std::size_t e = 6; e < 11; ++e) s.edges[e].probability = 0.8f;
    EXPECT_EQ(InstancesFromSamePart(s.ids, s.cls, s.edges), Ids({1, 1, 1, 1, 1, 1}));
    EXPECT_EQ(InstancesFromSamePart(s.ids, s.cls, s.edges, 0.6f), Ids({1, 1, 1, 4, 4, 4}));
}

TEST(InstancesTest, AverageLinkageCountsEachDirectionAndIgnoresOtherClasses) {
    const auto ids = Ids({7, 3, 9});
    // 7-3: 0.7 one way, 0.2 the other (mean 0.45); 3-9 confident but of another class.
    const std::vector<SamePartEdge> edges = {{0, 1, 0.7f}, {1, 0, 0.2f}, {1, 2, 0.99f}};
    EXPECT_EQ(InstancesFromSamePart(ids, {4, 4, 5}, edges), Ids({7, 3, 9}));
    EXPECT_EQ(InstancesFromSamePart(ids, {4, 4, 5}, edges, 0.5f, InstanceRule::kComponents),
              Ids({3, 3, 9}));
    EXPECT_EQ(InstancesFromSamePart(ids, {4, 4, 4}, edges), Ids({7, 3, 3}))
        << "3-9 joins (0.99); 7 does not join the pair, (0.7 + 0.2) / 2 is below 0.5";
}

TEST(InstancesTest, AverageLinkageDoesNotDependOnTheOrderOfTheEdges) {
    SideBySide s;
    s.edges.push_back({1, 4, 0.85f});  // now two confident edges between the objects
    const auto expected = InstancesFromSamePart(s.ids, s.cls, s.edges);
    std::vector<SamePartEdge> reversed(s.edges.rbegin(), s.edges.rend());
    EXPECT_EQ(InstancesFromSamePart(s.ids, s.cls, reversed), expected);
    std::vector<SamePartEdge> rotated = s.edges;
    std::rotate(rotated.begin(), rotated.begin() + 5, rotated.end());
    EXPECT_EQ(InstancesFromSamePart(s.ids, s.cls, rotated), expected);
}

TEST(InstancesTest, RuleNamesRoundTrip) {
    for (InstanceRule r : {InstanceRule::kAverageLinkage, InstanceRule::kComponents}) {
        InstanceRule back = r == InstanceRule::kComponents ? InstanceRule::kAverageLinkage
                                                           : InstanceRule::kComponents;
        ASSERT_TRUE(ParseInstanceRule(InstanceRuleName(r), &back));
        EXPECT_EQ(back, r);
    }
    InstanceRule r = InstanceRule::kComponents;
    EXPECT_FALSE(ParseInstanceRule("single", &r));
    EXPECT_EQ(r, InstanceRule::kComponents);
}

}  // namespace
}  // namespace sgf::graph
