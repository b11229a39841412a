#include "engine/export/scene_files.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <map>
#include <tuple>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace sgf::exporter {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

std::string Hex(Rgb8 c) { return fmt::format("#{:02x}{:02x}{:02x}", c.r, c.g, c.b); }

double LnP(float p) { return std::log(std::max(p, kMinProbability)); }

void PutU16(std::uint16_t v, std::vector<std::uint8_t>* out) {
    out->push_back(static_cast<std::uint8_t>(v));
    out->push_back(static_cast<std::uint8_t>(v >> 8));
}
void PutU32(std::uint32_t v, std::vector<std::uint8_t>* out) {
    for (int b = 0; b < 4; ++b) out->push_back(static_cast<std::uint8_t>(v >> (8 * b)));
}
void PutI32(int v, std::vector<std::uint8_t>* out) { PutU32(static_cast<std::uint32_t>(v), out); }
void PutVec(const Eigen::Vector3f& v, std::vector<std::uint8_t>* out) {
    for (int k = 0; k < 3; ++k) PutU32(std::bit_cast<std::uint32_t>(v[k]), out);
}

}  // namespace

int Nyu40Id(const std::string& class_name) {
    static const std::map<std::string, int> kIds = {
        {"wall", 1},    {"floor", 2},      {"cabinet", 3},       {"bed", 4},
        {"chair", 5},   {"sofa", 6},       {"table", 7},         {"door", 8},
        {"window", 9},  {"bookshelf", 10}, {"picture", 11},      {"counter", 12},
        {"desk", 14},   {"curtain", 16},   {"refrigerator", 24}, {"shower curtain", 28},
        {"toilet", 33}, {"sink", 34},      {"bathtub", 36},      {"otherfurniture", 39}};
    const auto it = kIds.find(class_name);
    return it == kIds.end() ? 0 : it->second;
}

std::vector<InstanceRelationship> InstanceRelationships(const ResultScene& scene) {
    std::map<std::tuple<int, int, int>, float> best;
    for (const Relationship& r : scene.Relationships()) {
        const int a = scene.FindSegment(r.subject)->instance;
        const int b = scene.FindSegment(r.object)->instance;
        if (a == b) continue;  // inside one object (its "same part" edges)
        float& p = best[{a, b, r.predicate}];
        p = std::max(p, r.probability);
    }
    std::vector<InstanceRelationship> out;
    for (const auto& [key, p] : best) {
        out.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), p});
    }
    return out;
}

std::string ObjectsJson(const ResultScene& scene) {
    json objects = json::array();
    for (const InstanceRecord& inst : scene.instances) {
        Eigen::Vector3f lo = scene.FindSegment(inst.segments.front())->bbox_min_m;
        Eigen::Vector3f hi = scene.FindSegment(inst.segments.front())->bbox_max_m;
        int surfels = 0;
        for (int id : inst.segments) {
            const SegmentRecord& s = *scene.FindSegment(id);
            lo = lo.cwiseMin(s.bbox_min_m);
            hi = hi.cwiseMax(s.bbox_max_m);
            surfels += s.surfels;
        }
        objects.push_back({{"id", std::to_string(inst.id)},
                           {"label", inst.class_name},
                           {"class_id", inst.class_id},
                           {"nyu40", std::to_string(Nyu40Id(inst.class_name))},
                           {"ply_color", Hex(scene.ClassColor(inst.class_id))},
                           {"segments", inst.segments},
                           {"surfels", surfels},
                           {"bbox_min_m", Vec(lo)},
                           {"bbox_max_m", Vec(hi)}});
    }
    const json j = {
        {"scans", json::array({{{"scan", scene.scan_id}, {"objects", std::move(objects)}}})}};
    return j.dump(1);
}

std::string RelationshipsJson(const ResultScene& scene) {
    json objects = json::object();
    for (const InstanceRecord& inst : scene.instances) {
        objects[std::to_string(inst.id)] = inst.class_name;
    }
    json relationships = json::array();
    json probabilities = json::array();
    for (const InstanceRelationship& r : InstanceRelationships(scene)) {
        relationships.push_back(
            {r.subject, r.object, r.predicate, scene.predicate_names[r.predicate]});
        probabilities.push_back(r.probability);
    }
    const json j = {{"scans", json::array({{{"scan", scene.scan_id},
                                            {"objects", std::move(objects)},
                                            {"relationships", std::move(relationships)},
                                            {"probabilities", std::move(probabilities)}}})}};
    return j.dump(1);
}

std::string PredictionsJson(const ResultScene& scene) {
    json nodes = json::object();
    for (const SegmentRecord& s : scene.segments) {
        if (s.class_probs.empty()) continue;
        json classes = json::object();
        for (std::size_t c = 0; c < s.class_probs.size(); ++c) {
            classes[scene.class_names[c]] = LnP(s.class_probs[c]);
        }
        nodes[std::to_string(s.id)] = std::move(classes);
    }
    json edges = json::object();
    for (const EdgeRecord& e : scene.edges) {
        if (e.predicate_probs.empty()) continue;
        json predicates = json::object();
        for (std::size_t p = 0; p < e.predicate_probs.size(); ++p) {
            predicates[scene.predicate_names[p]] = LnP(e.predicate_probs[p]);
        }
        edges[fmt::format("{}_{}", e.from, e.to)] = std::move(predicates);
    }
    json j = json::object();
    j[scene.scan_id] = {{"nodes", std::move(nodes)}, {"edges", std::move(edges)}};
    return j.dump(1);
}

std::vector<std::uint8_t> SemanticPly(const ResultScene& scene) {
    const Surfels& s = scene.surfels;
    const std::string header =
        "ply\nformat binary_little_endian 1.0\n"
        "comment SceneGraphFusion semantic cloud: stable surfels, world frame, metres\n"
        "comment colour = class colour; label = NYU40 id (0 unknown); class_id: index in the "
        "label set (-1 unknown); instance: instance id (-1 none); segment: segment id (0 none)\n"
        "element vertex " +
        std::to_string(s.size()) +
        "\nproperty float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "property ushort label\nproperty int class_id\nproperty int instance\n"
        "property int segment\nend_header\n";
    std::vector<std::uint8_t> out(header.begin(), header.end());
    out.reserve(header.size() + s.size() * kSemanticPlyVertexBytes);
    std::map<int, const SegmentRecord*> by_id;
    for (const SegmentRecord& seg : scene.segments) by_id[seg.id] = &seg;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const auto it = by_id.find(s.labels[i]);
        const SegmentRecord* seg = it == by_id.end() ? nullptr : it->second;
        const int class_id = seg ? seg->class_id : -1;
        const Rgb8 c = scene.ClassColor(class_id);
        PutVec(s.positions_m[i], &out);
        PutVec(s.normals[i], &out);
        out.insert(out.end(), {c.r, c.g, c.b});
        PutU16(static_cast<std::uint16_t>(Nyu40Id(scene.ClassName(class_id))), &out);
        PutI32(class_id, &out);
        PutI32(seg ? seg->instance : -1, &out);
        PutI32(seg ? seg->id : 0, &out);
    }
    return out;
}

}  // namespace sgf::exporter
