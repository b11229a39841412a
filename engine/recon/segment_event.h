#pragma once
/// What the segmentation tells the graph layer after each frame.

#include "engine/core/ids.h"

namespace sgf::recon {

/// One change of one segment of the surfel map.
struct SegmentEvent {
    enum class Type {
        kAdded,    ///< a new segment with its first surfels
        kGrown,    ///< surfels of the segment were added, fused (moved) or relabelled into it
        kMerged,   ///< `segment` was merged into `into` and no longer exists
        kRemoved,  ///< the segment lost its last surfel and no longer exists
    };
    Type type = Type::kAdded;
    SegmentId segment;  ///< the segment the event is about
    SegmentId into;     ///< kMerged: the surviving segment; otherwise 0
    friend bool operator==(const SegmentEvent&, const SegmentEvent&) = default;
};

}  // namespace sgf::recon
