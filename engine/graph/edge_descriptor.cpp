#include "engine/graph/edge_descriptor.h"

#include <cmath>

namespace sgf::graph {

EdgeDescriptor ComputeEdgeDescriptor(const SegmentProperties& i, const SegmentProperties& j,
                                     float min_extent_m) {
    const Eigen::Vector3d bi = i.bbox.Size().cwiseMax(min_extent_m).cast<double>();
    const Eigen::Vector3d bj = j.bbox.Size().cwiseMax(min_extent_m).cast<double>();
    EdgeDescriptor d{};
    for (int k = 0; k < 3; ++k) {
        d[static_cast<std::size_t>(k)] = i.centroid_m[k] - j.centroid_m[k];
        d[static_cast<std::size_t>(3 + k)] = i.std_m[k] - j.std_m[k];
        d[static_cast<std::size_t>(6 + k)] = static_cast<float>(std::log(bi[k] / bj[k]));
    }
    d[9] = static_cast<float>(std::log(bi.prod() / bj.prod()));
    d[10] = static_cast<float>(std::log(bi.maxCoeff() / bj.maxCoeff()));
    return d;
}

}  // namespace sgf::graph
