#include "engine/recon/inseg.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "engine/core/error.h"

namespace sgf::recon {

namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

ReconParams ScaledForWorkingArea(const ReconParams& params, long long working_px) {
    if (params.threshold_reference_px <= 0 || working_px <= 0) return params;
    const double scale = static_cast<double>(working_px) / params.threshold_reference_px;
    auto scaled = [scale](int px) {
        return std::max(1, static_cast<int>(std::lround(px * scale)));
    };
    ReconParams out = params;
    out.segmentation.min_region_px = scaled(params.segmentation.min_region_px);
    if (params.segmentation.color_part_px_min > 0) {
        out.segmentation.color_part_px_min = scaled(params.segmentation.color_part_px_min);
    }
    out.propagation.overlap_px_min = scaled(params.propagation.overlap_px_min);
    out.propagation.new_segment_px_min = scaled(params.propagation.new_segment_px_min);
    out.propagation.split_region_px_min = scaled(params.propagation.split_region_px_min);
    if (params.propagation.fragment_surfels_max > 0) {
        out.propagation.fragment_surfels_max = scaled(params.propagation.fragment_surfels_max);
    }
    return out;
}

InSeg::InSeg(const ReconParams& params)
    : params_(params),
      preprocessor_(params.pyramid),
      segmenter_(params.segmentation),
      fusion_(params.fusion),
      propagator_(params.propagation) {}

FrameResult InSeg::ProcessFrame(const RgbdFrame& frame) {
    const int level = params_.pyramid.working_level;
    const int min_size = 1 << level;
    if (!frame.intrinsics.IsValid() || frame.depth_m.width() < min_size ||
        frame.depth_m.height() < min_size || frame.color.width() != frame.depth_m.width() ||
        frame.color.height() != frame.depth_m.height() ||
        frame.intrinsics.width != frame.depth_m.width() ||
        frame.intrinsics.height != frame.depth_m.height()) {
        throw InputError(
            "InSeg", frame.index.value(),
            "frame sizes or intrinsics unusable at working level " + std::to_string(level));
    }
    FrameResult result;
    result.frame = frame.index;
    result.frame_counter = frame_counter_;
    events_.clear();
    const auto t0 = Clock::now();

    auto t = Clock::now();
    preprocessor_.Process(frame, &geometry_);
    result.timings.preprocess_ms = MsSince(t);
    if (frame_counter_ == 0) {
        // The working size is known from the first frame on; the stages are still fresh.
        const ReconParams scaled = ScaledForWorkingArea(
            params_, static_cast<long long>(geometry_.width()) * geometry_.height());
        segmenter_ = FrameSegmenter(scaled.segmentation);
        propagator_ = LabelPropagator(scaled.propagation);
    }

    t = Clock::now();
    result.regions = segmenter_.Segment(geometry_, &frame_labels_);
    result.timings.segmentation_ms = MsSince(t);

    t = Clock::now();
    result.fusion = fusion_.Process(geometry_, frame_counter_, &map_, &pixel_surfels_);
    result.timings.fusion_ms = MsSince(t);

    t = Clock::now();
    result.propagation = propagator_.Process(frame_labels_, result.regions, pixel_surfels_,
                                             frame_counter_, &map_, &events_, &frame_segment_ids_);
    result.timings.propagation_ms = MsSince(t);

    result.timings.total_ms = MsSince(t0);
    result.surfels = map_.size();
    result.stable_surfels = map_.StableCount();
    result.segments = map_.SegmentCount();
    ++frame_counter_;
    return result;
}

int InSeg::FinishSequence() {
    events_.clear();
    if (frame_counter_ == 0) return 0;
    return propagator_.DropRemainingFragments(&map_, &events_).fragments_dropped;
}

}  // namespace sgf::recon
