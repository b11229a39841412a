#pragma once
/// Helpers of the graph tests: hand-built surfel maps.

#include <Eigen/Core>

#include "engine/graph/segment_properties.h"
#include "engine/recon/surfel_map.h"

namespace sgf::graph::test {

/// Appends one surfel at `p` (metres) labelled `label`; its colour encodes `tag` (0..255).
inline std::uint32_t AddSurfel(recon::SurfelMap* map, const Eigen::Vector3f& p, SegmentId label,
                               bool stable = true, std::uint8_t tag = 0) {
    recon::Surfel s;
    s.position = p;
    s.normal = Eigen::Vector3f::UnitZ();
    s.color = {tag, static_cast<std::uint8_t>(255 - tag), 7};
    s.radius_m = 0.01f;
    s.confidence = stable ? 3.0f : 1.0f;
    s.stable = stable;
    s.label = label;
    s.label_confidence = 1.0f;
    return map->Add(s);
}

/// Fills the box [lo, hi] with an n x n x n lattice of stable surfels labelled `label`.
inline void AddLattice(recon::SurfelMap* map, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                       SegmentId label, int n = 3) {
    for (int x = 0; x < n; ++x)
        for (int y = 0; y < n; ++y)
            for (int z = 0; z < n; ++z) {
                const Eigen::Vector3f t(x, y, z);
                AddSurfel(map, lo + (hi - lo).cwiseProduct(t / static_cast<float>(n - 1)), label);
            }
}

/// Same node: counts and boxes exactly, centroid and std within `tol_m` (sums in a different
/// surfel order, after recon's swap-removals, may round differently in the last bit).
inline bool SameNode(const SegmentProperties& a, const SegmentProperties& b, float tol_m = 1e-6f) {
    return a.id == b.id && a.surfel_count == b.surfel_count && a.bbox == b.bbox &&
           a.max_length_m == b.max_length_m && a.volume_m3 == b.volume_m3 &&
           (a.centroid_m - b.centroid_m).cwiseAbs().maxCoeff() <= tol_m &&
           (a.std_m - b.std_m).cwiseAbs().maxCoeff() <= tol_m;
}

}  // namespace sgf::graph::test
