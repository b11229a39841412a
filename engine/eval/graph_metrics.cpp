#include "engine/eval/graph_metrics.h"

#include <algorithm>
#include <map>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/eval/point_grid.h"
#include "engine/graph/instances.h"
#include "engine/graph/label_completion.h"

namespace sgf::eval {
namespace {

using graph::GraphSample;

/// True when every entry of `row` is the same: no ranking at all, as the uniform class row and the
/// all-zero predicate row of a node or edge that was never predicted.
bool Flat(const float* row, int n) {
    return std::all_of(row, row + n, [&](float v) { return v == row[0]; });
}

/// Rank (0 = best) of entry `k` in `row` of length n. Ties go to the lower index, as a stable
/// sort orders them, so two equal entries never share a rank. A flat row ranks nothing: every
/// entry gets n.
int RankOf(const float* row, int n, int k) {
    if (Flat(row, n)) return n;
    int rank = 0;
    for (int j = 0; j < n; ++j) rank += row[j] > row[k] || (j < k && row[j] == row[k]);
    return rank;
}

bool IsStuff(int c) { return c == io::kWallClass || c == io::kFloorClass; }

/// PQ, SQ and RQ (percent) of one class from its panoptic sums; false when the class has no
/// instance on either side.
bool ClassPanoptic(double iou, std::int64_t tp, std::int64_t fp, std::int64_t fn, double* pq,
                   double* sq, double* rq) {
    const double denom = static_cast<double>(tp) + 0.5 * static_cast<double>(fp + fn);
    if (denom <= 0) return false;
    *pq = 100.0 * iou / denom;
    *sq = tp > 0 ? 100.0 * iou / static_cast<double>(tp) : 0.0;
    *rq = 100.0 * static_cast<double>(tp) / denom;
    return true;
}

void Panoptic(const std::vector<int>& gt_class, const std::vector<std::int64_t>& gt_inst,
              const std::vector<int>& pr_class, const std::vector<std::int64_t>& pr_inst,
              const GraphMetricParams& params, PanopticCounts* c) {
    // Surfels with ground truth only; stuff classes are one segment per class.
    using Key = std::pair<int, std::int64_t>;
    std::map<Key, std::int64_t> gt_area, pr_area;
    std::map<std::pair<Key, Key>, std::int64_t> inter;
    for (std::size_t i = 0; i < gt_class.size(); ++i) {
        if (gt_class[i] < 0) continue;
        const Key g{gt_class[i], IsStuff(gt_class[i]) ? 0 : gt_inst[i]};
        ++gt_area[g];
        if (pr_class[i] < 0) continue;
        const Key p{pr_class[i], IsStuff(pr_class[i]) ? 0 : pr_inst[i]};
        ++pr_area[p];
        if (g.first == p.first) ++inter[{g, p}];
    }
    std::map<Key, bool> gt_matched, pr_matched;
    for (const auto& [pair, n] : inter) {
        const auto& [g, p] = pair;
        const double iou =
            static_cast<double>(n) / static_cast<double>(gt_area[g] + pr_area[p] - n);
        if (iou <= params.pq_match_iou) continue;  // > 0.5 makes the matching unique
        gt_matched[g] = pr_matched[p] = true;
        const auto k = static_cast<std::size_t>(g.first);
        c->iou[k] += iou;
        ++c->tp[k];
    }
    for (const auto& [g, n] : gt_area) {
        if (!gt_matched[g]) ++c->fn[static_cast<std::size_t>(g.first)];
    }
    for (const auto& [p, n] : pr_area) {
        if (!pr_matched[p]) ++c->fp[static_cast<std::size_t>(p.first)];
    }
}

/// Semantic surfel counts of the labels `pr_class` against `gt_class` (-1: none).
void CountSurfels(const std::vector<int>& gt_class, const std::vector<int>& pr_class,
                  SurfelCounts* c) {
    for (std::size_t i = 0; i < gt_class.size(); ++i) {
        if (gt_class[i] < 0) continue;
        const auto g = static_cast<std::size_t>(gt_class[i]);
        if (pr_class[i] == gt_class[i]) {
            ++c->tp[g];
        } else {
            ++c->fn[g];
            if (pr_class[i] >= 0) ++c->fp[static_cast<std::size_t>(pr_class[i])];
        }
    }
}

/// Mean PQ, SQ and RQ over the classes present in `c`.
void MeanPanoptic(const PanopticCounts& c, double* pq, double* sq, double* rq) {
    double pq_sum = 0, sq_sum = 0, rq_sum = 0;
    int n = 0;
    for (std::size_t u = 0; u < static_cast<std::size_t>(io::kNumClasses); ++u) {
        double q = 0, s = 0, r = 0;
        if (!ClassPanoptic(c.iou[u], c.tp[u], c.fp[u], c.fn[u], &q, &s, &r)) continue;
        pq_sum += q, sq_sum += s, rq_sum += r;
        ++n;
    }
    *pq = n ? pq_sum / n : 0.0;
    *sq = n ? sq_sum / n : 0.0;
    *rq = n ? rq_sum / n : 0.0;
}

/// Per-class surfel IoU (-1 where a class has no surfel on either side) and their mean.
double SurfelIous(const SurfelCounts& c, std::array<double, io::kNumClasses>* iou) {
    double sum = 0;
    int n = 0;
    for (std::size_t u = 0; u < static_cast<std::size_t>(io::kNumClasses); ++u) {
        const std::int64_t all = c.tp[u] + c.fp[u] + c.fn[u];
        (*iou)[u] = all > 0 ? static_cast<double>(c.tp[u]) / static_cast<double>(all) : -1.0;
        if (all > 0) sum += (*iou)[u], ++n;
    }
    return n ? sum / n : 0.0;
}

}  // namespace

void PanopticCounts::Add(const PanopticCounts& o) {
    for (std::size_t k = 0; k < iou.size(); ++k) {
        iou[k] += o.iou[k], tp[k] += o.tp[k], fp[k] += o.fp[k], fn[k] += o.fn[k];
    }
}

void SurfelCounts::Add(const SurfelCounts& o) {
    for (std::size_t k = 0; k < tp.size(); ++k)
        tp[k] += o.tp[k], fp[k] += o.fp[k], fn[k] += o.fn[k];
}

void GraphMetricCounts::Add(const GraphMetricCounts& o) {
    nodes += o.nodes, node_r1 += o.node_r1, node_r3 += o.node_r3;
    predicate_pairs += o.predicate_pairs, predicate_r1 += o.predicate_r1;
    predicate_r2 += o.predicate_r2;
    triplets += o.triplets, triplet_r1 += o.triplet_r1, triplet_r3 += o.triplet_r3;
    for (int a = 0; a < io::kNumClasses; ++a) {
        const auto k = static_cast<std::size_t>(a);
        for (int b = 0; b < io::kNumClasses; ++b)
            confusion[k][static_cast<std::size_t>(b)] +=
                o.confusion[k][static_cast<std::size_t>(b)];
    }
    surfel.Add(o.surfel);
    surfel_network.Add(o.surfel_network);
    panoptic.Add(o.panoptic);
    panoptic_network.Add(o.panoptic_network);
    panoptic_nn.Add(o.panoptic_nn);
    scenes += o.scenes;
    nn_scenes += o.nn_scenes;
}

GraphMetricCounts ScoreGraph(const GraphSample& s, const gnn::Prediction& p,
                             const GraphMetricParams& params) {
    SGF_ASSERT(s.labelled() && p.nodes == s.nodes() && p.edges == s.edges());
    constexpr int K = io::kNumClasses, P = io::kNumPredicates;
    GraphMetricCounts c;
    c.scenes = 1;
    std::vector<int> top(s.nodes());
    for (std::size_t i = 0; i < s.nodes(); ++i) {
        top[i] = p.ArgmaxClass(i);
        const int gt = s.node_class[i];
        if (gt == graph::kUnknownClass) continue;
        const int rank = RankOf(p.ClassRow(i), K, gt);
        ++c.nodes;
        c.node_r1 += rank < 1;
        c.node_r3 += rank < 3;
        c.confusion[static_cast<std::size_t>(gt)][static_cast<std::size_t>(top[i])] += 1;
    }
    // Predicates and triplets over ground-truth (edge, predicate) pairs.
    std::vector<float> triplet(static_cast<std::size_t>(K * K * P));
    for (std::size_t e = 0; e < s.edges(); ++e) {
        const std::uint8_t* row = &s.edge_predicates[e * P];
        if (row[0] == graph::kEdgeIgnored) continue;
        const float* pr = p.PredicateRow(e);
        const auto from = static_cast<std::size_t>(s.edge_from[e]);
        const auto to = static_cast<std::size_t>(s.edge_to[e]);
        bool any = false;
        for (int k = 0; k < P; ++k) any = any || row[k];
        if (!any) continue;
        const float* cf = p.ClassRow(from);
        const float* ct = p.ClassRow(to);
        // A triplet with an end or the edge unpredicted is missed, whatever the others say.
        const bool unpredicted = Flat(cf, K) || Flat(ct, K) || Flat(pr, P);
        for (int a = 0; a < K && !unpredicted; ++a) {
            for (int b = 0; b < K; ++b) {
                for (int k = 0; k < P; ++k) {
                    triplet[static_cast<std::size_t>((a * K + b) * P + k)] = cf[a] * ct[b] * pr[k];
                }
            }
        }
        for (int k = 0; k < P; ++k) {
            if (!row[k]) continue;
            const int rank = RankOf(pr, P, k);
            ++c.predicate_pairs;
            c.predicate_r1 += rank < 1;
            c.predicate_r2 += rank < 2;
            const int gt = (s.node_class[from] * K + s.node_class[to]) * P + k;
            const int trank = unpredicted ? K * K * P : RankOf(triplet.data(), K * K * P, gt);
            ++c.triplets;
            c.triplet_r1 += trank < 1;
            c.triplet_r3 += trank < 3;
        }
    }
    // Surfel-level semantic and panoptic labels.
    std::vector<graph::SamePartEdge> same_part;
    for (std::size_t e = 0; e < s.edges(); ++e) {
        same_part.push_back({s.edge_from[e], s.edge_to[e], p.PredicateRow(e)[io::kSamePart]});
    }
    const std::vector<SegmentId> instance = graph::InstancesFromSamePart(
        s.node_ids, top, same_part, params.same_part_threshold, params.instance_rule);
    std::unordered_map<std::int64_t, std::size_t> node_of;
    for (std::size_t i = 0; i < s.nodes(); ++i) node_of[s.node_ids[i].value()] = i;
    const std::size_t n = s.surfel_segment.size();
    std::vector<int> gt_class(n, -1), pr_class(n, -1);
    std::vector<std::int64_t> gt_inst(n, 0), pr_inst(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t gi = s.surfel_instance[i];
        if (gi != 0 && gi < s.instance_class.size()) {
            gt_class[i] = s.instance_class[gi];
            gt_inst[i] = gi;
        }
        const auto it = node_of.find(s.surfel_segment[i]);
        // A node never predicted (a flat row) labels nothing.
        if (it != node_of.end() && !Flat(p.ClassRow(it->second), K)) {
            pr_class[i] = top[it->second];
            pr_inst[i] = instance[it->second].value();
        }
    }
    CountSurfels(gt_class, pr_class, &c.surfel_network);
    Panoptic(gt_class, gt_inst, pr_class, pr_inst, params, &c.panoptic_network);
    const bool positions = s.surfel_position.size() == 3 * n;
    std::vector<Eigen::Vector3f> position;
    if (positions) {
        position.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            position[i] = Eigen::Vector3f(s.surfel_position[3 * i], s.surfel_position[3 * i + 1],
                                          s.surfel_position[3 * i + 2]);
        }
    }
    // Label completion, as the labelled map of `sgfusion run` has it.
    if (positions && params.completion_radius_m > 0.0f) {
        std::vector<SegmentId> segment(n);
        std::map<SegmentId, graph::SegmentLabel> labelled;
        for (std::size_t i = 0; i < n; ++i) {
            segment[i] = SegmentId(s.surfel_segment[i]);
            if (pr_class[i] >= 0) labelled[segment[i]] = {pr_class[i], SegmentId(pr_inst[i])};
        }
        const auto completed =
            graph::CompleteLabels(position, segment, labelled, params.completion_radius_m);
        for (std::size_t i = 0; i < n; ++i) {
            const auto it = completed.find(segment[i]);
            if (it == completed.end()) continue;
            pr_class[i] = it->second.class_id;
            pr_inst[i] = it->second.instance.value();
        }
    }
    CountSurfels(gt_class, pr_class, &c.surfel);
    Panoptic(gt_class, gt_inst, pr_class, pr_inst, params, &c.panoptic);
    // Nearest-neighbour mapping: surfels still without a label take the class and instance of
    // the nearest labelled surfel within the radius.
    if (positions && params.pq_nn_radius_m > 0.0f) {
        std::vector<Eigen::Vector3f> labelled;
        std::vector<std::size_t> labelled_index;
        for (std::size_t i = 0; i < n; ++i) {
            if (pr_class[i] < 0) continue;
            labelled.push_back(position[i]);
            labelled_index.push_back(i);
        }
        std::vector<int> nn_class = pr_class;
        std::vector<std::int64_t> nn_inst = pr_inst;
        const PointGrid grid(labelled, params.pq_nn_radius_m);
        for (std::size_t i = 0; i < n; ++i) {
            if (pr_class[i] >= 0) continue;
            const long long j = grid.Nearest(position[i], params.pq_nn_radius_m);
            if (j < 0) continue;
            const std::size_t from = labelled_index[static_cast<std::size_t>(j)];
            nn_class[i] = pr_class[from];
            nn_inst[i] = pr_inst[from];
        }
        Panoptic(gt_class, gt_inst, nn_class, nn_inst, params, &c.panoptic_nn);
        c.nn_scenes = 1;
    }
    return c;
}

