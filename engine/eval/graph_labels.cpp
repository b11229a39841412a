#include "engine/eval/graph_labels.h"

#include <fstream>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/eval/point_grid.h"
#include "engine/io/label_set.h"

namespace sgf::eval {

std::vector<GtRelationship> LoadGtRelationships(const std::string& scene_dir) {
    const std::string path = scene_dir + "/gt/relationships.json";
    std::ifstream in(path);
    if (!in) throw InputError(path, std::nullopt, "cannot open");
    std::vector<GtRelationship> out;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        for (const auto& scan : j.at("scans")) {
            for (const auto& r : scan.at("relationships")) {
                GtRelationship rel;
                rel.subject = r.at(0).get<std::uint32_t>();
                rel.object = r.at(1).get<std::uint32_t>();
                rel.predicate = r.at(2).get<int>();
                if (rel.predicate < 0 || rel.predicate >= io::kNumPredicates) {
                    throw InputError(
                        path, std::nullopt,
                        "predicate id " + std::to_string(rel.predicate) + " out of range");
                }
                out.push_back(rel);
            }
        }
    } catch (const nlohmann::json::exception& e) {
        throw InputError(path, std::nullopt, std::string("malformed: ") + e.what());
    }
    return out;
}

std::vector<std::uint32_t> AssignInstances(const GtSurface& gt,
                                           const std::vector<Eigen::Vector3f>& positions,
                                           float max_distance_m) {
    const PointGrid grid(gt.points, max_distance_m);
    std::vector<std::uint32_t> out(positions.size(), 0);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const long long k = grid.Nearest(positions[i], max_distance_m);
        if (k >= 0) out[i] = gt.instance[static_cast<std::size_t>(k)];
    }
    return out;
}

std::map<SegmentId, std::uint32_t> MatchSegments(const std::vector<std::int64_t>& segment,
                                                 const std::vector<std::uint32_t>& instance,
                                                 const MatchParams& params) {
    SGF_ASSERT(segment.size() == instance.size());
    std::map<std::int64_t, std::map<std::uint32_t, std::size_t>> histogram;
    std::map<std::int64_t, std::size_t> size;
    for (std::size_t i = 0; i < segment.size(); ++i) {
        if (segment[i] <= 0) continue;
        ++size[segment[i]];
        if (instance[i] != 0) ++histogram[segment[i]][instance[i]];
    }
    std::map<SegmentId, std::uint32_t> out;
    for (const auto& [seg, total] : size) {
        std::uint32_t best = 0;
        std::size_t first = 0, second = 0;
        for (const auto& [inst, n] : histogram[seg]) {
            if (n > first) {
                second = first, first = n, best = inst;
            } else if (n > second) {
                second = n;
            }
        }
        const bool matched =
            first >= params.min_share * total && second <= params.max_other_share * total;
        out[SegmentId(seg)] = matched ? best : 0u;
    }
    return out;
}

void LabelGraphSample(const std::map<SegmentId, std::uint32_t>& matches,
                      const std::vector<int>& instance_class,
                      const std::vector<GtRelationship>& relationships,
                      graph::GraphSample* sample) {
    const std::size_t n = sample->nodes(), e = sample->edges();
    sample->node_class.assign(n, graph::kUnknownClass);
    sample->node_instance.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const auto it = matches.find(sample->node_ids[i]);
        if (it == matches.end() || it->second == 0) continue;
        const std::uint32_t inst = it->second;
        if (inst >= instance_class.size()) continue;
        sample->node_instance[i] = inst;
        sample->node_class[i] = instance_class[inst];
    }
    std::set<std::tuple<std::uint32_t, std::uint32_t, int>> rel;
    for (const GtRelationship& r : relationships) rel.insert({r.subject, r.object, r.predicate});
    sample->edge_predicates.assign(e * io::kNumPredicates, 0);
    for (std::size_t k = 0; k < e; ++k) {
        std::uint8_t* out = &sample->edge_predicates[k * io::kNumPredicates];
        const std::uint32_t a =
            sample->node_instance[static_cast<std::size_t>(sample->edge_from[k])];
        const std::uint32_t b = sample->node_instance[static_cast<std::size_t>(sample->edge_to[k])];
        if (a == 0 || b == 0) {
            out[0] = graph::kEdgeIgnored;
            continue;
        }
        if (a == b) {
            out[io::kSamePart] = 1;
            continue;
        }
        for (int p = 0; p < io::kNumPredicates; ++p) {
            if (rel.count({a, b, p})) out[p] = 1;
        }
    }
}

}  // namespace sgf::eval
