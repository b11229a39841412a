#include "engine/pipeline/scene_snapshot.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/io/frame_source.h"

namespace sgf::pipeline {
namespace {

const std::string kSample = std::string(SGF_SHARED_DIR) + "/data/7scenes-redkitchen-50";

struct PipelineRun {
    Pipeline pipe;
    std::vector<Pose> trajectory;
    RgbdFrame last;
};

PipelineRun RunFrames(int n) {
    auto source = io::OpenFrameSource(kSample);
    PipelineRun r;
    for (int i = 0; i < n; ++i) {
        r.last = source->Read(static_cast<std::size_t>(i));
        r.pipe.Step(r.last);
        r.trajectory.push_back(r.last.T_camera_to_world);
    }
    return r;
}

TEST(SceneSnapshotTest, CopiesTheStableMapTheGraphAndTheCamera) {
    const PipelineRun r = RunFrames(12);
    SnapshotContext ctx;
    ctx.frame = 11;
    ctx.total_frames = 50;
    ctx.last_frame = &r.last;
    ctx.trajectory = r.trajectory;
    const auto snap = MakeSceneSnapshot(r.pipe, nullptr, ctx);
    EXPECT_EQ(snap->frame, 11);
    EXPECT_EQ(snap->frames_processed, 12);
    EXPECT_EQ(snap->frame_index, r.last.index.value());
    EXPECT_EQ(snap->trajectory.size(), 12u);
    EXPECT_TRUE(snap->T_camera_to_world.isApprox(r.last.T_camera_to_world));
    EXPECT_EQ(snap->surfels.size(), r.pipe.map().StableCount());
    EXPECT_EQ(snap->map_surfels, r.pipe.map().size());
    EXPECT_EQ(snap->images.color.width(), r.last.color.width());
    EXPECT_FALSE(snap->images.segment_ids.empty());
    ASSERT_EQ(snap->segments.size(), r.pipe.graph().nodes().size());
    ASSERT_GE(snap->segments.size(), 5u);
    // Without predictions: one edge per neighbour pair, nothing predicted.
    EXPECT_EQ(snap->edges.size(), r.pipe.graph().Edges().size());
    for (const auto& [id, s] : snap->segments) {
        EXPECT_FALSE(s.predicted);
        EXPECT_EQ(s.class_id, -1);
        EXPECT_EQ(s.instance, id);
        EXPECT_TRUE(s.properties.SameGeometry(*r.pipe.graph().Node(id)));
    }
    // Every stable surfel of a node carries that node's (resolved) id.
    std::map<SegmentId, int> counts;
    for (SegmentId s : snap->surfels.segments) ++counts[s];
    for (const auto& [id, s] : snap->segments) EXPECT_EQ(counts[id], s.properties.surfel_count);
    const SegmentId largest = snap->LargestSegment();
    for (const auto& [id, s] : snap->segments) {
        EXPECT_LE(s.properties.surfel_count, snap->Segment(largest)->properties.surfel_count);
    }
    const auto [a, b] = r.pipe.graph().Edges().front();
    EXPECT_NE(snap->Edge(a, b), nullptr);
    EXPECT_EQ(snap->Segment(SegmentId(1 << 30)), nullptr);
}

TEST(SceneSnapshotTest, CarriesPredictionsWithConfidenceEntropyAndInstances) {
    const PipelineRun r = RunFrames(8);
    const auto nodes = r.pipe.graph().nodes();
    ASSERT_GE(nodes.size(), 2u);
    const SegmentId a = nodes.begin()->first, b = std::next(nodes.begin())->first;
    GraphPredictions p;
    p.model_id = "test";
    p.node_probs[a].fill(0.0f);
    p.node_probs[a][3] = 1.0f;                     // certain: entropy 0
    p.node_probs[b].fill(1.0f / io::kNumClasses);  // uniform: entropy 1
    p.node_weight[a] = 3.0f;
    p.node_weight[b] = 1.0f;
    p.instance[a] = a;
    p.instance[b] = a;
    p.edge_probs[{a, b}].fill(0.1f);
    p.edge_probs[{a, b}][io::kSamePart] = 0.9f;
    p.edge_weight[{a, b}] = 2.0f;
    const auto snap = MakeSceneSnapshot(r.pipe, &p, {.frame = 7, .predicted_frame = 7});
    EXPECT_EQ(snap->model_id, "test");
    EXPECT_EQ(snap->predicted_frame, 7);
    const SnapshotSegment& sa = *snap->Segment(a);
    EXPECT_TRUE(sa.predicted);
    EXPECT_EQ(sa.class_id, 3);
    EXPECT_FLOAT_EQ(sa.confidence, 1.0f);
    EXPECT_NEAR(sa.entropy, 0.0f, 1e-6);
    EXPECT_FLOAT_EQ(sa.fusion_weight, 3.0f);
    const SnapshotSegment& sb = *snap->Segment(b);
    EXPECT_NEAR(sb.entropy, 1.0f, 1e-5);
    EXPECT_EQ(sb.instance, a);
    // With predictions both directions of every neighbour pair are listed.
    EXPECT_EQ(snap->edges.size(), 2 * r.pipe.graph().Edges().size());
    if (const SnapshotEdge* e = snap->Edge(a, b)) {
        EXPECT_TRUE(e->predicted);
        EXPECT_FLOAT_EQ(e->probs[io::kSamePart], 0.9f);
        EXPECT_FLOAT_EQ(e->fusion_weight, 2.0f);
    }
    for (std::size_t k = 1; k < snap->edges.size(); ++k) {
        EXPECT_LT(std::pair(snap->edges[k - 1].from, snap->edges[k - 1].to),
                  std::pair(snap->edges[k].from, snap->edges[k].to));
    }
}

}  // namespace
}  // namespace sgf::pipeline
