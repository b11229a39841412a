#pragma once
/// The scene graph network as the rest of the engine sees it (no LibTorch in this header): a
/// model is created from a configuration or loaded from a model file with its metadata, and
/// predicts class and predicate probabilities for a GraphSample.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/gnn/gnn_config.h"
#include "engine/graph/graph_sample.h"

namespace sgf::gnn {

/// Probabilities for every node and directed edge of one GraphSample.
struct Prediction {
    std::size_t nodes = 0;
    std::size_t edges = 0;
    std::vector<float> class_probs;      ///< nodes x kNumClasses, rows sum to 1
    std::vector<float> predicate_probs;  ///< edges x kNumPredicates, independent sigmoids
    const float* ClassRow(std::size_t i) const;
    const float* PredicateRow(std::size_t k) const;
    int ArgmaxClass(std::size_t i) const;
};

/// Feature vectors of one network level, one row per node or edge (row-major).
struct FeatureRows {
    int dim = 0;
    std::vector<float> data;  ///< rows() x dim
    std::size_t rows() const { return dim > 0 ? data.size() / static_cast<std::size_t>(dim) : 0; }
    const float* Row(std::size_t i) const {
        return data.data() + i * static_cast<std::size_t>(dim);
    }
};

/// A network with its weights.
class Model {
public:
    /// A freshly initialised network (deterministic in `seed`).
    static Model Create(const NetworkConfig& config, std::uint64_t seed);
    /// Loads `path` (the weights file `X.pt` or its metadata `X.json`; both must exist). Checks
    /// the metadata's format, label sets, weights size and checksum, and that the weights fit
    /// the architecture; throws InputError naming the file and the reason otherwise.
    static Model Load(const std::string& path);

    Model(Model&&) noexcept;
    Model& operator=(Model&&) noexcept;
    ~Model();

    /// Writes `X.pt` and `X.json` (the given metadata object plus format, labels, network and
    /// weights fields) atomically; `path` is either name. Throws OutputError.
    void Save(const std::string& path, const std::string& metadata_json) const;

    /// Inference on one graph (no gradients, dropout off). Nodes with more stored points than
    /// the configured number use the first `points`; with fewer, points repeat.
    Prediction Predict(const graph::GraphSample& sample) const;

    // The forward pass in pieces, for incremental inference (gnn::IncrementalPredictor): the
    // pieces chained over a whole graph give Predict's result. No gradients, dropout off.

    /// Level-0 node features (PointNet + geometry) of the rows `nodes` of `sample` (all when
    /// empty), in that order.
    FeatureRows EncodeNodes(const graph::GraphSample& sample, const std::vector<int>& nodes) const;
    /// Level-0 edge features of `descriptors` (count x graph::kEdgeDescriptorSize).
    FeatureRows EncodeEdges(const std::vector<float>& descriptors) const;
    /// GNN layer `layer` (0-based), edge half, in two steps. LayerEdgeTerm: the part that
    /// depends on the edges' own previous-level features alone (rows x hidden_dim); it stays
    /// valid while they do. LayerEdgesFromTerm: the new features of the edges `from` -> `to`
    /// (row indices into `node`) from those terms and the previous level's features of their
    /// ends. Both apply the network's between-layer ReLU to their inputs when `layer` > 0.
    FeatureRows LayerEdgeTerm(int layer, const FeatureRows& edge) const;
    FeatureRows LayerEdgesFromTerm(int layer, const FeatureRows& node, const FeatureRows& edge_term,
                                   const std::vector<int>& from, const std::vector<int>& to) const;
    /// GNN layer `layer`, node half: the new features of every row of `node` (previous level)
    /// from the messages of the edges `from` -> `to` given with their new features. A row's
    /// result is right only when all its incoming edges are given. Not for PerEdgeMessages()
    /// networks, whose node half is LayerNodesFromTerms.
    FeatureRows LayerNodes(int layer, const FeatureRows& node, const FeatureRows& new_edge,
                           const std::vector<int>& from, const std::vector<int>& to) const;
    /// True when a node's message is the elementwise maximum of messages that each depend on
    /// one edge and its ends (FAT attention, or none). Messages can then be kept per edge, and
    /// a layer runs from per-node terms: the three functions below chained equal
    /// LayerEdgesFromTerm and LayerNodes.
    bool PerEdgeMessages() const;
    /// PerEdgeMessages() only. Every product of a node's previous-level features that layer
    /// `layer` takes (rows x a width of the layer's own); they stay valid while those features
    /// do, so a node whose features did not change need not be multiplied again.
    FeatureRows LayerNodeTerms(int layer, const FeatureRows& node) const;
    /// The new features of the edges `from` -> `to` (row indices into `node_terms`) from their
    /// LayerEdgeTerm and their ends' terms, and in `messages` each edge's message to its `to`
    /// end (rows x node_dim).
    FeatureRows LayerEdgesFromNodeTerms(int layer, const FeatureRows& node_terms,
                                        const FeatureRows& edge_term, const std::vector<int>& from,
                                        const std::vector<int>& to, FeatureRows* messages) const;
    /// The node half for the rows `rows` of `node_terms`, from each one's maximum incoming
    /// message (zero for a node without incoming edges), rows x node_dim both.
    FeatureRows LayerNodesFromTerms(int layer, const FeatureRows& node_terms,
                                    const std::vector<int>& rows, const FeatureRows& message) const;
    /// Class probabilities (rows x kNumClasses) of last-level node features.
    std::vector<float> ClassProbs(const FeatureRows& node) const;
    /// Predicate probabilities (rows x kNumPredicates) of last-level edge features.
    std::vector<float> PredicateProbs(const FeatureRows& edge) const;

    const NetworkConfig& config() const;
    /// The id recorded in the metadata (empty for a created model).
    const std::string& id() const;
    /// The metadata JSON the model was loaded with ("{}" for a created model).
    const std::string& metadata() const;
    std::int64_t ParameterCount() const;

    /// Multiply-adds of the matrix products (linear layers, 1x1 convolutions) that this thread
    /// has run through any network so far; the difference over a call is that call's compute.
    static std::int64_t ThreadMultiplyAdds();

    /// LibTorch intra-op threads for this process (and OpenBLAS, when it is the BLAS).
    static void SetThreads(int threads);

    struct Impl;
    Impl& impl() const { return *impl_; }

private:
    explicit Model(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

/// `X.pt` and `X.json` for a model path given as either (or without extension).
std::pair<std::string, std::string> ModelFiles(const std::string& path);

}  // namespace sgf::gnn
