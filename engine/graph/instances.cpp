#include "engine/graph/instances.h"

#include <cstdint>
#include <map>
#include <numeric>
#include <queue>
#include <tuple>

#include "engine/core/error.h"

namespace sgf::graph {
namespace {

std::vector<SegmentId> Components(const std::vector<SegmentId>& node_ids,
                                  const std::vector<int>& node_class,
                                  const std::vector<SamePartEdge>& edges, float threshold) {
    std::vector<std::size_t> parent(node_ids.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&parent](std::size_t v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    for (const SamePartEdge& e : edges) {
        const auto a = static_cast<std::size_t>(e.from), b = static_cast<std::size_t>(e.to);
        if (e.probability < threshold || node_class[a] != node_class[b]) continue;
        const std::size_t ra = find(a), rb = find(b);
        if (ra == rb) continue;
        // Keep the root with the smaller segment id, so the root names the instance.
        if (node_ids[rb] < node_ids[ra]) {
            parent[ra] = rb;
        } else {
            parent[rb] = ra;
        }
    }
    std::vector<SegmentId> out(node_ids.size());
    for (std::size_t v = 0; v < node_ids.size(); ++v) out[v] = node_ids[find(v)];
    return out;
}

/// The edges between two groups: their summed probability and how many there are.
struct Link {
    double sum = 0.0;
    int count = 0;
    double Mean() const { return sum / count; }
};

/// A candidate join. Stale once either group has changed since it was queued.
struct Candidate {
    double mean = 0.0;
    int a = 0, b = 0;  ///< groups, a < b
    std::uint32_t stamp_a = 0, stamp_b = 0;
};

/// The best candidate first: highest mean, then the lowest group indices (a deterministic order).
struct Worse {
    bool operator()(const Candidate& x, const Candidate& y) const {
        if (x.mean != y.mean) return x.mean < y.mean;
        return std::tie(x.a, x.b) > std::tie(y.a, y.b);
    }
};

std::vector<SegmentId> AverageLinkage(const std::vector<SegmentId>& node_ids,
                                      const std::vector<int>& node_class,
                                      const std::vector<SamePartEdge>& edges, float threshold) {
    const std::size_t n = node_ids.size();
    // Group g starts as node g; links[g] holds its edges to every neighbouring group.
    std::vector<std::map<int, Link>> links(n);
    for (const SamePartEdge& e : edges) {
        const auto a = static_cast<std::size_t>(e.from), b = static_cast<std::size_t>(e.to);
        if (a == b || node_class[a] != node_class[b]) continue;
        for (const auto& [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
            Link& l = links[x][static_cast<int>(y)];
            l.sum += e.probability;
            ++l.count;
        }
    }
    std::vector<SegmentId> name(node_ids);
    std::vector<std::uint32_t> stamp(n, 0);
    std::vector<std::vector<int>> members(n);
    for (std::size_t v = 0; v < n; ++v) members[v] = {static_cast<int>(v)};

    std::priority_queue<Candidate, std::vector<Candidate>, Worse> queue;
    const auto offer = [&](int a, int b, const Link& l) {
        if (l.Mean() < threshold) return;
        if (a > b) std::swap(a, b);
        queue.push({l.Mean(), a, b, stamp[static_cast<std::size_t>(a)],
                    stamp[static_cast<std::size_t>(b)]});
    };
    for (std::size_t a = 0; a < n; ++a) {
        for (const auto& [b, l] : links[a]) {
            if (static_cast<std::size_t>(b) > a) offer(static_cast<int>(a), b, l);
        }
    }
    while (!queue.empty()) {
        const Candidate c = queue.top();
        queue.pop();
        const auto ua = static_cast<std::size_t>(c.a), ub = static_cast<std::size_t>(c.b);
        if (stamp[ua] != c.stamp_a || stamp[ub] != c.stamp_b) continue;
        // Join b into a: a's edges to each group become the union of both groups' edges.
        links[ua].erase(c.b);
        for (const auto& [other, l] : links[ub]) {
            if (other == c.a) continue;
            Link& into = links[ua][other];
            into.sum += l.sum;
            into.count += l.count;
            auto& back = links[static_cast<std::size_t>(other)];
            back.erase(c.b);
            back[c.a] = into;
        }
        links[ub].clear();
        members[ua].insert(members[ua].end(), members[ub].begin(), members[ub].end());
        members[ub].clear();
        name[ua] = std::min(name[ua], name[ub]);
        ++stamp[ua];
        ++stamp[ub];  // b is gone: every candidate naming it is stale
        for (const auto& [other, l] : links[ua]) offer(c.a, other, l);
    }
    std::vector<SegmentId> out(n);
    for (std::size_t g = 0; g < n; ++g) {
        for (int v : members[g]) out[static_cast<std::size_t>(v)] = name[g];
    }
    return out;
}

}  // namespace

const char* InstanceRuleName(InstanceRule rule) {
    return rule == InstanceRule::kComponents ? "components" : "average";
}

bool ParseInstanceRule(const std::string& name, InstanceRule* rule) {
    if (name == "average") {
        *rule = InstanceRule::kAverageLinkage;
    } else if (name == "components") {
        *rule = InstanceRule::kComponents;
    } else {
        return false;
    }
    return true;
}

std::vector<SegmentId> InstancesFromSamePart(const std::vector<SegmentId>& node_ids,
                                             const std::vector<int>& node_class,
                                             const std::vector<SamePartEdge>& edges,
                                             float threshold, InstanceRule rule) {
    SGF_ASSERT(node_ids.size() == node_class.size());
    for (const SamePartEdge& e : edges) {
        SGF_ASSERT(e.from >= 0 && e.to >= 0 && static_cast<std::size_t>(e.from) < node_ids.size() &&
                   static_cast<std::size_t>(e.to) < node_ids.size());
    }
    return rule == InstanceRule::kComponents
               ? Components(node_ids, node_class, edges, threshold)
               : AverageLinkage(node_ids, node_class, edges, threshold);
}

}  // namespace sgf::graph
