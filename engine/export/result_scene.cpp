#include "engine/export/result_scene.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/io/image_io.h"
#include "engine/io/label_set.h"
#include "engine/io/ply.h"

namespace sgf::exporter {
namespace {

using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Checked access to graph.json: every failure names the file and the JSON path.
// ---------------------------------------------------------------------------------------------

class Reader {
public:
    explicit Reader(std::string name) : name_(std::move(name)) {}

    [[noreturn]] void Fail(const std::string& where, const std::string& reason) const {
        throw InputError(name_, std::nullopt, where + ": " + reason);
    }
    const json& Get(const json& object, const std::string& key, const std::string& where) const {
        const auto it = object.find(key);
        if (it == object.end()) Fail(where, "missing '" + key + "'");
        return *it;
    }
    /// nullptr when absent or null.
    const json* Optional(const json& object, const std::string& key) const {
        const auto it = object.find(key);
        return it == object.end() || it->is_null() ? nullptr : &*it;
    }
    int Int(const json& v, const std::string& where) const {
        if (!v.is_number_integer()) Fail(where, "expected an integer");
        const long long x = v.get<long long>();
        if (x < INT32_MIN || x > INT32_MAX) Fail(where, "integer out of range");
        return static_cast<int>(x);
    }
    float Number(const json& v, const std::string& where) const {
        return static_cast<float>(Double(v, where));
    }
    double Double(const json& v, const std::string& where) const {
        if (!v.is_number()) Fail(where, "expected a number");
        return v.get<double>();
    }
    std::string String(const json& v, const std::string& where) const {
        if (!v.is_string()) Fail(where, "expected a string");
        return v.get<std::string>();
    }
    const json& Array(const json& v, const std::string& where) const {
        if (!v.is_array()) Fail(where, "expected an array");
        return v;
    }
    Eigen::Vector3f Vec3(const json& v, const std::string& where) const {
        if (!v.is_array() || v.size() != 3) Fail(where, "expected 3 numbers");
        return {Number(v[0], where), Number(v[1], where), Number(v[2], where)};
    }
    std::vector<float> Probabilities(const json& v, std::size_t n, const std::string& where) const {
        if (!v.is_array() || v.size() != n)
            Fail(where, "expected " + std::to_string(n) + " numbers");
        std::vector<float> out;
        for (const json& p : v) {
            const float x = Number(p, where);
            if (!(x >= 0.0f && x <= 1.0f)) Fail(where, "probability outside [0, 1]");
            out.push_back(x);
        }
        return out;
    }
    std::vector<std::string> Names(const json& v, const std::string& where) const {
        std::vector<std::string> out;
        for (const json& n : Array(v, where)) out.push_back(String(n, where));
        if (out.empty()) Fail(where, "empty label list");
        return out;
    }

private:
    std::string name_;
};

int IndexOf(const std::vector<std::string>& names, const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::string At(const std::string& array, std::size_t k) {
    return array + "[" + std::to_string(k) + "]";
}

SegmentRecord ParseSegment(const Reader& r, const json& s, const std::string& where,
                           const ResultScene& scene) {
    SegmentRecord seg;
    seg.id = r.Int(r.Get(s, "id", where), where + ".id");
    if (seg.id <= 0) r.Fail(where + ".id", "segment ids start at 1");
    seg.surfels = r.Int(r.Get(s, "surfels", where), where + ".surfels");
    seg.centroid_m = r.Vec3(r.Get(s, "centroid_m", where), where + ".centroid_m");
    seg.bbox_min_m = r.Vec3(r.Get(s, "bbox_min_m", where), where + ".bbox_min_m");
    seg.bbox_max_m = r.Vec3(r.Get(s, "bbox_max_m", where), where + ".bbox_max_m");
    if (const json* d = r.Optional(s, "std_m")) seg.std_m = r.Vec3(*d, where + ".std_m");
    if (const json* c = r.Optional(s, "class")) {
        seg.class_name = r.String(*c, where + ".class");
        seg.class_id = IndexOf(scene.class_names, seg.class_name);
        if (seg.class_id < 0 && seg.class_name != kUnknownClass) {
            r.Fail(where + ".class", "'" + seg.class_name + "' is not in labels.classes");
        }
    }
    if (const json* p = r.Optional(s, "class_probs")) {
        seg.class_probs = r.Probabilities(*p, scene.class_names.size(), where + ".class_probs");
        if (seg.class_id < 0) {  // no class given: the most probable one
            seg.class_id =
                static_cast<int>(std::max_element(seg.class_probs.begin(), seg.class_probs.end()) -
                                 seg.class_probs.begin());
            seg.class_name = scene.class_names[seg.class_id];
        }
    }
    if (const json* w = r.Optional(s, "fusion_weight")) {
        seg.fusion_weight = r.Number(*w, where + ".fusion_weight");
    }
    seg.instance = seg.id;
    if (const json* i = r.Optional(s, "instance")) seg.instance = r.Int(*i, where + ".instance");
    if (const json* l = r.Optional(s, "label_source")) {
        seg.label_source = r.String(*l, where + ".label_source");
        if (seg.label_source != "network" && seg.label_source != "completion") {
            r.Fail(where + ".label_source",
                   "'" + seg.label_source + "' is neither 'network' nor 'completion'");
        }
    }
    if (const json* f = r.Optional(s, "completed_from")) {
        seg.completed_from = r.Int(*f, where + ".completed_from");
    }
    if (const json* f = r.Optional(s, "completed_share")) {
        seg.completed_share = r.Number(*f, where + ".completed_share");
    }
    return seg;
}

EdgeRecord ParseEdge(const Reader& r, const json& e, const std::string& where,
                     const ResultScene& scene) {
    EdgeRecord edge;
    edge.from = r.Int(r.Get(e, "from", where), where + ".from");
    edge.to = r.Int(r.Get(e, "to", where), where + ".to");
    if (!scene.FindSegment(edge.from) || !scene.FindSegment(edge.to)) {
        r.Fail(where, "edge " + std::to_string(edge.from) + "-" + std::to_string(edge.to) +
                          " names a segment that is not in 'segments'");
    }
    if (edge.from == edge.to) r.Fail(where, "edge from a segment to itself");
    if (const json* p = r.Optional(e, "predicate_probs")) {
        edge.predicate_probs =
            r.Probabilities(*p, scene.predicate_names.size(), where + ".predicate_probs");
    }
    if (const json* names = r.Optional(e, "predicates")) {
        for (const json& n : r.Array(*names, where + ".predicates")) {
            const std::string name = r.String(n, where + ".predicates");
            const int id = IndexOf(scene.predicate_names, name);
            if (id < 0) r.Fail(where + ".predicates", "'" + name + "' is not in labels.predicates");
            edge.predicates.push_back(id);
        }
    } else {
        for (std::size_t k = 0; k < edge.predicate_probs.size(); ++k) {
            if (edge.predicate_probs[k] >= scene.predicate_threshold) {
                edge.predicates.push_back(static_cast<int>(k));
            }
        }
    }
    std::sort(edge.predicates.begin(), edge.predicates.end());
    edge.predicates.erase(std::unique(edge.predicates.begin(), edge.predicates.end()),
                          edge.predicates.end());
    if (const json* w = r.Optional(e, "fusion_weight")) {
        edge.fusion_weight = r.Number(*w, where + ".fusion_weight");
    }
    return edge;
}

// The class of a group of segments: the one covering the most surfels.
int MajorityClass(const ResultScene& scene, const std::vector<int>& members) {
    std::map<int, long long> surfels_by_class;
    for (int id : members) {
        const SegmentRecord* s = scene.FindSegment(id);
        surfels_by_class[s->class_id] += std::max(1, s->surfels);
    }
    return std::max_element(surfels_by_class.begin(), surfels_by_class.end(),
                            [](const auto& a, const auto& b) { return a.second < b.second; })
        ->first;
}

// graph.json's `instances` list: each segment at most once. Fills `instance_of` (segment ->
// instance).
std::map<int, InstanceRecord> ParseInstanceList(const Reader& r, const json& list,
                                                const ResultScene& scene,
                                                std::map<int, int>* instance_of) {
    std::map<int, InstanceRecord> instances;
    r.Array(list, "instances");
    for (std::size_t k = 0; k < list.size(); ++k) {
        const json& i = list[k];
        const std::string where = At("instances", k);
        InstanceRecord inst;
        inst.id = r.Int(r.Get(i, "id", where), where + ".id");
        if (instances.count(inst.id)) r.Fail(where + ".id", "instance id listed twice");
        const std::string cls = r.String(r.Get(i, "class", where), where + ".class");
        inst.class_id = IndexOf(scene.class_names, cls);
        if (inst.class_id < 0 && cls != kUnknownClass) {
            r.Fail(where + ".class", "'" + cls + "' is not in labels.classes");
        }
        inst.class_name = cls;
        for (const json& s : r.Array(r.Get(i, "segments", where), where + ".segments")) {
            const int id = r.Int(s, where + ".segments");
            if (!scene.FindSegment(id)) {
                r.Fail(where + ".segments", "segment " + std::to_string(id) + " unknown");
            }
            if (instance_of->count(id)) {
                r.Fail(where + ".segments", "segment " + std::to_string(id) +
                                                " is also in instance " +
                                                std::to_string(instance_of->at(id)));
            }
            (*instance_of)[id] = inst.id;
            inst.segments.push_back(id);
        }
        if (inst.segments.empty()) r.Fail(where + ".segments", "instance without segments");
        instances[inst.id] = std::move(inst);
    }
    return instances;
}

// Instances: graph.json's `instances` where given (authoritative; each segment at most once and
// consistent with its own `instance` field), the rest grouped by their `instance` field (which
// defaults to the segment's own id: one instance per segment).
void BuildInstances(const Reader& r, const json& graph, ResultScene* scene) {
    std::map<int, int> instance_of;  // segment -> instance
    std::map<int, InstanceRecord> instances;
    if (const json* list = r.Optional(graph, "instances")) {
        instances = ParseInstanceList(r, *list, *scene, &instance_of);
    }
    std::map<int, std::vector<int>> grouped;  // instance field -> segments not listed
    for (const SegmentRecord& s : scene->segments) {
        const auto listed = instance_of.find(s.id);
        if (listed != instance_of.end()) {
            if (s.instance != s.id && s.instance != listed->second) {
                r.Fail("segments", "segment " + std::to_string(s.id) + " says instance " +
                                       std::to_string(s.instance) + " but instance " +
                                       std::to_string(listed->second) + " lists it");
            }
            continue;
        }
        if (instances.count(s.instance)) {
            r.Fail("segments", "segment " + std::to_string(s.id) + " says instance " +
                                   std::to_string(s.instance) + " but that instance omits it");
        }
        grouped[s.instance].push_back(s.id);
    }
    for (auto& [id, members] : grouped) {
        InstanceRecord inst;
        inst.id = id;
        inst.segments = std::move(members);
        inst.class_id = MajorityClass(*scene, inst.segments);
        inst.class_name = scene->ClassName(inst.class_id);
        instances[id] = std::move(inst);
    }
    for (auto& [id, inst] : instances) {
        std::sort(inst.segments.begin(), inst.segments.end());
        for (int s : inst.segments) {
            auto it = std::find_if(scene->segments.begin(), scene->segments.end(),
                                   [s](const SegmentRecord& x) { return x.id == s; });
            it->instance = id;
        }
        scene->instances.push_back(std::move(inst));
    }
}

std::vector<Eigen::Matrix4d> ParseTrajectory(const Reader& r, const json& list) {
    std::vector<Eigen::Matrix4d> out;
    r.Array(list, "trajectory");
    for (std::size_t k = 0; k < list.size(); ++k) {
        const std::string where = At("trajectory", k);
        const json& m = list[k];
        if (!m.is_array() || m.size() != 4) r.Fail(where, "expected a 4x4 matrix (4 rows)");
        Eigen::Matrix4d pose;
        for (int row = 0; row < 4; ++row) {
            if (!m[row].is_array() || m[row].size() != 4) r.Fail(where, "expected rows of 4");
            for (int col = 0; col < 4; ++col) pose(row, col) = r.Double(m[row][col], where);
        }
        if (!pose.allFinite()) r.Fail(where, "pose has non-finite values");
        out.push_back(pose);
    }
    return out;
}

Surfels ReadSurfels(const io::PlyFile& ply, const std::string& ply_name) {
    for (const char* p :
         {"x", "y", "z", "label", "nx", "ny", "nz", "red", "green", "blue", "radius"}) {
        if (!ply.Has("vertex", p)) {
            throw InputError(ply_name, std::nullopt, std::string("no vertex property '") + p + "'");
        }
    }
    const auto col = [&ply](const char* p) { return ply.Column("vertex", p); };
    const std::vector<double> x = col("x"), y = col("y"), z = col("z"), nx = col("nx"),
                              ny = col("ny"), nz = col("nz"), red = col("red"),
                              green = col("green"), blue = col("blue"), label = col("label"),
                              radius = col("radius");
    Surfels s;
    const std::size_t n = x.size();
    s.positions_m.reserve(n);
    s.normals.reserve(n);
    s.colors.reserve(n);
    s.labels.reserve(n);
    s.radii_m.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        s.positions_m.emplace_back(x[i], y[i], z[i]);
        s.normals.emplace_back(nx[i], ny[i], nz[i]);
        s.colors.push_back({static_cast<std::uint8_t>(red[i]), static_cast<std::uint8_t>(green[i]),
                            static_cast<std::uint8_t>(blue[i])});
        s.labels.push_back(static_cast<int>(label[i]));
        s.radii_m.push_back(static_cast<float>(radius[i]));
        if (!s.positions_m.back().allFinite() || !s.normals.back().allFinite() ||
            !std::isfinite(s.radii_m.back())) {
            throw InputError(ply_name, std::nullopt,
                             "vertex " + std::to_string(i) + " has non-finite values");
        }
    }
    return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// ResultScene
// ---------------------------------------------------------------------------------------------

bool ResultScene::HasPredictions() const {
    return std::any_of(segments.begin(), segments.end(),
                       [](const SegmentRecord& s) { return !s.class_probs.empty(); }) ||
           std::any_of(edges.begin(), edges.end(),
                       [](const EdgeRecord& e) { return !e.predicate_probs.empty(); });
}

const SegmentRecord* ResultScene::FindSegment(int id) const {
    const auto it = std::lower_bound(segments.begin(), segments.end(), id,
                                     [](const SegmentRecord& s, int v) { return s.id < v; });
    return it != segments.end() && it->id == id ? &*it : nullptr;
}

const InstanceRecord* ResultScene::FindInstance(int id) const {
    const auto it = std::lower_bound(instances.begin(), instances.end(), id,
                                     [](const InstanceRecord& s, int v) { return s.id < v; });
    return it != instances.end() && it->id == id ? &*it : nullptr;
}

Rgb8 ResultScene::ClassColor(int class_id) const {
    if (class_id < 0 || class_id >= static_cast<int>(class_names.size())) return kUnknownColor;
    if (const auto id = io::ClassIdFromName(class_names[class_id])) return io::ClassColor(*id);
    // A name outside the built-in set: a stable mid-bright colour from an FNV-1a hash.
    std::uint32_t h = 2166136261u;
    for (char c : class_names[class_id]) h = (h ^ static_cast<std::uint8_t>(c)) * 16777619u;
    return {static_cast<std::uint8_t>(64 + (h & 0x7F)),
            static_cast<std::uint8_t>(64 + ((h >> 8) & 0x7F)),
            static_cast<std::uint8_t>(64 + ((h >> 16) & 0x7F))};
}

std::string ResultScene::ClassName(int class_id) const {
    if (class_id < 0 || class_id >= static_cast<int>(class_names.size())) {
        return std::string(kUnknownClass);
    }
    return class_names[class_id];
}

std::vector<Relationship> ResultScene::Relationships() const {
    std::vector<Relationship> out;
    for (const EdgeRecord& e : edges) {
        for (int p : e.predicates) {
            const float prob = p < static_cast<int>(e.predicate_probs.size())
                                   ? e.predicate_probs[p]
                                   : 1.0f;  // named without probabilities: certain
            out.push_back({e.from, e.to, p, prob, &e});
        }
    }
    return out;
}

ResultScene::SurfelGroups ResultScene::GroupSurfels() const {
    SurfelGroups groups;
    groups.by_segment.resize(segments.size());
    std::map<int, std::size_t> index;
    for (std::size_t k = 0; k < segments.size(); ++k) index[segments[k].id] = k;
    for (std::size_t i = 0; i < surfels.size(); ++i) {
        const auto it = index.find(surfels.labels[i]);
        if (it == index.end()) {
            groups.unassigned.push_back(static_cast<std::uint32_t>(i));
        } else {
            groups.by_segment[it->second].push_back(static_cast<std::uint32_t>(i));
        }
    }
    return groups;
}

// ---------------------------------------------------------------------------------------------
// Reading
// ---------------------------------------------------------------------------------------------

ResultScene ParseResult(const std::string& graph_json, const std::string& graph_name,
                        const io::PlyFile& ply, const std::string& ply_name) {
    const Reader r(graph_name);
    json graph;
    try {
        graph = json::parse(graph_json);
    } catch (const json::exception& e) {  // syntax, and numbers out of range (1e400)
        throw InputError(graph_name, std::nullopt, std::string("malformed JSON: ") + e.what());
    }
    if (!graph.is_object()) r.Fail("/", "expected a JSON object");

    ResultScene scene;
    scene.scan_id = r.String(r.Get(graph, "scan_id", "/"), "scan_id");
    scene.frames = r.Int(r.Get(graph, "frames", "/"), "frames");
    scene.source = scene.scan_id;
    if (const json* s = r.Optional(graph, "source")) scene.source = r.String(*s, "source");
    if (const json* m = r.Optional(graph, "model")) scene.model = r.String(*m, "model");
    if (const json* t = r.Optional(graph, "predicate_threshold")) {
        scene.predicate_threshold = r.Number(*t, "predicate_threshold");
    }
    for (std::string_view n : io::kClassNames) scene.class_names.emplace_back(n);
    for (std::string_view n : io::kPredicateNames) scene.predicate_names.emplace_back(n);
    if (const json* labels = r.Optional(graph, "labels")) {
        scene.class_names = r.Names(r.Get(*labels, "classes", "labels"), "labels.classes");
        scene.predicate_names =
            r.Names(r.Get(*labels, "predicates", "labels"), "labels.predicates");
    }

    const json& segments = r.Array(r.Get(graph, "segments", "/"), "segments");
    for (std::size_t k = 0; k < segments.size(); ++k) {
        scene.segments.push_back(ParseSegment(r, segments[k], At("segments", k), scene));
    }
    std::sort(scene.segments.begin(), scene.segments.end(),
              [](const SegmentRecord& a, const SegmentRecord& b) { return a.id < b.id; });
    for (std::size_t k = 1; k < scene.segments.size(); ++k) {
        if (scene.segments[k].id == scene.segments[k - 1].id) {
            r.Fail("segments", "segment id " + std::to_string(scene.segments[k].id) + " twice");
        }
    }
    const json& edges = r.Array(r.Get(graph, "edges", "/"), "edges");
    for (std::size_t k = 0; k < edges.size(); ++k) {
        scene.edges.push_back(ParseEdge(r, edges[k], At("edges", k), scene));
    }
    BuildInstances(r, graph, &scene);
    if (const json* t = r.Optional(graph, "trajectory")) scene.trajectory = ParseTrajectory(r, *t);

    scene.surfels = ReadSurfels(ply, ply_name);
    return scene;
}

ResultScene ReadResultDir(const std::string& dir) {
    const std::string graph_path = (std::filesystem::path(dir) / "graph.json").string();
    const std::string ply_path = (std::filesystem::path(dir) / "segments.ply").string();
    const std::string text = io::ReadTextFile(graph_path);
    return ParseResult(text, graph_path, io::PlyFile::Read(ply_path), ply_path);
}

}  // namespace sgf::exporter
