#pragma once
/// Object instances from predictions (the paper's panoptic by-product): nodes joined through
/// `same part` edges whose two ends have the same predicted class form one instance; the
/// instance id is the smallest segment id in it.
///
/// Two rules decide which joins are made:
/// - `kComponents` (the paper's): union-find over every edge whose probability reaches the
///   threshold, so one confident edge joins two groups however the other edges between them
///   vote;
/// - `kAverageLinkage` (the default): agglomerative clustering. Groups start as single nodes;
///   the two groups whose edges between them have the highest mean probability join, while that
///   mean reaches the threshold. Two objects of one class side by side (two curtain panels, a
///   run of cabinets) then stay apart unless most of the edges between them say `same part`.

#include <string>
#include <vector>

#include "engine/core/ids.h"

namespace sgf::graph {

/// One directed edge's `same part` evidence.
struct SamePartEdge {
    int from = 0;  ///< node index
    int to = 0;    ///< node index
    float probability = 0.0f;
};

enum class InstanceRule {
    kAverageLinkage,  ///< join groups while the mean probability of their edges reaches the
                      ///< threshold
    kComponents,      ///< union-find over the edges that reach the threshold (the paper)
};

/// "average" or "components".
const char* InstanceRuleName(InstanceRule rule);
/// The rule named `name`; false when there is none.
bool ParseInstanceRule(const std::string& name, InstanceRule* rule);

/// Instance of every node (its smallest member's segment id). Only edges with
/// `node_class[from] == node_class[to]` count; `threshold` is the probability (kComponents) or
/// mean probability (kAverageLinkage) a join needs.
std::vector<SegmentId> InstancesFromSamePart(const std::vector<SegmentId>& node_ids,
                                             const std::vector<int>& node_class,
                                             const std::vector<SamePartEdge>& edges,
                                             float threshold = 0.5f,
                                             InstanceRule rule = InstanceRule::kAverageLinkage);

}  // namespace sgf::graph
