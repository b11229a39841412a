#pragma once
/// LibTorch modules of the scene graph network (internal to engine/gnn; include only from its
/// .cpp files). Each layer's node and edge features are kept as separate tensors, indexed by
/// node and edge, so incremental inference can cache and reuse them.

#include <vector>

#include <torch/torch.h>

#include "engine/gnn/gnn_config.h"
#include "engine/gnn/model.h"
#include "engine/graph/graph_sample.h"

namespace sgf::gnn {

/// A stack of Linear layers with ReLU between them (and after the last when `relu_last`).
class MlpImpl : public torch::nn::Module {
public:
    MlpImpl(const std::vector<int>& sizes, bool relu_last);
    torch::Tensor forward(torch::Tensor x);

private:
    std::vector<torch::nn::Linear> layers_;
    bool relu_last_;
};
TORCH_MODULE(Mlp);

/// PointNet without batch norm: shared per-point MLP (1x1 convolutions), max-pooled.
class PointNetImpl : public torch::nn::Module {
public:
    PointNetImpl(int in_channels, int out_dim);
    /// points [N, C, P] -> [N, out_dim]
    torch::Tensor forward(torch::Tensor points);

private:
    torch::nn::Conv1d c1_{nullptr}, c2_{nullptr}, c3_{nullptr};
};
TORCH_MODULE(PointNet);

/// One message-passing layer: edges are updated from their two ends, then nodes from the
/// attention-weighted messages of their incoming edges.
class GnnLayerImpl : public torch::nn::Module {
public:
    explicit GnnLayerImpl(const NetworkConfig& c);
    /// node [N, Dn], edge [E, De], from/to [E] (messages flow from -> to). Returns the new
    /// node and edge features.
    std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& node,
                                                    const torch::Tensor& edge,
                                                    const torch::Tensor& from,
                                                    const torch::Tensor& to);

private:
    torch::Tensor Messages(const torch::Tensor& node, const torch::Tensor& edge,
                           const torch::Tensor& from, const torch::Tensor& to);
    NetworkConfig c_;
    Mlp edge_mlp_{nullptr};
    Mlp node_mlp_{nullptr};
    torch::nn::Linear query_{nullptr}, key_{nullptr}, value_{nullptr};
    Mlp attention_mlp_{nullptr};
    torch::Tensor gat_vector_;
};
TORCH_MODULE(GnnLayer);

/// Tensors of one graph, ready for the network.
struct GraphTensors {
    torch::Tensor points;      ///< [N, C, P], normalised
    torch::Tensor geometry;    ///< [N, 8]
    torch::Tensor descriptor;  ///< [E, 11]
    torch::Tensor from, to;    ///< [E] int64
};

/// Every layer's features: node[0], edge[0] are the encoders' outputs, node[l], edge[l] the
/// outputs of GNN layer l.
struct LayerFeatures {
    std::vector<torch::Tensor> node;
    std::vector<torch::Tensor> edge;
};

/// Outputs of one forward pass.
struct NetworkOutput {
    LayerFeatures features;
    torch::Tensor class_log_probs;   ///< [N, K]
    torch::Tensor predicate_logits;  ///< [E, P]
};

/// The whole network: PointNet + geometry node encoder, edge MLP, GNN layers, two heads.
class SceneGraphNetImpl : public torch::nn::Module {
public:
    explicit SceneGraphNetImpl(const NetworkConfig& c);
    NetworkOutput forward(const GraphTensors& g);
    /// Encoders only (level 0).
    torch::Tensor EncodeNodes(const torch::Tensor& points, const torch::Tensor& geometry);
    torch::Tensor EncodeEdges(const torch::Tensor& descriptor);
    GnnLayer& layer(int l) { return layers_[static_cast<std::size_t>(l)]; }
    torch::Tensor ClassHead(const torch::Tensor& node);
    torch::Tensor PredicateHead(const torch::Tensor& edge);
    const NetworkConfig& config() const { return c_; }

private:
    NetworkConfig c_;
    PointNet pointnet_{nullptr};
    Mlp edge_encoder_{nullptr};
    std::vector<GnnLayer> layers_;
    Mlp class_head_{nullptr};
    Mlp predicate_head_{nullptr};
};
TORCH_MODULE(SceneGraphNet);

/// Point tensor [N, C, P] from a sample: `nodes` selects rows (all when empty); points are
/// centred and scaled into the unit sphere per node, RGB mapped to [-1, 1]. When `rng` is given,
/// `points` stored points are drawn at random without replacement and jittered.
torch::Tensor PointTensor(const graph::GraphSample& s, const NetworkConfig& c,
                          const std::vector<int>& nodes, torch::Generator* rng = nullptr,
                          float jitter_m = 0.0f);
/// All tensors of a whole sample.
GraphTensors ToTensors(const graph::GraphSample& s, const NetworkConfig& c);

struct Model::Impl {
    NetworkConfig config;
    SceneGraphNet net{nullptr};
    std::string id;
    std::string metadata = "{}";
};

}  // namespace sgf::gnn