GraphMetrics Finish(const GraphMetricCounts& c) {
    GraphMetrics m;
    const auto ratio = [](std::int64_t a, std::int64_t b) {
        return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
    };
    m.object_r1 = ratio(c.node_r1, c.nodes);
    m.object_r3 = ratio(c.node_r3, c.nodes);
    m.predicate_r1 = ratio(c.predicate_r1, c.predicate_pairs);
    m.predicate_r2 = ratio(c.predicate_r2, c.predicate_pairs);
    m.relationship_r1 = ratio(c.triplet_r1, c.triplets);
    m.relationship_r3 = ratio(c.triplet_r3, c.triplets);
    m.scenes = c.scenes;
    m.nodes = c.nodes;
    m.predicate_pairs = c.predicate_pairs;
    m.triplets = c.triplets;
    double seg_sum = 0;
    int seg_n = 0;
    for (int k = 0; k < io::kNumClasses; ++k) {
        const auto u = static_cast<std::size_t>(k);
        double tp = c.confusion[u][u], fp = 0, fn = 0;
        for (int j = 0; j < io::kNumClasses; ++j) {
            if (j == k) continue;
            fn += c.confusion[u][static_cast<std::size_t>(j)];
            fp += c.confusion[static_cast<std::size_t>(j)][u];
        }
        m.class_iou[u] = tp + fp + fn > 0 ? tp / (tp + fp + fn) : -1.0;
        if (m.class_iou[u] >= 0) seg_sum += m.class_iou[u], ++seg_n;
        const PanopticCounts& q = c.panoptic;
        m.class_pq_tp[u] = q.tp[u], m.class_pq_fp[u] = q.fp[u], m.class_pq_fn[u] = q.fn[u];
        m.class_pq[u] = m.class_sq[u] = m.class_rq[u] = -1.0;
        ClassPanoptic(q.iou[u], q.tp[u], q.fp[u], q.fn[u], &m.class_pq[u], &m.class_sq[u],
                      &m.class_rq[u]);
    }
    m.segment_miou = seg_n ? seg_sum / seg_n : 0.0;
    m.miou = SurfelIous(c.surfel, &m.surfel_iou);
    std::array<double, io::kNumClasses> network_iou{};
    m.miou_network = SurfelIous(c.surfel_network, &network_iou);
    MeanPanoptic(c.panoptic, &m.pq, &m.sq, &m.rq);
    MeanPanoptic(c.panoptic_network, &m.pq_network, &m.sq_network, &m.rq_network);
    if (c.nn_scenes > 0) MeanPanoptic(c.panoptic_nn, &m.pq_nn, &m.sq_nn, &m.rq_nn);
    return m;
}

