#pragma once
/// The 11-d geometric descriptor of a directed edge i -> j that the network's edge encoder reads
/// (public code, CVPR'21): [c_i - c_j (3), s_i - s_j (3), log(b_i / b_j) (3), log(V_i / V_j),
/// log(L_i / L_j)] with centroid c, per-axis std s, bbox size b, volume V and maximum length L.

#include <array>

#include "engine/graph/segment_properties.h"

namespace sgf::graph {

inline constexpr int kEdgeDescriptorSize = 11;
/// Metres for the first six entries; natural-log ratios for the rest.
using EdgeDescriptor = std::array<float, kEdgeDescriptorSize>;

/// Descriptor of the edge from `i` to `j`. Bbox sides are clamped to at least `min_extent_m`
/// (volume and max length follow from the clamped sides) so flat or single-surfel segments give
/// finite logs. Descriptor(j, i) = -Descriptor(i, j).
EdgeDescriptor ComputeEdgeDescriptor(const SegmentProperties& i, const SegmentProperties& j,
                                     float min_extent_m);

}  // namespace sgf::graph
