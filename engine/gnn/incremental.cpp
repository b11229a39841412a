#include "engine/gnn/incremental.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include "engine/core/error.h"
#include "engine/io/label_set.h"

namespace sgf::gnn {
namespace {

using graph::SegmentPair;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// Sorts `v` by `less` and drops repeats.
template <typename T, typename Less>
void SortUnique(std::vector<T>* v, Less less) {
    std::sort(v->begin(), v->end(), less);
    v->erase(std::unique(v->begin(), v->end(),
                         [&](const T& a, const T& b) { return !less(a, b) && !less(b, a); }),
             v->end());
}

/// Sorts (key, row) pairs by key and keeps, of each key, the pair that came last.
template <typename K, typename R>
void SortUniqueLast(std::vector<std::pair<K, R>>* v) {
    std::stable_sort(v->begin(), v->end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::pair<K, R>> out;
    out.reserve(v->size());
    for (std::size_t i = 0; i < v->size(); ++i) {
        if (i + 1 < v->size() && (*v)[i + 1].first == (*v)[i].first) continue;
        out.push_back((*v)[i]);
    }
    *v = std::move(out);
}

}  // namespace

IncrementalPredictor::IncrementalPredictor(const Model& model) : model_(&model) {}

IncrementalPredictor::IncrementalPredictor(const IncrementalPredictor& other)
    : model_(other.model_),
      points_per_node_(other.points_per_node_),
      stamp_(other.stamp_),
      nodes_(other.nodes_),
      edges_(other.edges_) {
    RebuildAdjacency();
}

IncrementalPredictor& IncrementalPredictor::operator=(const IncrementalPredictor& other) {
    if (this != &other) *this = IncrementalPredictor(other);
    return *this;
}

void IncrementalPredictor::Clear() {
    nodes_.clear();
    edges_.clear();
}

bool IncrementalPredictor::SameAsCached(const NodeState& s, const graph::GraphSample& fed,
                                        std::size_t row, std::size_t pn) {
    const auto points = fed.points.begin() + static_cast<std::ptrdiff_t>(row * pn);
    const auto geometry =
        fed.node_geometry.begin() + static_cast<std::ptrdiff_t>(row * graph::kNodeGeometrySize);
    return s.surfels == fed.node_surfels[row] && s.points.size() == pn &&
           s.geometry.size() == graph::kNodeGeometrySize &&
           std::equal(s.points.begin(), s.points.end(), points) &&
           std::equal(s.geometry.begin(), s.geometry.end(), geometry);
}

void IncrementalPredictor::RebuildAdjacency() {
    for (auto& [id, n] : nodes_) {
        n.in.clear();
        n.out.clear();
    }
    // Edges in key order: each node's `out` ascends by target and its `in` by source.
    auto from = nodes_.begin();
    for (auto& [key, e] : edges_) {
        if (from->first != key.first) from = nodes_.find(key.first);
        SGF_ASSERT(from != nodes_.end());
        e.from = &from->second;
        e.to = &nodes_.at(key.second);
        e.from->out.push_back(&e);
        e.to->in.push_back(&e);
    }
}

void IncrementalPredictor::Widen(NodeSet* nodes, EdgeSet* edges) {
    for (const NodeState* n : *nodes) {
        edges->insert(edges->end(), n->in.begin(), n->in.end());
        edges->insert(edges->end(), n->out.begin(), n->out.end());
    }
    SortUnique(edges, [](const EdgeState* a, const EdgeState* b) { return a->key < b->key; });
    for (const EdgeState* e : *edges) nodes->push_back(e->to);
    SortUnique(nodes, [](const NodeState* a, const NodeState* b) { return a->id < b->id; });
}

void IncrementalPredictor::AppendCached(const NodeSet& nodes, const EdgeSet& edges,
                                        std::uint64_t done, UpdateOutput* out) {
    for (const NodeState* n : nodes) {
        if (n->mark == done) continue;
        out->nodes.push_back(n->id);
        out->class_probs.insert(out->class_probs.end(), n->class_probs.begin(),
                                n->class_probs.end());
    }
    for (const EdgeState* e : edges) {
        if (e->in_set == done) continue;
        out->edges.push_back(e->key);
        out->predicate_probs.insert(out->predicate_probs.end(), e->predicate_probs.begin(),
                                    e->predicate_probs.end());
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
    out.stats.layer_node_terms.assign(static_cast<std::size_t>(layers), 0);
    if (in.fed.nodes() > 0) {
        SGF_ASSERT(points_per_node_ == 0 || points_per_node_ == in.fed.points_per_node);
        points_per_node_ = in.fed.points_per_node;
    }

    // Which nodes exist after this update: those of the input with features (cached or fed).
    // Fed rows by id (a repeated id keeps its last row).
    std::vector<std::pair<SegmentId, int>> fed_rows;
    for (std::size_t i = 0; i < in.fed.nodes(); ++i) {
        fed_rows.emplace_back(in.fed.node_ids[i], static_cast<int>(i));
    }
    SortUniqueLast(&fed_rows);
    const auto is_fed = [&](SegmentId id) {
        const auto it = std::lower_bound(fed_rows.begin(), fed_rows.end(),
                                         std::make_pair(id, std::numeric_limits<int>::min()));
        return it != fed_rows.end() && it->first == id;
    };
    std::vector<SegmentId> present;
    for (SegmentId id : in.nodes) {
        if (is_fed(id) || nodes_.count(id) > 0) present.push_back(id);
    }
    std::sort(present.begin(), present.end());
    present.erase(std::unique(present.begin(), present.end()), present.end());
    const auto is_present = [&](SegmentId id) {
        return std::binary_search(present.begin(), present.end(), id);
    };
    // The kept edges in key order, each with its row of in.edges (a repeated key keeps its last).
    std::vector<std::pair<SegmentPair, std::size_t>> kept;
    for (std::size_t k = 0; k < in.edges.size(); ++k) {
        const auto& [a, b] = in.edges[k];
        if (a != b && is_present(a) && is_present(b)) kept.emplace_back(in.edges[k], k);
    }
    SortUniqueLast(&kept);

    // Removals: gone nodes and edges leave the cache; a node that lost an incoming edge must
    // aggregate again from the first GNN layer on.
    bool topology_changed = false;
    std::vector<SegmentId> regather;
    for (auto it = nodes_.begin(); it != nodes_.end();) {
        if (is_present(it->first)) {
            ++it;
        } else {
            it = nodes_.erase(it);
            topology_changed = true;
        }
    }
    {
        auto k = kept.begin();
        for (auto it = edges_.begin(); it != edges_.end();) {
            while (k != kept.end() && k->first < it->first) ++k;
            if (k != kept.end() && k->first == it->first) {
                ++it;
                continue;
            }
            if (is_present(it->first.second)) regather.push_back(it->first.second);
            it = edges_.erase(it);
            topology_changed = true;
        }
    }

    // Level 0, nodes: the fed ones. A fed node whose inputs equal the cached ones is not
    // encoded again; it goes to repeat_nodes, and what its feed would have recomputed is output
    // again from the cache below, so fusion counts the observation as before.
    NodeSet changed_nodes;
    NodeSet repeat_nodes;
    {
        const auto t = Clock::now();
        std::vector<int> rows;
        std::vector<SegmentId> ids;
        const std::size_t pn =
            static_cast<std::size_t>(in.fed.points_per_node) * graph::kPointChannels;
        for (const auto& [id, row] : fed_rows) {
            if (!is_present(id)) continue;
            const auto cached = nodes_.find(id);
            if (cached != nodes_.end() &&
                SameAsCached(cached->second, in.fed, static_cast<std::size_t>(row), pn)) {
                repeat_nodes.push_back(&cached->second);
                continue;
            }
            rows.push_back(row);
            ids.push_back(id);
        }
        if (!rows.empty()) {
            const FeatureRows f = model_->EncodeNodes(in.fed, rows);
            for (std::size_t i = 0; i < ids.size(); ++i) {
                const auto [it, added] = nodes_.try_emplace(ids[i]);
                topology_changed |= added;
                NodeState& s = it->second;
                s.id = ids[i];
                const auto r = static_cast<std::size_t>(rows[i]);
                s.surfels = in.fed.node_surfels[r];
                s.points.assign(in.fed.points.begin() + static_cast<std::ptrdiff_t>(r * pn),
                                in.fed.points.begin() + static_cast<std::ptrdiff_t>((r + 1) * pn));
                const auto g = in.fed.node_geometry.begin() +
                               static_cast<std::ptrdiff_t>(r * graph::kNodeGeometrySize);
                s.geometry.assign(g, g + graph::kNodeGeometrySize);
                s.level.resize(static_cast<std::size_t>(layers) + 1);
                s.level[0].assign(f.Row(i), f.Row(i) + f.dim);
                s.terms.resize(static_cast<std::size_t>(layers));
                s.terms[0].clear();
                changed_nodes.push_back(&s);
            }
        }
        out.stats.node_features = static_cast<int>(ids.size());
        out.stats.unchanged_fed = static_cast<int>(repeat_nodes.size());
        out.stats.node_ms = MsSince(t);
    }
    // Both sets ascend by id (the fed rows do): a few entries, searched without map lookups.
    const auto in_set = [](const NodeSet& set, SegmentId id) {
        const auto it = std::lower_bound(set.begin(), set.end(), id,
                                         [](const NodeState* n, SegmentId v) { return n->id < v; });
        return it != set.end() && (*it)->id == id;
    };
    const auto changed = [&](SegmentId id) { return in_set(changed_nodes, id); };
    const auto repeated = [&](SegmentId id) { return in_set(repeat_nodes, id); };

    // Level 0, edges: new ones and those touching a fed node. An edge of an unchanged fed node
    // is encoded again only when its descriptor changed (its other end grew or moved).
    EdgeSet changed_edges;
    EdgeSet repeat_edges;
    {
        const auto t = Clock::now();
        std::vector<SegmentPair> keys;
        std::vector<float> descriptors;
        auto edge = edges_.begin();
        for (const auto& [key, k] : kept) {
            while (edge != edges_.end() && edge->first < key) ++edge;
            const bool fresh = edge == edges_.end() || edge->first != key;
            const auto d = in.descriptors.begin() +
                           static_cast<std::ptrdiff_t>(k * graph::kEdgeDescriptorSize);
            if (!fresh && !changed(key.first) && !changed(key.second)) {
                if (!repeated(key.first) && !repeated(key.second)) continue;
                const std::vector<float>& cached = edge->second.descriptor;
                if (cached.size() == static_cast<std::size_t>(graph::kEdgeDescriptorSize) &&
                    std::equal(cached.begin(), cached.end(), d)) {
                    repeat_edges.push_back(&edge->second);
                    continue;
                }
            }
            if (fresh) regather.push_back(key.second);
            keys.push_back(key);
            descriptors.insert(descriptors.end(), d, d + graph::kEdgeDescriptorSize);
        }
        if (!keys.empty()) {
            const FeatureRows f = model_->EncodeEdges(descriptors);
            for (std::size_t i = 0; i < keys.size(); ++i) {
                auto hint = edges_.lower_bound(keys[i]);
                if (hint == edges_.end() || hint->first != keys[i]) {
                    hint = edges_.emplace_hint(hint, keys[i], EdgeState{});
                    topology_changed = true;
                }
                EdgeState& s = hint->second;
                s.key = keys[i];
                const auto d = descriptors.begin() +
                               static_cast<std::ptrdiff_t>(i * graph::kEdgeDescriptorSize);
                s.descriptor.assign(d, d + graph::kEdgeDescriptorSize);
                s.level.resize(static_cast<std::size_t>(layers) + 1);
                s.term.resize(static_cast<std::size_t>(layers));
                s.message.resize(static_cast<std::size_t>(layers));
                s.level[0].assign(f.Row(i), f.Row(i) + f.dim);
                changed_edges.push_back(&s);
            }
        }
        out.stats.edge_features = static_cast<int>(keys.size());
        out.stats.edge_ms = MsSince(t);
    }
    if (topology_changed) RebuildAdjacency();

    // GNN layers: an edge is recomputed when its own features or an end's changed; a node when
    // its features, an incoming edge's or (first layer) its set of incoming edges changed.
    for (int l = 0; l < layers; ++l) {
        const auto t = Clock::now();
        const std::uint64_t fresh_mark = NextStamp();
        for (EdgeState* e : changed_edges) e->fresh = fresh_mark;
        EdgeSet layer_edges = changed_edges;
        NodeSet layer_nodes = changed_nodes;
        Widen(&layer_nodes, &layer_edges);
        if (l == 0 && !regather.empty()) {
            for (SegmentId id : regather) layer_nodes.push_back(&nodes_.at(id));
            SortUnique(&layer_nodes,
                       [](const NodeState* a, const NodeState* b) { return a->id < b->id; });
        }
        RunLayer(l, layer_nodes, layer_edges, fresh_mark, &out.stats);
        out.stats.layer_nodes[static_cast<std::size_t>(l)] = static_cast<int>(layer_nodes.size());
        out.stats.layer_edges[static_cast<std::size_t>(l)] = static_cast<int>(layer_edges.size());
        out.stats.layer_ms[static_cast<std::size_t>(l)] = MsSince(t);
        changed_nodes = std::move(layer_nodes);
        changed_edges = std::move(layer_edges);
        Widen(&repeat_nodes, &repeat_edges);  // the unchanged feeds' reach, computing nothing
    }

    // Heads for what changed at the last layer.
    const std::uint64_t done = NextStamp();
    {
        const auto t = Clock::now();
        FeatureRows nf{model_->config().node_dim, {}};
        for (const NodeState* n : changed_nodes) {
            nf.data.insert(nf.data.end(), n->level.back().begin(), n->level.back().end());
        }
        FeatureRows ef{model_->config().edge_dim, {}};
        for (const EdgeState* e : changed_edges) {
            ef.data.insert(ef.data.end(), e->level.back().begin(), e->level.back().end());
        }
        out.class_probs = model_->ClassProbs(nf);
        out.predicate_probs = model_->PredicateProbs(ef);
        std::size_t i = 0;
        for (NodeState* n : changed_nodes) {
            const float* row = out.class_probs.data() + i++ * io::kNumClasses;
            n->class_probs.assign(row, row + io::kNumClasses);
            n->mark = done;
            out.nodes.push_back(n->id);
        }
        i = 0;
        for (EdgeState* e : changed_edges) {
            const float* row = out.predicate_probs.data() + i++ * io::kNumPredicates;
            e->predicate_probs.assign(row, row + io::kNumPredicates);
            e->in_set = done;
            out.edges.push_back(e->key);
        }
        out.stats.class_predictions = static_cast<int>(out.nodes.size());
        out.stats.predicate_predictions = static_cast<int>(out.edges.size());
        out.stats.heads_ms = MsSince(t);
    }
    // What the unchanged feeds reach, from the cache (it equals a recompute).
    AppendCached(repeat_nodes, repeat_edges, done, &out);
    out.stats.nodes = static_cast<int>(nodes_.size());
    out.stats.edges = static_cast<int>(edges_.size());
    out.stats.multiply_adds = Model::ThreadMultiplyAdds() - products_before;
    out.stats.total_ms = MsSince(start);
    return out;
}

void IncrementalPredictor::RunLayer(int l, const NodeSet& node_set, const EdgeSet& edge_set,
                                    std::uint64_t fresh_stamp, UpdateStats* stats) {
    const auto level = static_cast<std::size_t>(l);
    const bool per_edge = model_->PerEdgeMessages();
    // Numbers `rows` (ascending id, unique) and stacks one vector of each, `dim` wide.
    const auto gather = [](NodeSet* rows, int dim, const auto& of) {
        SortUnique(rows, [](const NodeState* a, const NodeState* b) { return a->id < b->id; });
        FeatureRows f{dim, {}};
        f.data.reserve(rows->size() * static_cast<std::size_t>(dim));
        int row = 0;
        for (NodeState* n : *rows) {
            n->row = row++;
            const std::vector<float>& v = of(*n);
            f.data.insert(f.data.end(), v.begin(), v.end());
        }
        return f;
    };
    const auto features = [&](const NodeState& n) -> const std::vector<float>& {
        return n.level[level];
    };
    // The gathered rows of the ends of `edges`.
    const auto ends = [](const auto& edges, std::vector<int>* from, std::vector<int>* to) {
        for (const EdgeState* e : edges) {
            from->push_back(e->from->row);
            to->push_back(e->to->row);
        }
    };
    const std::uint64_t set_stamp = NextStamp();
    for (EdgeState* e : edge_set) e->in_set = set_stamp;
    // The edge-only term for edges whose own features changed (or that have none yet); the
    // others changed only at an end and keep theirs. Stacked in the order of `edge_set`.
    const auto edge_terms = [&] {
        FeatureRows edge{model_->config().edge_dim, {}};
        std::vector<EdgeState*> need;
        for (EdgeState* e : edge_set) {
            if (e->fresh != fresh_stamp && !e->term[level].empty()) continue;
            edge.data.insert(edge.data.end(), e->level[level].begin(), e->level[level].end());
            need.push_back(e);
        }
        if (!need.empty()) {
            const FeatureRows term = model_->LayerEdgeTerm(l, edge);
            for (std::size_t k = 0; k < need.size(); ++k) {
                need[k]->term[level].assign(term.Row(k), term.Row(k) + term.dim);
            }
        }
        stats->layer_edge_terms[level] = static_cast<int>(need.size());
        FeatureRows terms{model_->config().hidden_dim, {}};
        terms.data.reserve(edge_set.size() * static_cast<std::size_t>(terms.dim));
        for (const EdgeState* e : edge_set) {
            terms.data.insert(terms.data.end(), e->term[level].begin(), e->term[level].end());
        }
        return terms;
    };
    // Stores an edge half's results (level l+1) in the order of `edge_set`.
    const auto store_edges = [&](const FeatureRows& out, const FeatureRows* messages) {
        for (std::size_t k = 0; k < edge_set.size(); ++k) {
            EdgeState& e = *edge_set[k];
            e.level[level + 1].assign(out.Row(k), out.Row(k) + out.dim);
            if (messages)
                e.message[level].assign(messages->Row(k), messages->Row(k) + messages->dim);
        }
    };
    // Stores a node's level l+1 features; the terms of that level no longer hold.
    const auto store_node = [&](NodeState* n, const float* row, int dim) {
        n->level[level + 1].assign(row, row + dim);
        if (level + 1 < n->terms.size()) n->terms[level + 1].clear();
    };
    if (per_edge) {
        // Every node the layer reads (the ends of `edge_set` and `node_set` itself) by its terms:
        // computed for those whose level-l features changed, the others' taken from the cache.
        NodeSet rows = node_set;
        rows.reserve(node_set.size() + 2 * edge_set.size());
        for (EdgeState* e : edge_set) {
            rows.push_back(e->from);
            rows.push_back(e->to);
        }
        SortUnique(&rows, [](const NodeState* a, const NodeState* b) { return a->id < b->id; });
        {
            FeatureRows node{model_->config().node_dim, {}};
            std::vector<NodeState*> need;
            for (NodeState* n : rows) {
                if (!n->terms[level].empty()) continue;
                node.data.insert(node.data.end(), n->level[level].begin(), n->level[level].end());
                need.push_back(n);
            }
            if (!need.empty()) {
                const FeatureRows t = model_->LayerNodeTerms(l, node);
                for (std::size_t k = 0; k < need.size(); ++k) {
                    need[k]->terms[level].assign(t.Row(k), t.Row(k) + t.dim);
                }
            }
            stats->layer_node_terms[level] = static_cast<int>(need.size());
        }
        const FeatureRows terms =
            gather(&rows, rows.empty() ? 0 : static_cast<int>(rows.front()->terms[level].size()),
                   [&](const NodeState& n) -> const std::vector<float>& { return n.terms[level]; });
        // Edge half for the edges whose inputs changed, with their messages.
        if (!edge_set.empty()) {
            std::vector<int> from, to;
            ends(edge_set, &from, &to);
            FeatureRows messages;
            const FeatureRows out =
                model_->LayerEdgesFromNodeTerms(l, terms, edge_terms(), from, to, &messages);
            store_edges(out, &messages);
        }
        // Node half from kept messages: the incoming edges outside `edge_set` did not change,
        // nor did their ends, so their messages are still those of the cache.
        if (!node_set.empty()) {
            const auto dim = static_cast<std::size_t>(model_->config().node_dim);
            FeatureRows message{model_->config().node_dim, {}};
            message.data.assign(node_set.size() * dim, 0.0f);
            std::vector<int> node_rows;
            node_rows.reserve(node_set.size());
            for (std::size_t i = 0; i < node_set.size(); ++i) {
                const NodeState& n = *node_set[i];
                node_rows.push_back(n.row);
                float* m = message.data.data() + i * dim;
                for (std::size_t k = 0; k < n.in.size(); ++k) {
                    const EdgeState& e = *n.in[k];
                    if (e.in_set != set_stamp) ++stats->layer_messages_reused[level];
                    const float* v = e.message[level].data();
                    SGF_ASSERT(e.message[level].size() == dim);
                    if (k == 0) {
                        std::copy(v, v + dim, m);
                    } else {
                        for (std::size_t d = 0; d < dim; ++d) m[d] = std::max(m[d], v[d]);
                    }
                }
            }
            const FeatureRows out = model_->LayerNodesFromTerms(l, terms, node_rows, message);
            for (std::size_t i = 0; i < node_set.size(); ++i) {
                store_node(node_set[i], out.Row(i), out.dim);
            }
        }
        return;
    }
    // Edge half for the edges whose inputs changed.
    if (!edge_set.empty()) {
        NodeSet rows;
        rows.reserve(2 * edge_set.size());
        for (EdgeState* e : edge_set) {
            rows.push_back(e->from);
            rows.push_back(e->to);
        }
        const FeatureRows nodes = gather(&rows, model_->config().node_dim, features);
        std::vector<int> from, to;
        ends(edge_set, &from, &to);
        store_edges(model_->LayerEdgesFromTerm(l, nodes, edge_terms(), from, to), nullptr);
    }
    // Node half: messages of all incoming edges (new features, now all current in the cache).
    if (!node_set.empty()) {
        NodeSet rows = node_set;
        std::vector<const EdgeState*> incoming;
        for (const NodeState* n : node_set) {
            for (const EdgeState* e : n->in) {
                incoming.push_back(e);
                rows.push_back(e->from);
            }
        }
        const FeatureRows nodes = gather(&rows, model_->config().node_dim, features);
        FeatureRows edge{model_->config().edge_dim, {}};
        for (const EdgeState* e : incoming) {
            edge.data.insert(edge.data.end(), e->level[level + 1].begin(),
                             e->level[level + 1].end());
        }
        std::vector<int> from, to;
        ends(incoming, &from, &to);
        const FeatureRows out = model_->LayerNodes(l, nodes, edge, from, to);
        for (NodeState* n : node_set) {
            store_node(n, out.Row(static_cast<std::size_t>(n->row)), out.dim);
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
