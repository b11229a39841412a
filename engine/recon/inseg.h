#pragma once
/// InSeg: incremental surfel reconstruction with geometric segmentation (Tateno et al., IROS
/// 2015), the first core of SceneGraphFusion (Sec. 3.1). Synchronous and single-threaded.

#include <vector>

#include "engine/core/ids.h"
#include "engine/core/image.h"
#include "engine/core/rgbd_frame.h"
#include "engine/recon/frame_geometry.h"
#include "engine/recon/frame_segmenter.h"
#include "engine/recon/label_propagation.h"
#include "engine/recon/recon_params.h"
#include "engine/recon/segment_event.h"
#include "engine/recon/surfel_fusion.h"
#include "engine/recon/surfel_map.h"

namespace sgf::recon {

/// Version of InSeg's behaviour beyond its parameters: bump it when a code change alters the
/// segments that the same ReconParams give (caches of extracted graphs are keyed by it).
/// 1: merge candidates only where the pair can vote (2026-12-20).
/// 2: colour parts (color_part_px_min), on by default (2026-12-25).
inline constexpr int kInSegVersion = 2;

/// Wall-clock time of each stage of one frame, milliseconds.
struct StageTimings {
    double preprocess_ms = 0.0;    ///< pyramid, filter, vertex and normal maps
    double segmentation_ms = 0.0;  ///< edges, region growing
    double fusion_ms = 0.0;        ///< stale removal, index map, association, fusion, new surfels
    double propagation_ms = 0.0;   ///< label propagation, merges, events
    double total_ms = 0.0;         ///< the whole ProcessFrame call
};

/// What ProcessFrame did.
struct FrameResult {
    FrameIndex frame;       ///< RgbdFrame::index of the processed frame
    int frame_counter = 0;  ///< frames processed before this one (the surfels' time base)
    StageTimings timings;
    int regions = 0;  ///< frame regions (after small-region removal)
    FusionStats fusion;
    PropagationStats propagation;
    std::size_t surfels = 0;         ///< in the map after the frame
    std::size_t stable_surfels = 0;  ///< of them stable
    std::size_t segments = 0;        ///< segments with at least one surfel
};

/// Fuses posed RGB-D frames into a segmented surfel map.
class InSeg {
public:
    explicit InSeg(const ReconParams& params = {});
    /// Processes one frame (depth in metres, colour registered to depth, camera-to-world pose).
    /// Throws InputError when the frame's sizes or intrinsics are unusable.
    FrameResult ProcessFrame(const RgbdFrame& frame);
    /// Ends the sequence: drops the fragments that were still too young for the fragment rule
    /// (LabelPropagator::DropRemainingFragments); events() then holds their removals. Returns how
    /// many were dropped. Processing frames afterwards continues the same map.
    int FinishSequence();

    const ReconParams& params() const { return params_; }
    /// The segmented surfel map.
    const SurfelMap& map() const { return map_; }
    /// Segment changes of the last frame, in order: merges, additions, growth, removals.
    const std::vector<SegmentEvent>& events() const { return events_; }
    /// Working-level regions of the last frame, 1..N (0 = unlabelled), for viewers.
    const Image<int>& frame_labels() const { return frame_labels_; }
    /// Working-level global segment id per pixel of the last frame (0 = none), for viewers.
    const Image<int>& frame_segment_ids() const { return frame_segment_ids_; }
    /// Working-level geometry of the last frame.
    const FrameGeometry& geometry() const { return geometry_; }
    /// Working-level geometric edges of the last frame (1 = edge).
    const Image<std::uint8_t>& frame_edges() const { return segmenter_.edges(); }
    /// The surviving segment that `id` was merged into (itself when it never merged).
    SegmentId ResolveSegment(SegmentId id) const { return propagator_.Find(id); }
    /// Frames processed so far.
    int frame_count() const { return frame_counter_; }

private:
    ReconParams params_;
    FramePreprocessor preprocessor_;
    FrameSegmenter segmenter_;
    SurfelFusion fusion_;
    LabelPropagator propagator_;
    SurfelMap map_;
    FrameGeometry geometry_;
    PixelSurfels pixel_surfels_;
    Image<int> frame_labels_;
    Image<int> frame_segment_ids_;
    std::vector<SegmentEvent> events_;
    int frame_counter_ = 0;
};

}  // namespace sgf::recon
