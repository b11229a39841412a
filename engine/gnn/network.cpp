// The scene graph network in LibTorch: its modules (PointNet node encoder, edge encoder, GNN
// layers with the four attentions, heads), model files, inference and training. One translation
// unit on purpose: LibTorch headers stay in this .cpp file and nothing else in the project
// compiles them. The public interfaces are model.h and trainer.h (no LibTorch types).
// Measured 2026-12-19 on the 2-core machine (GCC 12, -O3): <torch/torch.h> alone costs 11.6 s
// and 1.1 GB per translation unit, this whole file 23.8 s. Splitting it along its sections
// (modules, Model, training) would compile those headers three times and need the module
// declarations in a header shared by the parts, which ARCHITECTURE.md rules out.
#include "engine/gnn/model.h"
#include "engine/gnn/trainer.h"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/core/hash.h"
#include "engine/gnn/gnn_config.h"
#include "engine/gnn/model_metadata.h"
#include "engine/graph/graph_sample.h"
#include "engine/io/image_io.h"
#include "engine/io/label_set.h"

// =============================================================================================
// Modules and tensors of the network (declarations)
// =============================================================================================
namespace sgf::gnn {

/// A stack of Linear layers with ReLU between them (and after the last when `relu_last`).
class MlpImpl : public torch::nn::Module {
public:
    MlpImpl(const std::vector<int>& sizes, bool relu_last);
    torch::Tensor forward(torch::Tensor x);
    /// The first Linear layer (callers may apply it in pieces, see GnnLayerImpl::UpdateEdges).
    torch::nn::Linear& first() { return layers_.front(); }
    /// The rest of forward() given the first layer's output (before its ReLU).
    torch::Tensor AfterFirst(torch::Tensor x);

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
    static constexpr std::int64_t kMaxChunk = 32;  ///< nodes per convolution call, at most
    /// The network on one chunk of nodes.
    torch::Tensor Chunk(const torch::Tensor& points);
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
    /// The edge half: new edge features from both ends and the old edge features.
    torch::Tensor UpdateEdges(const torch::Tensor& node, const torch::Tensor& edge,
                              const torch::Tensor& from, const torch::Tensor& to);
    /// The edge half's term that depends on the old edge features alone, [E, hidden]:
    /// UpdateEdgesFromTerm with it equals UpdateEdges.
    torch::Tensor EdgeTerm(const torch::Tensor& edge);
    torch::Tensor UpdateEdgesFromTerm(const torch::Tensor& node, const torch::Tensor& edge_term,
                                      const torch::Tensor& from, const torch::Tensor& to);
    /// The node half (SDPA, GAT): new node features from the attention-weighted messages of
    /// the incoming edges (their new features). Rows without incoming edges get a zero message.
    torch::Tensor UpdateNodes(const torch::Tensor& node, const torch::Tensor& new_edge,
                              const torch::Tensor& from, const torch::Tensor& to);
    /// True when each edge's message depends on that edge and its two ends alone and the node
    /// half takes their maximum (FAT, no attention): messages can then be kept per edge, and
    /// the layer runs from per-node terms (NodeTerms).
    bool PerEdgeMessages() const;
    /// PerEdgeMessages() only: every product of a node's features that the layer takes,
    /// [N, NodeTermDim()]: the edge MLP's first layer for the node as an edge's source and as
    /// its target, the node MLP's first layer for the node itself, and the message's node part
    /// (FAT: the value, and per head the attention MLP's first layer on the query; none: the
    /// message MLP's first layer). Computed once per node instead of once per edge, and valid
    /// while the node's features are.
    torch::Tensor NodeTerms(const torch::Tensor& node);
    std::int64_t NodeTermDim() const;
    std::int64_t SourceTermDim() const;
    std::int64_t TargetTermDim() const;
    /// From the terms of the nodes (rows indexed by `from` and `to`) and the edges' own
    /// EdgeTerm: the new edge features, and each edge's message to its `to` end, [E, Dn].
    std::pair<torch::Tensor, torch::Tensor> EdgesFromNodeTerms(const torch::Tensor& terms,
                                                               const torch::Tensor& edge_term,
                                                               const torch::Tensor& from,
                                                               const torch::Tensor& to);
    /// The node half from the nodes' terms and each row's aggregated (maximum) message.
    torch::Tensor UpdateNodesFromTerms(const torch::Tensor& terms, const torch::Tensor& message);

private:
    /// SDPA and GAT: each node's message from its incoming edges.
    torch::Tensor Messages(const torch::Tensor& node, const torch::Tensor& edge,
                           const torch::Tensor& from, const torch::Tensor& to);
    /// PerEdgeMessages(): each edge's message from its new features and the terms of its
    /// source (`src`) and target (`tgt`) gathered per edge.
    torch::Tensor MessagesFromGathered(const torch::Tensor& src, const torch::Tensor& tgt,
                                       const torch::Tensor& edge);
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

// =============================================================================================
// Modules (definitions)
// =============================================================================================
namespace sgf::gnn {
namespace {

namespace F = torch::nn::functional;

/// Multiply-adds of the matrix products this thread has run through a network: linear layers,
/// 1x1 convolutions and the split first layers (Model::ThreadMultiplyAdds).
thread_local std::int64_t t_multiply_adds = 0;

/// `layer` (Linear on [..., in], or Conv1d with kernel 1 on [N, in, P]) applied to `x`, counted:
/// each input value meets every output channel once.
template <typename Layer>
torch::Tensor Apply(Layer& layer, const torch::Tensor& x) {
    t_multiply_adds += x.numel() * layer->weight.size(0);
    return layer->forward(x);
}

/// a [m, k] x b [k, n], counted.
torch::Tensor Product(const torch::Tensor& a, const torch::Tensor& b) {
    t_multiply_adds += a.numel() * b.size(1);
    return torch::mm(a, b);
}

/// c + a [m, k] x b [k, n], counted as the product.
torch::Tensor ProductAdd(const torch::Tensor& c, const torch::Tensor& a, const torch::Tensor& b) {
    t_multiply_adds += a.numel() * b.size(1);
    return torch::addmm(c, a, b);
}

/// Max over the rows of `src` that share a target index (rows with no source stay 0).
torch::Tensor ScatterMax(const torch::Tensor& src, const torch::Tensor& index, std::int64_t n) {
    std::vector<std::int64_t> shape(src.sizes().begin(), src.sizes().end());
    shape[0] = n;
    if (src.size(0) == 0) return torch::zeros(shape, src.options());
    torch::Tensor idx = index;
    for (std::int64_t d = 1; d < src.dim(); ++d) idx = idx.unsqueeze(-1);
    idx = idx.expand_as(src);
    return torch::zeros(shape, src.options()).scatter_reduce(0, idx, src, "amax", false);
}

/// Sum over the rows of `src` that share a target index.
torch::Tensor ScatterSum(const torch::Tensor& src, const torch::Tensor& index, std::int64_t n) {
    std::vector<std::int64_t> shape(src.sizes().begin(), src.sizes().end());
    shape[0] = n;
    return torch::zeros(shape, src.options()).index_add(0, index, src);
}

/// Softmax of `score` [E, H] over the edges that share a target node.
torch::Tensor ScatterSoftmax(const torch::Tensor& score, const torch::Tensor& index,
                             std::int64_t n) {
    if (score.size(0) == 0) return score;
    const torch::Tensor max = ScatterMax(score.detach(), index, n);
    const torch::Tensor ex = torch::exp(score - max.index_select(0, index));
    const torch::Tensor sum = ScatterSum(ex, index, n);
    return ex / sum.index_select(0, index).clamp_min(1e-12);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Building blocks
// ---------------------------------------------------------------------------------------------

MlpImpl::MlpImpl(const std::vector<int>& sizes, bool relu_last) : relu_last_(relu_last) {
    SGF_ASSERT(sizes.size() >= 2);
    for (std::size_t k = 0; k + 1 < sizes.size(); ++k) {
        layers_.push_back(
            register_module("fc" + std::to_string(k), torch::nn::Linear(sizes[k], sizes[k + 1])));
    }
}

torch::Tensor MlpImpl::forward(torch::Tensor x) { return AfterFirst(Apply(layers_.front(), x)); }

torch::Tensor MlpImpl::AfterFirst(torch::Tensor x) {
    for (std::size_t k = 0; k < layers_.size(); ++k) {
        if (k > 0) x = Apply(layers_[k], x);
        if (k + 1 < layers_.size() || relu_last_) x = torch::relu(x);
    }
    return x;
}

PointNetImpl::PointNetImpl(int in_channels, int out_dim) {
    c1_ = register_module("conv1", torch::nn::Conv1d(torch::nn::Conv1dOptions(in_channels, 64, 1)));
    c2_ = register_module("conv2", torch::nn::Conv1d(torch::nn::Conv1dOptions(64, 128, 1)));
    c3_ = register_module("conv3", torch::nn::Conv1d(torch::nn::Conv1dOptions(128, out_dim, 1)));
}

torch::Tensor PointNetImpl::Chunk(const torch::Tensor& points) {
    torch::Tensor h = torch::relu(Apply(c1_, points));
    h = torch::relu(Apply(c2_, h));
    h = Apply(c3_, h);
    return std::get<0>(h.max(2));
}

torch::Tensor PointNetImpl::forward(torch::Tensor points) {
    // LibTorch's convolution prepares a kernel for every batch size it has not seen before
    // (about 50-100 ms for 60 nodes of 256 points), and the number of nodes changes all the
    // time. So the nodes go through in chunks of 32, then the binary digits of the rest (16,
    // 8, 4, 2, 1): six batch sizes in all, each prepared once per process.
    const std::int64_t n = points.size(0);
    if (n <= 1) return Chunk(points);
    std::vector<torch::Tensor> parts;
    std::int64_t start = 0;
    while (n - start >= kMaxChunk) {
        parts.push_back(Chunk(points.narrow(0, start, kMaxChunk)));
        start += kMaxChunk;
    }
    for (std::int64_t size = kMaxChunk / 2; size >= 1; size /= 2) {
        if ((n - start) & size) {
            parts.push_back(Chunk(points.narrow(0, start, size)));
            start += size;
        }
    }
    return parts.size() == 1 ? parts.front() : torch::cat(parts, 0);
}

// ---------------------------------------------------------------------------------------------
// GNN layer
// ---------------------------------------------------------------------------------------------

GnnLayerImpl::GnnLayerImpl(const NetworkConfig& c) : c_(c) {
    const int dn = c.node_dim, de = c.edge_dim, hid = c.hidden_dim, dh = c.node_dim / c.heads;
    edge_mlp_ = register_module("edge_mlp", Mlp(std::vector<int>{2 * dn + de, hid, de}, false));
    node_mlp_ = register_module("node_mlp", Mlp(std::vector<int>{2 * dn, hid, dn}, false));
    switch (c.attention) {
        case Attention::kFat:
            query_ = register_module("query", torch::nn::Linear(dn, dn));
            key_ = register_module("key", torch::nn::Linear(de, dn));
            value_ = register_module("value", torch::nn::Linear(dn, dn));
            attention_mlp_ =
                register_module("attention_mlp", Mlp(std::vector<int>{2 * dh, 2 * dh, dh}, false));
            break;
        case Attention::kNone:
            attention_mlp_ =
                register_module("message_mlp", Mlp(std::vector<int>{dn + de, hid, dn}, false));
            break;
        case Attention::kSdpa:
            query_ = register_module("query", torch::nn::Linear(dn, dn));
            key_ = register_module("key", torch::nn::Linear(dn + de, dn));
            value_ = register_module("value", torch::nn::Linear(dn + de, dn));
            break;
        case Attention::kGat:
            key_ = register_module("key", torch::nn::Linear(de, dn));
            value_ = register_module("value", torch::nn::Linear(dn, dn));
            gat_vector_ = register_parameter(
                "gat_vector", torch::randn({c.heads, 3 * dh}) * (1.0 / std::sqrt(3.0 * dh)));
            break;
    }
}

bool GnnLayerImpl::PerEdgeMessages() const {
    return c_.attention == Attention::kFat || c_.attention == Attention::kNone;
}

// A node's terms side by side, grouped by the end of an edge that takes them, so that an edge
// gathers two slices: [as source: edge MLP source part, FAT: value / none: message MLP | as
// target: edge MLP target part, FAT: per head the attention MLP's first layer on the query |
// itself: node MLP node part]. The split first layers leave out their biases, which are added
// where the parts meet.
std::int64_t GnnLayerImpl::SourceTermDim() const {
    return c_.hidden_dim + (c_.attention == Attention::kFat ? c_.node_dim : c_.hidden_dim);
}

std::int64_t GnnLayerImpl::TargetTermDim() const {
    return c_.hidden_dim + (c_.attention == Attention::kFat ? 2 * c_.node_dim : 0);
}

std::int64_t GnnLayerImpl::NodeTermDim() const {
    SGF_ASSERT(PerEdgeMessages());
    return SourceTermDim() + TargetTermDim() + c_.hidden_dim;
}

torch::Tensor GnnLayerImpl::NodeTerms(const torch::Tensor& node) {
    SGF_ASSERT(PerEdgeMessages());
    const std::int64_t n = node.size(0), dn = c_.node_dim, de = c_.edge_dim;
    const torch::Tensor& we = edge_mlp_->first()->weight;
    const torch::Tensor& wm = attention_mlp_->first()->weight;
    const bool fat = c_.attention == Attention::kFat;
    std::vector<torch::Tensor> parts = {
        Product(node, we.narrow(1, 0, dn).t()),
        fat ? Apply(value_, node) : Product(node, wm.narrow(1, 0, dn).t()),
        Product(node, we.narrow(1, dn + de, dn).t())};
    if (fat) {
        const std::int64_t h = c_.heads, dh = dn / h;
        const torch::Tensor q = Apply(query_, node).view({n * h, dh});
        parts.push_back(Product(q, wm.narrow(1, 0, dh).t()).view({n, 2 * dn}));
    }
    parts.push_back(Product(node, node_mlp_->first()->weight.narrow(1, 0, dn).t()));
    return torch::cat(parts, 1);
}

std::pair<torch::Tensor, torch::Tensor> GnnLayerImpl::EdgesFromNodeTerms(
    const torch::Tensor& terms, const torch::Tensor& edge_term, const torch::Tensor& from,
    const torch::Tensor& to) {
    const std::int64_t hid = c_.hidden_dim;
    const torch::Tensor src = terms.narrow(1, 0, SourceTermDim()).index_select(0, from);
    const torch::Tensor tgt = terms.narrow(1, SourceTermDim(), TargetTermDim()).index_select(0, to);
    torch::Tensor x = edge_term + src.narrow(1, 0, hid);
    x.add_(tgt.narrow(1, 0, hid)).add_(edge_mlp_->first()->bias);
    torch::Tensor edge = edge_mlp_->AfterFirst(x);
    torch::Tensor message = MessagesFromGathered(src, tgt, edge);
    return {std::move(edge), std::move(message)};
}

torch::Tensor GnnLayerImpl::MessagesFromGathered(const torch::Tensor& src, const torch::Tensor& tgt,
                                                 const torch::Tensor& edge) {
    const std::int64_t e = edge.size(0), hid = c_.hidden_dim, dn = c_.node_dim;
    const torch::nn::Linear& first = attention_mlp_->first();
    if (c_.attention == Attention::kFat) {
        // Per head, the attention MLP on [query of the target, key of the edge], weighting the
        // source's value.
        const std::int64_t h = c_.heads, dh = dn / h;
        const torch::Tensor k = Apply(key_, edge).view({e * h, dh});
        torch::Tensor y = ProductAdd(tgt.narrow(1, hid, 2 * dn).reshape({e * h, 2 * dh}), k,
                                     first->weight.narrow(1, dh, dh).t());
        y.add_(first->bias);
        const torch::Tensor a = torch::softmax(attention_mlp_->AfterFirst(y), -1).view({e, h, dh});
        const torch::Tensor v = src.narrow(1, hid, dn).view({e, h, dh});
        return (a * v).view({e, dn});
    }
    SGF_ASSERT(c_.attention == Attention::kNone);
    torch::Tensor y =
        ProductAdd(src.narrow(1, hid, hid), edge, first->weight.narrow(1, dn, c_.edge_dim).t());
    y.add_(first->bias);
    return attention_mlp_->AfterFirst(y);
}

torch::Tensor GnnLayerImpl::UpdateNodesFromTerms(const torch::Tensor& terms,
                                                 const torch::Tensor& message) {
    const std::int64_t dn = c_.node_dim, hid = c_.hidden_dim;
    const torch::nn::Linear& first = node_mlp_->first();
    torch::Tensor x = ProductAdd(terms.narrow(1, SourceTermDim() + TargetTermDim(), hid), message,
                                 first->weight.narrow(1, dn, dn).t());
    x.add_(first->bias);
    return node_mlp_->AfterFirst(x);
}

torch::Tensor GnnLayerImpl::Messages(const torch::Tensor& node, const torch::Tensor& edge,
                                     const torch::Tensor& from, const torch::Tensor& to) {
    const std::int64_t e = edge.size(0), n = node.size(0), h = c_.heads;
    const std::int64_t dh = c_.node_dim / c_.heads;
    switch (c_.attention) {
        case Attention::kFat:
        case Attention::kNone:
            SGF_ASSERT(false);  // their messages come from the node terms
            return {};
        case Attention::kSdpa: {
            const torch::Tensor src = torch::cat({node.index_select(0, from), edge}, -1);
            const torch::Tensor q = Apply(query_, node.index_select(0, to)).view({e, h, dh});
            const torch::Tensor k = Apply(key_, src).view({e, h, dh});
            const torch::Tensor v = Apply(value_, src).view({e, h, dh});
            const torch::Tensor score = (q * k).sum(-1) / std::sqrt(static_cast<double>(dh));
            const torch::Tensor alpha = ScatterSoftmax(score, to, n);
            return ScatterSum((alpha.unsqueeze(-1) * v).view({e, h * dh}), to, n);
        }
        case Attention::kGat: {
            const torch::Tensor wv = Apply(value_, node);
            const torch::Tensor wi = wv.index_select(0, to).view({e, h, dh});
            const torch::Tensor wj = wv.index_select(0, from).view({e, h, dh});
            const torch::Tensor we = Apply(key_, edge).view({e, h, dh});
            const torch::Tensor score =
                F::leaky_relu((torch::cat({wi, wj, we}, -1) * gat_vector_.unsqueeze(0)).sum(-1),
                              F::LeakyReLUFuncOptions().negative_slope(0.2));
            const torch::Tensor alpha = ScatterSoftmax(score, to, n);
            return ScatterSum((alpha.unsqueeze(-1) * (wj + we)).view({e, h * dh}), to, n);
        }
    }
    return {};
}

torch::Tensor GnnLayerImpl::UpdateEdges(const torch::Tensor& node, const torch::Tensor& edge,
                                        const torch::Tensor& from, const torch::Tensor& to) {
    return UpdateEdgesFromTerm(node, EdgeTerm(edge), from, to);
}

torch::Tensor GnnLayerImpl::EdgeTerm(const torch::Tensor& edge) {
    const torch::Tensor& w = edge_mlp_->first()->weight;
    return Product(edge, w.narrow(1, c_.node_dim, c_.edge_dim).t());
}

torch::Tensor GnnLayerImpl::UpdateEdgesFromTerm(const torch::Tensor& node,
                                                const torch::Tensor& edge_term,
                                                const torch::Tensor& from,
                                                const torch::Tensor& to) {
    // The first layer of MLP([x_from, e, x_to]) split by columns: the node parts are computed
    // once per node instead of once per edge (the same function, far fewer products on graphs
    // with many edges per node), and the edge part can be kept while the edge features are
    // (incremental inference).
    const torch::nn::Linear& first = edge_mlp_->first();
    const std::int64_t dn = node.size(1), de = c_.edge_dim;
    const torch::Tensor& w = first->weight;
    const torch::Tensor h =
        Product(node, w.narrow(1, 0, dn).t()).index_select(0, from) + edge_term +
        Product(node, w.narrow(1, dn + de, dn).t()).index_select(0, to) + first->bias;
    return edge_mlp_->AfterFirst(h);
}

torch::Tensor GnnLayerImpl::UpdateNodes(const torch::Tensor& node, const torch::Tensor& new_edge,
                                        const torch::Tensor& from, const torch::Tensor& to) {
    SGF_ASSERT(!PerEdgeMessages());  // those run from node terms (forward, Model)
    return node_mlp_->forward(torch::cat({node, Messages(node, new_edge, from, to)}, -1));
}

std::pair<torch::Tensor, torch::Tensor> GnnLayerImpl::forward(const torch::Tensor& node,
                                                              const torch::Tensor& edge,
                                                              const torch::Tensor& from,
                                                              const torch::Tensor& to) {
    if (PerEdgeMessages()) {
        // Every product of a node's features once per node, shared by both halves.
        const torch::Tensor terms = NodeTerms(node);
        const auto [new_edge, message] = EdgesFromNodeTerms(terms, EdgeTerm(edge), from, to);
        return {UpdateNodesFromTerms(terms, ScatterMax(message, to, node.size(0))), new_edge};
    }
    const torch::Tensor new_edge = UpdateEdges(node, edge, from, to);
    return {UpdateNodes(node, new_edge, from, to), new_edge};
}

// ---------------------------------------------------------------------------------------------
// The network
// ---------------------------------------------------------------------------------------------

SceneGraphNetImpl::SceneGraphNetImpl(const NetworkConfig& c) : c_(c) {
    pointnet_ = register_module(
        "pointnet", PointNet(c.point_channels(), c.node_dim - graph::kNodeGeometrySize));
    edge_encoder_ = register_module(
        "edge_encoder",
        Mlp(std::vector<int>{graph::kEdgeDescriptorSize, 64, 128, c.edge_dim}, false));
    for (int l = 0; l < c.layers; ++l) {
        layers_.push_back(register_module("gnn" + std::to_string(l), GnnLayer(c)));
    }
    class_head_ = register_module(
        "class_head",
        Mlp(std::vector<int>{c.node_dim, c.hidden_dim, c.hidden_dim / 2, io::kNumClasses}, false));
    predicate_head_ = register_module(
        "predicate_head",
        Mlp(std::vector<int>{c.edge_dim, c.hidden_dim, c.hidden_dim / 2, io::kNumPredicates},
            false));
}

torch::Tensor SceneGraphNetImpl::EncodeNodes(const torch::Tensor& points,
                                             const torch::Tensor& geometry) {
    return torch::cat({pointnet_->forward(points), geometry}, 1);
}

torch::Tensor SceneGraphNetImpl::EncodeEdges(const torch::Tensor& descriptor) {
    return edge_encoder_->forward(descriptor);
}

torch::Tensor SceneGraphNetImpl::ClassHead(const torch::Tensor& node) {
    return torch::log_softmax(class_head_->forward(node), 1);
}

torch::Tensor SceneGraphNetImpl::PredicateHead(const torch::Tensor& edge) {
    return predicate_head_->forward(edge);
}

NetworkOutput SceneGraphNetImpl::forward(const GraphTensors& g) {
    NetworkOutput out;
    torch::Tensor node = EncodeNodes(g.points, g.geometry);
    torch::Tensor edge = EncodeEdges(g.descriptor);
    out.features.node.push_back(node);
    out.features.edge.push_back(edge);
    for (std::size_t l = 0; l < layers_.size(); ++l) {
        std::tie(node, edge) = layers_[l]->forward(node, edge, g.from, g.to);
        out.features.node.push_back(node);
        out.features.edge.push_back(edge);
        if (l + 1 < layers_.size()) {
            node = F::dropout(torch::relu(node),
                              F::DropoutFuncOptions().p(c_.dropout).training(is_training()));
            edge = F::dropout(torch::relu(edge),
                              F::DropoutFuncOptions().p(c_.dropout).training(is_training()));
        }
    }
    out.class_log_probs = ClassHead(node);
    out.predicate_logits = PredicateHead(edge);
    return out;
}

// ---------------------------------------------------------------------------------------------
// Tensors from samples
// ---------------------------------------------------------------------------------------------

torch::Tensor PointTensor(const graph::GraphSample& s, const NetworkConfig& c,
                          const std::vector<int>& nodes, torch::Generator* rng, float jitter_m) {
    const std::int64_t stored = s.points_per_node;
    const torch::Tensor all = torch::from_blob(
        const_cast<float*>(s.points.data()),
        {static_cast<std::int64_t>(s.nodes()), stored, graph::kPointChannels}, torch::kFloat32);
    torch::Tensor pts = all;
    if (!nodes.empty()) {
        const torch::Tensor idx =
            torch::tensor(std::vector<std::int64_t>(nodes.begin(), nodes.end()), torch::kInt64);
        pts = all.index_select(0, idx);
    }
    const std::int64_t n = pts.size(0), p = c.points;
    if (rng != nullptr && stored >= p) {
        const torch::Tensor order =
            std::get<1>(torch::rand({n, stored}, *rng).sort(1)).narrow(1, 0, p);
        pts = pts.gather(1, order.unsqueeze(-1).expand({n, p, graph::kPointChannels}));
    } else if (stored >= p) {
        pts = pts.narrow(1, 0, p);
    } else {
        const torch::Tensor idx = torch::arange(p, torch::kInt64).remainder(stored);
        pts = pts.index_select(1, idx);
    }
    torch::Tensor xyz = pts.narrow(2, 0, 3);
    torch::Tensor normal = pts.narrow(2, 6, 3);
    if (rng != nullptr && jitter_m > 0.0f) xyz = xyz + torch::randn(xyz.sizes(), *rng) * jitter_m;
    xyz = xyz - xyz.mean(1, true);
    if (rng != nullptr) {
        // Augmentation: each segment turned by a random angle about the vertical (z) axis.
        const torch::Tensor angle = torch::rand({n, 1}, *rng) * (2.0 * M_PI);
        const torch::Tensor c = torch::cos(angle), s = torch::sin(angle);
        const auto turn = [&](const torch::Tensor& v) {
            const torch::Tensor x = v.select(2, 0), y = v.select(2, 1);
            return torch::stack({c * x - s * y, s * x + c * y, v.select(2, 2)}, 2);
        };
        xyz = turn(xyz);
        normal = turn(normal);
    }
    const torch::Tensor scale = std::get<0>(xyz.norm(2, 2).max(1)).clamp_min(1e-6);
    xyz = xyz / scale.view({n, 1, 1});
    std::vector<torch::Tensor> channels = {xyz};
    if (c.use_rgb) channels.push_back(pts.narrow(2, 3, 3) * 2.0 - 1.0);
    if (c.use_normal) channels.push_back(normal);
    return torch::cat(channels, 2).permute({0, 2, 1}).contiguous();
}

GraphTensors ToTensors(const graph::GraphSample& s, const NetworkConfig& c) {
    GraphTensors g;
    const auto n = static_cast<std::int64_t>(s.nodes());
    const auto e = static_cast<std::int64_t>(s.edges());
    g.points = PointTensor(s, c, {});
    g.geometry = torch::from_blob(const_cast<float*>(s.node_geometry.data()),
                                  {n, graph::kNodeGeometrySize}, torch::kFloat32)
                     .clone();
    g.descriptor = torch::from_blob(const_cast<float*>(s.edge_descriptor.data()),
                                    {e, graph::kEdgeDescriptorSize}, torch::kFloat32)
                       .clone();
    g.from = torch::tensor(std::vector<std::int64_t>(s.edge_from.begin(), s.edge_from.end()),
                           torch::kInt64);
    g.to =
        torch::tensor(std::vector<std::int64_t>(s.edge_to.begin(), s.edge_to.end()), torch::kInt64);
    return g;
}

}  // namespace sgf::gnn

// =============================================================================================
// Model: files, inference
// =============================================================================================
namespace sgf::gnn {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::uint8_t> ReadAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, std::nullopt, "cannot open model file");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Drops LibTorch's warnings (e.g. "scatter_reduce() is in beta"): they are not actionable for
/// users and would break the one-line-per-problem output of the command line.
class QuietWarnings : public c10::WarningHandler {
public:
    void process(const c10::SourceLocation&, const std::string&, bool) override {}
};

void SilenceTorchWarnings() {
    static QuietWarnings handler;
    c10::Warning::set_warning_handler(&handler);
}

}  // namespace

const float* Prediction::ClassRow(std::size_t i) const {
    return class_probs.data() + i * io::kNumClasses;
}
const float* Prediction::PredicateRow(std::size_t k) const {
    return predicate_probs.data() + k * io::kNumPredicates;
}
int Prediction::ArgmaxClass(std::size_t i) const {
    const float* row = ClassRow(i);
    return static_cast<int>(std::max_element(row, row + io::kNumClasses) - row);
}

std::pair<std::string, std::string> ModelFiles(const std::string& path) {
    fs::path p(path);
    if (p.extension() == ".pt" || p.extension() == ".json") p.replace_extension();
    return {p.string() + ".pt", p.string() + ".json"};
}

Model::Model(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

Model Model::Create(const NetworkConfig& config, std::uint64_t seed) {
    SilenceTorchWarnings();
    torch::manual_seed(seed);
    auto impl = std::make_unique<Impl>();
    impl->config = config;
    impl->net = SceneGraphNet(config);
    return Model(std::move(impl));
}

Model Model::Load(const std::string& path) {
    SilenceTorchWarnings();
    const auto [weights_path, meta_path] = ModelFiles(path);
    const std::vector<std::uint8_t> meta_bytes = ReadAll(meta_path);
    const ModelMetadata meta =
        ParseModelMetadata(std::string(meta_bytes.begin(), meta_bytes.end()), meta_path);
    auto impl = std::make_unique<Impl>();
    impl->config = meta.network;
    const std::vector<std::uint8_t> weights = ReadAll(weights_path);
    if (meta.weights_bytes != static_cast<std::int64_t>(weights.size())) {
        throw InputError(weights_path, std::nullopt,
                         "weights file has " + std::to_string(weights.size()) +
                             " bytes, metadata says " + std::to_string(meta.weights_bytes) +
                             " (truncated or replaced)");
    }
    if (meta.weights_fnv1a64 != WeightsChecksum(weights)) {
        throw InputError(weights_path, std::nullopt, "weights checksum mismatch (corrupt file)");
    }
    impl->net = SceneGraphNet(impl->config);
    try {
        std::istringstream in(std::string(weights.begin(), weights.end()));
        torch::serialize::InputArchive archive;
        archive.load_from(in);
        impl->net->load(archive);
        // Loading replaces tensors whatever their shape: compare with the architecture.
        const SceneGraphNet expected(impl->config);
        const auto want = expected->named_parameters();
        const auto got = impl->net->named_parameters();
        if (want.size() != got.size()) {
            throw InputError(weights_path, std::nullopt,
                             "weights do not fit the architecture in the metadata: " +
                                 std::to_string(got.size()) + " tensors, expected " +
                                 std::to_string(want.size()));
        }
        for (const auto& item : want) {
            const torch::Tensor* t = got.find(item.key());
            if (t == nullptr || t->sizes() != item.value().sizes()) {
                throw InputError(weights_path, std::nullopt,
                                 "weights do not fit the architecture in the metadata: tensor " +
                                     item.key() + " has another shape");
            }
        }
    } catch (const c10::Error& e) {
        std::string what = e.what_without_backtrace();
        what = what.substr(0, what.find('\n'));
        throw InputError(weights_path, std::nullopt,
                         "weights do not fit the architecture in the metadata: " + what);
    }
    impl->net->eval();
    impl->id = meta.id;
    impl->metadata = meta.json;
    return Model(std::move(impl));
}

void Model::Save(const std::string& path, const std::string& metadata_json) const {
    const auto [weights_path, meta_path] = ModelFiles(path);
    std::ostringstream out;
    {
        torch::serialize::OutputArchive archive;
        impl_->net->save(archive);
        archive.save_to(out);
    }
    const std::string s = out.str();
    const std::vector<std::uint8_t> weights(s.begin(), s.end());
    io::WriteFileAtomic(weights_path, weights);
    io::WriteFileAtomic(meta_path,
                        ModelMetadataJson(metadata_json, impl_->config, ParameterCount(),
                                          fs::path(weights_path).filename().string(), weights));
}

Prediction Model::Predict(const graph::GraphSample& sample) const {
    Prediction p;
    p.nodes = sample.nodes();
    p.edges = sample.edges();
    if (p.nodes == 0) return p;
    SilenceTorchWarnings();
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    const GraphTensors g = ToTensors(sample, impl_->config);
    const NetworkOutput out = impl_->net->forward(g);
    const torch::Tensor cls = out.class_log_probs.exp().contiguous();
    const torch::Tensor pred = torch::sigmoid(out.predicate_logits).contiguous();
    p.class_probs.assign(cls.data_ptr<float>(), cls.data_ptr<float>() + cls.numel());
    p.predicate_probs.assign(pred.data_ptr<float>(), pred.data_ptr<float>() + pred.numel());
    return p;
}

namespace {

torch::Tensor ToTensor(const FeatureRows& f) {
    return torch::from_blob(const_cast<float*>(f.data.data()),
                            {static_cast<std::int64_t>(f.rows()), f.dim}, torch::kFloat32);
}

FeatureRows ToRows(const torch::Tensor& t) {
    const torch::Tensor c = t.contiguous();
    FeatureRows f;
    f.dim = static_cast<int>(c.size(1));
    f.data.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
    return f;
}

std::vector<float> ToVector(const torch::Tensor& t) {
    const torch::Tensor c = t.contiguous();
    return {c.data_ptr<float>(), c.data_ptr<float>() + c.numel()};
}

torch::Tensor IndexTensor(const std::vector<int>& v) {
    return torch::tensor(std::vector<std::int64_t>(v.begin(), v.end()), torch::kInt64);
}

}  // namespace

FeatureRows Model::EncodeNodes(const graph::GraphSample& sample,
                               const std::vector<int>& nodes) const {
    SilenceTorchWarnings();  // the handler is per thread: the GNN worker calls these
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    const auto n = static_cast<std::int64_t>(sample.nodes());
    torch::Tensor geometry = torch::from_blob(const_cast<float*>(sample.node_geometry.data()),
                                              {n, graph::kNodeGeometrySize}, torch::kFloat32);
    if (!nodes.empty()) geometry = geometry.index_select(0, IndexTensor(nodes));
    const torch::Tensor points = PointTensor(sample, impl_->config, nodes);
    if (points.size(0) == 0) return FeatureRows{impl_->config.node_dim, {}};
    return ToRows(impl_->net->EncodeNodes(points, geometry));
}

FeatureRows Model::EncodeEdges(const std::vector<float>& descriptors) const {
    SilenceTorchWarnings();  // the handler is per thread: the GNN worker calls these
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    const auto e = static_cast<std::int64_t>(descriptors.size() / graph::kEdgeDescriptorSize);
    if (e == 0) return FeatureRows{impl_->config.edge_dim, {}};
    return ToRows(impl_->net->EncodeEdges(torch::from_blob(
        const_cast<float*>(descriptors.data()), {e, graph::kEdgeDescriptorSize}, torch::kFloat32)));
}

FeatureRows Model::LayerEdgeTerm(int layer, const FeatureRows& edge) const {
    SGF_ASSERT(layer >= 0 && layer < impl_->config.layers);
    if (edge.rows() == 0) return FeatureRows{impl_->config.hidden_dim, {}};
    SilenceTorchWarnings();  // the handler is per thread: the GNN worker calls these
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    torch::Tensor e = ToTensor(edge);
    if (layer > 0) e = torch::relu(e);
    return ToRows(impl_->net->layer(layer)->EdgeTerm(e));
}

FeatureRows Model::LayerEdgesFromTerm(int layer, const FeatureRows& node,
                                      const FeatureRows& edge_term, const std::vector<int>& from,
                                      const std::vector<int>& to) const {
    SGF_ASSERT(layer >= 0 && layer < impl_->config.layers);
    SGF_ASSERT(from.size() == to.size() && from.size() == edge_term.rows());
    SGF_ASSERT(edge_term.rows() == 0 || edge_term.dim == impl_->config.hidden_dim);
    if (edge_term.rows() == 0) return FeatureRows{impl_->config.edge_dim, {}};
    SilenceTorchWarnings();
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    torch::Tensor n = ToTensor(node);
    if (layer > 0) n = torch::relu(n);
    return ToRows(impl_->net->layer(layer)->UpdateEdgesFromTerm(
        n, ToTensor(edge_term), IndexTensor(from), IndexTensor(to)));
}

bool Model::PerEdgeMessages() const {
    return impl_->config.attention == Attention::kFat ||
           impl_->config.attention == Attention::kNone;
}

FeatureRows Model::LayerNodeTerms(int layer, const FeatureRows& node) const {
    SGF_ASSERT(layer >= 0 && layer < impl_->config.layers && PerEdgeMessages());
    GnnLayer& l = impl_->net->layer(layer);
    if (node.rows() == 0) return FeatureRows{static_cast<int>(l->NodeTermDim()), {}};
    SilenceTorchWarnings();
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    torch::Tensor n = ToTensor(node);
    if (layer > 0) n = torch::relu(n);
    return ToRows(l->NodeTerms(n));
}

FeatureRows Model::LayerEdgesFromNodeTerms(int layer, const FeatureRows& node_terms,
                                           const FeatureRows& edge_term,
                                           const std::vector<int>& from, const std::vector<int>& to,
                                           FeatureRows* messages) const {
    SGF_ASSERT(layer >= 0 && layer < impl_->config.layers && PerEdgeMessages());
    SGF_ASSERT(from.size() == to.size() && from.size() == edge_term.rows());
    SGF_ASSERT(edge_term.rows() == 0 || edge_term.dim == impl_->config.hidden_dim);
    SGF_ASSERT(messages != nullptr);
    if (edge_term.rows() == 0) {
        *messages = FeatureRows{impl_->config.node_dim, {}};
        return FeatureRows{impl_->config.edge_dim, {}};
    }
    SilenceTorchWarnings();
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    GnnLayer& l = impl_->net->layer(layer);
    SGF_ASSERT(node_terms.dim == l->NodeTermDim());
    const torch::Tensor terms = ToTensor(node_terms);
    const torch::Tensor f = IndexTensor(from), t = IndexTensor(to);
    const auto [e, m] = l->EdgesFromNodeTerms(terms, ToTensor(edge_term), f, t);
    *messages = ToRows(m);
    return ToRows(e);
}

FeatureRows Model::LayerNodesFromTerms(int layer, const FeatureRows& node_terms,
                                       const std::vector<int>& rows,
                                       const FeatureRows& message) const {
    SGF_ASSERT(layer >= 0 && layer < impl_->config.layers && PerEdgeMessages());
    SGF_ASSERT(rows.size() == message.rows());
    if (rows.empty()) return FeatureRows{impl_->config.node_dim, {}};
    SilenceTorchWarnings();
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    GnnLayer& l = impl_->net->layer(layer);
    SGF_ASSERT(node_terms.dim == l->NodeTermDim());
    const torch::Tensor terms = ToTensor(node_terms).index_select(0, IndexTensor(rows));
    return ToRows(l->UpdateNodesFromTerms(terms, ToTensor(message)));
}

FeatureRows Model::LayerNodes(int layer, const FeatureRows& node, const FeatureRows& new_edge,
                              const std::vector<int>& from, const std::vector<int>& to) const {
    SGF_ASSERT(layer >= 0 && layer < impl_->config.layers);
    SGF_ASSERT(from.size() == to.size() && from.size() == new_edge.rows() && !PerEdgeMessages());
    if (node.rows() == 0) return FeatureRows{impl_->config.node_dim, {}};
    SilenceTorchWarnings();
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    torch::Tensor n = ToTensor(node);
    if (layer > 0) n = torch::relu(n);
    torch::Tensor e = ToTensor(new_edge);
    if (new_edge.rows() == 0) e = torch::zeros({0, impl_->config.edge_dim});
    return ToRows(impl_->net->layer(layer)->UpdateNodes(n, e, IndexTensor(from), IndexTensor(to)));
}

std::vector<float> Model::ClassProbs(const FeatureRows& node) const {
    if (node.rows() == 0) return {};
    SilenceTorchWarnings();  // the handler is per thread: the GNN worker calls these
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    return ToVector(impl_->net->ClassHead(ToTensor(node)).exp());
}

std::vector<float> Model::PredicateProbs(const FeatureRows& edge) const {
    if (edge.rows() == 0) return {};
    SilenceTorchWarnings();  // the handler is per thread: the GNN worker calls these
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    return ToVector(torch::sigmoid(impl_->net->PredicateHead(ToTensor(edge))));
}

const NetworkConfig& Model::config() const { return impl_->config; }
const std::string& Model::id() const { return impl_->id; }
const std::string& Model::metadata() const { return impl_->metadata; }

std::int64_t Model::ParameterCount() const {
    std::int64_t n = 0;
    for (const torch::Tensor& t : impl_->net->parameters()) n += t.numel();
    return n;
}

std::int64_t Model::ThreadMultiplyAdds() { return t_multiply_adds; }

void Model::SetThreads(int threads) {
    torch::set_num_threads(std::max(1, threads));
    using SetFn = void (*)(int);
    if (auto* fn = reinterpret_cast<SetFn>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
        fn(std::max(1, threads));
    }
}

}  // namespace sgf::gnn

// =============================================================================================
// Training
// =============================================================================================
namespace sgf::gnn {
namespace {

using graph::GraphSample;

/// Loss weights from the training label counts (public code: 1 / (ln(count + 1) + 1),
/// normalised to mean 1 over the labels that occur).
template <std::size_t K>
torch::Tensor InverseLogWeights(const std::array<std::int64_t, K>& counts) {
    std::vector<float> w(K, 1.0f);
    double sum = 0.0;
    int seen = 0;
    for (std::size_t k = 0; k < K; ++k) {
        if (counts[k] == 0) continue;
        w[k] = 1.0f / (std::log(static_cast<float>(counts[k]) + 1.0f) + 1.0f);
        sum += w[k];
        ++seen;
    }
    const double mean = seen ? sum / seen : 1.0;
    for (std::size_t k = 0; k < K; ++k) w[k] = counts[k] ? static_cast<float>(w[k] / mean) : 1.0f;
    return torch::tensor(w);
}

struct LossWeights {
    torch::Tensor classes;        ///< [K]
    torch::Tensor predicates;     ///< [P] per-column weight
    torch::Tensor predicate_pos;  ///< [P] positive weight (positives are rare)
};

LossWeights MakeWeights(const LabelCounts& c) {
    LossWeights w;
    w.classes = InverseLogWeights(c.classes);
    w.predicates = InverseLogWeights(c.predicates);
    std::vector<float> pos(io::kNumPredicates, 1.0f);
    for (int p = 0; p < io::kNumPredicates; ++p) {
        const double positives = static_cast<double>(c.predicates[p]);
        const double negatives = static_cast<double>(c.labelled_edges) - positives;
        if (positives > 0)
            pos[p] = static_cast<float>(std::clamp(std::sqrt(negatives / positives), 1.0, 10.0));
    }
    w.predicate_pos = torch::tensor(pos);
    return w;
}

/// Labels of the chosen nodes and edges of a sample as tensors.
struct Targets {
    torch::Tensor node_index;   ///< rows of labelled nodes
    torch::Tensor node_class;   ///< their classes
    torch::Tensor edge_index;   ///< rows of labelled edges
    torch::Tensor edge_target;  ///< [E', P] 0/1
};

Targets MakeTargets(const GraphSample& s, const std::vector<int>& nodes,
                    const std::vector<int>& edges) {
    std::vector<std::int64_t> ni, nc, ei;
    std::vector<float> et;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        const int c = s.node_class[static_cast<std::size_t>(nodes[k])];
        if (c == graph::kUnknownClass) continue;
        ni.push_back(static_cast<std::int64_t>(k));
        nc.push_back(c);
    }
    for (std::size_t k = 0; k < edges.size(); ++k) {
        const std::uint8_t* row =
            &s.edge_predicates[static_cast<std::size_t>(edges[k]) * io::kNumPredicates];
        if (row[0] == graph::kEdgeIgnored) continue;
        ei.push_back(static_cast<std::int64_t>(k));
        for (int p = 0; p < io::kNumPredicates; ++p) et.push_back(row[p] ? 1.0f : 0.0f);
    }
    Targets t;
    t.node_index = torch::tensor(ni, torch::kInt64);
    t.node_class = torch::tensor(nc, torch::kInt64);
    t.edge_index = torch::tensor(ei, torch::kInt64);
    t.edge_target =
        torch::tensor(et).view({static_cast<std::int64_t>(ei.size()), io::kNumPredicates});
    return t;
}

/// The tensors of the sub-graph of `nodes` (indices into s) and `edges` (indices into s).
GraphTensors SubgraphTensors(const GraphSample& s, const NetworkConfig& c,
                             const std::vector<int>& nodes, const std::vector<int>& edges,
                             torch::Generator* rng, float jitter_m) {
    std::vector<int> local(s.nodes(), -1);
    for (std::size_t k = 0; k < nodes.size(); ++k)
        local[static_cast<std::size_t>(nodes[k])] = static_cast<int>(k);
    GraphTensors g;
    g.points = PointTensor(s, c, nodes, rng, jitter_m);
    const auto n = static_cast<std::int64_t>(s.nodes());
    const auto e = static_cast<std::int64_t>(s.edges());
    const torch::Tensor geometry = torch::from_blob(const_cast<float*>(s.node_geometry.data()),
                                                    {n, graph::kNodeGeometrySize}, torch::kFloat32);
    const torch::Tensor descriptor =
        torch::from_blob(const_cast<float*>(s.edge_descriptor.data()),
                         {e, graph::kEdgeDescriptorSize}, torch::kFloat32);
    g.geometry = geometry.index_select(
        0, torch::tensor(std::vector<std::int64_t>(nodes.begin(), nodes.end()), torch::kInt64));
    g.descriptor = descriptor.index_select(
        0, torch::tensor(std::vector<std::int64_t>(edges.begin(), edges.end()), torch::kInt64));
    std::vector<std::int64_t> from, to;
    for (int k : edges) {
        from.push_back(local[static_cast<std::size_t>(s.edge_from[static_cast<std::size_t>(k)])]);
        to.push_back(local[static_cast<std::size_t>(s.edge_to[static_cast<std::size_t>(k)])]);
    }
    g.from = torch::tensor(from, torch::kInt64);
    g.to = torch::tensor(to, torch::kInt64);
    return g;
}

torch::Tensor Loss(const NetworkOutput& out, const Targets& t, const LossWeights& w,
                   const TrainConfig& c) {
    torch::Tensor loss = torch::zeros({});
    if (t.node_index.numel() > 0) {
        const torch::Tensor lp = out.class_log_probs.index_select(0, t.node_index);
        loss = loss + c.class_loss_weight * torch::nll_loss(lp, t.node_class, w.classes);
    }
    if (c.predicate_loss && t.edge_index.numel() > 0) {
        const torch::Tensor logits = out.predicate_logits.index_select(0, t.edge_index);
        loss = loss + torch::binary_cross_entropy_with_logits(
                          logits, t.edge_target, w.predicates.unsqueeze(0), w.predicate_pos);
    }
    return loss;
}

/// Random seed nodes, their k-hop neighbourhood (capped) and a random share of its edges.
void SampleSubgraph(const GraphSample& s, const TrainConfig& c, std::mt19937_64& rng,
                    std::vector<int>* nodes, std::vector<int>* edges) {
    const int n = static_cast<int>(s.nodes());
    std::vector<std::vector<int>> adjacency(s.nodes());
    for (std::size_t k = 0; k < s.edges(); ++k) {
        adjacency[static_cast<std::size_t>(s.edge_from[k])].push_back(s.edge_to[k]);
    }
    std::vector<int> labelled;
    for (int i = 0; i < n; ++i) {
        if (s.node_class[static_cast<std::size_t>(i)] != graph::kUnknownClass)
            labelled.push_back(i);
    }
    const std::vector<int>& pool = labelled.empty() ? std::vector<int>{} : labelled;
    std::vector<int> order(pool.begin(), pool.end());
    if (order.empty()) {
        for (int i = 0; i < n; ++i) order.push_back(i);
    }
    std::shuffle(order.begin(), order.end(), rng);
    const int seeds = std::uniform_int_distribution<int>(c.seed_nodes_min, c.seed_nodes_max)(rng);
    std::vector<int> depth(s.nodes(), -1);
    std::deque<int> queue;
    nodes->clear();
    for (int k = 0; k < std::min<int>(seeds, static_cast<int>(order.size())); ++k) {
        depth[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = 0;
        queue.push_back(order[static_cast<std::size_t>(k)]);
        nodes->push_back(order[static_cast<std::size_t>(k)]);
    }
    while (!queue.empty() && static_cast<int>(nodes->size()) < c.max_nodes) {
        const int v = queue.front();
        queue.pop_front();
        if (depth[static_cast<std::size_t>(v)] >= c.hops) continue;
        std::vector<int> next = adjacency[static_cast<std::size_t>(v)];
        std::shuffle(next.begin(), next.end(), rng);
        for (int u : next) {
            if (depth[static_cast<std::size_t>(u)] >= 0) continue;
            if (static_cast<int>(nodes->size()) >= c.max_nodes) break;
            depth[static_cast<std::size_t>(u)] = depth[static_cast<std::size_t>(v)] + 1;
            nodes->push_back(u);
            queue.push_back(u);
        }
    }
    std::sort(nodes->begin(), nodes->end());
    const float keep = std::uniform_real_distribution<float>(c.edge_keep_min, 1.0f)(rng);
    std::uniform_real_distribution<float> coin(0.0f, 1.0f);
    edges->clear();
    for (std::size_t k = 0; k < s.edges(); ++k) {
        if (depth[static_cast<std::size_t>(s.edge_from[k])] < 0 ||
            depth[static_cast<std::size_t>(s.edge_to[k])] < 0) {
            continue;
        }
        if (coin(rng) <= keep) edges->push_back(static_cast<int>(k));
    }
}

std::vector<int> Iota(std::size_t n) {
    std::vector<int> v(n);
    for (std::size_t k = 0; k < n; ++k) v[k] = static_cast<int>(k);
    return v;
}

std::string SaveState(SceneGraphNet& net) {
    std::ostringstream out;
    torch::serialize::OutputArchive archive;
    net->save(archive);
    archive.save_to(out);
    return out.str();
}

void LoadState(SceneGraphNet& net, const std::string& state) {
    std::istringstream in(state);
    torch::serialize::InputArchive archive;
    archive.load_from(in);
    net->load(archive);
}

}  // namespace

LabelCounts CountLabels(const std::vector<GraphSample>& graphs) {
    LabelCounts c;
    for (const GraphSample& g : graphs) {
        c.nodes += static_cast<std::int64_t>(g.nodes());
        c.edges += static_cast<std::int64_t>(g.edges());
        if (!g.labelled()) continue;
        for (int k : g.node_class) {
            if (k != graph::kUnknownClass) ++c.classes[static_cast<std::size_t>(k)];
        }
        for (std::size_t e = 0; e < g.edges(); ++e) {
            const std::uint8_t* row = &g.edge_predicates[e * io::kNumPredicates];
            if (row[0] == graph::kEdgeIgnored) continue;
            ++c.labelled_edges;
            for (int p = 0; p < io::kNumPredicates; ++p)
                c.predicates[static_cast<std::size_t>(p)] += row[p];
        }
    }
    return c;
}

EpochLog Validate(const Model& model, const std::vector<GraphSample>& graphs,
                  const TrainConfig& config, const LabelCounts& train_counts) {
    torch::NoGradGuard no_grad;
    SceneGraphNet& net = model.impl().net;
    const bool was_training = net->is_training();
    net->eval();
    const LossWeights w = MakeWeights(train_counts);
    EpochLog log;
    double loss_sum = 0.0;
    std::int64_t node_hits = 0, node_total = 0, pred_hits = 0, pred_total = 0;
    int graphs_scored = 0;
    for (const GraphSample& s : graphs) {
        if (!s.labelled() || s.nodes() == 0) continue;
        const std::vector<int> nodes = Iota(s.nodes()), edges = Iota(s.edges());
        const GraphTensors g = SubgraphTensors(s, config.network, nodes, edges, nullptr, 0.0f);
        const NetworkOutput out = net->forward(g);
        const Targets t = MakeTargets(s, nodes, edges);
        loss_sum += Loss(out, t, w, config).item<double>();
        ++graphs_scored;
        const torch::Tensor top = out.class_log_probs.argmax(1);
        for (std::size_t i = 0; i < s.nodes(); ++i) {
            const int c = s.node_class[i];
            if (c == graph::kUnknownClass) continue;
            ++node_total;
            node_hits += top[static_cast<std::int64_t>(i)].item<std::int64_t>() == c;
        }
        const torch::Tensor best = out.predicate_logits.argmax(1);
        for (std::size_t e = 0; e < s.edges(); ++e) {
            const std::uint8_t* row = &s.edge_predicates[e * io::kNumPredicates];
            if (row[0] == graph::kEdgeIgnored) continue;
            const std::int64_t b =
                s.edges() ? best[static_cast<std::int64_t>(e)].item<std::int64_t>() : -1;
            for (int p = 0; p < io::kNumPredicates; ++p) {
                if (!row[p]) continue;
                ++pred_total;
                pred_hits += b == p;
            }
        }
    }
    if (was_training) net->train();
    log.val_loss = graphs_scored ? loss_sum / graphs_scored : 0.0;
    log.val_object_r1 = node_total ? static_cast<double>(node_hits) / node_total : 0.0;
    log.val_predicate_r1 = pred_total ? static_cast<double>(pred_hits) / pred_total : 0.0;
    return log;
}

TrainResult Train(const std::vector<GraphSample>& train, const std::vector<GraphSample>& val,
                  const TrainConfig& config, const TrainProgress& progress,
                  const EpochCallback& on_epoch, const Model* init) {
    std::vector<const GraphSample*> usable;
    for (const GraphSample& g : train) {
        if (!g.labelled()) continue;
        const bool any = std::any_of(g.node_class.begin(), g.node_class.end(),
                                     [](int c) { return c != graph::kUnknownClass; });
        if (any) usable.push_back(&g);
    }
    if (usable.empty()) throw std::invalid_argument("no training graph has a labelled segment");
    Model::SetThreads(config.threads);

    TrainConfig cfg = config;
    if (init != nullptr) cfg.network = init->config();
    TrainResult result{Model::Create(cfg.network, cfg.seed), {}, {}, 0};
    SceneGraphNet& net = result.model.impl().net;
    if (init != nullptr) LoadState(net, SaveState(init->impl().net));
    net->train();
    const LabelCounts counts = CountLabels(train);
    const LossWeights weights = MakeWeights(counts);
    torch::optim::AdamW optimizer(
        net->parameters(),
        torch::optim::AdamWOptions(cfg.learning_rate).amsgrad(true).weight_decay(cfg.weight_decay));
    std::mt19937_64 rng(cfg.seed);
    torch::Generator gen = at::make_generator<at::CPUGeneratorImpl>(cfg.seed + 1);

    const int per_epoch = static_cast<int>(usable.size());
    int total = cfg.epochs * per_epoch;
    if (cfg.max_steps > 0) total = std::min(total > 0 ? total : cfg.max_steps, cfg.max_steps);
    const auto start = std::chrono::steady_clock::now();
    std::string best_state;
    double best_score = -1.0;
    int step = 0;
    std::vector<int> nodes, edges;
    for (int epoch = 1; step < total; ++epoch) {
        std::vector<const GraphSample*> order = usable;
        std::shuffle(order.begin(), order.end(), rng);
        double epoch_loss = 0.0;
        int epoch_steps = 0;
        for (const GraphSample* s : order) {
            if (step >= total) break;
            SampleSubgraph(*s, cfg, rng, &nodes, &edges);
            const GraphTensors g =
                SubgraphTensors(*s, cfg.network, nodes, edges, &gen, cfg.point_jitter_m);
            const Targets t = MakeTargets(*s, nodes, edges);
            const NetworkOutput out = net->forward(g);
            const torch::Tensor loss = Loss(out, t, weights, cfg);
            const double lr =
                cfg.learning_rate /
                std::max(1.0,
                         std::log(static_cast<double>(std::max<std::size_t>(edges.size(), 1))));
            for (auto& group : optimizer.param_groups()) {
                static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
            }
            optimizer.zero_grad();
            if (loss.requires_grad()) {
                loss.backward();
                optimizer.step();
            }
            const double l = loss.item<double>();
            result.step_loss.push_back(l);
            epoch_loss += l;
            ++epoch_steps;
            ++step;
            if (progress) progress(step, total, l);
        }
        EpochLog log = val.empty() ? EpochLog{} : Validate(result.model, val, cfg, counts);
        log.epoch = epoch;
        log.steps = step;
        log.train_loss = epoch_steps ? epoch_loss / epoch_steps : 0.0;
        log.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double score = log.val_object_r1 + log.val_predicate_r1;
        if (val.empty() || score > best_score) {
            best_score = score;
            best_state = SaveState(net);
            result.best_epoch = epoch;
        }
        result.log.push_back(log);
        if (on_epoch) on_epoch(log);
    }
    if (!best_state.empty()) LoadState(net, best_state);
    net->eval();
    return result;
}

}  // namespace sgf::gnn
