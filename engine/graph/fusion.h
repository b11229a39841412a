#pragma once
/// Temporal fusion of the network's predictions (the paper's Sec. 3.3): per node a running
/// average of the class distribution and per directed edge one of the predicate probabilities,
/// each new prediction weighted 1 against the accumulated weight, which is capped (w_max = 100),
/// so old evidence fades once a segment has been seen often. Segment merges combine their
/// distributions by weight. Instances with ids that stay stable from update to update.

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "engine/core/ids.h"
#include "engine/graph/neighbour_graph.h"
#include "engine/io/label_set.h"

namespace sgf::graph {

struct FusionParams {
    bool enabled = true;        ///< false: every prediction replaces the previous one (weight 1)
    float weight_cap = 100.0f;  ///< w_max, > 0
    /// Weight of one prediction: false = 1 (the paper); true = the surfels its segment had then
    /// over `size_unit` (at least 1; an edge: the smaller of its two ends), so a prediction on a
    /// segment seen twice as large counts twice as much as an early, partial-shape one.
    bool weight_by_size = false;
    float size_unit = 512.0f;  ///< surfels per unit of weight, > 0
};

/// One fused distribution.
template <std::size_t K>
struct Fused {
    std::array<float, K> probs{};
    float weight = 0.0f;  ///< accumulated weight (capped)
    int updates = 0;      ///< predictions fused in
    int last_frame = -1;  ///< frames processed when the last prediction was taken
};

using FusedClasses = Fused<io::kNumClasses>;
using FusedPredicates = Fused<io::kNumPredicates>;

/// The fused beliefs about every node and directed edge.
class PredictionFusion {
public:
    explicit PredictionFusion(FusionParams params = {});

    /// Fuses one class distribution (kNumClasses values) of `id`, whose segment had `surfels`
    /// surfels (used with `weight_by_size`).
    void AddNode(SegmentId id, const float* probs, int frame, int surfels = 0);
    /// Fuses one predicate distribution (kNumPredicates values) of the edge from -> to, the
    /// smaller end having `surfels` surfels.
    void AddEdge(const SegmentPair& edge, const float* probs, int frame, int surfels = 0);
    /// The weight one prediction on a segment of `surfels` surfels gets.
    float ObservationWeight(int surfels) const;
    /// Segment `from` was merged into `into`: the survivor's distribution becomes the
    /// weight-averaged one (weights add, capped); `from`'s edges move onto `into` and combine
    /// with those it already has; edges between the two disappear.
    void Merge(SegmentId from, SegmentId into);
    /// Keeps only the nodes in `nodes` and the edges in `edges` (the current graph).
    void Retain(const std::set<SegmentId>& nodes, const std::set<SegmentPair>& edges);

    const std::map<SegmentId, FusedClasses>& nodes() const { return nodes_; }
    const std::map<SegmentPair, FusedPredicates>& edges() const { return edges_; }
    const FusionParams& params() const { return params_; }

private:
    template <std::size_t K>
    void Fuse(const float* probs, int frame, float w_new, Fused<K>* f) const;
    template <std::size_t K>
    void Combine(const Fused<K>& from, Fused<K>* into) const;

    FusionParams params_;
    std::map<SegmentId, FusedClasses> nodes_;
    std::map<SegmentPair, FusedPredicates> edges_;
};

/// Keeps instance ids stable while components of `same part` change: a component keeps the id
/// of the previous instance it overlaps most (by member surfels), one component per id, as long
/// as that id is not a live segment outside it; others take their smallest member's id. Ids are
/// segment ids (a member's, or one that no longer exists), so they never collide with the
/// default id of an unlabelled segment.
class InstanceTracker {
public:
    /// `component`: segment -> component key (any id shared by the members); `surfels`: member
    /// sizes; `alive`: every segment of the current map. Returns segment -> instance id.
    std::map<SegmentId, SegmentId> Assign(const std::map<SegmentId, SegmentId>& component,
                                          const std::map<SegmentId, int>& surfels,
                                          const std::set<SegmentId>& alive);

private:
    std::map<SegmentId, SegmentId> previous_;  ///< segment -> instance id of the last call
};

}  // namespace sgf::graph
