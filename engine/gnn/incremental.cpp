#include "engine/gnn/incremental.h"

#include <algorithm>
#include <chrono>
#include <set>

#include "engine/core/error.h"
#include "engine/io/label_set.h"

namespace sgf::gnn {
namespace {

using graph::SegmentPair;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

template <typename T>
std::vector<T> Sorted(const std::set<T>& s) {
    return {s.begin(), s.end()};
}

}  // namespace

IncrementalPredictor::IncrementalPredictor(const Model& model) : model_(&model) {}

void IncrementalPredictor::Clear() {
    nodes_.clear();
    edges_.clear();
    incoming_.clear();
}

bool IncrementalPredictor::SameAsCached(SegmentId id, const graph::GraphSample& fed,
                                        std::size_t row, std::size_t pn) const {
    const auto it = nodes_.find(id);
    if (it == nodes_.end()) return false;
    const NodeState& s = it->second;
    const auto points = fed.points.begin() + static_cast<std::ptrdiff_t>(row * pn);
    const auto geometry =
        fed.node_geometry.begin() + static_cast<std::ptrdiff_t>(row * graph::kNodeGeometrySize);
    return s.surfels == fed.node_surfels[row] && s.points.size() == pn &&
           s.geometry.size() == graph::kNodeGeometrySize &&
           std::equal(s.points.begin(), s.points.end(), points) &&
           std::equal(s.geometry.begin(), s.geometry.end(), geometry);
}

void IncrementalPredictor::AppendCached(const std::set<SegmentId>& node_ids,
                                        const std::set<SegmentPair>& edge_keys,
                                        UpdateOutput* out) const {
    const std::set<SegmentId> done_nodes(out->nodes.begin(), out->nodes.end());
    for (SegmentId id : node_ids) {
        if (done_nodes.count(id) > 0) continue;
        const auto& p = nodes_.at(id).class_probs;
        out->nodes.push_back(id);
        out->class_probs.insert(out->class_probs.end(), p.begin(), p.end());
    }
    const std::set<SegmentPair> done_edges(out->edges.begin(), out->edges.end());
    for (const auto& key : edge_keys) {
        if (done_edges.count(key) > 0) continue;
        const auto& p = edges_.at(key).predicate_probs;
        out->edges.push_back(key);
        out->predicate_probs.insert(out->predicate_probs.end(), p.begin(), p.end());
    }
}

UpdateOutput IncrementalPredictor::Update(const UpdateInput& in) {
    const auto start = Clock::now();
    const std::int64_t products_before = Model::ThreadMultiplyAdds();
    const int layers = model_->config().layers;
    UpdateOutput out;
    out.graph_version = in.graph_version;
    out.frame = in.frame;
    out.stats.layer_nodes.assign(static_cast<std::size_t>(layers), 0);
    out.stats.layer_edges.assign(static_cast<std::size_t>(layers), 0);
    out.stats.layer_ms.assign(static_cast<std::size_t>(layers), 0.0);
    out.stats.layer_edge_terms.assign(static_cast<std::size_t>(layers), 0);
    out.stats.layer_messages_reused.assign(static_cast<std::size_t>(layers), 0);
    if (in.fed.nodes() > 0) {
        SGF_ASSERT(points_per_node_ == 0 || points_per_node_ == in.fed.points_per_node);
        points_per_node_ = in.fed.points_per_node;
    }

    // Which nodes exist after this update: those of the input with features (cached or fed).
    std::map<SegmentId, int> fed_row;
    for (std::size_t i = 0; i < in.fed.nodes(); ++i) {
        fed_row[in.fed.node_ids[i]] = static_cast<int>(i);
    }
    std::set<SegmentId> present;
    for (SegmentId id : in.nodes) {
        if (fed_row.count(id) > 0 || nodes_.count(id) > 0) present.insert(id);
    }
    std::set<SegmentPair> edge_set;
    std::vector<std::size_t> edge_row;  // index into in.edges of each kept edge, in key order
    {
        std::map<SegmentPair, std::size_t> rows;
        for (std::size_t k = 0; k < in.edges.size(); ++k) {
            const auto& [a, b] = in.edges[k];
            if (a != b && present.count(a) > 0 && present.count(b) > 0) rows[in.edges[k]] = k;
        }
        for (const auto& [key, k] : rows) {
            edge_set.insert(key);
            edge_row.push_back(k);
        }
    }

    // Removals: gone nodes and edges leave the cache; a node that lost an incoming edge must
    // aggregate again from the first GNN layer on.
    std::set<SegmentId> regather;
    for (auto it = nodes_.begin(); it != nodes_.end();) {
        it = present.count(it->first) > 0 ? std::next(it) : nodes_.erase(it);
    }
    for (auto it = edges_.begin(); it != edges_.end();) {
        if (edge_set.count(it->first) > 0) {
            ++it;
            continue;
        }
        if (present.count(it->first.second) > 0) regather.insert(it->first.second);
        it = edges_.erase(it);
    }

    // Level 0, nodes: the fed ones. A fed node whose inputs equal the cached ones is not
    // encoded again; it goes to repeat_nodes, and what its feed would have recomputed is output
    // again from the cache below, so fusion counts the observation as before.
    std::set<SegmentId> changed_nodes;
    std::set<SegmentId> repeat_nodes;
    {
        const auto t = Clock::now();
        std::vector<int> rows;
        std::vector<SegmentId> ids;
        const std::size_t pn =
            static_cast<std::size_t>(in.fed.points_per_node) * graph::kPointChannels;
        for (const auto& [id, row] : fed_row) {
            if (present.count(id) == 0) continue;
            if (SameAsCached(id, in.fed, static_cast<std::size_t>(row), pn)) {
                repeat_nodes.insert(id);
                continue;
            }
            rows.push_back(row);
            ids.push_back(id);
        }
        if (!rows.empty()) {
            const FeatureRows f = model_->EncodeNodes(in.fed, rows);
            for (std::size_t i = 0; i < ids.size(); ++i) {
                NodeState& s = nodes_[ids[i]];
                const auto r = static_cast<std::size_t>(rows[i]);
                s.surfels = in.fed.node_surfels[r];
                s.points.assign(in.fed.points.begin() + static_cast<std::ptrdiff_t>(r * pn),
                                in.fed.points.begin() + static_cast<std::ptrdiff_t>((r + 1) * pn));
                const auto g = in.fed.node_geometry.begin() +
                               static_cast<std::ptrdiff_t>(r * graph::kNodeGeometrySize);
                s.geometry.assign(g, g + graph::kNodeGeometrySize);
                s.level.resize(static_cast<std::size_t>(layers) + 1);
                s.level[0].assign(f.Row(i), f.Row(i) + f.dim);
                changed_nodes.insert(ids[i]);
            }
        }
        out.stats.node_features = static_cast<int>(ids.size());
        out.stats.unchanged_fed = static_cast<int>(repeat_nodes.size());
        out.stats.node_ms = MsSince(t);
    }

    // Level 0, edges: new ones and those touching a fed node. An edge of an unchanged fed node
    // is encoded again only when its descriptor changed (its other end grew or moved).
    std::set<SegmentPair> changed_edges;
    std::set<SegmentPair> repeat_edges;
    {
        const auto t = Clock::now();
        std::vector<SegmentPair> keys;
        std::vector<float> descriptors;
        for (std::size_t k : edge_row) {
            const SegmentPair& key = in.edges[k];
            const auto edge = edges_.find(key);
            const bool fresh = edge == edges_.end();
            const auto d = in.descriptors.begin() +
                           static_cast<std::ptrdiff_t>(k * graph::kEdgeDescriptorSize);
            if (!fresh && changed_nodes.count(key.first) == 0 &&
                changed_nodes.count(key.second) == 0) {
                if (repeat_nodes.count(key.first) == 0 && repeat_nodes.count(key.second) == 0) {
                    continue;
                }
                const std::vector<float>& cached = edge->second.descriptor;
                if (cached.size() == static_cast<std::size_t>(graph::kEdgeDescriptorSize) &&
                    std::equal(cached.begin(), cached.end(), d)) {
                    repeat_edges.insert(key);
                    continue;
                }
            }
            if (fresh) regather.insert(key.second);
            keys.push_back(key);
            descriptors.insert(descriptors.end(), d, d + graph::kEdgeDescriptorSize);
        }
        if (!keys.empty()) {
            const FeatureRows f = model_->EncodeEdges(descriptors);
            for (std::size_t i = 0; i < keys.size(); ++i) {
                EdgeState& s = edges_[keys[i]];
                const auto d = descriptors.begin() +
                               static_cast<std::ptrdiff_t>(i * graph::kEdgeDescriptorSize);
                s.descriptor.assign(d, d + graph::kEdgeDescriptorSize);
                s.level.resize(static_cast<std::size_t>(layers) + 1);
                s.term.resize(static_cast<std::size_t>(layers));
                s.message.resize(static_cast<std::size_t>(layers));
                s.level[0].assign(f.Row(i), f.Row(i) + f.dim);
                changed_edges.insert(keys[i]);
            }
        }
        out.stats.edge_features = static_cast<int>(keys.size());
        out.stats.edge_ms = MsSince(t);
    }

    incoming_.clear();
    std::map<SegmentId, std::vector<SegmentId>> outgoing;
    for (const auto& [key, s] : edges_) {
        incoming_[key.second].push_back(key.first);
        outgoing[key.first].push_back(key.second);
    }

    // One hop: `edges` gains every edge at a node of `nodes`, then `nodes` their targets.
    const auto widen = [&](std::set<SegmentId>* nodes, std::set<SegmentPair>* edges) {
        for (SegmentId id : *nodes) {
            for (SegmentId from : incoming_[id]) edges->insert({from, id});
            for (SegmentId to : outgoing[id]) edges->insert({id, to});
        }
        for (const auto& key : *edges) nodes->insert(key.second);
    };

    // GNN layers: an edge is recomputed when its own features or an end's changed; a node when
    // its features, an incoming edge's or (first layer) its set of incoming edges changed.
    for (int l = 0; l < layers; ++l) {
        const auto t = Clock::now();
        std::set<SegmentPair> layer_edges = changed_edges;
        std::set<SegmentId> layer_nodes = changed_nodes;
        widen(&layer_nodes, &layer_edges);
        if (l == 0) layer_nodes.insert(regather.begin(), regather.end());
        RunLayer(l, Sorted(layer_nodes), Sorted(layer_edges), changed_edges, &out.stats);
        out.stats.layer_nodes[static_cast<std::size_t>(l)] = static_cast<int>(layer_nodes.size());
        out.stats.layer_edges[static_cast<std::size_t>(l)] = static_cast<int>(layer_edges.size());
        out.stats.layer_ms[static_cast<std::size_t>(l)] = MsSince(t);
        changed_nodes = std::move(layer_nodes);
        changed_edges = std::move(layer_edges);
        widen(&repeat_nodes, &repeat_edges);  // the unchanged feeds' reach, computing nothing
    }

    // Heads for what changed at the last layer.
    {
        const auto t = Clock::now();
        FeatureRows nf{model_->config().node_dim, {}};
        for (SegmentId id : changed_nodes) {
            const auto& v = nodes_.at(id).level.back();
            nf.data.insert(nf.data.end(), v.begin(), v.end());
        }
        FeatureRows ef{model_->config().edge_dim, {}};
        for (const auto& key : changed_edges) {
            const auto& v = edges_.at(key).level.back();
            ef.data.insert(ef.data.end(), v.begin(), v.end());
        }
        out.class_probs = model_->ClassProbs(nf);
        out.predicate_probs = model_->PredicateProbs(ef);
        std::size_t i = 0;
        for (SegmentId id : changed_nodes) {
            const float* row = out.class_probs.data() + i++ * io::kNumClasses;
            nodes_.at(id).class_probs.assign(row, row + io::kNumClasses);
            out.nodes.push_back(id);
        }
        i = 0;
        for (const auto& key : changed_edges) {
            const float* row = out.predicate_probs.data() + i++ * io::kNumPredicates;
            edges_.at(key).predicate_probs.assign(row, row + io::kNumPredicates);
            out.edges.push_back(key);
        }
        out.stats.class_predictions = static_cast<int>(out.nodes.size());
        out.stats.predicate_predictions = static_cast<int>(out.edges.size());
        out.stats.heads_ms = MsSince(t);
    }
    // What the unchanged feeds reach, from the cache (it equals a recompute).
    AppendCached(repeat_nodes, repeat_edges, &out);
    out.stats.nodes = static_cast<int>(nodes_.size());
    out.stats.edges = static_cast<int>(edges_.size());
    out.stats.multiply_adds = Model::ThreadMultiplyAdds() - products_before;
    out.stats.total_ms = MsSince(start);
    return out;
}

void IncrementalPredictor::RunLayer(int l, const std::vector<SegmentId>& node_set,
                                    const std::vector<SegmentPair>& edge_set,
                                    const std::set<SegmentPair>& fresh, UpdateStats* stats) {
    const auto level = static_cast<std::size_t>(l);
    const bool per_edge = model_->PerEdgeMessages();
    const auto gather = [&](const std::map<SegmentId, int>& rows) {
        FeatureRows f{model_->config().node_dim, {}};
        for (const auto& [id, row] : rows) {
            const auto& v = nodes_.at(id).level[level];
            f.data.insert(f.data.end(), v.begin(), v.end());
        }
        return f;
    };
    const auto number = [](std::map<SegmentId, int>* rows) {
        int row = 0;
        for (auto& [id, index] : *rows) index = row++;
    };
    // Edge half for the edges whose inputs changed.
    if (!edge_set.empty()) {
        std::map<SegmentId, int> rows;
        for (const auto& [a, b] : edge_set) {
            rows.emplace(a, 0);
            rows.emplace(b, 0);
        }
        number(&rows);
        // The edge-only term for edges whose own features changed (or that have none yet);
        // the others changed only at an end and keep theirs.
        FeatureRows edge{model_->config().edge_dim, {}};
        std::vector<EdgeState*> need;
        for (const auto& key : edge_set) {
            EdgeState& e = edges_.at(key);
            if (fresh.count(key) == 0 && !e.term[level].empty()) continue;
            edge.data.insert(edge.data.end(), e.level[level].begin(), e.level[level].end());
            need.push_back(&e);
        }
        if (!need.empty()) {
            const FeatureRows term = model_->LayerEdgeTerm(l, edge);
            for (std::size_t k = 0; k < need.size(); ++k) {
                need[k]->term[level].assign(term.Row(k), term.Row(k) + term.dim);
            }
        }
        stats->layer_edge_terms[level] = static_cast<int>(need.size());
        FeatureRows terms{model_->config().hidden_dim, {}};
        std::vector<int> from, to;
        for (const auto& key : edge_set) {
            const auto& v = edges_.at(key).term[level];
            terms.data.insert(terms.data.end(), v.begin(), v.end());
            from.push_back(rows.at(key.first));
            to.push_back(rows.at(key.second));
        }
        FeatureRows messages;
        const FeatureRows out = model_->LayerEdgesFromTerm(l, gather(rows), terms, from, to,
                                                           per_edge ? &messages : nullptr);
        for (std::size_t k = 0; k < edge_set.size(); ++k) {
            EdgeState& e = edges_.at(edge_set[k]);
            e.level[level + 1].assign(out.Row(k), out.Row(k) + out.dim);
            if (per_edge) e.message[level].assign(messages.Row(k), messages.Row(k) + messages.dim);
        }
    }
    // Node half from kept messages: the incoming edges outside `edge_set` did not change, nor
    // did their ends, so their messages are still those of the cache.
    if (per_edge && !node_set.empty()) {
        const auto dim = static_cast<std::size_t>(model_->config().node_dim);
        FeatureRows node{model_->config().node_dim, {}};
        FeatureRows message{model_->config().node_dim, {}};
        message.data.assign(node_set.size() * dim, 0.0f);
        for (std::size_t i = 0; i < node_set.size(); ++i) {
            const auto& v = nodes_.at(node_set[i]).level[level];
            node.data.insert(node.data.end(), v.begin(), v.end());
            const auto in = incoming_.find(node_set[i]);
            if (in == incoming_.end()) continue;
            float* m = message.data.data() + i * dim;
            bool first = true;
            for (SegmentId from : in->second) {
                if (!std::binary_search(edge_set.begin(), edge_set.end(),
                                        SegmentPair{from, node_set[i]})) {
                    ++stats->layer_messages_reused[level];
                }
                const std::vector<float>& e = edges_.at({from, node_set[i]}).message[level];
                SGF_ASSERT(e.size() == dim);
                for (std::size_t d = 0; d < dim; ++d) m[d] = first ? e[d] : std::max(m[d], e[d]);
                first = false;
            }
        }
        const FeatureRows out = model_->LayerNodesFromMessages(l, node, message);
        for (std::size_t i = 0; i < node_set.size(); ++i) {
            nodes_.at(node_set[i]).level[level + 1].assign(out.Row(i), out.Row(i) + out.dim);
        }
        return;
    }
    // Node half: messages of all incoming edges (new features, now all current in the cache).
    if (!node_set.empty()) {
        std::map<SegmentId, int> rows;
        for (SegmentId id : node_set) rows.emplace(id, 0);
        std::vector<SegmentPair> incoming;
        for (SegmentId id : node_set) {
            const auto in = incoming_.find(id);
            if (in == incoming_.end()) continue;
            for (SegmentId from : in->second) {
                incoming.push_back({from, id});
                rows.emplace(from, 0);
            }
        }
        number(&rows);
        FeatureRows edge{model_->config().edge_dim, {}};
        std::vector<int> from, to;
        for (const auto& key : incoming) {
            const auto& v = edges_.at(key).level[level + 1];
            edge.data.insert(edge.data.end(), v.begin(), v.end());
            from.push_back(rows.at(key.first));
            to.push_back(rows.at(key.second));
        }
        const FeatureRows out = model_->LayerNodes(l, gather(rows), edge, from, to);
        for (SegmentId id : node_set) {
            const float* r = out.Row(static_cast<std::size_t>(rows.at(id)));
            nodes_.at(id).level[level + 1].assign(r, r + out.dim);
        }
    }
}

UpdateOutput IncrementalPredictor::Current() const {
    UpdateOutput out;
    for (const auto& [id, s] : nodes_) {
        out.nodes.push_back(id);
        out.class_probs.insert(out.class_probs.end(), s.class_probs.begin(), s.class_probs.end());
    }
    for (const auto& [key, s] : edges_) {
        out.edges.push_back(key);
        out.predicate_probs.insert(out.predicate_probs.end(), s.predicate_probs.begin(),
                                   s.predicate_probs.end());
    }
    out.stats.nodes = static_cast<int>(nodes_.size());
    out.stats.edges = static_cast<int>(edges_.size());
    return out;
}

graph::GraphSample IncrementalPredictor::CachedGraph() const {
    graph::GraphSample s;
    s.points_per_node = points_per_node_;
    std::map<SegmentId, int> index;
    for (const auto& [id, n] : nodes_) {
        index[id] = static_cast<int>(s.node_ids.size());
        s.node_ids.push_back(id);
        s.node_surfels.push_back(n.surfels);
        s.points.insert(s.points.end(), n.points.begin(), n.points.end());
        s.node_geometry.insert(s.node_geometry.end(), n.geometry.begin(), n.geometry.end());
    }
    for (const auto& [key, e] : edges_) {
        s.edge_from.push_back(index.at(key.first));
        s.edge_to.push_back(index.at(key.second));
        s.edge_descriptor.insert(s.edge_descriptor.end(), e.descriptor.begin(), e.descriptor.end());
    }
    return s;
}

UpdateOutput IncrementalPredictor::Recompute() const {
    const auto start = Clock::now();
    const graph::GraphSample s = CachedGraph();
    const std::int64_t products_before = Model::ThreadMultiplyAdds();
    const Prediction p = model_->Predict(s);
    const std::int64_t products = Model::ThreadMultiplyAdds() - products_before;
    UpdateOutput out;
    out.nodes = s.node_ids;
    out.class_probs = p.class_probs;
    for (const auto& [key, e] : edges_) out.edges.push_back(key);
    out.predicate_probs = p.predicate_probs;
    const int layers = model_->config().layers;
    out.stats.nodes = out.stats.node_features = out.stats.class_predictions =
        static_cast<int>(s.nodes());
    out.stats.edges = out.stats.edge_features = out.stats.predicate_predictions =
        static_cast<int>(s.edges());
    out.stats.layer_nodes.assign(static_cast<std::size_t>(layers), out.stats.nodes);
    out.stats.layer_edges.assign(static_cast<std::size_t>(layers), out.stats.edges);
    out.stats.layer_ms.assign(static_cast<std::size_t>(layers), 0.0);
    out.stats.multiply_adds = products;
    out.stats.total_ms = MsSince(start);
    return out;
}

}  // namespace sgf::gnn
