#include "engine/graph/update_scheduler.h"

#include <cmath>
#include <cstdlib>

namespace sgf::graph {

void UpdateScheduler::Track(SegmentId id, int surfel_count) { states_[id].count = surfel_count; }

void UpdateScheduler::Forget(SegmentId id) { states_.erase(id); }

bool UpdateScheduler::Due(const State& s, int frame) const {
    if (s.count < params_.min_surfels) return false;
    if (s.fed_frame < 0) return true;
    if (frame - s.fed_frame >= params_.refeed_timeout_frames) return true;
    // The ratio is a float (0.1f is slightly above 0.1): a relative tolerance keeps exactly 10%
    // due.
    const double change = std::abs(s.count - s.fed_count);
    return change >= static_cast<double>(params_.refeed_change_ratio) * s.fed_count * (1.0 - 1e-6);
}

bool UpdateScheduler::IsDue(SegmentId id, int frame) const {
    auto it = states_.find(id);
    return it != states_.end() && Due(it->second, frame);
}

std::vector<SegmentId> UpdateScheduler::Due(int frame) const {
    std::vector<SegmentId> out;
    for (const auto& [id, s] : states_) {
        if (Due(s, frame)) out.push_back(id);
    }
    return out;
}

void UpdateScheduler::MarkFed(const std::vector<SegmentId>& ids, int frame) {
    for (SegmentId id : ids) {
        auto it = states_.find(id);
        if (it == states_.end()) continue;
        it->second.fed_count = it->second.count;
        it->second.fed_frame = frame;
    }
}

int UpdateScheduler::LastFed(SegmentId id) const {
    auto it = states_.find(id);
    return it == states_.end() ? -1 : it->second.fed_frame;
}

}  // namespace sgf::graph
