#pragma once
/// Incremental inference with a per-layer feature cache (the paper's Fig. 3): level-0 features
/// are computed only for the nodes an update feeds (and the edges touching them or new), each
/// GNN layer recomputes the set of the level before widened by one hop, and everything else
/// reuses cached features, down to each edge's message and each node's products where the
/// attention allows it (Model::PerEdgeMessages, Model::LayerNodeTerms). Removed nodes and edges
/// drop out of the cache; the nodes they touched are recomputed from the first GNN layer on.
/// Besides the layers' own work an update costs one walk over the input's edges: cache entries link
/// to their edges by pointer, and the sets of a layer are sorted vectors. Free of LibTorch: it
/// drives Model's pieces.

#include <cstdint>
#include <map>
#include <vector>

#include "engine/core/ids.h"
#include "engine/gnn/model.h"
#include "engine/graph/graph_sample.h"
#include "engine/graph/neighbour_graph.h"

namespace sgf::gnn {

/// The inputs of one update, copied off the reconstruction thread.
struct UpdateInput {
    std::uint64_t graph_version = 0;  ///< SceneGraph::version() when taken
    int frame = 0;                    ///< frames processed when taken
    std::vector<SegmentId> nodes;     ///< every node the network sees, ascending
    /// Fresh samples (points, geometry) of the nodes to (re)encode: due, new, or changed by a
    /// merge. Its edges are unused. Every node of `nodes` without cached features must be here.
    graph::GraphSample fed;
    std::vector<graph::SegmentPair> edges;  ///< directed (from, to), both ends in `nodes`
    std::vector<float> descriptors;         ///< edges x kEdgeDescriptorSize, current values
};

/// What one update computed (the paper's supplementary runtime table), rows and milliseconds.
struct UpdateStats {
    int nodes = 0;                  ///< nodes of the graph after the update
    int edges = 0;                  ///< directed edges of the graph after the update
    int node_features = 0;          ///< level-0 node features computed (PointNet)
    int edge_features = 0;          ///< level-0 edge features computed
    std::vector<int> layer_nodes;   ///< per GNN layer, node features computed
    std::vector<int> layer_edges;   ///< per GNN layer, edge features computed
    int class_predictions = 0;      ///< nodes whose class distribution was recomputed
    int predicate_predictions = 0;  ///< edges whose predicate distribution was recomputed
    /// Fed nodes whose points, geometry and surfel count equal the cached ones (a re-feed of a
    /// segment that did not change): not encoded again, and nothing around them recomputed
    /// unless an edge's descriptor changed. What the feed reaches within the layers' hops is
    /// output from the cache (equal to a recompute); the counts above leave it out.
    int unchanged_fed = 0;
    /// Per GNN layer, edges whose edge-only term (Model::LayerEdgeTerm) was computed; the
    /// other edges of layer_edges reused the cached one.
    std::vector<int> layer_edge_terms;
    /// Per GNN layer, the incoming messages the node half took from the cache instead of
    /// computing them (Model::PerEdgeMessages() only): edges outside layer_edges.
    std::vector<int> layer_messages_reused;
    /// Per GNN layer, the nodes whose terms (Model::LayerNodeTerms) were computed; the layer's
    /// other nodes and ends of its edges reused the cached ones (Model::PerEdgeMessages() only).
    std::vector<int> layer_node_terms;
    /// Multiply-adds of the network's matrix products in this update (Model::ThreadMultiplyAdds):
    /// its compute, free of timing noise.
    std::int64_t multiply_adds = 0;
    double node_ms = 0.0;          ///< level-0 node features
    double edge_ms = 0.0;          ///< level-0 edge features
    std::vector<double> layer_ms;  ///< per GNN layer
    double heads_ms = 0.0;         ///< class and predicate heads
    double total_ms = 0.0;         ///< the whole update, bookkeeping included
};

/// Distributions for a set of nodes and directed edges.
/// Nodes and edges in no particular order: the recomputed ones, then those output from the cache.
struct UpdateOutput {
    std::uint64_t graph_version = 0;
    int frame = 0;
    std::vector<SegmentId> nodes;
    std::vector<float> class_probs;  ///< nodes x kNumClasses
    std::vector<graph::SegmentPair> edges;
    std::vector<float> predicate_probs;  ///< edges x kNumPredicates
    UpdateStats stats;
};

/// The feature cache of one graph and the updates that maintain it.
class IncrementalPredictor {
public:
    /// `model` must outlive the predictor.
    explicit IncrementalPredictor(const Model& model);
    // The cache links its entries by pointer: a copy links its own entries again (checkpoints
    // copy the predictor), a move keeps the maps' nodes and so the links.
    IncrementalPredictor(const IncrementalPredictor& other);
    IncrementalPredictor& operator=(const IncrementalPredictor& other);
    IncrementalPredictor(IncrementalPredictor&&) noexcept = default;
    IncrementalPredictor& operator=(IncrementalPredictor&&) noexcept = default;

