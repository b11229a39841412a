#include "engine/pipeline/sequence_run.h"

#include <algorithm>
#include <chrono>
#include <string>

#include "engine/core/error.h"
#include "engine/core/interrupt.h"

namespace sgf::pipeline {
namespace {

template <typename Stepper, typename After>
SequenceRunResult Run(io::FrameSource& source, Stepper& stepper, const SequenceProgress& progress,
                      const After& after) {
    SequenceRunResult result;
    const std::size_t n = source.Size();
    for (std::size_t i = 0; i < n; ++i) {
        // Ctrl-C: stop between frames (a frame takes well under a second), nothing half-done.
        if (InterruptRequested()) {
            throw Interrupted("after " + std::to_string(i) + " of " + std::to_string(n) +
                              " frames of " + source.Info().path);
        }
        const auto start = std::chrono::steady_clock::now();
        std::optional<RgbdFrame> frame = source.TryRead(i);
        const double read_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        if (frame) {
            const auto& depth = frame->depth_m.pixels();
            result.frames_without_depth +=
                std::none_of(depth.begin(), depth.end(), [](float d) { return d > 0.0f; });
            result.trajectory.push_back(frame->T_camera_to_world);
            StageTimings t = stepper.Step(*frame).timings;
            t.read_ms = read_ms;
            result.timings.Add(t);
            after();
        }
        if (progress) progress(i + 1, n);
    }
    result.skipped_frames = source.SkippedFrames();
    const int read = static_cast<int>(result.timings.size());
    if (read > 0 && result.frames_without_depth == read) {
        throw InputError(source.Info().path, std::nullopt,
                         "no frame has valid depth (" + std::to_string(read) +
                             " frames read: all zero, invalid or outside the depth range)");
    }
    return result;
}

}  // namespace

SequenceRunResult RunSequence(io::FrameSource& source, Pipeline& pipeline,
                              const SequenceProgress& progress) {
    SequenceRunResult result = Run(source, pipeline, progress, [] {});
    pipeline.FinishSequence();
    return result;
}

SequenceRunResult RunSequence(io::FrameSource& source, PipelineRunner& runner,
                              const SequenceProgress& progress, const FrameCallback& after_frame) {
    SequenceRunResult result = Run(source, runner, progress, [&] {
        if (after_frame) after_frame(runner);
    });
    runner.FinishSequence();
    runner.Finish();
    return result;
}

}  // namespace sgf::pipeline
