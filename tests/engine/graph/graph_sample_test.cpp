// The binary cache of extracted graphs: round trip and clear errors on damaged files.
#include "engine/graph/graph_sample.h"

#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/engine/gnn/toy_graphs.h"
#include "tests/support/cli.h"
#include "tests/support/fixtures.h"

namespace sgf::graph {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const std::string& path) {
    try {
        ReadGraphSamples(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(GraphSampleCacheTest, RoundTripKeepsEveryField) {
    const fs::path dir = sgf::testing::FreshTempDir("graph-cache", "roundtrip");
    GraphSample a = sgf::testing::ToyGraph(5, 16, 3);
    a.frame = 120;
    a.surfel_segment = {1, 1, 2, 5};
    a.surfel_instance = {3, 0, 3, 7};
    a.surfel_position = {0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3.5f};
    a.instance_class = {0, 4, 4, 1};
    GraphSample b = sgf::testing::ToyGraph(2, 4, 4);
    b.node_class.clear();  // unlabelled graphs are allowed
    b.node_instance.clear();
    b.edge_predicates.clear();
    const std::string path = (dir / "x.graphs").string();
    WriteGraphSamples(path, {a, b});
    const std::vector<GraphSample> back = ReadGraphSamples(path);
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[0].scan_id, "toy");
    EXPECT_EQ(back[0].frame, 120);
    EXPECT_EQ(back[0].node_ids, a.node_ids);
    EXPECT_EQ(back[0].points, a.points);
    EXPECT_EQ(back[0].node_geometry, a.node_geometry);
    EXPECT_EQ(back[0].edge_from, a.edge_from);
    EXPECT_EQ(back[0].edge_descriptor, a.edge_descriptor);
    EXPECT_EQ(back[0].node_class, a.node_class);
    EXPECT_EQ(back[0].edge_predicates, a.edge_predicates);
    EXPECT_EQ(back[0].surfel_instance, a.surfel_instance);
    EXPECT_EQ(back[0].surfel_position, a.surfel_position);
    EXPECT_EQ(back[0].instance_class, a.instance_class);
    EXPECT_FALSE(back[1].labelled());
    EXPECT_EQ(back[1].nodes(), 2u);
    fs::remove_all(dir);
}

TEST(GraphSampleCacheTest, DamagedFilesAreNamed) {
    const fs::path dir = sgf::testing::FreshTempDir("graph-cache", "damaged");
    const std::string path = (dir / "x.graphs").string();
    WriteGraphSamples(path, {sgf::testing::ToyGraph(4, 16, 1)});
    const std::size_t size = sgf::test::FileSize(path);
    sgf::test::TruncateFile(path, size - 10);
    std::string e = ErrorOf(path);
    EXPECT_NE(e.find(path), std::string::npos) << e;
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
    sgf::test::WriteText(path, "not a cache at all, just text");
    EXPECT_NE(ErrorOf(path).find("not a graph cache"), std::string::npos);
    EXPECT_NE(ErrorOf((dir / "missing").string()).find("cannot open"), std::string::npos);
    fs::remove_all(dir);
}

TEST(GraphSampleCacheTest, SurfelPositionsMustMatchTheSurfels) {
    const fs::path dir = sgf::testing::FreshTempDir("graph-cache", "positions");
    const std::string path = (dir / "x.graphs").string();
    GraphSample g = sgf::testing::ToyGraph(3, 8, 1);
    g.surfel_segment = {1, 2};
    g.surfel_instance = {1, 1};
    g.surfel_position = {0, 0, 0, 1, 1};  // 5 numbers for 2 surfels
    WriteGraphSamples(path, {g});
    EXPECT_NE(ErrorOf(path).find("inconsistent sizes"), std::string::npos) << ErrorOf(path);
    fs::remove_all(dir);
}

TEST(GraphSampleCacheTest, OutOfRangeEdgesAreRefused) {
    const fs::path dir = sgf::testing::FreshTempDir("graph-cache", "range");
    const std::string path = (dir / "x.graphs").string();
    GraphSample g = sgf::testing::ToyGraph(3, 8, 1);
    g.edge_to[2] = 9;
    WriteGraphSamples(path, {g});
    EXPECT_NE(ErrorOf(path).find("out of range"), std::string::npos);
    fs::remove_all(dir);
}

TEST(NodeGeometryTest, LogsOfClampedSides) {
    SegmentProperties p;
    p.std_m = {0.1f, 0.2f, 0.0f};
    p.bbox.min_m = {0, 0, 0};
    p.bbox.max_m = {2.0f, 0.5f, 0.0f};  // flat: z clamped to 1 mm
    const auto g = NodeGeometry(p, 1e-3f);
    EXPECT_FLOAT_EQ(g[0], 0.1f);
    EXPECT_NEAR(g[3], std::log(2.0f), 1e-6);
    EXPECT_NEAR(g[5], std::log(1e-3f), 1e-5);
    EXPECT_NEAR(g[6], std::log(2.0f * 0.5f * 1e-3f), 1e-5);
    EXPECT_NEAR(g[7], std::log(2.0f), 1e-6);
}

}  // namespace
}  // namespace sgf::graph

namespace sgf::graph {
namespace {

TEST(SubsampleEdgesTest, KeepsPairsTogetherAndAboutTheShare) {
    const GraphSample g = sgf::testing::ToyGraph(30, 4, 1);  // 870 directed edges
    const GraphSample half = SubsampleEdges(g, 0.5, 17);
    EXPECT_EQ(half.nodes(), g.nodes());
    EXPECT_NEAR(static_cast<double>(half.edges()) / g.edges(), 0.5, 0.08);
    std::set<std::pair<int, int>> kept;
    for (std::size_t e = 0; e < half.edges(); ++e)
        kept.insert({half.edge_from[e], half.edge_to[e]});
    for (const auto& [a, b] : kept) EXPECT_TRUE(kept.count({b, a})) << a << "-" << b;
    EXPECT_EQ(half.edge_predicates.size(), half.edges() * io::kNumPredicates);
    EXPECT_EQ(SubsampleEdges(g, 0.5, 17).edge_from, half.edge_from);  // deterministic
    EXPECT_EQ(SubsampleEdges(g, 1.0, 17).edges(), g.edges());
}

}  // namespace
}  // namespace sgf::graph
