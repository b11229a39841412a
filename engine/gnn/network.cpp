#include "engine/gnn/network.h"

#include <cmath>

#include "engine/core/error.h"
#include "engine/io/label_set.h"

namespace sgf::gnn {
namespace {

namespace F = torch::nn::functional;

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

torch::Tensor MlpImpl::forward(torch::Tensor x) {
    for (std::size_t k = 0; k < layers_.size(); ++k) {
        x = layers_[k]->forward(x);
        if (k + 1 < layers_.size() || relu_last_) x = torch::relu(x);
    }
    return x;
}

PointNetImpl::PointNetImpl(int in_channels, int out_dim) {
    c1_ = register_module("conv1", torch::nn::Conv1d(torch::nn::Conv1dOptions(in_channels, 64, 1)));
    c2_ = register_module("conv2", torch::nn::Conv1d(torch::nn::Conv1dOptions(64, 128, 1)));
    c3_ = register_module("conv3", torch::nn::Conv1d(torch::nn::Conv1dOptions(128, out_dim, 1)));
}

torch::Tensor PointNetImpl::forward(torch::Tensor points) {
    torch::Tensor h = torch::relu(c1_->forward(points));
    h = torch::relu(c2_->forward(h));
    h = c3_->forward(h);
    return std::get<0>(h.max(2));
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

torch::Tensor GnnLayerImpl::Messages(const torch::Tensor& node, const torch::Tensor& edge,
                                     const torch::Tensor& from, const torch::Tensor& to) {
    const std::int64_t e = edge.size(0), n = node.size(0), h = c_.heads;
    const std::int64_t dh = c_.node_dim / c_.heads;
    switch (c_.attention) {
        case Attention::kFat: {
            const torch::Tensor q = query_->forward(node.index_select(0, to)).view({e, h, dh});
            const torch::Tensor k = key_->forward(edge).view({e, h, dh});
            const torch::Tensor a =
                torch::softmax(attention_mlp_->forward(torch::cat({q, k}, -1)), -1);
            const torch::Tensor v = value_->forward(node.index_select(0, from)).view({e, h, dh});
            return ScatterMax((a * v).view({e, h * dh}), to, n);
        }
        case Attention::kNone: {
            const torch::Tensor m =
                attention_mlp_->forward(torch::cat({node.index_select(0, from), edge}, -1));
            return ScatterMax(m, to, n);
        }
        case Attention::kSdpa: {
            const torch::Tensor src = torch::cat({node.index_select(0, from), edge}, -1);
            const torch::Tensor q = query_->forward(node.index_select(0, to)).view({e, h, dh});
            const torch::Tensor k = key_->forward(src).view({e, h, dh});
            const torch::Tensor v = value_->forward(src).view({e, h, dh});
            const torch::Tensor score = (q * k).sum(-1) / std::sqrt(static_cast<double>(dh));
            const torch::Tensor alpha = ScatterSoftmax(score, to, n);
            return ScatterSum((alpha.unsqueeze(-1) * v).view({e, h * dh}), to, n);
        }
        case Attention::kGat: {
            const torch::Tensor wv = value_->forward(node);
            const torch::Tensor wi = wv.index_select(0, to).view({e, h, dh});
            const torch::Tensor wj = wv.index_select(0, from).view({e, h, dh});
            const torch::Tensor we = key_->forward(edge).view({e, h, dh});
            const torch::Tensor score =
                F::leaky_relu((torch::cat({wi, wj, we}, -1) * gat_vector_.unsqueeze(0)).sum(-1),
                              F::LeakyReLUFuncOptions().negative_slope(0.2));
            const torch::Tensor alpha = ScatterSoftmax(score, to, n);
            return ScatterSum((alpha.unsqueeze(-1) * (wj + we)).view({e, h * dh}), to, n);
        }
    }
    return {};
}

std::pair<torch::Tensor, torch::Tensor> GnnLayerImpl::forward(const torch::Tensor& node,
                                                              const torch::Tensor& edge,
                                                              const torch::Tensor& from,
                                                              const torch::Tensor& to) {
    const torch::Tensor new_edge = edge_mlp_->forward(
        torch::cat({node.index_select(0, from), edge, node.index_select(0, to)}, -1));
    const torch::Tensor message = Messages(node, new_edge, from, to);
    const torch::Tensor new_node = node_mlp_->forward(torch::cat({node, message}, -1));
    return {new_node, new_edge};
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