gnn::Prediction OraclePrediction(const GraphSample& s) {
    SGF_ASSERT(s.labelled());
    constexpr int K = io::kNumClasses, P = io::kNumPredicates;
    std::unordered_map<std::int64_t, std::size_t> node_of;
    for (std::size_t i = 0; i < s.nodes(); ++i) node_of[s.node_ids[i].value()] = i;
    // Surfels per (node, GT instance); the majority instance of every node.
    std::vector<std::map<std::uint32_t, std::int64_t>> votes(s.nodes());
    for (std::size_t i = 0; i < s.surfel_segment.size(); ++i) {
        const auto it = node_of.find(s.surfel_segment[i]);
        if (it != node_of.end() && s.surfel_instance[i] != 0)
            ++votes[it->second][s.surfel_instance[i]];
    }
    std::vector<std::uint32_t> majority(s.nodes(), 0);
    for (std::size_t i = 0; i < s.nodes(); ++i) {
        std::int64_t best = 0;
        for (const auto& [inst, n] : votes[i]) {
            if (n > best) best = n, majority[i] = inst;  // ascending ids: ties keep the lower
        }
    }
    gnn::Prediction p;
    p.nodes = s.nodes();
    p.edges = s.edges();
    p.class_probs.assign(s.nodes() * K, 0.0f);
    for (std::size_t i = 0; i < s.nodes(); ++i) {
        int cls = io::kWallClass;
        if (majority[i] != 0 && majority[i] < s.instance_class.size()) {
            cls = s.instance_class[majority[i]];
        }
        p.class_probs[i * K + static_cast<std::size_t>(cls)] = 1.0f;
    }
    p.predicate_probs.assign(s.edges() * P, 0.0f);
    for (std::size_t e = 0; e < s.edges(); ++e) {
        const std::uint8_t* row = &s.edge_predicates[e * P];
        float* out = &p.predicate_probs[e * P];
        if (row[0] != graph::kEdgeIgnored) {
            for (int k = 0; k < P; ++k) out[k] = row[k] ? 1.0f : 0.0f;
        }
        const std::uint32_t a = majority[static_cast<std::size_t>(s.edge_from[e])];
        const std::uint32_t b = majority[static_cast<std::size_t>(s.edge_to[e])];
        out[io::kSamePart] = (a != 0 && a == b) ? 1.0f : 0.0f;
    }
    return p;
}

