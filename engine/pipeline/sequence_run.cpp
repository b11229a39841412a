#include "engine/pipeline/sequence_run.h"

#include <chrono>

namespace sgf::pipeline {
namespace {

template <typename Stepper, typename After>
SequenceRunResult Run(io::FrameSource& source, Stepper& stepper, const SequenceProgress& progress,
                      const After& after) {
    SequenceRunResult result;
    const std::size_t n = source.Size();
    for (std::size_t i = 0; i < n; ++i) {
        const auto start = std::chrono::steady_clock::now();
        std::optional<RgbdFrame> frame = source.TryRead(i);
        const double read_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        if (frame) {
            StageTimings t = stepper.Step(*frame).timings;
            t.read_ms = read_ms;
            result.timings.Add(t);
            after();
        }
        if (progress) progress(i + 1, n);
    }
    result.skipped_frames = source.SkippedFrames();
    return result;
}

}  // namespace

SequenceRunResult RunSequence(io::FrameSource& source, Pipeline& pipeline,
                              const SequenceProgress& progress) {
    return Run(source, pipeline, progress, [] {});
}

SequenceRunResult RunSequence(io::FrameSource& source, PipelineRunner& runner,
                              const SequenceProgress& progress, const FrameCallback& after_frame) {
    SequenceRunResult result = Run(source, runner, progress, [&] {
        if (after_frame) after_frame(runner);
    });
    runner.Finish();
    return result;
}

}  // namespace sgf::pipeline