    /// Brings the cache to the graph of `in` and returns the distributions of the nodes and
    /// edges whose outputs were recomputed, and of those a fed node whose inputs had not changed
    /// would have recomputed (from the cache, which equals a recompute); others are not repeated.
    UpdateOutput Update(const UpdateInput& in);
    /// The cached distributions of every node and edge.
    UpdateOutput Current() const;
    /// The whole network run from scratch over the cached inputs of every node and edge (the
    /// same graph state): what Current() must equal. Stats count everything as computed.
    UpdateOutput Recompute() const;
    /// The cached inputs as one GraphSample (nodes ascending, edges in key order).
    graph::GraphSample CachedGraph() const;

    std::size_t nodes() const { return nodes_.size(); }
    std::size_t edges() const { return edges_.size(); }
    void Clear();

private:
    struct EdgeState;
    struct NodeState {
        SegmentId id;
        int surfels = 0;
        std::vector<float> points;              ///< points_per_node x kPointChannels, as fed
        std::vector<float> geometry;            ///< kNodeGeometrySize, as fed
        std::vector<std::vector<float>> level;  ///< layers + 1 feature vectors
        /// Per layer, Model::LayerNodeTerms of level[l] (Model::PerEdgeMessages() only; empty
        /// until computed, and emptied whenever level[l] changes): a node whose features did
        /// not change but a neighbour's did is not multiplied again.
        std::vector<std::vector<float>> terms;
        std::vector<float> class_probs;
        /// The edges into and out of the node, in key order (rebuilt when the edges change).
        std::vector<EdgeState*> in, out;
        std::uint64_t mark = 0;  ///< scratch of one update: a stamp (see NextStamp)
        int row = 0;             ///< scratch: the node's row in a gathered batch
    };
    struct EdgeState {
        graph::SegmentPair key;
        NodeState* from = nullptr;  ///< its ends (set with the adjacency)
        NodeState* to = nullptr;
        std::vector<float> descriptor;          ///< as last encoded
        std::vector<std::vector<float>> level;  ///< layers + 1 feature vectors
        /// Per layer, Model::LayerEdgeTerm of level[l] (empty until computed): an edge whose
        /// own features did not change but an end's did reuses it.
        std::vector<std::vector<float>> term;
        /// Per layer, the edge's message to its `to` end (Model::PerEdgeMessages() only): a
        /// node whose incoming edges did not all change takes the maximum with the kept ones.
        std::vector<std::vector<float>> message;
        std::vector<float> predicate_probs;
        std::uint64_t fresh = 0;   ///< scratch: stamp of the set whose features changed
        std::uint64_t in_set = 0;  ///< scratch: stamp of the set a layer computes
    };
    /// Sets of cached nodes (ascending id) and edges (ascending key) within one update.
    using NodeSet = std::vector<NodeState*>;
    using EdgeSet = std::vector<EdgeState*>;

    /// True when row `row` of `fed` (pn floats of points) is what node `s` was last encoded
    /// from: same points, geometry and surfel count.
    static bool SameAsCached(const NodeState& s, const graph::GraphSample& fed, std::size_t row,
                             std::size_t pn);
    /// A value no mark holds yet.
    std::uint64_t NextStamp() { return ++stamp_; }
    /// Every node's `in` and `out` and every edge's ends, from the edges of the cache.
    void RebuildAdjacency();
    /// One hop: `edges` gains every edge at a node of `nodes`, then `nodes` their targets.
    static void Widen(NodeSet* nodes, EdgeSet* edges);
    /// Appends to `out` the cached distributions of `nodes` and `edges`, but for those whose
    /// mark / in_set is `done`.
    static void AppendCached(const NodeSet& nodes, const EdgeSet& edges, std::uint64_t done,
                             UpdateOutput* out);
    /// Runs GNN layer `l` for `node_set` / `edge_set`, storing level l+1. The edges whose
    /// level-l features changed in this update have `fresh` == `fresh_stamp`.
    void RunLayer(int l, const NodeSet& node_set, const EdgeSet& edge_set,
                  std::uint64_t fresh_stamp, UpdateStats* stats);

    const Model* model_;
    int points_per_node_ = 0;
    std::uint64_t stamp_ = 0;
    std::map<SegmentId, NodeState> nodes_;
    std::map<graph::SegmentPair, EdgeState> edges_;
};

}  // namespace sgf::gnn
