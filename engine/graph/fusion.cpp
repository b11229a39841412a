#include "engine/graph/fusion.h"

#include <algorithm>
#include <tuple>

#include "engine/core/error.h"

namespace sgf::graph {

PredictionFusion::PredictionFusion(FusionParams params) : params_(params) {
    SGF_ASSERT(params_.weight_cap > 0.0f);
    SGF_ASSERT(params_.size_unit > 0.0f);
}

float PredictionFusion::ObservationWeight(int surfels) const {
    if (!params_.weight_by_size) return 1.0f;
    return std::max(1.0f, static_cast<float>(surfels) / params_.size_unit);
}

template <std::size_t K>
void PredictionFusion::Fuse(const float* probs, int frame, float w_new, Fused<K>* f) const {
    if (!params_.enabled || f->updates == 0) {
        std::copy(probs, probs + K, f->probs.begin());
        f->weight = params_.enabled ? std::min(w_new, params_.weight_cap) : 1.0f;
    } else {
        const float w = f->weight;
        for (std::size_t k = 0; k < K; ++k) {
            f->probs[k] = (w * f->probs[k] + w_new * probs[k]) / (w + w_new);
        }
        f->weight = std::min(w + w_new, params_.weight_cap);
    }
    ++f->updates;
    f->last_frame = std::max(f->last_frame, frame);
}

template <std::size_t K>
void PredictionFusion::Combine(const Fused<K>& from, Fused<K>* into) const {
    if (from.updates == 0) return;
    if (into->updates == 0) {
        *into = from;
        return;
    }
    if (params_.enabled) {
        const float total = from.weight + into->weight;
        for (std::size_t k = 0; k < K; ++k) {
            into->probs[k] = (from.weight * from.probs[k] + into->weight * into->probs[k]) / total;
        }
        into->weight = std::min(total, params_.weight_cap);
    } else if (from.last_frame > into->last_frame) {
        into->probs = from.probs;  // without fusion the latest prediction stands
    }
    into->updates += from.updates;
    into->last_frame = std::max(into->last_frame, from.last_frame);
}

void PredictionFusion::AddNode(SegmentId id, const float* probs, int frame, int surfels) {
    Fuse(probs, frame, ObservationWeight(surfels), &nodes_[id]);
}

void PredictionFusion::AddEdge(const SegmentPair& edge, const float* probs, int frame,
                               int surfels) {
    Fuse(probs, frame, ObservationWeight(surfels), &edges_[edge]);
}

void PredictionFusion::Merge(SegmentId from, SegmentId into) {
    if (from == into) return;
    if (const auto it = nodes_.find(from); it != nodes_.end()) {
        Combine(it->second, &nodes_[into]);
        nodes_.erase(it);
    }
    std::vector<std::pair<SegmentPair, FusedPredicates>> moved;
    for (auto it = edges_.begin(); it != edges_.end();) {
        const auto [a, b] = it->first;
        if (a != from && b != from) {
            ++it;
            continue;
        }
        const SegmentPair key{a == from ? into : a, b == from ? into : b};
        if (key.first != key.second) moved.emplace_back(key, it->second);
        it = edges_.erase(it);
    }
    for (const auto& [key, f] : moved) {
        if (const auto it = edges_.find(key); it != edges_.end()) {
            Combine(f, &it->second);
        } else {
            edges_[key] = f;
        }
    }
}

void PredictionFusion::Retain(const std::set<SegmentId>& nodes,
                              const std::set<SegmentPair>& edges) {
    for (auto it = nodes_.begin(); it != nodes_.end();) {
        it = nodes.count(it->first) > 0 ? std::next(it) : nodes_.erase(it);
    }
    for (auto it = edges_.begin(); it != edges_.end();) {
        it = edges.count(it->first) > 0 ? std::next(it) : edges_.erase(it);
    }
}

std::map<SegmentId, SegmentId> InstanceTracker::Assign(
    const std::map<SegmentId, SegmentId>& component, const std::map<SegmentId, int>& surfels,
    const std::set<SegmentId>& alive) {
    std::map<SegmentId, std::vector<SegmentId>> members;  // component key -> members
    for (const auto& [seg, key] : component) members[key].push_back(seg);
    // Overlap (member surfels) of every component with every previous instance.
    std::map<std::pair<SegmentId, SegmentId>, long long> overlap;  // (component, old id)
    for (const auto& [seg, key] : component) {
        const auto old = previous_.find(seg);
        if (old == previous_.end()) continue;
        const auto s = surfels.find(seg);
        overlap[{key, old->second}] += 1 + (s != surfels.end() ? std::max(0, s->second) : 0);
    }
    std::vector<std::tuple<long long, SegmentId, SegmentId>> candidates;
    for (const auto& [k, v] : overlap) candidates.emplace_back(v, k.first, k.second);
    std::sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) {
        if (std::get<0>(x) != std::get<0>(y)) return std::get<0>(x) > std::get<0>(y);
        return std::tie(std::get<1>(x), std::get<2>(x)) < std::tie(std::get<1>(y), std::get<2>(y));
    });
    std::map<SegmentId, SegmentId> id_of;  // component key -> instance id
    std::set<SegmentId> used;
    for (const auto& [v, key, old] : candidates) {
        if (id_of.count(key) > 0 || used.count(old) > 0) continue;
        const auto& m = members[key];
        const bool member = std::find(m.begin(), m.end(), old) != m.end();
        if (!member && alive.count(old) > 0) continue;  // would collide with a live segment
        id_of[key] = old;
        used.insert(old);
    }
    for (const auto& [key, m] : members) {
        if (id_of.count(key) == 0) id_of[key] = *std::min_element(m.begin(), m.end());
    }
    std::map<SegmentId, SegmentId> out;
    for (const auto& [seg, key] : component) out[seg] = id_of[key];
    previous_ = out;
    return out;
}

}  // namespace sgf::graph
