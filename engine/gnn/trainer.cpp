#include "engine/gnn/trainer.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "engine/core/error.h"
#include "engine/gnn/network.h"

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
