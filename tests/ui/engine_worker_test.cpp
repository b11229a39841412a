// The viewer's engine thread: stepping, seeking back through checkpoints and playing give the
// same state as the synchronous pipeline run to that frame (deterministic replay).
#include "ui/engine_worker.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "engine/io/frame_source.h"
#include "engine/pipeline/pipeline.h"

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

}  // namespace
}  // namespace sgf::ui
