#include "engine/recon/label_propagation.h"

#include <algorithm>

namespace sgf::recon {

namespace {

std::uint64_t PairKey(std::int32_t a, std::int32_t b) {
    const auto lo = static_cast<std::uint32_t>(std::min(a, b));
    const auto hi = static_cast<std::uint32_t>(std::max(a, b));
    return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

}  // namespace

std::int32_t LabelPropagator::Root(std::int32_t label) const {
    if (label <= 0 || static_cast<std::size_t>(label) >= parent_.size()) return label;
    std::int32_t r = label;
    while (parent_[static_cast<std::size_t>(r)] != r) r = parent_[static_cast<std::size_t>(r)];
    while (parent_[static_cast<std::size_t>(label)] != r) {
        const std::int32_t next = parent_[static_cast<std::size_t>(label)];
        parent_[static_cast<std::size_t>(label)] = r;
        label = next;
    }
    return r;
}

SegmentId LabelPropagator::Find(SegmentId id) const {
    return SegmentId(Root(static_cast<std::int32_t>(id.value())));
}

void LabelPropagator::Touch(std::int32_t label) {
    if (label <= 0) return;
    const auto l = static_cast<std::size_t>(label);
    if (touched_stamp_.size() <= l) touched_stamp_.resize(l + 1, 0);
    if (touched_stamp_[l] == frame_ + 1) return;
    touched_stamp_[l] = frame_ + 1;
    touched_.push_back(label);
}

// Only pixels fused into an already labelled surfel vote: new and unlabelled surfels have no
// opinion, so a region that extends a known segment into unseen surface keeps its label.
void LabelPropagator::CountOverlaps(const Image<int>& regions, int region_count,
                                    const PixelSurfels& pixels, const SurfelMap& map) {
    const auto n = static_cast<std::size_t>(region_count) + 1;
    if (overlaps_.size() < n) overlaps_.resize(n);
    for (std::size_t r = 0; r < n; ++r) overlaps_[r].clear();
    associated_.assign(n, 0);
    const auto& labels = map.raw_labels();
    for (std::size_t p = 0; p < regions.size(); ++p) {
        const int r = regions.data()[p];
        const std::int32_t s = pixels.surfel.data()[p];
        if (r == 0 || s < 0 || pixels.is_new.data()[p]) continue;
        const std::int32_t l = labels[static_cast<std::size_t>(s)];
        if (l == 0) continue;
        ++associated_[static_cast<std::size_t>(r)];
        auto& list = overlaps_[static_cast<std::size_t>(r)];
        auto it =
            std::find_if(list.begin(), list.end(), [l](const Overlap& o) { return o.label == l; });
        if (it == list.end()) {
            list.push_back({l, 1, false});
        } else {
            ++it->pixels;
        }
    }
}

std::int32_t LabelPropagator::ChooseLabel(int region, SurfelMap* map,
                                          std::vector<std::pair<int, int>>* votes) {
    auto& list = overlaps_[static_cast<std::size_t>(region)];
    const float assoc = static_cast<float>(associated_[static_cast<std::size_t>(region)]);
    Overlap* best = nullptr;
    for (Overlap& o : list) {
        if (best == nullptr || o.pixels > best->pixels ||
            (o.pixels == best->pixels && o.label < best->label))
            best = &o;
    }
    if (best != nullptr && best->pixels >= params_.overlap_px_min &&
        static_cast<float>(best->pixels) >= params_.overlap_ratio_min * assoc) {
        for (Overlap& o : list) {
            if (&o == best || o.pixels < params_.overlap_px_min ||
                static_cast<float>(o.pixels) < params_.merge_ratio_min * assoc)
                continue;
            votes->emplace_back(best->label, o.label);
            o.merge_candidate = true;
        }
        return best->label;
    }
    const auto label = static_cast<std::int32_t>(map->NewSegment().value());
    parent_.resize(static_cast<std::size_t>(label) + 1);
    parent_[static_cast<std::size_t>(label)] = label;
    created_.push_back(label);
    return label;
}

void LabelPropagator::Merge(const std::vector<std::pair<int, int>>& votes, SurfelMap* map,
                            std::vector<SegmentEvent>* events, PropagationStats* stats) {
    // One vote per pair and frame, however many regions the pair shares.
    std::vector<std::uint64_t> keys;
    keys.reserve(votes.size());
    for (const auto& [a, b] : votes) keys.push_back(PairKey(a, b));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    bool merged = false;
    for (std::uint64_t key : keys) {
        int& count = merge_votes_[key];
        if (++count < params_.merge_confidence) continue;
        merge_votes_.erase(key);
        const std::int32_t a = Root(static_cast<std::int32_t>(key >> 32));
        const std::int32_t b = Root(static_cast<std::int32_t>(key & 0xffffffffu));
        if (a == b) continue;
        // The bigger segment survives (fewer surfels change); ties keep the older id.
        const int na = map->SegmentSurfelCount(SegmentId(a));
        const int nb = map->SegmentSurfelCount(SegmentId(b));
        const bool keep_a = na > nb || (na == nb && a < b);
        const std::int32_t into = keep_a ? a : b, from = keep_a ? b : a;
        parent_[static_cast<std::size_t>(from)] = into;
        events->push_back({SegmentEvent::Type::kMerged, SegmentId(from), SegmentId(into)});
        Touch(into);
        ++stats->merges;
        merged = true;
    }
    if (!merged) return;
    std::vector<std::int32_t> root(parent_.size());
    for (std::size_t l = 0; l < root.size(); ++l) root[l] = Root(static_cast<std::int32_t>(l));
    map->RemapLabels(root);
}

bool LabelPropagator::IsMergeCandidate(int region, std::int32_t label) const {
    for (const Overlap& o : overlaps_[static_cast<std::size_t>(region)]) {
        if (o.label == label) return o.merge_candidate;
    }
    return false;
}

void LabelPropagator::AssignSurfels(const Image<int>& regions, const PixelSurfels& pixels,
                                    SurfelMap* map, Image<int>* segment_ids) {
    const auto& labels = map->raw_labels();
    const auto& confs = map->label_confidences();
    for (std::size_t p = 0; p < regions.size(); ++p) {
        const std::int32_t s = pixels.surfel.data()[p];
        if (s < 0) {
            segment_ids->data()[p] = 0;
            continue;
        }
        const auto i = static_cast<std::size_t>(s);
        const std::int32_t current = labels[i];
        const int r = regions.data()[p];
        if (r == 0) {
            Touch(current);
            segment_ids->data()[p] = current;
            continue;
        }
        const std::int32_t target = region_label_[static_cast<std::size_t>(r)];
        if (current != target && !pixels.is_new.data()[p] && IsMergeCandidate(r, current)) {
            // Keep the label until the merge vote decides; relabelling now would hide the
            // overlap that the vote counts.
            Touch(current);
            segment_ids->data()[p] = current;
            continue;
        }
        if (pixels.is_new.data()[p] || current == 0) {
            map->SetLabel(i, SegmentId(target), 1.0f);
        } else if (current == target) {
            map->SetLabelConfidence(i, std::min(confs[i] + 1.0f, params_.label_confidence_max));
        } else if (confs[i] - 1.0f <= 0.0f) {
            Touch(current);
            map->SetLabel(i, SegmentId(target), 1.0f);
        } else {
            map->SetLabelConfidence(i, confs[i] - 1.0f);
        }
        Touch(labels[i]);
        segment_ids->data()[p] = labels[i];
    }
}

PropagationStats LabelPropagator::Process(const Image<int>& regions, int region_count,
                                          const PixelSurfels& pixels, std::int32_t frame,
                                          SurfelMap* map, std::vector<SegmentEvent>* events,
                                          Image<int>* segment_ids) {
    SGF_ASSERT(pixels.surfel.size() == regions.size());
    frame_ = frame;
    touched_.clear();
    created_.clear();
    const auto max_label = static_cast<std::size_t>(map->MaxSegmentId().value());
    for (std::size_t l = parent_.size(); l <= max_label; ++l) {
        parent_.push_back(static_cast<std::int32_t>(l));
    }
    if (segment_ids->width() != regions.width() || segment_ids->height() != regions.height()) {
        *segment_ids = Image<int>(regions.width(), regions.height());
    }
    PropagationStats stats;
    CountOverlaps(regions, region_count, pixels, *map);
    region_label_.assign(static_cast<std::size_t>(region_count) + 1, 0);
    std::vector<std::pair<int, int>> votes;
    for (int r = 1; r <= region_count; ++r) {
        region_label_[static_cast<std::size_t>(r)] = ChooseLabel(r, map, &votes);
    }
    stats.new_segments = static_cast<int>(created_.size());
    Merge(votes, map, events, &stats);
    for (auto& l : region_label_) l = Root(l);
    AssignSurfels(regions, pixels, map, segment_ids);

    for (std::int32_t l : created_) {
        if (map->SegmentSurfelCount(SegmentId(l)) > 0)
            events->push_back({SegmentEvent::Type::kAdded, SegmentId(l), SegmentId(0)});
    }
    for (std::int32_t l : touched_) {
        const bool created = std::find(created_.begin(), created_.end(), l) != created_.end();
        if (!created && Root(l) == l && map->SegmentSurfelCount(SegmentId(l)) > 0)
            events->push_back({SegmentEvent::Type::kGrown, SegmentId(l), SegmentId(0)});
    }
    std::vector<std::int32_t> emptied = map->TakeEmptied();
    std::sort(emptied.begin(), emptied.end());
    emptied.erase(std::unique(emptied.begin(), emptied.end()), emptied.end());
    for (std::int32_t l : emptied) {
        if (Root(l) == l && map->SegmentSurfelCount(SegmentId(l)) == 0)
            events->push_back({SegmentEvent::Type::kRemoved, SegmentId(l), SegmentId(0)});
    }
    return stats;
}

}  // namespace sgf::recon
