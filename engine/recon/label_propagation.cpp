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
    for (std::int32_t l : seen_labels_) label_pixels_[static_cast<std::size_t>(l)] = 0;
    seen_labels_.clear();
    if (label_pixels_.size() < parent_.size()) label_pixels_.resize(parent_.size(), 0);
    const auto& labels = map.raw_labels();
    region_px_.assign(n, 0);
    for (std::size_t p = 0; p < regions.size(); ++p) {
        const int r = regions.data()[p];
        ++region_px_[static_cast<std::size_t>(r)];
        const std::int32_t s = pixels.surfel.data()[p];
        if (r == 0 || s < 0 || pixels.is_new.data()[p]) continue;
        const std::int32_t l = labels[static_cast<std::size_t>(s)];
        if (l == 0) continue;
        ++associated_[static_cast<std::size_t>(r)];
        if (label_pixels_[static_cast<std::size_t>(l)]++ == 0) seen_labels_.push_back(l);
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

bool LabelPropagator::Qualifies(int region, const Overlap& o) const {
    const float assoc = static_cast<float>(associated_[static_cast<std::size_t>(region)]);
    return o.pixels >= params_.overlap_px_min &&
           static_cast<float>(o.pixels) >= params_.overlap_ratio_min * assoc;
}

bool LabelPropagator::Taken(std::int32_t label) const {
    return std::find(taken_.begin(), taken_.end(), label) != taken_.end();
}

// The label with the most pixels in `region` that is a root, not taken this frame, was created
// fewer than young_segment_frames ago and shows most of its pixels of this frame in `region`;
// 0 when there is none.
std::int32_t LabelPropagator::YoungOverlap(int region) const {
    if (params_.young_segment_frames <= 0) return 0;
    const Overlap* best = nullptr;
    for (const Overlap& o : overlaps_[static_cast<std::size_t>(region)]) {
        const auto l = static_cast<std::size_t>(o.label);
        if (l >= born_.size() || born_[l] == 0 ||
            frame_ - born_[l] >= params_.young_segment_frames || Root(o.label) != o.label ||
            Taken(o.label)) {
            continue;
        }
        if (!MostlyInside(o)) continue;  // most of what the frame sees of it is elsewhere
        if (!best || o.pixels > best->pixels) best = &o;
    }
    return best ? best->label : 0;
}

// Each label goes to at most one large region per frame: regions claim labels in order of
// overlap (most associated pixels first), and a region of split_region_px_min pixels or more
// whose labels are all taken by bigger overlaps starts a new segment (smaller regions share the
// taken label). A label seen in two large regions separated by edges is thereby split
// rather than spread over both (a leak in an earlier frame does not stay baked in), and its
// surfels in the other region move to that region's label as their confidence runs out.
void LabelPropagator::ChooseLabels(int region_count, SurfelMap* map,
                                   std::vector<std::pair<int, int>>* votes) {
    claims_.clear();
    for (int r = 1; r <= region_count; ++r) {
        auto& list = overlaps_[static_cast<std::size_t>(r)];
        std::sort(list.begin(), list.end(), [](const Overlap& a, const Overlap& b) {
            return a.pixels > b.pixels || (a.pixels == b.pixels && a.label < b.label);
        });
        if (!list.empty() && Qualifies(r, list.front()))
            claims_.emplace_back(list.front().pixels, r);
    }
    std::sort(claims_.begin(), claims_.end(), [](const auto& a, const auto& b) {
        return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    taken_.clear();
    for (const auto& claim : claims_) {
        const int r = claim.second;
        for (const Overlap& o : overlaps_[static_cast<std::size_t>(r)]) {
            if (!Qualifies(r, o)) break;  // sorted by pixels: the rest do not qualify either
            // Small regions (noise fragments of a segment) share a taken label.
            if (region_px_[static_cast<std::size_t>(r)] >= params_.split_region_px_min &&
                Taken(o.label))
                continue;
            taken_.push_back(o.label);
            region_label_[static_cast<std::size_t>(r)] = o.label;
            break;
        }
    }
    for (int r = 1; r <= region_count; ++r) {
        std::int32_t& chosen = region_label_[static_cast<std::size_t>(r)];
        if (chosen == 0) {
            // Too small to start a segment: its surfels stay unlabelled until a bigger region
            // covers them (boundary slivers would otherwise become tiny mixed segments).
            if (region_px_[static_cast<std::size_t>(r)] < params_.new_segment_px_min) continue;
            if (const std::int32_t young = YoungOverlap(r); young != 0) {
                taken_.push_back(young);
                chosen = young;
                continue;
            }
            const auto label = static_cast<std::int32_t>(map->NewSegment().value());
            parent_.resize(static_cast<std::size_t>(label) + 1);
            parent_[static_cast<std::size_t>(label)] = label;
            created_.push_back(label);
            if (born_.size() <= static_cast<std::size_t>(label)) {
                born_.resize(static_cast<std::size_t>(label) + 1, 0);
            }
            born_[static_cast<std::size_t>(label)] = frame_;
            chosen = label;
            continue;
        }
        // A second label shares the region when it covers a good part of the region and the
        // region also holds most of both labels as seen in this frame; the pair votes for a
        // merge, and the second label's surfels here keep it until the vote decides. A label
        // mostly elsewhere (a leak into a corner of another segment) does not vote, and its
        // surfels here move to the region's label as their confidence runs out.
        auto& list = overlaps_[static_cast<std::size_t>(r)];
        const float assoc = static_cast<float>(associated_[static_cast<std::size_t>(r)]);
        const Overlap* best = nullptr;
        for (const Overlap& o : list) {
            if (o.label == chosen) best = &o;
        }
        const bool best_inside = MostlyInside(*best);
        for (Overlap& o : list) {
            if (o.label == chosen || o.pixels < params_.overlap_px_min ||
                static_cast<float>(o.pixels) < params_.merge_ratio_min * assoc)
                continue;
            if (!best_inside || !MostlyInside(o)) continue;  // the pair cannot vote
            o.merge_candidate = true;
            has_candidates_[static_cast<std::size_t>(r)] = 1;
            votes->emplace_back(chosen, o.label);
        }
    }
}

void LabelPropagator::Merge(const std::vector<std::pair<int, int>>& votes, SurfelMap* map,
                            std::vector<SegmentEvent>* events, PropagationStats* stats) {
    // One vote per pair and frame, however many regions the pair shares.
    std::vector<std::uint64_t> keys;
    keys.reserve(votes.size());
    for (const auto& [a, b] : votes) keys.push_back(PairKey(a, b));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    // Pending pairs seen in this frame without sharing a region start over: a merge needs
    // merge_confidence frames in a row where the two are seen together.
    for (auto it = merge_votes_.begin(); it != merge_votes_.end();) {
        const std::int32_t a = Root(static_cast<std::int32_t>(it->first >> 32));
        const std::int32_t b = Root(static_cast<std::int32_t>(it->first & 0xffffffffu));
        const bool voted = std::binary_search(keys.begin(), keys.end(), it->first);
        if (a == b || (!voted && LabelPixels(a) >= params_.overlap_px_min &&
                       LabelPixels(b) >= params_.overlap_px_min)) {
            it = merge_votes_.erase(it);
        } else {
            ++it;
        }
    }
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

// Segments that stay a few stable surfels long after they were created are fragments: a
// region that split off for a frame or two and took a few surfels along, or a sliver between
// two objects. Their surfels become unlabelled (a region big enough to start a segment may
// label them again). fragment_surfels_max stays below new_segment_px_min, so a segment that a
// region keeps labelling grows past it and is never dropped and started again.
void LabelPropagator::DropFragments(int age_frames_min, SurfelMap* map, PropagationStats* stats) {
    const std::size_t labels = static_cast<std::size_t>(map->MaxSegmentId().value()) + 1;
    const auto& label_of = map->raw_labels();
    const auto& stable_flag = map->stable_flags();
    std::vector<int> stable(labels, 0);
    for (std::size_t i = 0; i < label_of.size(); ++i) {
        stable[static_cast<std::size_t>(label_of[i])] += stable_flag[i];
    }
    std::vector<std::uint8_t> drop(labels, 0);
    bool any = false;
    for (std::size_t l = 1; l < labels; ++l) {
        const auto label = static_cast<std::int32_t>(l);
        if (stable[l] > params_.fragment_surfels_max || Root(label) != label ||
            map->SegmentSurfelCount(SegmentId(label)) == 0) {
            continue;
        }
        const std::int32_t born = l < born_.size() ? born_[l] : 0;
        if (frame_ - born < age_frames_min) continue;
        drop[l] = 1;
        ++stats->fragments_dropped;
        any = true;
    }
    if (!any) return;
    for (std::size_t i = 0; i < label_of.size(); ++i) {
        if (drop[static_cast<std::size_t>(label_of[i])]) map->SetLabel(i, SegmentId(0), 0.0f);
    }
}

int LabelPropagator::LabelPixels(std::int32_t label) const {
    const auto l = static_cast<std::size_t>(label);
    return label > 0 && l < label_pixels_.size() ? label_pixels_[l] : 0;
}

bool LabelPropagator::MostlyInside(const Overlap& o) const {
    return static_cast<float>(o.pixels) >=
           params_.merge_label_share_min * static_cast<float>(LabelPixels(o.label));
}

// In a region shared by several labels, new surfels take the label of the nearest pixel (in
// steps within the region) whose surfel already carries one of them, rather than the region's
// label: a region that spans two segments until they merge does not grow one into the other.
void LabelPropagator::SpreadLocalLabels(const Image<int>& regions, const PixelSurfels& pixels,
                                        const SurfelMap& map) {
    const int w = regions.width(), h = regions.height();
    if (local_label_.width() != w || local_label_.height() != h) {
        local_label_ = Image<std::int32_t>(w, h);
    }
    std::fill(local_label_.pixels().begin(), local_label_.pixels().end(), 0);
    queue_.clear();
    const auto& labels = map.raw_labels();
    std::int32_t* local = local_label_.data();
    for (int p = 0; p < w * h; ++p) {
        const int r = regions.data()[p];
        if (r == 0 || !has_candidates_[static_cast<std::size_t>(r)]) continue;
        const std::int32_t s = pixels.surfel.data()[p];
        if (s < 0 || pixels.is_new.data()[p]) continue;
        const std::int32_t l = labels[static_cast<std::size_t>(s)];
        if (l == 0) continue;
        if (l != region_label_[static_cast<std::size_t>(r)] && !IsMergeCandidate(r, l)) continue;
        local[p] = l;
        queue_.push_back(p);
    }
    for (std::size_t head = 0; head < queue_.size(); ++head) {
        const int p = queue_[head];
        const int x = p % w, y = p / w, r = regions.data()[p];
        const int nb[4] = {x > 0 ? p - 1 : -1, x + 1 < w ? p + 1 : -1, y > 0 ? p - w : -1,
                           y + 1 < h ? p + w : -1};
        for (int q : nb) {
            if (q < 0 || local[q] != 0 || regions.data()[q] != r) continue;
            local[q] = local[p];
            queue_.push_back(q);
        }
    }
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
        if (pixels.covered.data()[p]) {  // seen, but neither fused nor created: no vote
            segment_ids->data()[p] = current;
            continue;
        }
        if (r == 0) {
            Touch(current);
            segment_ids->data()[p] = current;
            continue;
        }
        const std::int32_t target = region_label_[static_cast<std::size_t>(r)];
        if (target == 0) {
            Touch(current);
            segment_ids->data()[p] = current;
            continue;
        }
        if (current != target && !pixels.is_new.data()[p] && IsMergeCandidate(r, current)) {
            // Keep the label until the merge vote decides; relabelling now would hide the
            // overlap that the vote counts.
            Touch(current);
            segment_ids->data()[p] = current;
            continue;
        }
        if (pixels.is_new.data()[p] || current == 0) {
            const std::int32_t local = local_label_.data()[p];
            map->SetLabel(i, SegmentId(local != 0 ? Root(local) : target), 1.0f);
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
    if (params_.fragment_surfels_max > 0 &&
        frame % std::max(1, params_.fragment_check_frames) == 0) {
        DropFragments(params_.fragment_age_frames, map, &stats);
    }
    CountOverlaps(regions, region_count, pixels, *map);
    region_label_.assign(static_cast<std::size_t>(region_count) + 1, 0);
    has_candidates_.assign(static_cast<std::size_t>(region_count) + 1, 0);
    std::vector<std::pair<int, int>> votes;
    ChooseLabels(region_count, map, &votes);
    stats.new_segments = static_cast<int>(created_.size());
    Merge(votes, map, events, &stats);
    for (auto& l : region_label_) l = Root(l);
    SpreadLocalLabels(regions, pixels, *map);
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
    AppendRemovals(map, events);
    return stats;
}

void LabelPropagator::AppendRemovals(SurfelMap* map, std::vector<SegmentEvent>* events) const {
    std::vector<std::int32_t> emptied = map->TakeEmptied();
    std::sort(emptied.begin(), emptied.end());
    emptied.erase(std::unique(emptied.begin(), emptied.end()), emptied.end());
    for (std::int32_t l : emptied) {
        if (Root(l) == l && map->SegmentSurfelCount(SegmentId(l)) == 0)
            events->push_back({SegmentEvent::Type::kRemoved, SegmentId(l), SegmentId(0)});
    }
}

// The age rule gives a young segment time to grow; after the last frame there is none, so what
// is still a fragment then stays one (a sliver seen in the last frames, a glimpse of a surface).
PropagationStats LabelPropagator::DropRemainingFragments(SurfelMap* map,
                                                         std::vector<SegmentEvent>* events) {
    PropagationStats stats;
    if (params_.fragment_surfels_max > 0 && params_.fragments_at_end) {
        DropFragments(0, map, &stats);
    }
    AppendRemovals(map, events);
    return stats;
}

}  // namespace sgf::recon
