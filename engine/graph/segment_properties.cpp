#include "engine/graph/segment_properties.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/core/hash.h"

namespace sgf::graph {

namespace {

// Uniform integer in [0, bound); the modulo bias is below bound / 2^64, negligible here.
std::size_t Below(std::uint64_t* state, std::size_t bound) {
    return static_cast<std::size_t>(SplitMix64(state) % bound);
}

}  // namespace

void PropertyAccumulator::Add(const Eigen::Vector3f& p) {
    const Eigen::Vector3d d = p.cast<double>();
    if (count == 0) {
        min_m = p;
        max_m = p;
    } else {
        min_m = min_m.cwiseMin(p);
        max_m = max_m.cwiseMax(p);
    }
    ++count;
    sum += d;
    sum_sq += d.cwiseProduct(d);
}

SegmentProperties PropertyAccumulator::Finish(SegmentId id, int frame) const {
    SegmentProperties p;
    p.id = id;
    p.last_changed_frame = frame;
    p.surfel_count = static_cast<int>(count);
    if (count == 0) return p;
    const double n = static_cast<double>(count);
    const Eigen::Vector3d mean = sum / n;
    const Eigen::Vector3d var = (sum_sq / n - mean.cwiseProduct(mean)).cwiseMax(0.0);
    p.centroid_m = mean.cast<float>();
    p.std_m = var.cwiseSqrt().cast<float>();
    p.bbox = {min_m, max_m};
    const Eigen::Vector3f size = p.bbox.Size();
    p.max_length_m = size.maxCoeff();
    p.volume_m3 = size.prod();
    return p;
}

SegmentProperties ComputeSegmentProperties(const recon::SurfelMap& map, SegmentId id, int frame) {
    return ComputeSegmentProperties(map, std::vector<SegmentId>{id}, frame).front();
}

std::vector<SegmentProperties> ComputeSegmentProperties(const recon::SurfelMap& map,
                                                        const std::vector<SegmentId>& ids,
                                                        int frame) {
    // One pass over the map with a label -> slot table touches every surfel once however many
    // segments changed. Sums run in the map's index order; an incremental update equals a
    // recompute from scratch exactly except where recon's swap-removal has since reordered a
    // segment's surfels (then centroid and std may differ in the last bit).
    std::int64_t max_id = 0;
    for (SegmentId id : ids) max_id = std::max(max_id, id.value());
    std::vector<int> slot(static_cast<std::size_t>(max_id) + 1, -1);
    for (std::size_t k = 0; k < ids.size(); ++k) {
        SGF_ASSERT(ids[k].value() > 0);
        slot[static_cast<std::size_t>(ids[k].value())] = static_cast<int>(k);
    }
    std::vector<PropertyAccumulator> acc(ids.size());
    const auto& labels = map.raw_labels();
    const auto& stable = map.stable_flags();
    const auto& positions = map.positions();
    for (std::size_t i = 0; i < map.size(); ++i) {
        const std::int32_t l = labels[i];
        if (l <= 0 || l > max_id || !stable[i]) continue;
        const int s = slot[static_cast<std::size_t>(l)];
        if (s >= 0) acc[static_cast<std::size_t>(s)].Add(positions[i]);
    }
    std::vector<SegmentProperties> out;
    out.reserve(ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k) out.push_back(acc[k].Finish(ids[k], frame));
    return out;
}

SegmentSample SampleStableSurfels(const recon::SurfelMap& map, SegmentId id, int n,
                                  std::uint64_t seed) {
    SGF_ASSERT(n >= 0);
    std::vector<std::uint32_t> all, pool;
    map.CollectSegmentSurfels(id, &all);
    pool.reserve(all.size());
    for (std::uint32_t i : all) {
        if (map.stable(i)) pool.push_back(i);
    }
    SegmentSample sample;
    if (pool.empty() || n == 0) return sample;
    std::uint64_t state = seed ^ (static_cast<std::uint64_t>(id.value()) * 0xd6e8feb86659fd93ull);
    const auto count = static_cast<std::size_t>(n);
    std::vector<std::uint32_t> chosen;
    chosen.reserve(count);
    if (pool.size() >= count) {
        // Partial Fisher-Yates: the first n of a random permutation.
        for (std::size_t k = 0; k < count; ++k) {
            std::swap(pool[k], pool[k + Below(&state, pool.size() - k)]);
        }
        chosen.assign(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(count));
    } else {
        chosen = pool;
        while (chosen.size() < count) chosen.push_back(pool[Below(&state, pool.size())]);
    }
    sample.positions.reserve(count);
    sample.normals.reserve(count);
    sample.colors.reserve(count);
    for (std::uint32_t i : chosen) {
        sample.positions.push_back(map.positions()[i]);
        sample.normals.push_back(map.normals()[i]);
        sample.colors.push_back(map.colors()[i]);
    }
    return sample;
}

}  // namespace sgf::graph
