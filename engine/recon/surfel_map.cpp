#include "engine/recon/surfel_map.h"

#include <algorithm>

#include "engine/core/error.h"

namespace sgf::recon {

Surfel SurfelMap::Get(std::size_t i) const {
    SGF_ASSERT(i < size());
    Surfel s;
    s.position = positions_[i];
    s.normal = normals_[i];
    s.color = colors_[i];
    s.radius_m = radii_m_[i];
    s.confidence = confidences_[i];
    s.stable = stable_[i] != 0;
    s.first_seen = first_seen_[i];
    s.last_seen = last_seen_[i];
    s.label = SegmentId(labels_[i]);
    s.label_confidence = label_confidences_[i];
    return s;
}

int SurfelMap::SegmentSurfelCount(SegmentId id) const {
    const auto v = id.value();
    if (v <= 0 || v >= static_cast<std::int64_t>(segment_sizes_.size())) return 0;
    return segment_sizes_[static_cast<std::size_t>(v)];
}

std::vector<SegmentId> SurfelMap::SegmentIds() const {
    std::vector<SegmentId> ids;
    ids.reserve(live_segments_);
    for (std::size_t l = 1; l < segment_sizes_.size(); ++l) {
        if (segment_sizes_[l] > 0) ids.emplace_back(static_cast<std::int64_t>(l));
    }
    return ids;
}

void SurfelMap::CollectSegmentSurfels(SegmentId id, std::vector<std::uint32_t>* out) const {
    const auto v = static_cast<std::int32_t>(id.value());
    for (std::size_t i = 0; i < labels_.size(); ++i) {
        if (labels_[i] == v) out->push_back(static_cast<std::uint32_t>(i));
    }
}

void SurfelMap::GroupBySegment(std::vector<std::uint32_t>* offsets,
                               std::vector<std::uint32_t>* indices) const {
    offsets->assign(segment_sizes_.size() + 1, 0);
    for (std::int32_t l : labels_) ++(*offsets)[static_cast<std::size_t>(l) + 1];
    for (std::size_t l = 1; l < offsets->size(); ++l) (*offsets)[l] += (*offsets)[l - 1];
    indices->resize(labels_.size());
    std::vector<std::uint32_t> cursor(offsets->begin(), offsets->end() - 1);
    for (std::size_t i = 0; i < labels_.size(); ++i) {
        (*indices)[cursor[static_cast<std::size_t>(labels_[i])]++] = static_cast<std::uint32_t>(i);
    }
}

std::uint32_t SurfelMap::Add(const Surfel& s) {
    positions_.push_back(s.position);
    normals_.push_back(s.normal);
    colors_.push_back(s.color);
    radii_m_.push_back(s.radius_m);
    confidences_.push_back(s.confidence);
    stable_.push_back(s.stable ? 1 : 0);
    first_seen_.push_back(s.first_seen);
    last_seen_.push_back(s.last_seen);
    const auto label = static_cast<std::int32_t>(s.label.value());
    SGF_ASSERT(label >= 0 && label < next_label_);
    labels_.push_back(label);
    label_confidences_.push_back(s.label_confidence);
    stable_count_ += s.stable ? 1 : 0;
    CountLabel(label, +1);
    const auto index = static_cast<std::uint32_t>(positions_.size() - 1);
    // The cube's integer coordinates, 21 bits each (+-524 km at 0.5 m), packed into one key.
    const Eigen::Vector3i c = (s.position / kChunkSizeM).array().floor().cast<int>();
    const std::uint64_t key = (static_cast<std::uint64_t>(c.x() & 0x1fffff) << 42) |
                              (static_cast<std::uint64_t>(c.y() & 0x1fffff) << 21) |
                              static_cast<std::uint64_t>(c.z() & 0x1fffff);
    const auto [it, added] =
        chunk_ids_.try_emplace(key, static_cast<std::uint32_t>(chunks_.size()));
    if (added) chunks_.emplace_back();
    Chunk& chunk = chunks_[it->second];
    chunk.bounds.extend(s.position);
    ++chunk.surfels;
    chunk_of_.push_back(it->second);
    return index;
}

SegmentId SurfelMap::NewSegment() {
    segment_sizes_.push_back(0);
    return SegmentId(next_label_++);
}

void SurfelMap::CountLabel(std::int32_t label, int delta) {
    int& n = segment_sizes_[static_cast<std::size_t>(label)];
    if (label != 0 && n == 0 && delta > 0) ++live_segments_;
    n += delta;
    SGF_ASSERT(n >= 0);
    if (label != 0 && n == 0 && delta < 0) {
        --live_segments_;
        emptied_.push_back(label);
    }
}

void SurfelMap::SetLabel(std::size_t i, SegmentId label, float label_confidence) {
    const auto l = static_cast<std::int32_t>(label.value());
    SGF_ASSERT(l >= 0 && l < next_label_);
    if (labels_[i] != l) {
        CountLabel(labels_[i], -1);
        CountLabel(l, +1);
        labels_[i] = l;
    }
    label_confidences_[i] = label_confidence;
}

void SurfelMap::Fuse(std::size_t i, const Eigen::Vector3f& position, const Eigen::Vector3f& normal,
                     Rgb8 color, float radius_m, float weight, std::int32_t frame,
                     float confidence_max, float stable_confidence) {
    const float c = confidences_[i], sum = c + weight;
    const float a = c / sum, b = weight / sum;
    positions_[i] = a * positions_[i] + b * position;
    const Eigen::Vector3f n = a * normals_[i] + b * normal;
    const float len = n.norm();
    if (len > 1e-6f) normals_[i] = n / len;
    Rgb8& rgb = colors_[i];
    rgb.r = static_cast<std::uint8_t>(a * rgb.r + b * color.r + 0.5f);
    rgb.g = static_cast<std::uint8_t>(a * rgb.g + b * color.g + 0.5f);
    rgb.b = static_cast<std::uint8_t>(a * rgb.b + b * color.b + 0.5f);
    radii_m_[i] = std::min(radii_m_[i], radius_m);
    confidences_[i] = std::min(sum, confidence_max);
    last_seen_[i] = frame;
    chunks_[chunk_of_[i]].bounds.extend(positions_[i]);
    if (!stable_[i] && confidences_[i] >= stable_confidence) {
        stable_[i] = 1;
        ++stable_count_;
    }
}

void SurfelMap::RemoveAt(std::size_t i) {
    const std::size_t last = size() - 1;
    stable_count_ -= stable_[i];
    CountLabel(labels_[i], -1);
    --chunks_[chunk_of_[i]].surfels;
    chunk_of_[i] = chunk_of_[last];  // the last surfel moves to index i
    chunk_of_.pop_back();
    if (i != last) {
        positions_[i] = positions_[last];
        normals_[i] = normals_[last];
        colors_[i] = colors_[last];
        radii_m_[i] = radii_m_[last];
        confidences_[i] = confidences_[last];
        stable_[i] = stable_[last];
        first_seen_[i] = first_seen_[last];
        last_seen_[i] = last_seen_[last];
        labels_[i] = labels_[last];
        label_confidences_[i] = label_confidences_[last];
    }
    positions_.pop_back();
    normals_.pop_back();
    colors_.pop_back();
    radii_m_.pop_back();
    confidences_.pop_back();
    stable_.pop_back();
    first_seen_.pop_back();
    last_seen_.pop_back();
    labels_.pop_back();
    label_confidences_.pop_back();
}

std::size_t SurfelMap::RemoveStale(std::int32_t frame, int timeout_frames) {
    std::size_t removed = 0;
    std::size_t i = 0;
    while (i < size()) {
        if (!stable_[i] && frame - last_seen_[i] > timeout_frames) {
            RemoveAt(i);
            ++removed;
        } else {
            ++i;
        }
    }
    return removed;
}

void SurfelMap::RemapLabels(const std::vector<std::int32_t>& root) {
    for (std::size_t i = 0; i < labels_.size(); ++i) {
        const std::int32_t l = labels_[i];
        if (l == 0 || static_cast<std::size_t>(l) >= root.size() || root[l] == l) continue;
        CountLabel(l, -1);
        CountLabel(root[l], +1);
        labels_[i] = root[l];
    }
}

std::vector<std::int32_t> SurfelMap::TakeEmptied() {
    std::vector<std::int32_t> out;
    out.swap(emptied_);
    return out;
}

}  // namespace sgf::recon
