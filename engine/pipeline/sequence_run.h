#pragma once
/// Runs a Pipeline over a whole frame source, timing read/decode separately from processing.

#include <cstddef>
#include <functional>
#include <vector>

#include "engine/core/camera.h"
#include "engine/io/frame_source.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/pipeline_runner.h"
#include "engine/pipeline/stage_timings.h"

namespace sgf::pipeline {

/// Called after each frame with (frames done, frames in the source).
using SequenceProgress = std::function<void(std::size_t, std::size_t)>;

/// What RunSequence did.
struct SequenceRunResult {
    TimingLog timings;             ///< one entry per processed frame, read_ms included
    int skipped_frames = 0;        ///< unreadable frames skipped (SourceOptions::skip_bad_frames)
    int frames_without_depth = 0;  ///< processed frames with no valid depth pixel
    std::vector<Pose> trajectory;  ///< T_camera_to_world of each processed frame, in order
};

/// Reads every frame of `source` (TryRead: bad frames are skipped when the source's options
/// allow it, otherwise InputError propagates) and steps `pipeline` with it, then ends the
/// sequence (Pipeline::FinishSequence: fragments too young to be dropped so far). Throws
/// Interrupted between frames once a stop was requested (engine/core/interrupt.h), and InputError
/// naming the sequence when frames were read but none had a valid depth pixel (nothing to
/// reconstruct).
SequenceRunResult RunSequence(io::FrameSource& source, Pipeline& pipeline,
                              const SequenceProgress& progress = nullptr);

/// Called after each processed frame with the runner (e.g. to write the graph every K frames).
using FrameCallback = std::function<void(PipelineRunner&)>;

/// The same with the online runner (reconstruction here, the network in its thread); ends
/// with PipelineRunner::FinishSequence and Finish, so the last graph is predicted.
SequenceRunResult RunSequence(io::FrameSource& source, PipelineRunner& runner,
                              const SequenceProgress& progress = nullptr,
                              const FrameCallback& after_frame = nullptr);

}  // namespace sgf::pipeline
