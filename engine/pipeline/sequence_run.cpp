#include "engine/pipeline/sequence_run.h"

#include <chrono>

namespace sgf::pipeline {

SequenceRunResult RunSequence(io::FrameSource& source, Pipeline& pipeline,
                              const SequenceProgress& progress) {
    SequenceRunResult result;
    const std::size_t n = source.Size();
    for (std::size_t i = 0; i < n; ++i) {
        const auto start = std::chrono::steady_clock::now();
        std::optional<RgbdFrame> frame = source.TryRead(i);
        const double read_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        if (frame) {
            StageTimings t = pipeline.Step(*frame).timings;
            t.read_ms = read_ms;
            result.timings.Add(t);
        }
        if (progress) progress(i + 1, n);
    }
    result.skipped_frames = source.SkippedFrames();
    return result;
}

}  // namespace sgf::pipeline
