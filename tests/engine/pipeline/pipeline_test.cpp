#include "engine/pipeline/pipeline.h"

#include <algorithm>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "engine/io/frame_source.h"
#include "engine/pipeline/sequence_run.h"

namespace sgf::pipeline {
namespace {

const std::string kSample = std::string(SGF_SHARED_DIR) + "/data/7scenes-redkitchen-50";

TEST(PipelineTest, TwoRunsGiveIdenticalGraphs) {
    auto source = io::OpenFrameSource(kSample);
    Pipeline a, b;
    const SequenceRunResult ra = RunSequence(*source, a);
    const SequenceRunResult rb = RunSequence(*source, b);
    ASSERT_EQ(ra.timings.size(), 50u);
    ASSERT_EQ(rb.timings.size(), 50u);
    EXPECT_EQ(a.frames(), 50);
    EXPECT_EQ(a.map().size(), b.map().size());
    EXPECT_EQ(a.map().positions(), b.map().positions());
    EXPECT_EQ(a.map().raw_labels(), b.map().raw_labels());
    ASSERT_EQ(a.graph().nodes().size(), b.graph().nodes().size());
    EXPECT_GE(a.graph().nodes().size(), 15u);
    for (const auto& [id, p] : a.graph().nodes()) {
        ASSERT_NE(b.graph().Node(id), nullptr);
        EXPECT_TRUE(b.graph().Node(id)->SameGeometry(p)) << id;
        EXPECT_EQ(b.graph().Node(id)->last_changed_frame, p.last_changed_frame) << id;
    }
    EXPECT_EQ(a.graph().Edges(), b.graph().Edges());
    EXPECT_EQ(a.graph().version(), b.graph().version());
    EXPECT_EQ(a.graph().DueSegments(), b.graph().DueSegments());
    // Timings are filled and add up (processing covers every stage, plus a little).
    const StageTimings& t = ra.timings.frames().back();
    EXPECT_GT(t.read_ms, 0.0);
    EXPECT_GT(t.preprocess_ms, 0.0);
    const double stages = t.preprocess_ms + t.segmentation_ms + t.fusion_ms + t.propagation_ms +
                          t.properties_ms + t.neighbours_ms;
    EXPECT_GE(t.processing_ms, stages);
    EXPECT_LT(t.processing_ms, stages + 5.0);
}

// RunSequence ends the sequence: the segments that are still fragments after the last frame
// (at most fragment_surfels_max stable surfels, too young for the rule so far) leave the map
// and the graph; every other segment stays as it was.
TEST(PipelineTest, TheEndOfASequenceDropsItsRemainingFragments) {
    auto source = io::OpenFrameSource(kSample);
    Pipeline stepped;
    for (std::size_t i = 0; i < source->Size(); ++i) stepped.Step(source->Read(i));
    // Working size 160x120: the pixel and surfel thresholds apply unscaled.
    const int max_stable = stepped.params().recon.propagation.fragment_surfels_max;
    ASSERT_GT(max_stable, 0);
    std::map<std::int32_t, int> stable;
    const auto& labels = stepped.map().raw_labels();
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] > 0) stable[labels[i]] += stepped.map().stable_flags()[i];
    }
    std::vector<SegmentId> fragments;
    for (const auto& [label, n] : stable) {
        if (n <= max_stable) fragments.emplace_back(label);
    }
    ASSERT_GE(fragments.size(), 5u) << "the real sample ends with young fragments";
    const std::size_t segments = stepped.map().SegmentCount();
    ASSERT_EQ(stepped.graph().nodes().size(), segments);

    graph::GraphUpdate update = stepped.FinishSequence();
    std::sort(update.removed.begin(), update.removed.end());
    EXPECT_EQ(update.removed, fragments);
    EXPECT_TRUE(update.added.empty());
    EXPECT_EQ(stepped.map().SegmentCount(), segments - fragments.size());
    EXPECT_EQ(stepped.graph().nodes().size(), stepped.map().SegmentCount());
    for (SegmentId id : fragments) {
        EXPECT_EQ(stepped.map().SegmentSurfelCount(id), 0) << id;
        EXPECT_EQ(stepped.graph().Node(id), nullptr) << id;
    }
    // RunSequence does the same.
    Pipeline run;
    RunSequence(*source, run);
    EXPECT_EQ(run.map().raw_labels(), stepped.map().raw_labels());
    EXPECT_EQ(run.graph().Edges(), stepped.graph().Edges());
    // A second end changes nothing.
    EXPECT_TRUE(stepped.FinishSequence().removed.empty());
}

TEST(PipelineTest, WorkingLevelAndBadFrames) {
    PipelineParams params;
    params.recon.pyramid.working_level = 3;
    Pipeline p(params);
    auto source = io::OpenFrameSource(kSample, {.stride = 10});
    const StepResult r = p.Step(source->Read(0));
    EXPECT_EQ(p.inseg().geometry().width(), 80);
    EXPECT_EQ(r.recon.frame_counter, 0);
    EXPECT_EQ(static_cast<std::size_t>(r.graph.added.size()), p.graph().nodes().size());
    RgbdFrame bad = source->Read(1);
    bad.color = ColorImage(3, 3);
    EXPECT_THROW(p.Step(bad), InputError);
}

TEST(StageTimingsTest, QuantilesAndThirds) {
    EXPECT_DOUBLE_EQ(Quantile({}, 0.5), 0.0);
    EXPECT_DOUBLE_EQ(Quantile({3, 1, 2}, 0.5), 2.0);
    EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4}, 0.5), 2.5);
    EXPECT_NEAR(Quantile({0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100}, 0.95), 95.0, 1e-9);
    TimingLog log;
    for (int i = 0; i < 9; ++i) {
        StageTimings t;
        t.processing_ms = i < 3 ? 1.0 + i : (i < 6 ? 10.0 : 100.0 + i);
        t.read_ms = 0.5;
        log.Add(t);
    }
    const auto thirds = log.ProcessingThirds();
    EXPECT_DOUBLE_EQ(thirds[0], 2.0);
    EXPECT_DOUBLE_EQ(thirds[1], 10.0);
    EXPECT_DOUBLE_EQ(thirds[2], 107.0);
    EXPECT_DOUBLE_EQ(log.Summary(0).median_ms, 0.5);
    EXPECT_EQ(std::string(kStageNames[0]), "read_decode");
    EXPECT_NE(log.ToJson().find("\"frame_ms_thirds\""), std::string::npos);
}

}  // namespace
}  // namespace sgf::pipeline
