#include "engine/pipeline/run_outputs.h"

#include <algorithm>
#include <bit>
#include <filesystem>
#include <system_error>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/graph/instances.h"
#include "engine/io/output_files.h"
#include "engine/io/text_parse.h"

namespace sgf::pipeline {

namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// PLY
// ---------------------------------------------------------------------------------------------

void PutU32(std::uint32_t v, std::vector<std::uint8_t>* out) {
    for (int b = 0; b < 4; ++b) out->push_back(static_cast<std::uint8_t>(v >> (8 * b)));
}
void PutF32(float v, std::vector<std::uint8_t>* out) {
    PutU32(std::bit_cast<std::uint32_t>(v), out);
}
void PutVec(const Eigen::Vector3f& v, std::vector<std::uint8_t>* out) {
    for (int k = 0; k < 3; ++k) PutF32(v[k], out);
}

std::string PlyHeader(std::size_t vertices) {
    return "ply\nformat binary_little_endian 1.0\n"
           "comment SceneGraphFusion segments: stable surfels, world frame, metres\n"
           "element vertex " +
           std::to_string(vertices) +
           "\nproperty float x\nproperty float y\nproperty float z\nproperty int label\n"
           "property float nx\nproperty float ny\nproperty float nz\n"
           "property uchar red\nproperty uchar green\nproperty uchar blue\n"
           "property float confidence\nproperty float radius\nend_header\n";
}

// ---------------------------------------------------------------------------------------------
// graph.json
// ---------------------------------------------------------------------------------------------

nlohmann::json Vec(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json SegmentJson(const graph::SegmentProperties& p, const graph::SceneGraph& graph) {
    return {{"id", p.id.value()},
            {"surfels", p.surfel_count},
            {"centroid_m", Vec(p.centroid_m)},
            {"std_m", Vec(p.std_m)},
            {"bbox_min_m", Vec(p.bbox.min_m)},
            {"bbox_max_m", Vec(p.bbox.max_m)},
            {"bbox_size_m", Vec(p.bbox.Size())},
            {"max_length_m", p.max_length_m},
            {"volume_m3", p.volume_m3},
            {"last_changed_frame", p.last_changed_frame},
            {"due", graph.scheduler().IsDue(p.id, graph.frame())}};
}

}  // namespace

std::vector<std::uint8_t> SegmentsPly(const recon::SurfelMap& map) {
    const std::string header = PlyHeader(map.StableCount());
    std::vector<std::uint8_t> out(header.begin(), header.end());
    out.reserve(header.size() + map.StableCount() * kSegmentsPlyVertexBytes);
    for (std::size_t i = 0; i < map.size(); ++i) {
        if (!map.stable(i)) continue;
        PutVec(map.positions()[i], &out);
        PutU32(static_cast<std::uint32_t>(map.raw_labels()[i]), &out);
        PutVec(map.normals()[i], &out);
        const Rgb8 c = map.colors()[i];
        out.insert(out.end(), {c.r, c.g, c.b});
        PutF32(map.confidences()[i], &out);
        PutF32(map.radii_m()[i], &out);
    }
    return out;
}

GraphPredictions MakeGraphPredictions(const graph::GraphSample& sample, const gnn::Prediction& p,
                                      const std::string& model_id, float predicate_threshold,
                                      graph::InstanceRule instance_rule) {
    GraphPredictions out;
    out.model_id = model_id;
    out.predicate_threshold = predicate_threshold;
    out.instance_rule = instance_rule;
    std::vector<int> top(sample.nodes());
    for (std::size_t i = 0; i < sample.nodes(); ++i) {
        std::array<float, io::kNumClasses> row{};
        std::copy(p.ClassRow(i), p.ClassRow(i) + io::kNumClasses, row.begin());
        out.node_probs[sample.node_ids[i]] = row;
        out.node_weight[sample.node_ids[i]] = 1.0f;
        top[i] = p.ArgmaxClass(i);
    }
    std::vector<graph::SamePartEdge> same_part;
    for (std::size_t e = 0; e < sample.edges(); ++e) {
        const auto key = std::pair{sample.node_ids[static_cast<std::size_t>(sample.edge_from[e])],
                                   sample.node_ids[static_cast<std::size_t>(sample.edge_to[e])]};
        std::array<float, io::kNumPredicates> row{};
        std::copy(p.PredicateRow(e), p.PredicateRow(e) + io::kNumPredicates, row.begin());
        out.edge_probs[key] = row;
        out.edge_weight[key] = 1.0f;
        same_part.push_back({sample.edge_from[e], sample.edge_to[e], row[io::kSamePart]});
    }
    const std::vector<SegmentId> instance = graph::InstancesFromSamePart(
        sample.node_ids, top, same_part, predicate_threshold, instance_rule);
    for (std::size_t i = 0; i < sample.nodes(); ++i) out.instance[sample.node_ids[i]] = instance[i];
    return out;
}

void CompletePredictions(const recon::SurfelMap& map,
                         const std::function<SegmentId(SegmentId)>& resolve, float radius_m,
                         GraphPredictions* p) {
    p->completion_radius_m = radius_m;
    p->completed.clear();
    if (radius_m <= 0.0f) return;
    std::map<SegmentId, graph::SegmentLabel> labelled;
    for (const auto& [id, row] : p->node_probs) {
        const auto inst = p->instance.find(id);
        labelled[id] = {static_cast<int>(std::max_element(row.begin(), row.end()) - row.begin()),
                        inst != p->instance.end() ? inst->second : id};
    }
    std::vector<Eigen::Vector3f> positions;
    std::vector<SegmentId> segments;
    positions.reserve(map.StableCount());
    segments.reserve(map.StableCount());
    // Resolved once per raw label (labels are small integers).
    std::vector<std::int64_t> resolved;
    for (std::size_t i = 0; i < map.size(); ++i) {
        if (!map.stable(i)) continue;
        positions.push_back(map.positions()[i]);
        const std::int64_t raw = map.label(i).value();
        if (raw <= 0) {
            segments.emplace_back(0);
            continue;
        }
        if (static_cast<std::size_t>(raw) >= resolved.size()) {
            resolved.resize(static_cast<std::size_t>(raw) + 1, -1);
        }
        std::int64_t& r = resolved[static_cast<std::size_t>(raw)];
        if (r < 0) r = resolve(SegmentId(raw)).value();
        segments.emplace_back(r);
    }
    p->completed = graph::CompleteLabels(positions, segments, labelled, radius_m);
}

GraphPredictions PredictGraph(const recon::SurfelMap& map, const graph::SceneGraph& graph,
                              const gnn::Model& model) {
    const graph::GraphSample sample =
        graph::BuildGraphSample(map, graph, model.config().points, /*seed=*/7);
    return MakeGraphPredictions(sample, model.Predict(sample), model.id());
}

namespace {

template <std::size_t N>
std::size_t Argmax(const std::array<float, N>& row) {
    return static_cast<std::size_t>(std::max_element(row.begin(), row.end()) - row.begin());
}

}  // namespace

std::string GraphJson(const graph::SceneGraph& graph, const PipelineParams& params,
                      const std::string& scan_id, int frames_processed, int indent,
                      const GraphPredictions* predictions, const io::GravityAlignment* world,
                      const std::vector<Pose>* trajectory) {
    nlohmann::json segments = nlohmann::json::array();
    for (const auto& [id, p] : graph.nodes()) {
        nlohmann::json seg = SegmentJson(p, graph);
        if (predictions != nullptr) {
            if (const auto it = predictions->node_probs.find(id);
                it != predictions->node_probs.end()) {
                seg["class"] = std::string(io::kClassNames[Argmax(it->second)]);
                seg["label_source"] = "network";
                seg["class_probs"] = it->second;
                seg["fusion_weight"] = predictions->node_weight.at(id);
                seg["instance"] = predictions->instance.at(id).value();
                if (const auto f = predictions->node_last_frame.find(id);
                    f != predictions->node_last_frame.end()) {
                    seg["last_predicted_frame"] = f->second;
                }
                if (const auto h = predictions->history.find(id); h != predictions->history.end()) {
                    nlohmann::json list = nlohmann::json::array();
                    for (const NodeHistoryEntry& e : h->second) {
                        list.push_back(
                            {{"frame", e.frame},
                             {"class",
                              std::string(io::kClassNames[static_cast<std::size_t>(e.class_id)])},
                             {"probability", e.probability},
                             {"fusion_weight", e.weight}});
                    }
                    seg["history"] = list;
                }
            } else if (const auto c = predictions->completed.find(id);
                       c != predictions->completed.end()) {
                seg["class"] =
                    std::string(io::kClassNames[static_cast<std::size_t>(c->second.class_id)]);
                seg["label_source"] = "completion";
                seg["instance"] = c->second.instance.value();
                seg["completed_from"] = c->second.source.value();
                seg["completed_share"] = c->second.share;
            }
        }
        segments.push_back(seg);
    }
    nlohmann::json edges = nlohmann::json::array();
    for (const auto& [a, b] : graph.Edges()) {
        if (predictions == nullptr) {
            edges.push_back(
                {{"from", a.value()}, {"to", b.value()}, {"descriptor", graph.Descriptor(a, b)}});
            continue;
        }
        for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
            nlohmann::json e = {{"from", from.value()},
                                {"to", to.value()},
                                {"descriptor", graph.Descriptor(from, to)}};
            if (const auto it = predictions->edge_probs.find({from, to});
                it != predictions->edge_probs.end()) {
                nlohmann::json names = nlohmann::json::array();
                for (int k = 0; k < io::kNumPredicates; ++k) {
                    if (it->second[static_cast<std::size_t>(k)] >=
                        predictions->predicate_threshold) {
                        names.push_back(
                            std::string(io::kPredicateNames[static_cast<std::size_t>(k)]));
                    }
                }
                e["predicate_probs"] = it->second;
                e["predicates"] = names;
                e["fusion_weight"] = predictions->edge_weight.at({from, to});
            }
            edges.push_back(e);
        }
    }
    nlohmann::json j = {
        {"scan_id", scan_id},
        {"frames", frames_processed},
        {"params", nlohmann::json::parse(PipelineParamsToJson(params, -1))},
        {"descriptor_layout",
         "c_from-c_to (3, m), s_from-s_to (3, m), log(b_from/b_to) (3), log(V_from/V_to), "
         "log(L_from/L_to)"},
        {"segments", segments},
        {"edges", edges}};
    if (world != nullptr) {
        j["world"] = {{"gravity", io::GravityModeName(world->mode)},
                      {"turned", world->turned},
                      {"world_from_input", io::RowsOf4(world->world_from_input.matrix())},
                      {"how", world->how}};
    }
    if (trajectory != nullptr) {
        nlohmann::json poses = nlohmann::json::array();
        for (const Pose& pose : *trajectory) poses.push_back(io::RowsOf4(pose.matrix()));
        j["trajectory"] = std::move(poses);
    }
    if (predictions != nullptr) {
        j["model"] = predictions->model_id;
        nlohmann::json classes = nlohmann::json::array(), preds = nlohmann::json::array();
        for (auto n : io::kClassNames) classes.push_back(std::string(n));
        for (auto n : io::kPredicateNames) preds.push_back(std::string(n));
        j["labels"] = {{"classes", classes}, {"predicates", preds}};
        j["predicate_threshold"] = predictions->predicate_threshold;
        j["instance_rule"] = graph::InstanceRuleName(predictions->instance_rule);
        j["completion_radius_m"] = predictions->completion_radius_m;
        // Instances: members grouped by instance id; class from the summed, weighted
        // distributions of the members.
        // Completed segments join their instance but do not vote on its class.
        std::map<SegmentId, std::vector<SegmentId>> members;
        for (const auto& [seg, inst] : predictions->instance) members[inst].push_back(seg);
        for (const auto& [seg, c] : predictions->completed) {
            if (graph.Node(seg) != nullptr && members.count(c.instance)) {
                members[c.instance].push_back(seg);
            }
        }
        nlohmann::json instances = nlohmann::json::array();
        for (auto& [inst, segs] : members) {
            std::sort(segs.begin(), segs.end());
            std::array<float, io::kNumClasses> sum{};
            nlohmann::json ids = nlohmann::json::array();
            for (SegmentId s : segs) {
                ids.push_back(s.value());
                if (predictions->node_probs.count(s) == 0) continue;
                const auto& row = predictions->node_probs.at(s);
                const float w = predictions->node_weight.at(s);
                for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += w * row[k];
            }
            instances.push_back({{"id", inst.value()},
                                 {"class", std::string(io::kClassNames[Argmax(sum)])},
                                 {"segments", ids}});
        }
        j["instances"] = instances;
    }
    return j.dump(indent);
}

std::string ScanIdFromPath(const std::string& path) {
    fs::path p(path);
    if (!p.has_filename()) p = p.parent_path();
    const std::string name = p.has_extension() ? p.stem().string() : p.filename().string();
    return name.empty() ? std::string("scan") : name;
}

void WriteFilesAtomic(const std::vector<std::pair<std::string, std::vector<std::uint8_t>>>& files) {
    io::WriteFilesAtomic(files);
}

void PrepareOutputDir(const std::string& dir) { io::PrepareOutputDir(dir); }

}  // namespace sgf::pipeline
