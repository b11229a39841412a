// The viewer's engine thread: stepping, seeking back through checkpoints and playing give the
// same state as the synchronous pipeline run to that frame (deterministic replay).
#include "ui/engine_worker.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "engine/gnn/model.h"
#include "engine/io/frame_source.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/pipeline_runner.h"
#include "engine/pipeline/sequence_run.h"
#include "ui/scene_view.h"

namespace sgf::ui {
namespace {

const std::string kSample = std::string(SGF_SHARED_DIR) + "/data/7scenes-redkitchen-50";

void WaitIdle(const EngineWorker& engine) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    // Commands are picked up asynchronously: idle only counts once the state moved or settled.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    while (!engine.Idle() && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(engine.Idle());
    ASSERT_EQ(engine.Error(), "");
}

std::vector<Eigen::Vector3f> Reference(int frames) {
    auto source = io::OpenFrameSource(kSample);
    pipeline::Pipeline pipe;
    for (int i = 0; i < frames; ++i) pipe.Step(source->Read(static_cast<std::size_t>(i)));
    std::vector<Eigen::Vector3f> out;
    for (std::size_t i = 0; i < pipe.map().size(); ++i) {
        if (pipe.map().stable(i)) out.push_back(pipe.map().positions()[i]);
    }
    return out;
}

TEST(EngineWorkerTest, StepSeekBackAndPlayReplayDeterministically) {
    EngineOptions options;
    options.path = kSample;
    options.checkpoint_every = 10;
    options.frames_per_second = 0.0;
    EngineWorker engine(options);
    EXPECT_EQ(engine.total_frames(), 50u);
    EXPECT_EQ(engine.Latest()->frame, -1);

    engine.Step(24);
    WaitIdle(engine);
    EXPECT_EQ(engine.Latest()->frame, 23);
    EXPECT_EQ(engine.Latest()->frames_processed, 24);
    EXPECT_EQ(engine.Latest()->trajectory.size(), 24u);
    const long long read_forward = engine.FramesProcessed();
    EXPECT_EQ(read_forward, 24);

    // Back to frame 12: from the checkpoint after frame 9, three frames replayed.
    engine.Seek(12);
    WaitIdle(engine);
    auto snap = engine.Latest();
    EXPECT_EQ(snap->frame, 12);
    EXPECT_EQ(snap->frames_processed, 13);
    EXPECT_EQ(engine.FramesProcessed() - read_forward, 3);
    EXPECT_EQ(snap->surfels.positions, Reference(13));

    engine.Play();
    WaitIdle(engine);
    snap = engine.Latest();
    EXPECT_EQ(snap->frame, 49);
    EXPECT_FALSE(engine.playing());
    EXPECT_EQ(snap->surfels.positions, Reference(50));
}

// Played with the network, the viewer takes label completion only every so often; at rest it
// shows what `run --sync` writes: the same segments completed, with the same labels.
TEST(EngineWorkerTest, AtRestCompletedLabelsAreThoseOfASyncRun) {
    auto model = std::make_shared<const gnn::Model>(
        gnn::Model::Load(std::string(SGF_SOURCE_DIR) + "/assets/models/sgfusion.pt"));
    EngineOptions options;
    options.path = kSample;
    options.model = model;
    options.frames_per_second = 0.0;
    options.graph_layout = false;
    EngineWorker engine(options);
    engine.Play();
    WaitIdle(engine);
    const auto snap = engine.Latest();
    ASSERT_EQ(snap->frame, 49);

    pipeline::OnlineParams online;
    online.sync = true;
    pipeline::PipelineRunner runner(options.params, model.get(), online);
    auto source = io::OpenFrameSource(kSample);
    pipeline::RunSequence(*source, runner);
    const pipeline::GraphPredictions p = runner.Predictions();
    ASSERT_GE(p.completed.size(), 10u);
    int completed = 0;
    for (const auto& [id, s] : snap->segments) {
        const auto c = p.completed.find(id);
        EXPECT_EQ(s.completed, c != p.completed.end()) << id;
        if (!s.completed || c == p.completed.end()) continue;
        ++completed;
        EXPECT_EQ(s.class_id, c->second.class_id) << id;
        EXPECT_EQ(s.instance, c->second.instance) << id;
        EXPECT_EQ(s.completed_from, c->second.source) << id;
    }
    EXPECT_EQ(completed, static_cast<int>(p.completed.size()));
}

// The engine thread colours the timeline's depth and frame-segment pictures, so the drawing
// thread only uploads them: black where depth is missing, the segment's id colour elsewhere.
TEST(EngineWorkerTest, SnapshotsCarryTheTimelinePicturesReadyToUpload) {
    EngineOptions options;
    options.path = kSample;
    options.frames_per_second = 0.0;
    EngineWorker engine(options);
    engine.Step(3);
    WaitIdle(engine);
    const auto snap = engine.Latest();
    const pipeline::SnapshotFrameImages& im = snap->images;
    ASSERT_FALSE(im.depth_m.empty());
    ASSERT_EQ(im.depth_display.width(), im.depth_m.width());
    ASSERT_EQ(im.depth_display.height(), im.depth_m.height());
    ASSERT_EQ(im.segments_display.width(), im.segment_ids.width());
    ASSERT_EQ(im.segments_display.height(), im.segment_ids.height());
    int missing = 0, valid = 0, segmented = 0;
    for (int y = 0; y < im.depth_m.height(); ++y) {
        for (int x = 0; x < im.depth_m.width(); ++x) {
            const Rgb8 c = im.depth_display.at(x, y);
            if (im.depth_m.at(x, y) <= 0.0f) {
                EXPECT_EQ(c, (Rgb8{0, 0, 0}));
                ++missing;
            } else {
                EXPECT_NE(c, (Rgb8{0, 0, 0}));
                ++valid;
            }
        }
    }
    for (int y = 0; y < im.segment_ids.height(); ++y) {
        for (int x = 0; x < im.segment_ids.width(); ++x) {
            EXPECT_EQ(im.segments_display.at(x, y), IdColor(im.segment_ids.at(x, y)));
            segmented += im.segment_ids.at(x, y) != 0;
        }
    }
    EXPECT_GT(missing, 0);  // the real sample has holes
    EXPECT_GT(valid, missing);
    EXPECT_GT(segmented, 0);
}

}  // namespace
}  // namespace sgf::ui
