#include "engine/graph/instances.h"

#include <numeric>

#include "engine/core/error.h"

namespace sgf::graph {

std::vector<SegmentId> InstancesFromSamePart(const std::vector<SegmentId>& node_ids,
                                             const std::vector<int>& node_class,
                                             const std::vector<SamePartEdge>& edges,
                                             float threshold) {
    SGF_ASSERT(node_ids.size() == node_class.size());
    std::vector<std::size_t> parent(node_ids.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&parent](std::size_t v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    for (const SamePartEdge& e : edges) {
        const auto a = static_cast<std::size_t>(e.from), b = static_cast<std::size_t>(e.to);
        SGF_ASSERT(a < node_ids.size() && b < node_ids.size());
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

}  // namespace sgf::graph
