// The graph layer on the real 7-Scenes sample: the incremental graph stays equal to one rebuilt
// from scratch while InSeg adds, grows, merges and removes segments.
#include <gtest/gtest.h>

#include "engine/graph/scene_graph.h"
#include "engine/io/frame_source.h"
#include "engine/recon/inseg.h"
#include "tests/engine/graph/graph_test_util.h"
#include "tests/support/fixtures.h"

namespace sgf::graph {
namespace {

TEST(SceneGraphRealDataTest, IncrementalEqualsRebuildOnRedKitchen) {
    auto source = io::OpenFrameSource(sgf::test::SharedDataDir() + "/7scenes-redkitchen-50");
    recon::InSeg inseg;
    SceneGraph g;
    int merges = 0, recomputed = 0, checks = 0;
    for (std::size_t i = 0; i < source->Size(); ++i) {
        inseg.ProcessFrame(source->Read(i));
        const GraphUpdate u = g.ApplyFrame(inseg);
        merges += static_cast<int>(u.merged.size());
        recomputed += static_cast<int>(u.added.size() + u.updated.size());
        if (i % 7 != 6 && i + 1 != source->Size()) continue;
        ++checks;
        SceneGraph ref;
        ref.Rebuild(inseg.map(), g.frame());
        ASSERT_EQ(g.nodes().size(), ref.nodes().size()) << "frame " << i;
        for (const auto& [id, p] : ref.nodes()) {
            ASSERT_NE(g.Node(id), nullptr) << "frame " << i << " node " << id;
            ASSERT_TRUE(test::SameNode(*g.Node(id), p)) << "frame " << i << " node " << id;
        }
        ASSERT_EQ(g.Edges(), ref.Edges()) << "frame " << i;
    }
    EXPECT_GE(checks, 7);
    EXPECT_GT(merges, 0) << "the sample should exercise merges";
    // Only changed segments are recomputed: fewer than all nodes every frame.
    EXPECT_LT(recomputed, static_cast<int>(source->Size() * g.nodes().size()));
    EXPECT_GE(g.nodes().size(), 15u);
    EXPECT_GT(g.neighbours().EdgeCount(), g.nodes().size());
    EXPECT_FALSE(g.DueSegments().empty());
    for (const auto& [a, b] : g.Edges()) {
        EXPECT_TRUE(BoxesAreNeighbours(g.Node(a)->bbox, g.Node(b)->bbox, 0.5f));
    }
}

}  // namespace
}  // namespace sgf::graph
