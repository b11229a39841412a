#pragma once
/// Architecture and training parameters of the scene graph network (public header, no
/// LibTorch). Stored in the model's metadata JSON; docs/NETWORK.md lists the defaults.

#include <cstdint>
#include <string>

namespace sgf::gnn {

/// How a GNN layer weighs the messages of a node's neighbours.
enum class Attention {
    kFat,   ///< multi-head feature-wise attention (FAN / MFAT), max aggregation (the paper)
    kNone,  ///< an MLP message per edge, max aggregation
    kSdpa,  ///< multi-head scaled dot-product attention over neighbours, weighted sum
    kGat,   ///< graph attention (additive scores, LeakyReLU, softmax over neighbours)
};

/// "fat", "none", "sdpa", "gat".
std::string AttentionName(Attention a);
/// Parses AttentionName's spelling; throws std::invalid_argument otherwise.
Attention ParseAttention(const std::string& name);

/// Shape of the network.
struct NetworkConfig {
    std::string name = "compact";  ///< "compact" (public code) or "paper" (the paper's sizes)
    Attention attention = Attention::kFat;
    int points = 256;        ///< points sampled per segment
    bool use_rgb = true;     ///< RGB channels in the point encoder
    bool use_normal = true;  ///< normal channels in the point encoder
    int node_dim = 256;      ///< node feature size (PointNet output + 8 geometry values)
    int edge_dim = 256;      ///< edge feature size
    int hidden_dim = 512;    ///< hidden width of the layer and head MLPs
    int heads = 4;           ///< attention heads (node_dim and edge_dim divisible by it)
    int layers = 2;          ///< message-passing layers
    float dropout = 0.3f;    ///< between layers, training only
    int point_channels() const { return 3 + (use_rgb ? 3 : 0) + (use_normal ? 3 : 0); }
};

/// The two configurations of the issue: the public code's compact one (256-d, 4 heads) and the
/// paper's wider one (8 heads, wider features; see its supplementary material).
NetworkConfig CompactConfig();
NetworkConfig PaperConfig();

/// Training parameters (`sgfusion train --config FILE` overrides any of them).
struct TrainConfig {
    NetworkConfig network;
    int epochs = 30;         ///< passes; one epoch = one step per training graph
    int max_steps = 0;       ///< stop after this many steps when > 0
    std::uint64_t seed = 1;  ///< all randomness (init, subgraphs, points)
    int seed_nodes_min = 1;  ///< random seed segments per step, inclusive range
    int seed_nodes_max = 4;
    int hops = 2;                    ///< k-hop neighbourhood of the seeds
    int max_nodes = 48;              ///< subgraph node cap
    float edge_keep_min = 0.5f;      ///< keep a random share of edges in [min, 1]
    float learning_rate = 1e-3f;     ///< divided by ln(edges) each step (paper)
    float weight_decay = 1e-4f;      ///< AdamW, amsgrad
    float class_loss_weight = 0.1f;  ///< loss = w x weighted NLL + weighted BCE
    bool predicate_loss = true;      ///< off: classes only (the ablation of Table 6)
    float point_jitter_m = 0.005f;   ///< Gaussian jitter on sampled points, metres
    float predicate_threshold = 0.5f;
    int threads = 1;  ///< LibTorch intra-op threads
};

/// JSON round trip (unknown keys are errors; missing keys keep their defaults).
std::string TrainConfigToJson(const TrainConfig& c, int indent = 2);
TrainConfig TrainConfigFromJson(const std::string& text, const TrainConfig& base = {});
std::string NetworkConfigToJson(const NetworkConfig& c);
NetworkConfig NetworkConfigFromJson(const std::string& text);

}  // namespace sgf::gnn
