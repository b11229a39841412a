#include "engine/graph/label_completion.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include <Eigen/Geometry>

namespace sgf::graph {
namespace {

/// Largest search grid; a wider box gets coarser cells.
constexpr double kMaxGridCells = 2e6;

/// Cubic cells of `size` over a box, indexed densely (x fastest).
struct DenseCells {
    Eigen::Vector3f origin;
    float size = 1.0f;
    Eigen::Vector3i dims;

    DenseCells(const Eigen::AlignedBox3f& box, float cell_m)
        : origin(box.min()),
          size(cell_m),
          dims((box.sizes() / cell_m).array().floor().cast<int>() + 1) {}
    std::size_t count() const { return static_cast<std::size_t>(dims.prod()); }
    /// The cell of a point of the box (points beyond its faces go to the nearest cell).
    Eigen::Vector3i Of(const Eigen::Vector3f& p) const {
        return ((p - origin) / size)
            .array()
            .floor()
            .cast<int>()
            .cwiseMax(0)
            .cwiseMin(dims.array() - 1);
    }
    bool Inside(const Eigen::Vector3i& c) const {
        return (c.array() >= 0).all() && (c.array() < dims.array()).all();
    }
    std::size_t Index(const Eigen::Vector3i& c) const {
        return (static_cast<std::size_t>(c.z()) * static_cast<std::size_t>(dims.y()) +
                static_cast<std::size_t>(c.y())) *
                   static_cast<std::size_t>(dims.x()) +
               static_cast<std::size_t>(c.x());
    }
};

}  // namespace

std::map<SegmentId, CompletedLabel> CompleteLabels(
    const std::vector<Eigen::Vector3f>& positions, const std::vector<SegmentId>& segments,
    const std::map<SegmentId, SegmentLabel>& labelled, float radius_m) {
    std::map<SegmentId, CompletedLabel> out;
    if (radius_m <= 0.0f || labelled.empty()) return out;
    const std::size_t n = std::min(positions.size(), segments.size());
    // Label of each segment id by direct index: the map's surfels of one segment are spread
    // over the arrays, so a tree lookup per surfel would dominate.
    using Entry = const std::pair<const SegmentId, SegmentLabel>;
    const std::int64_t max_id = labelled.rbegin()->first.value();
    std::vector<Entry*> by_id(static_cast<std::size_t>(std::max<std::int64_t>(max_id, 0)) + 1,
                              nullptr);
    for (const auto& entry : labelled) {
        if (entry.first.value() > 0) by_id[static_cast<std::size_t>(entry.first.value())] = &entry;
    }
    const auto label_of = [&](SegmentId id) -> Entry* {
        const std::int64_t v = id.value();
        return v > 0 && v <= max_id ? by_id[static_cast<std::size_t>(v)] : nullptr;
    };
    std::vector<std::size_t> open;
    std::map<SegmentId, int> open_count;
    Eigen::AlignedBox3f box;
    for (std::size_t i = 0; i < n; ++i) {
        if (segments[i] == SegmentId(0) || label_of(segments[i]) != nullptr) continue;
        open.push_back(i);
        ++open_count[segments[i]];
        box.extend(positions[i]);
    }
    if (open.empty()) return out;
    // Only labelled surfels within the radius of the open ones' box can vote. They go into a
    // dense grid over that box (a counting sort by cell, no hashing): the map has some 10^5
    // labelled surfels and this runs after every prediction update in the viewer.
    box.min().array() -= radius_m;
    box.max().array() += radius_m;
    float cell = 0.5f * radius_m;
    while (static_cast<double>(DenseCells(box, cell).count()) > kMaxGridCells) cell *= 1.5f;
    const DenseCells fine(box, cell);
    const int rings = static_cast<int>(std::ceil(radius_m / cell - 1e-4f));
    // A coarse mask (cells of the radius) of where open surfels are, widened by one cell:
    // most labelled surfels are far from every open one and are skipped after one look-up.
    const DenseCells coarse(box, std::max(radius_m, cell));
    std::vector<std::uint8_t> near(coarse.count(), 0);
    for (std::size_t i : open) {
        const Eigen::Vector3i c0 = coarse.Of(positions[i]);
        for (int dz = -1; dz <= 1; ++dz) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const Eigen::Vector3i c = c0 + Eigen::Vector3i(dx, dy, dz);
                    if (coarse.Inside(c)) near[coarse.Index(c)] = 1;
                }
            }
        }
    }
    std::vector<std::uint32_t> start(fine.count() + 1, 0);
    std::vector<std::pair<std::size_t, std::size_t>> sources;  // (surfel, cell)
    for (std::size_t i = 0; i < n; ++i) {
        if (!box.contains(positions[i]) || !near[coarse.Index(coarse.Of(positions[i]))]) continue;
        Entry* entry = label_of(segments[i]);
        if (entry == nullptr || entry->second.class_id < 0) continue;
        const std::size_t c = fine.Index(fine.Of(positions[i]));
        sources.emplace_back(i, c);
        ++start[c + 1];
    }
    if (sources.empty()) return out;
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    std::vector<std::size_t> in_cell(sources.size());
    for (const auto& [i, c] : sources) in_cell[fill[c]++] = i;
    // Nearest labelled surfel within the radius: rings of cells around the query's, stopping
    // once the best lies nearer than any cell of the next ring can (a point outside ring k is
    // at least k cells from the query).
    const float r2 = radius_m * radius_m;
    const auto nearest = [&](const Eigen::Vector3f& q) -> long long {
        const Eigen::Vector3i c0 = fine.Of(q);
        long long best = -1;
        float best_d2 = r2;
        for (int k = 0; k <= rings; ++k) {
            for (int dz = -k; dz <= k; ++dz) {
                for (int dy = -k; dy <= k; ++dy) {
                    for (int dx = -k; dx <= k; ++dx) {
                        if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != k) continue;
                        const Eigen::Vector3i c = c0 + Eigen::Vector3i(dx, dy, dz);
                        if (!fine.Inside(c)) continue;
                        const std::size_t l = fine.Index(c);
                        for (std::uint32_t j = start[l]; j < start[l + 1]; ++j) {
                            const float d2 = (positions[in_cell[j]] - q).squaredNorm();
                            if (d2 <= best_d2)
                                best_d2 = d2, best = static_cast<long long>(in_cell[j]);
                        }
                    }
                }
            }
            const float reach = static_cast<float>(k) * cell;
            if (best >= 0 && best_d2 <= reach * reach) break;
        }
        return best;
    };
    // Votes per open segment: (instance, class) -> count, and per source segment within it.
    using LabelKey = std::pair<SegmentId, int>;
    std::map<SegmentId, std::map<LabelKey, int>> votes;
    std::map<SegmentId, std::map<LabelKey, std::map<SegmentId, int>>> sources_of;
    for (std::size_t i : open) {
        const long long j = nearest(positions[i]);
        if (j < 0) continue;
        const auto& [source, label] = *label_of(segments[static_cast<std::size_t>(j)]);
        const LabelKey key{label.instance, label.class_id};
        ++votes[segments[i]][key];
        ++sources_of[segments[i]][key][source];
    }
    for (const auto& [segment, tally] : votes) {
        // Ascending keys: a tie keeps the lower instance, then the lower class.
        const auto* best = &*tally.begin();
        for (const auto& entry : tally) {
            if (entry.second > best->second) best = &entry;
        }
        CompletedLabel c;
        c.instance = best->first.first;
        c.class_id = best->first.second;
        int best_source_votes = 0;
        for (const auto& [source, k] : sources_of[segment][best->first]) {
            if (k > best_source_votes) best_source_votes = k, c.source = source;
        }
        c.share = static_cast<float>(best->second) / static_cast<float>(open_count[segment]);
        out[segment] = c;
    }
    return out;
}

}  // namespace sgf::graph
