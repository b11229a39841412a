#pragma once
/// Decides which segments the network should (re)read: a segment is due when it has at least
/// `min_surfels` stable surfels and was never fed, or its count changed by `refeed_change_ratio`
/// since it was last fed, or it was last fed `refeed_timeout_frames` or more frames ago.

#include <map>
#include <vector>

#include "engine/core/ids.h"
#include "engine/graph/graph_params.h"

namespace sgf::graph {

/// Feeding state of the segments.
class UpdateScheduler {
public:
    explicit UpdateScheduler(const GraphParams& params = {}) : params_(params) {}

    /// Records the current stable surfel count of `id` (adds it when new).
    void Track(SegmentId id, int surfel_count);
    /// Drops `id` (merged away or removed).
    void Forget(SegmentId id);
    /// True when `id` is due at frame counter `frame`.
    bool IsDue(SegmentId id, int frame) const;
    /// Segments due at frame counter `frame`, ascending.
    std::vector<SegmentId> Due(int frame) const;
    /// Records that `ids` were fed at frame counter `frame` with their current counts; unknown
    /// ids are ignored.
    void MarkFed(const std::vector<SegmentId>& ids, int frame);
    /// Frame counter of the last feed of `id`, -1 when never fed or unknown.
    int LastFed(SegmentId id) const;

private:
    struct State {
        int count = 0;       ///< current stable surfels
        int fed_count = 0;   ///< stable surfels when last fed
        int fed_frame = -1;  ///< frame counter of the last feed, -1 = never
    };
    bool Due(const State& s, int frame) const;

    GraphParams params_;
    std::map<SegmentId, State> states_;
};

}  // namespace sgf::graph
