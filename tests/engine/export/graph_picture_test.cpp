// graph.dot / .svg / .png through Graphviz: instance boxes, predicate labels, colours.
#include "engine/export/graph_picture.h"

#include <algorithm>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/io/label_set.h"
#include "tests/support/fixtures.h"
#include "tests/support/result_fixture.h"

namespace sgf::exporter {
namespace {

ResultScene Fixture(bool predictions) {
    test::TempDir dir;
    test::WriteResultFixture(dir.path(), {.predictions = predictions});
    return ReadResultDir(dir.path());
}

int Count(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
}

// The body of `subgraph NAME { ... }` in DOT text (clusters hold no nested braces here).
std::string Cluster(const std::string& dot, const std::string& name) {
    const std::size_t start = dot.find("subgraph " + name + " {");
    if (start == std::string::npos) return "";
    return dot.substr(start, dot.find('}', start) - start);
}

TEST(GraphPictureTest, InstanceBoxesAndPredicateLabels) {
    const GraphPictures g = DrawGraph(Fixture(true));
    // One box per instance, the chair's holding both its segments.
    EXPECT_EQ(Count(g.dot, "subgraph cluster_instance_"), 4);
    const std::string chair = Cluster(g.dot, "cluster_instance_3");
    ASSERT_FALSE(chair.empty()) << g.dot;
    EXPECT_NE(chair.find("chair_3"), std::string::npos);
    EXPECT_NE(chair.find("s3"), std::string::npos);
    EXPECT_NE(chair.find("s4"), std::string::npos);
    EXPECT_EQ(chair.find("s5"), std::string::npos);
    // Relationships between instances carry predicate and probability; 2 -> 1 predicts none.
    EXPECT_NE(g.dot.find("s3 -> s1"), std::string::npos);
    EXPECT_NE(g.dot.find("standing on 0.90"), std::string::npos);
    EXPECT_NE(g.dot.find("standing on 0.85"), std::string::npos);
    EXPECT_EQ(g.dot.find("s2 -> s1"), std::string::npos);
    // The chair's own "same part" edge is drawn quietly (dashed, unlabelled).
    const std::size_t same = g.dot.find("s4 -> s3");
    ASSERT_NE(same, std::string::npos);
    EXPECT_NE(g.dot.substr(same, 200).find("dashed"), std::string::npos);
    // Segments filled with their class colour (chair: ScanNet 188,189,34).
    EXPECT_NE(g.dot.find("#bcbd22"), std::string::npos);

    EXPECT_EQ(g.svg.rfind("<?xml", 0), 0u);
    EXPECT_NE(g.svg.find("</svg>"), std::string::npos);
    EXPECT_NE(g.svg.find("standing on 0.90"), std::string::npos);
    ASSERT_GT(g.png.size(), 1000u);
    EXPECT_EQ(std::string(g.png.begin() + 1, g.png.begin() + 4), "PNG");
}

TEST(GraphPictureTest, SegmentsTheNetworkDidNotSeeAreLeftOut) {
    ResultScene scene = Fixture(true);
    // The wall (2) without a prediction, as for a segment under 512 surfels; its only edge
    // (2 -> 1) predicts nothing, so nothing draws it.
    for (SegmentRecord& s : scene.segments) {
        if (s.id == 2) s.class_probs.clear();
    }
    const GraphPictures g = DrawGraph(scene);
    EXPECT_FALSE(std::regex_search(g.dot, std::regex("\\bs2\\b"))) << g.dot;
    EXPECT_TRUE(std::regex_search(g.dot, std::regex("\\bs1\\b")));
    EXPECT_NE(g.dot.find("1 segment without a prediction left out"), std::string::npos);
}

TEST(GraphPictureTest, WithoutPredictionsNeighbourEdgesAtCentroids) {
    const GraphPictures g = DrawGraph(Fixture(false));
    EXPECT_EQ(Count(g.dot, "cluster"), 0);
    EXPECT_EQ(Count(g.dot, " -> "), 5);  // every neighbour edge, undirected style
    EXPECT_EQ(Count(g.dot, "dir=none"), 5);
    EXPECT_EQ(Count(g.dot, "pos=\""), 5);  // pinned at the centroids
    EXPECT_NE(g.dot.find("no predictions"), std::string::npos);
    EXPECT_NE(g.svg.find("</svg>"), std::string::npos);
}

constexpr int kDenseSegments = 48;

// 16 instance boxes of three segments and 140 labelled edges between random segments.
ResultScene DenseScene() {
    ResultScene scene;
    scene.scan_id = "dense";
    scene.model = "test";
    for (std::string_view n : io::kClassNames) scene.class_names.emplace_back(n);
    for (std::string_view n : io::kPredicateNames) scene.predicate_names.emplace_back(n);
    for (int id = 1; id <= kDenseSegments; ++id) {
        SegmentRecord s;
        s.id = id;
        s.surfels = 100;
        s.class_id = (id / 3) % io::kNumClasses;
        s.class_name = scene.class_names[s.class_id];
        s.class_probs.assign(io::kNumClasses, 0.01f);
        s.class_probs[s.class_id] = 0.81f;
        s.instance = (id - 1) / 3 * 3 + 1;  // boxes of three
        scene.segments.push_back(s);
    }
    for (int first = 1; first <= kDenseSegments; first += 3) {
        InstanceRecord inst;
        inst.id = first;
        inst.class_id = scene.segments[first - 1].class_id;
        inst.class_name = scene.class_names[inst.class_id];
        inst.segments = {first, first + 1, first + 2};
        scene.instances.push_back(inst);
    }
    std::uint32_t lcg = 7;
    const auto next = [&lcg](int n) {
        lcg = lcg * 1664525u + 1013904223u;
        return static_cast<int>((lcg >> 8) % static_cast<std::uint32_t>(n));
    };
    for (int k = 0; k < 140; ++k) {
        EdgeRecord e;
        e.from = 1 + next(kDenseSegments);
        e.to = 1 + next(kDenseSegments);
        if (e.from == e.to) continue;
        e.predicate_probs.assign(io::kNumPredicates, 0.05f);
        const int p = next(io::kNumPredicates - 1);
        e.predicate_probs[p] = 0.9f;
        e.predicates = {p};
        scene.edges.push_back(e);
    }
    return scene;
}

// Labelled edges across many instance boxes: Graphviz 2.43's default ranking crashes (double free
// in gvFreeLayout) on graphs like this one; the layout must not.
TEST(GraphPictureTest, DenseGraphOfManyInstancesLaysOut) {
    ResultScene scene = DenseScene();
    constexpr int kSegments = kDenseSegments;
    const GraphPictures g = DrawGraph(scene);
    EXPECT_EQ(Count(g.dot, "subgraph cluster_instance_"), kSegments / 3);
    EXPECT_EQ(Count(g.dot, " -> "), static_cast<int>(scene.edges.size()));
    EXPECT_NE(g.svg.find("</svg>"), std::string::npos);
    EXPECT_GT(g.png.size(), 1000u);

    // With a cap, only the most probable edges are drawn and the title says so.
    scene.edges[5].predicate_probs[scene.edges[5].predicates[0]] = 0.95f;
    scene.edges[9].predicate_probs[scene.edges[9].predicates[0]] = 0.99f;
    const GraphPictures capped = DrawGraph(scene, {.max_drawn_edges = 2});
    EXPECT_EQ(Count(capped.dot, " -> "), 2);
    const auto edge = [&scene](int k) {
        std::string text = "s";  // appended: `"s" + std::to_string(...)` trips GCC 12 -Wrestrict
        text += std::to_string(scene.edges[k].from);
        text += " -> s";
        text += std::to_string(scene.edges[k].to);
        return text;
    };
    EXPECT_NE(capped.dot.find(edge(5)), std::string::npos) << capped.dot;
    EXPECT_NE(capped.dot.find(edge(9)), std::string::npos) << capped.dot;
    EXPECT_NE(capped.dot.find("the 2 most probable of " + std::to_string(scene.edges.size()) +
                              " edges with predicates drawn"),
              std::string::npos);
}

// Graphviz's default IDs are the addresses of the names, and the DOT writer and the layout visit
// instance boxes in ID order: the same scene gave different graph.dot / .svg / .png from run to
// run. The boxes come in the scene's instance order, so the files depend only on the scene.
TEST(GraphPictureTest, InstanceBoxesComeInTheOrderOfTheScene) {
    ResultScene scene = DenseScene();
    // Instances in an order that is neither ascending nor the order of their names' lengths.
    std::reverse(scene.instances.begin(), scene.instances.begin() + 8);
    std::rotate(scene.instances.begin(), scene.instances.begin() + 5, scene.instances.end());
    const GraphPictures g = DrawGraph(scene);
    std::vector<int> drawn;
    const std::regex box("subgraph cluster_instance_([0-9]+) \\{");
    for (auto it = std::sregex_iterator(g.dot.begin(), g.dot.end(), box);
         it != std::sregex_iterator(); ++it) {
        drawn.push_back(std::stoi((*it)[1]));
    }
    std::vector<int> expected;
    for (const InstanceRecord& inst : scene.instances) expected.push_back(inst.id);
    EXPECT_EQ(drawn, expected);
    // Drawing it again, after other graphs came and went, gives the same bytes.
    (void)DrawGraph(Fixture(true));
    const GraphPictures again = DrawGraph(scene);
    EXPECT_TRUE(again.dot == g.dot) << "graph.dot differs";
    EXPECT_TRUE(again.svg == g.svg) << "graph.svg differs";
    EXPECT_TRUE(again.png == g.png) << "graph.png differs";
}

}  // namespace
}  // namespace sgf::exporter