std::string GraphMetricsJson(const GraphMetrics& m) {
    nlohmann::json seg = nlohmann::json::object(), surf = nlohmann::json::object();
    nlohmann::json panoptic = nlohmann::json::object();
    for (int k = 0; k < io::kNumClasses; ++k) {
        const auto u = static_cast<std::size_t>(k);
        const std::string name(io::kClassNames[u]);
        if (m.class_iou[u] >= 0) seg[name] = m.class_iou[u];
        if (m.surfel_iou[u] >= 0) surf[name] = m.surfel_iou[u];
        if (m.class_pq[u] >= 0) {
            panoptic[name] = {{"pq", m.class_pq[u]},    {"sq", m.class_sq[u]},
                              {"rq", m.class_rq[u]},    {"tp", m.class_pq_tp[u]},
                              {"fp", m.class_pq_fp[u]}, {"fn", m.class_pq_fn[u]}};
        }
    }
    const nlohmann::json j = {{"object_r1", m.object_r1},
                              {"object_r3", m.object_r3},
                              {"predicate_r1", m.predicate_r1},
                              {"predicate_r2", m.predicate_r2},
                              {"relationship_r1", m.relationship_r1},
                              {"relationship_r3", m.relationship_r3},
                              {"segment_miou", m.segment_miou},
                              {"miou", m.miou},
                              {"pq", m.pq},
                              {"sq", m.sq},
                              {"rq", m.rq},
                              {"miou_network", m.miou_network},
                              {"pq_network", m.pq_network},
                              {"sq_network", m.sq_network},
                              {"rq_network", m.rq_network},
                              {"pq_nn", m.pq_nn},
                              {"sq_nn", m.sq_nn},
                              {"rq_nn", m.rq_nn},
                              {"segment_iou", seg},
                              {"surfel_iou", surf},
                              {"panoptic_class", panoptic},
                              {"scenes", m.scenes},
                              {"nodes", m.nodes},
                              {"predicate_pairs", m.predicate_pairs},
                              {"triplets", m.triplets}};
    return j.dump();
}

}  // namespace sgf::eval
