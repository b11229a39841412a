#pragma once
/// Label propagation from frame regions to global segments (Tateno et al. 2015, Sec. III-C):
/// each region takes the global label it overlaps most, or a new one; labels that keep sharing a
/// region merge through a disjoint set.

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "engine/core/image.h"
#include "engine/recon/recon_params.h"
#include "engine/recon/segment_event.h"
#include "engine/recon/surfel_fusion.h"
#include "engine/recon/surfel_map.h"

namespace sgf::recon {

/// What one frame's propagation did.
struct PropagationStats {
    int new_segments = 0;       ///< regions that started a segment
    int merges = 0;             ///< segment pairs merged
    int fragments_dropped = 0;  ///< fragments whose surfels became unlabelled
};

/// Keeps the merge votes and the disjoint set across frames. Owns its buffers.
class LabelPropagator {
public:
    explicit LabelPropagator(const PropagationParams& params) : params_(params) {}
    /// Labels the surfels of `pixels` from the frame regions `regions` (1..region_count) and
    /// appends this frame's segment events to `events`. `segment_ids` receives the global
    /// label of each pixel (0 = none), for viewers.
    PropagationStats Process(const Image<int>& regions, int region_count,
                             const PixelSurfels& pixels, std::int32_t frame, SurfelMap* map,
                             std::vector<SegmentEvent>* events, Image<int>* segment_ids);
    /// The end of a sequence: drops every fragment (a segment of at most fragment_surfels_max
    /// stable surfels) whatever its age, since no later frame can grow it, and appends the
    /// removals to `events`. Nothing is dropped when fragment_surfels_max is 0 or
    /// fragments_at_end is off.
    PropagationStats DropRemainingFragments(SurfelMap* map, std::vector<SegmentEvent>* events);
    /// The surviving segment `id` was merged into (itself when never merged).
    SegmentId Find(SegmentId id) const;

private:
    struct Overlap {
        std::int32_t label;
        int pixels;
        bool merge_candidate;  ///< shares the region with its chosen label; waits for a merge
    };
    void CountOverlaps(const Image<int>& regions, int region_count, const PixelSurfels& pixels,
                       const SurfelMap& map);
    void ChooseLabels(int region_count, SurfelMap* map, std::vector<std::pair<int, int>>* votes);
    bool Qualifies(int region, const Overlap& o) const;
    void Merge(const std::vector<std::pair<int, int>>& pairs, SurfelMap* map,
               std::vector<SegmentEvent>* events, PropagationStats* stats);
    /// Drops the fragments created at least `age_frames_min` frames before the current one.
    void DropFragments(int age_frames_min, SurfelMap* map, PropagationStats* stats);
    /// Appends a removal for each segment the map emptied since the last call.
    void AppendRemovals(SurfelMap* map, std::vector<SegmentEvent>* events) const;
    std::int32_t YoungOverlap(int region) const;
    /// True when `label` went to a region in this frame.
    bool Taken(std::int32_t label) const;
    void AssignSurfels(const Image<int>& regions, const PixelSurfels& pixels, SurfelMap* map,
                       Image<int>* segment_ids);
    void SpreadLocalLabels(const Image<int>& regions, const PixelSurfels& pixels,
                           const SurfelMap& map);
    int LabelPixels(std::int32_t label) const;
    /// True when the region holds at least merge_label_share_min of the pixels this frame shows
    /// of the overlap's label.
    bool MostlyInside(const Overlap& o) const;
    bool IsMergeCandidate(int region, std::int32_t label) const;
    std::int32_t Root(std::int32_t label) const;
    void Touch(std::int32_t label);

    PropagationParams params_;
    std::vector<std::vector<Overlap>> overlaps_;  ///< per region: labels it overlaps
    std::vector<int> associated_;                 ///< per region: associated pixels
    std::vector<int> region_px_;                  ///< per region: pixels
    std::vector<int> label_pixels_;               ///< per label: associated pixels
    std::vector<std::int32_t> seen_labels_;       ///< labels with label_pixels_ > 0
    std::vector<std::uint8_t> has_candidates_;    ///< per region: shares labels
    Image<std::int32_t> local_label_;             ///< per pixel: nearest label in region
    std::vector<int> queue_;
    std::vector<std::pair<int, int>> claims_;      ///< (pixels, region) of each region's best label
    std::vector<std::int32_t> taken_;              ///< labels given to a region in this frame
    std::vector<std::int32_t> region_label_;       ///< per region: chosen global label
    mutable std::vector<std::int32_t> parent_{0};  ///< disjoint set over labels
    std::unordered_map<std::uint64_t, int> merge_votes_;  ///< (low << 32 | high) -> frames
    std::vector<std::int32_t> touched_stamp_;             ///< per label: last frame it changed + 1
    std::vector<std::int32_t> touched_;                   ///< labels changed in this frame
    std::vector<std::int32_t> created_;                   ///< labels created in this frame
    std::vector<std::int32_t> born_;                      ///< per label: frame it was created
    std::int32_t frame_ = 0;
};

}  // namespace sgf::recon
