#include "engine/graph/neighbour_graph.h"

#include <random>

#include <gtest/gtest.h>

namespace sgf::graph {
namespace {

Box3f Box(float x0, float y0, float z0, float x1, float y1, float z1) {
    return {{x0, y0, z0}, {x1, y1, z1}};
}

TEST(NeighbourGraphTest, InflatedBoxRule) {
    const Box3f a = Box(0, 0, 0, 1, 1, 1);
    // With 0.5 m on each box, boxes up to 1 m apart connect.
    EXPECT_TRUE(BoxesAreNeighbours(a, Box(1.9f, 0, 0, 2.5f, 1, 1), 0.5f));   // 0.9 m apart
    EXPECT_FALSE(BoxesAreNeighbours(a, Box(2.1f, 0, 0, 2.5f, 1, 1), 0.5f));  // 1.1 m apart
    EXPECT_TRUE(BoxesAreNeighbours(a, Box(-1.9f, 0, 0, -0.9f, 1, 1), 0.5f));
    EXPECT_FALSE(BoxesAreNeighbours(a, Box(0, 0, -2.2f, 1, 1, -1.1f), 0.5f));
    // Apart on one axis only counts: 0.9 m on x and 0.9 m on y still connect (per-axis rule).
    EXPECT_TRUE(BoxesAreNeighbours(a, Box(1.9f, 1.9f, 0, 2, 2, 1), 0.5f));
    EXPECT_FALSE(BoxesAreNeighbours(a, Box(1.9f, 0, 0, 2.5f, 1, 1), 0.4f));
    EXPECT_TRUE(BoxesAreNeighbours(a, Box(0.2f, 0.2f, 0.2f, 0.3f, 0.3f, 0.3f), 0.0f));  // inside
    EXPECT_FALSE(BoxesAreNeighbours(a, Box3f{}, 10.0f));                                // empty box

    NeighbourGraph g(0.5f, 1.0f);
    EXPECT_FALSE(g.Set(SegmentId(1), a));
    EXPECT_TRUE(g.Set(SegmentId(2), Box(1.9f, 0, 0, 2.5f, 1, 1)));
    EXPECT_FALSE(g.Set(SegmentId(3), Box(2.1f + 1.5f, 0, 0, 4, 1, 1)));  // 1.1 m from 2
    ASSERT_EQ(g.Edges().size(), 1u);
    EXPECT_EQ(g.Edges()[0], SegmentPair(SegmentId(1), SegmentId(2)));
    EXPECT_TRUE(g.Set(SegmentId(3), Box(3.4f, 0, 0, 4, 1, 1)));  // moved: 0.9 m from 2
    EXPECT_EQ(g.EdgeCount(), 2u);
    EXPECT_EQ(g.Neighbours(SegmentId(2)), (std::set<SegmentId>{SegmentId(1), SegmentId(3)}));
    EXPECT_TRUE(g.Remove(SegmentId(2)));
    EXPECT_FALSE(g.Remove(SegmentId(2)));
    EXPECT_EQ(g.EdgeCount(), 0u);
    EXPECT_TRUE(g.Neighbours(SegmentId(1)).empty());
}

Box3f RandomBox(std::mt19937& rng, float world_m, float max_size_m) {
    std::uniform_real_distribution<float> pos(-world_m, world_m), size(0.0f, max_size_m);
    Box3f b;
    for (int k = 0; k < 3; ++k) {
        b.min_m[k] = pos(rng);
        b.max_m[k] = b.min_m[k] + size(rng);
    }
    return b;
}

// The grid must give exactly the all-pairs edges, after inserts, moves and removals, whatever
// the cell size (0.05 m forces the oversized-box path; 7 m puts everything in a few cells).
TEST(NeighbourGraphTest, GridEqualsBruteForceOnRandomBoxes) {
    for (float cell : {0.05f, 0.3f, 1.0f, 7.0f}) {
        std::mt19937 rng(17);
        NeighbourGraph g(0.5f, cell);
        std::map<SegmentId, Box3f> boxes;
        for (int step = 0; step < 600; ++step) {
            const SegmentId id(1 + static_cast<int>(rng() % 120));
            if (rng() % 5 == 0) {
                g.Remove(id);
                boxes.erase(id);
            } else {
                const Box3f b = RandomBox(rng, 8.0f, rng() % 10 == 0 ? 4.0f : 0.8f);
                g.Set(id, b);
                boxes[id] = b;
            }
            if (step % 50 == 49) {
                ASSERT_EQ(g.Edges(), BruteForceNeighbours(boxes, 0.5f))
                    << "cell " << cell << " step " << step;
                ASSERT_EQ(g.EdgeCount(), g.Edges().size());
                ASSERT_EQ(g.size(), boxes.size());
            }
        }
        EXPECT_GT(g.EdgeCount(), 20u) << "the test should exercise many edges";
    }
}

}  // namespace
}  // namespace sgf::graph
