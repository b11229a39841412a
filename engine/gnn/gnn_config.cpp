#include "engine/gnn/gnn_config.h"

#include <stdexcept>

#include <nlohmann/json.hpp>

namespace sgf::gnn {
namespace {

using nlohmann::json;

json NetworkJson(const NetworkConfig& c) {
    return {{"name", c.name},
            {"attention", AttentionName(c.attention)},
            {"points", c.points},
            {"use_rgb", c.use_rgb},
            {"use_normal", c.use_normal},
            {"node_dim", c.node_dim},
            {"edge_dim", c.edge_dim},
            {"hidden_dim", c.hidden_dim},
            {"heads", c.heads},
            {"layers", c.layers},
            {"dropout", c.dropout}};
}

template <typename T>
void Take(const json& j, const char* key, T* out) {
    if (j.contains(key)) *out = j.at(key).get<T>();
}

void CheckKeys(const json& j, std::initializer_list<const char*> keys, const char* what) {
    for (const auto& [k, v] : j.items()) {
        bool known = false;
        for (const char* key : keys) known = known || k == key;
        if (!known)
            throw std::invalid_argument(std::string("unknown ") + what + " key '" + k + "'");
    }
}

NetworkConfig NetworkFrom(const json& j, NetworkConfig c) {
    CheckKeys(j,
              {"name", "attention", "points", "use_rgb", "use_normal", "node_dim", "edge_dim",
               "hidden_dim", "heads", "layers", "dropout"},
              "network");
    Take(j, "name", &c.name);
    if (j.contains("attention")) c.attention = ParseAttention(j.at("attention").get<std::string>());
    Take(j, "points", &c.points);
    Take(j, "use_rgb", &c.use_rgb);
    Take(j, "use_normal", &c.use_normal);
    Take(j, "node_dim", &c.node_dim);
    Take(j, "edge_dim", &c.edge_dim);
    Take(j, "hidden_dim", &c.hidden_dim);
    Take(j, "heads", &c.heads);
    Take(j, "layers", &c.layers);
    Take(j, "dropout", &c.dropout);
    if (c.points < 1 || c.node_dim <= 8 || c.edge_dim < 1 || c.hidden_dim < 1 || c.heads < 1 ||
        c.layers < 0 || c.node_dim % c.heads != 0 || c.edge_dim % c.heads != 0 ||
        c.dropout < 0.0f || c.dropout >= 1.0f) {
        throw std::invalid_argument("network configuration out of range (dims divisible by heads)");
    }
    return c;
}

}  // namespace

std::string AttentionName(Attention a) {
    switch (a) {
        case Attention::kFat:
            return "fat";
        case Attention::kNone:
            return "none";
        case Attention::kSdpa:
            return "sdpa";
        case Attention::kGat:
            return "gat";
    }
    return "fat";
}

Attention ParseAttention(const std::string& name) {
    for (Attention a : {Attention::kFat, Attention::kNone, Attention::kSdpa, Attention::kGat}) {
        if (AttentionName(a) == name) return a;
    }
    throw std::invalid_argument("unknown attention '" + name + "' (fat, none, sdpa, gat)");
}

NetworkConfig CompactConfig() { return NetworkConfig{}; }

NetworkConfig PaperConfig() {
    NetworkConfig c;
    c.name = "paper";
    c.node_dim = 512;
    c.edge_dim = 512;
    c.hidden_dim = 1024;
    c.heads = 8;
    c.points = 512;
    return c;
}

std::string NetworkConfigToJson(const NetworkConfig& c) { return NetworkJson(c).dump(); }

NetworkConfig NetworkConfigFromJson(const std::string& text) {
    return NetworkFrom(json::parse(text), NetworkConfig{});
}

std::string TrainConfigToJson(const TrainConfig& c, int indent) {
    const json j = {{"network", NetworkJson(c.network)},
                    {"epochs", c.epochs},
                    {"max_steps", c.max_steps},
                    {"seed", c.seed},
                    {"seed_nodes_min", c.seed_nodes_min},
                    {"seed_nodes_max", c.seed_nodes_max},
                    {"hops", c.hops},
                    {"max_nodes", c.max_nodes},
                    {"edge_keep_min", c.edge_keep_min},
                    {"learning_rate", c.learning_rate},
                    {"weight_decay", c.weight_decay},
                    {"class_loss_weight", c.class_loss_weight},
                    {"predicate_loss", c.predicate_loss},
                    {"point_jitter_m", c.point_jitter_m},
                    {"predicate_threshold", c.predicate_threshold},
                    {"threads", c.threads}};
    return j.dump(indent);
}

TrainConfig TrainConfigFromJson(const std::string& text, const TrainConfig& base) {
    const json j = json::parse(text);
    CheckKeys(j,
              {"network", "epochs", "max_steps", "seed", "seed_nodes_min", "seed_nodes_max", "hops",
               "max_nodes", "edge_keep_min", "learning_rate", "weight_decay", "class_loss_weight",
               "predicate_loss", "point_jitter_m", "predicate_threshold", "threads"},
              "training");
    TrainConfig c = base;
    if (j.contains("network")) {
        const json& n = j.at("network");
        NetworkConfig start = c.network;
        if (n.contains("name") && n.at("name") == "paper") start = PaperConfig();
        if (n.contains("name") && n.at("name") == "compact") start = CompactConfig();
        c.network = NetworkFrom(n, start);
    }
    Take(j, "epochs", &c.epochs);
    Take(j, "max_steps", &c.max_steps);
    Take(j, "seed", &c.seed);
    Take(j, "seed_nodes_min", &c.seed_nodes_min);
    Take(j, "seed_nodes_max", &c.seed_nodes_max);
    Take(j, "hops", &c.hops);
    Take(j, "max_nodes", &c.max_nodes);
    Take(j, "edge_keep_min", &c.edge_keep_min);
    Take(j, "learning_rate", &c.learning_rate);
    Take(j, "weight_decay", &c.weight_decay);
    Take(j, "class_loss_weight", &c.class_loss_weight);
    Take(j, "predicate_loss", &c.predicate_loss);
    Take(j, "point_jitter_m", &c.point_jitter_m);
    Take(j, "predicate_threshold", &c.predicate_threshold);
    Take(j, "threads", &c.threads);
    if (c.epochs < 0 || c.max_steps < 0 || c.seed_nodes_min < 1 ||
        c.seed_nodes_max < c.seed_nodes_min || c.hops < 0 || c.max_nodes < 1 ||
        c.edge_keep_min <= 0.0f || c.edge_keep_min > 1.0f || c.learning_rate <= 0.0f ||
        c.threads < 1) {
        throw std::invalid_argument("training configuration out of range");
    }
    return c;
}

}  // namespace sgf::gnn
