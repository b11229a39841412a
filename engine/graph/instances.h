#pragma once
/// Object instances from predictions (the paper's panoptic by-product): nodes joined by a
/// `same part` edge whose two ends have the same predicted class form one instance (union-find);
/// the instance id is the smallest segment id in it.

#include <vector>

#include "engine/core/ids.h"

namespace sgf::graph {

/// One directed edge's `same part` evidence.
struct SamePartEdge {
    int from = 0;  ///< node index
    int to = 0;    ///< node index
    float probability = 0.0f;
};

/// Instance of every node (its smallest member's segment id). An edge joins its ends when its
/// probability is at least `threshold` and `node_class[from] == node_class[to]`.
std::vector<SegmentId> InstancesFromSamePart(const std::vector<SegmentId>& node_ids,
                                             const std::vector<int>& node_class,
                                             const std::vector<SamePartEdge>& edges,
                                             float threshold = 0.5f);

}  // namespace sgf::graph
