#include "engine/export/gltf_writer.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"

namespace sgf::exporter {
namespace {

using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// extras: built as nlohmann::json, converted to tinygltf::Value
// ---------------------------------------------------------------------------------------------

// Every number in extras started as a float (graph.json is read as float32): writing the
// shortest decimal of that float keeps extras readable (0.25, not 0.25000000372529).
double ShortestDouble(double v) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), static_cast<float>(v));
    SGF_ASSERT(ec == std::errc());
    *end = '\0';
    return std::strtod(buf, nullptr);
}

// tinygltf 2.7 writes an empty array or object as null and drops null members; so extras
// leave out members that would be empty or null (documented: such keys are optional).
bool IsEmpty(const json& j) {
    return j.is_null() || ((j.is_array() || j.is_object()) && j.empty());
}

tinygltf::Value ToValue(const json& j) {
    switch (j.type()) {
        case json::value_t::boolean:
            return tinygltf::Value(j.get<bool>());
        case json::value_t::number_integer:
        case json::value_t::number_unsigned:
            return tinygltf::Value(j.get<int>());
        case json::value_t::number_float:
            return tinygltf::Value(ShortestDouble(j.get<double>()));
        case json::value_t::string:
            return tinygltf::Value(j.get<std::string>());
        case json::value_t::array: {
            tinygltf::Value::Array a;
            for (const json& e : j) {
                SGF_ASSERT_MSG(!IsEmpty(e), "extras arrays hold no empty or null elements");
                a.push_back(ToValue(e));
            }
            return tinygltf::Value(std::move(a));
        }
        case json::value_t::object: {
            tinygltf::Value::Object o;
            for (const auto& [key, e] : j.items()) {
                if (!IsEmpty(e)) o[key] = ToValue(e);
            }
            return tinygltf::Value(std::move(o));
        }
        default:
            return tinygltf::Value();
    }
}

json Vec(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

json Probs(const std::vector<float>& p) { return json(p); }

// ---------------------------------------------------------------------------------------------
// Geometry
// ---------------------------------------------------------------------------------------------

float SrgbToLinear(std::uint8_t c) {
    const float s = static_cast<float>(c) / 255.0f;
    return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

Eigen::Vector3f Linear(Rgb8 c) { return {SrgbToLinear(c.r), SrgbToLinear(c.g), SrgbToLinear(c.b)}; }

// The validator requires unit normals; zero or broken normals point up.
Eigen::Vector3f UnitNormal(const Eigen::Vector3f& n) {
    const float len = n.norm();
    return len > 1e-6f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
}

/// Vertex data of one primitive.
struct Geometry {
    std::vector<Eigen::Vector3f> positions, normals, colors;
    std::vector<std::uint32_t> indices;  ///< empty for POINTS
};

Geometry PointGeometry(const Surfels& s, const std::vector<std::uint32_t>& members) {
    Geometry g;
    for (std::uint32_t i : members) {
        g.positions.push_back(s.positions_m[i]);
        g.normals.push_back(UnitNormal(s.normals[i]));
        g.colors.push_back(Linear(s.colors[i]));
    }
    return g;
}

// A regular polygon of `sides` around each surfel, in its tangent plane, counter-clockwise seen
// from the normal (the front face); its circumradius gives it the area of the surfel's disc.
Geometry DiscGeometry(const Surfels& s, const std::vector<std::uint32_t>& members, int sides) {
    const double k = sides;
    const float area_scale = static_cast<float>(
        std::sqrt(2.0 * std::numbers::pi / (k * std::sin(2.0 * std::numbers::pi / k))));
    std::vector<float> cosines, sines;
    for (int j = 0; j < sides; ++j) {
        cosines.push_back(static_cast<float>(std::cos(2.0 * std::numbers::pi * j / k)));
        sines.push_back(static_cast<float>(std::sin(2.0 * std::numbers::pi * j / k)));
    }
    Geometry g;
    for (std::uint32_t i : members) {
        const Eigen::Vector3f n = UnitNormal(s.normals[i]);
        const Eigen::Vector3f a =
            std::abs(n.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
        const Eigen::Vector3f u = n.cross(a).normalized();
        const Eigen::Vector3f v = n.cross(u);  // (u, v, n) right-handed
        const float r = s.radii_m[i] * area_scale;
        const Eigen::Vector3f c = Linear(s.colors[i]);
        const auto centre = static_cast<std::uint32_t>(g.positions.size());
        g.positions.push_back(s.positions_m[i]);
        for (int j = 0; j < sides; ++j) {
            g.positions.push_back(s.positions_m[i] + r * (cosines[j] * u + sines[j] * v));
        }
        for (int j = 0; j <= sides; ++j) {
            g.normals.push_back(n);
            g.colors.push_back(c);
        }
        for (int j = 0; j < sides; ++j) {
            g.indices.insert(g.indices.end(),
                             {centre, centre + 1 + static_cast<std::uint32_t>(j),
                              centre + 1 + static_cast<std::uint32_t>((j + 1) % sides)});
        }
    }
    return g;
}

// ---------------------------------------------------------------------------------------------
// The glTF model
// ---------------------------------------------------------------------------------------------

/// Buffer views and accessors over one binary buffer (the GLB's BIN chunk).
class ModelBuilder {
public:
    explicit ModelBuilder(tinygltf::Model* model) : m_(model) {}

    /// An accessor over `count` elements of `bytes`; min/max given for POSITION.
    int Add(const void* data, std::size_t bytes, int component, int type, std::size_t count,
            int target, std::vector<double> min = {}, std::vector<double> max = {}) {
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = data_.size();
        view.byteLength = bytes;
        view.target = target;
        const auto* p = static_cast<const std::uint8_t*>(data);
        data_.insert(data_.end(), p, p + bytes);
        data_.resize((data_.size() + 3) / 4 * 4, 0);  // every view starts 4-byte aligned
        m_->bufferViews.push_back(view);
        tinygltf::Accessor acc;
        acc.bufferView = static_cast<int>(m_->bufferViews.size()) - 1;
        acc.byteOffset = 0;
        acc.componentType = component;
        acc.type = type;
        acc.count = count;
        acc.minValues = std::move(min);
        acc.maxValues = std::move(max);
        m_->accessors.push_back(acc);
        return static_cast<int>(m_->accessors.size()) - 1;
    }

    int AddVec3(const std::vector<Eigen::Vector3f>& v, bool with_bounds) {
        std::vector<double> lo, hi;
        if (with_bounds) {
            Eigen::Vector3f mn = v.front(), mx = v.front();
            for (const auto& x : v) {
                mn = mn.cwiseMin(x);
                mx = mx.cwiseMax(x);
            }
            lo = {mn.x(), mn.y(), mn.z()};
            hi = {mx.x(), mx.y(), mx.z()};
        }
        static_assert(sizeof(Eigen::Vector3f) == 12);
        return Add(v.data(), v.size() * 12, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                   v.size(), TINYGLTF_TARGET_ARRAY_BUFFER, lo, hi);
    }

    int AddIndices(const std::vector<std::uint32_t>& idx) {
        return Add(idx.data(), idx.size() * 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                   TINYGLTF_TYPE_SCALAR, idx.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    }

    /// A mesh of one primitive; returns its index.
    int AddMesh(const std::string& name, const Geometry& g, int material) {
        tinygltf::Primitive prim;
        prim.attributes["POSITION"] = AddVec3(g.positions, true);
        prim.attributes["NORMAL"] = AddVec3(g.normals, false);
        prim.attributes["COLOR_0"] = AddVec3(g.colors, false);
        prim.material = material;
        if (g.indices.empty()) {
            prim.mode = TINYGLTF_MODE_POINTS;
        } else {
            prim.mode = TINYGLTF_MODE_TRIANGLES;
            prim.indices = AddIndices(g.indices);
        }
        tinygltf::Mesh mesh;
        mesh.name = name;
        mesh.primitives.push_back(prim);
        m_->meshes.push_back(mesh);
        return static_cast<int>(m_->meshes.size()) - 1;
    }

    int AddNode(tinygltf::Node node) {
        m_->nodes.push_back(std::move(node));
        return static_cast<int>(m_->nodes.size()) - 1;
    }

    /// Moves the collected bytes into buffer 0 (none when there is no geometry).
    void Finish() {
        if (data_.empty()) return;
        if (data_.size() > std::numeric_limits<std::uint32_t>::max() - (1u << 24)) {
            throw OutputError("scene.glb", "the scene is too large for one GLB (4 GiB)");
        }
        tinygltf::Buffer buffer;
        buffer.data = std::move(data_);
        m_->buffers.push_back(std::move(buffer));
    }

private:
    tinygltf::Model* m_;
    std::vector<std::uint8_t> data_;
};

// Materials by class id (-1: unknown), created on first use.
class Materials {
public:
    Materials(const ResultScene& scene, tinygltf::Model* model, bool double_sided)
        : scene_(scene), m_(model), double_sided_(double_sided) {}

    int For(int class_id) {
        const auto it = index_.find(class_id);
        if (it != index_.end()) return it->second;
        tinygltf::Material mat;
        mat.name = scene_.ClassName(class_id);
        const Eigen::Vector3f c = Linear(scene_.ClassColor(class_id));
        mat.pbrMetallicRoughness.baseColorFactor = {c.x(), c.y(), c.z(), 1.0};
        mat.pbrMetallicRoughness.metallicFactor = 0.0;
        mat.pbrMetallicRoughness.roughnessFactor = 1.0;
        mat.doubleSided = double_sided_;
        json extras = {{"class", mat.name}, {"class_id", class_id}};
        mat.extras = ToValue(extras);
        m_->materials.push_back(mat);
        return index_[class_id] = static_cast<int>(m_->materials.size()) - 1;
    }

private:
    const ResultScene& scene_;
    tinygltf::Model* m_;
    bool double_sided_;
    std::map<int, int> index_;
};

json SegmentExtras(const SegmentRecord& s) {
    return {{"class", s.class_name},
            {"class_id", s.class_id},
            {"class_distribution", Probs(s.class_probs)},
            {"instance_id", s.instance},
            {"segment_ids", json::array({s.id})},
            {"surfels", s.surfels},
            {"centroid_m", Vec(s.centroid_m)},
            {"bbox_min_m", Vec(s.bbox_min_m)},
            {"bbox_max_m", Vec(s.bbox_max_m)},
            {"fusion_weight", s.fusion_weight},
            {"label_source", s.label_source.empty() ? json() : json(s.label_source)},
            {"completed_from", s.completed_from > 0 ? json(s.completed_from) : json()}};
}

// An instance's distribution is the surfel-weighted mean of its segments' distributions, its
// box their union, its fusion weight their mean.
json InstanceExtras(const ResultScene& scene, const InstanceRecord& inst) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f hi = -lo;
    std::vector<double> dist;
    double dist_weight = 0.0, fusion = 0.0;
    int surfels = 0;
    for (int id : inst.segments) {
        const SegmentRecord& s = *scene.FindSegment(id);
        lo = lo.cwiseMin(s.bbox_min_m);
        hi = hi.cwiseMax(s.bbox_max_m);
        surfels += s.surfels;
        fusion += s.fusion_weight;
        if (s.class_probs.empty()) continue;
        dist.resize(s.class_probs.size(), 0.0);
        const double w = std::max(1, s.surfels);
        for (std::size_t k = 0; k < dist.size(); ++k) dist[k] += w * s.class_probs[k];
        dist_weight += w;
    }
    std::vector<float> mean;
    for (double d : dist) mean.push_back(static_cast<float>(d / dist_weight));
    return {{"class", inst.class_name},
            {"class_id", inst.class_id},
            {"class_distribution", Probs(mean)},
            {"instance_id", inst.id},
            {"segment_ids", inst.segments},
            {"surfels", surfels},
            {"bbox_min_m", Vec(lo)},
            {"bbox_max_m", Vec(hi)},
            {"fusion_weight", static_cast<float>(fusion / inst.segments.size())}};
}

json SceneExtras(const ResultScene& scene) {
    json relationships = json::array();
    for (const Relationship& r : scene.Relationships()) {
        relationships.push_back({{"subject", r.subject},
                                 {"object", r.object},
                                 {"subject_instance", scene.FindSegment(r.subject)->instance},
                                 {"object_instance", scene.FindSegment(r.object)->instance},
                                 {"predicate", scene.predicate_names[r.predicate]},
                                 {"predicate_id", r.predicate},
                                 {"probability", r.probability},
                                 {"distribution", Probs(r.edge->predicate_probs)}});
    }
    json palette = json::object();
    for (int c = -1; c < static_cast<int>(scene.class_names.size()); ++c) {
        const Rgb8 rgb = scene.ClassColor(c);
        palette[scene.ClassName(c)] = {rgb.r, rgb.g, rgb.b};
    }
    return {{"scan_id", scene.scan_id},
            {"source", scene.source},
            {"frames", scene.frames},
            {"model", scene.model.empty() ? json() : json(scene.model)},
            {"labels", {{"classes", scene.class_names}, {"predicates", scene.predicate_names}}},
            {"palette", palette},
            {"relationships", relationships},
            {"units", "metres"},
            {"up_axis", "world +z, turned to glTF +y by the root node"}};
}

// OpenCV camera axes (x right, y down, z forward) to glTF's (y up, looking along -z).
tinygltf::Node TrajectoryNode(const Eigen::Matrix4d& T_camera_to_world, std::size_t k) {
    const Eigen::Matrix3d flip = Eigen::Vector3d(1, -1, -1).asDiagonal();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(T_camera_to_world.topLeftCorner<3, 3>(),
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();  // nearest rotation
    if (R.determinant() < 0) R = -R;
    const Eigen::Quaterniond q(R * flip);
    tinygltf::Node node;
    node.name = "camera_" + std::to_string(k);
    const Eigen::Vector3d t = T_camera_to_world.topRightCorner<3, 1>();
    node.translation = {t.x(), t.y(), t.z()};
    const Eigen::Quaterniond u = q.normalized();
    node.rotation = {u.x(), u.y(), u.z(), u.w()};
    node.extras = ToValue(json{{"frame_index", static_cast<int>(k)}});
    return node;
}

// The optional camera trajectory: one node per processed frame under "camera_trajectory".
int AddTrajectory(const ResultScene& scene, ModelBuilder* build) {
    tinygltf::Node node;
    node.name = "camera_trajectory";
    node.extras = ToValue(json{{"poses", scene.trajectory.size()},
                               {"convention",
                                "one child per processed frame: T_camera_to_world with glTF camera "
                                "axes (OpenCV x, -y, -z)"}});
    for (std::size_t k = 0; k < scene.trajectory.size(); ++k) {
        node.children.push_back(build->AddNode(TrajectoryNode(scene.trajectory[k], k)));
    }
    return build->AddNode(std::move(node));
}

// The scene (root node, graph extras) and the GLB bytes.
std::vector<std::uint8_t> WriteGlb(tinygltf::Model* model, int root_index,
                                   const ResultScene& scene) {
    tinygltf::Scene gscene;
    gscene.name = scene.scan_id;
    gscene.nodes = {root_index};
    gscene.extras = ToValue(SceneExtras(scene));
    model->scenes.push_back(gscene);
    model->defaultScene = 0;
    tinygltf::TinyGLTF writer;
    std::ostringstream out;
    if (!writer.WriteGltfSceneToStream(model, out, /*prettyPrint=*/false, /*writeBinary=*/true)) {
        throw OutputError("scene.glb", "the glTF writer failed");
    }
    const std::string bytes = out.str();
    return {bytes.begin(), bytes.end()};
}

}  // namespace

std::string InstanceNodeName(const InstanceRecord& instance) {
    return instance.class_name + "_" + std::to_string(instance.id);
}

std::vector<std::uint8_t> SceneGlb(const ResultScene& scene, const GlbOptions& options) {
    SGF_ASSERT(options.disc_sides >= 3 && options.disc_sides <= 32);
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "SceneGraphFusion (sgfusion export)";
    ModelBuilder build(&model);
    Materials materials(scene, &model, options.surfels_as_discs);
    const ResultScene::SurfelGroups groups = scene.GroupSurfels();
    const auto geometry = [&](const std::vector<std::uint32_t>& members) {
        return options.surfels_as_discs ? DiscGeometry(scene.surfels, members, options.disc_sides)
                                        : PointGeometry(scene.surfels, members);
    };

    tinygltf::Node root;
    root.name = scene.scan_id;
    const double h = std::sqrt(0.5);
    root.rotation = {-h, 0.0, 0.0, h};  // -90 degrees about x: world +z becomes glTF +y
    std::map<int, std::size_t> segment_index;
    for (std::size_t k = 0; k < scene.segments.size(); ++k) segment_index[scene.segments[k].id] = k;
    for (const InstanceRecord& inst : scene.instances) {
        tinygltf::Node node;
        node.name = InstanceNodeName(inst);
        node.extras = ToValue(InstanceExtras(scene, inst));
        for (int id : inst.segments) {
            const std::size_t k = segment_index.at(id);
            const SegmentRecord& seg = scene.segments[k];
            tinygltf::Node child;
            child.name = "segment_" + std::to_string(id);
            child.extras = ToValue(SegmentExtras(seg));
            if (!groups.by_segment[k].empty()) {
                child.mesh = build.AddMesh(child.name, geometry(groups.by_segment[k]),
                                           materials.For(seg.class_id));
            }
            node.children.push_back(build.AddNode(std::move(child)));
        }
        root.children.push_back(build.AddNode(std::move(node)));
    }
    if (!groups.unassigned.empty()) {
        tinygltf::Node node;
        node.name = "unassigned_surfels";
        node.extras = ToValue(json{{"class", kUnknownClass},
                                   {"class_id", -1},
                                   {"surfels", groups.unassigned.size()},
                                   {"note", "surfels in no graph segment (label 0 or unknown)"}});
        node.mesh = build.AddMesh(node.name, geometry(groups.unassigned), materials.For(-1));
        root.children.push_back(build.AddNode(std::move(node)));
    }
    if (!scene.trajectory.empty()) root.children.push_back(AddTrajectory(scene, &build));
    const int root_index = build.AddNode(std::move(root));
    build.Finish();
    return WriteGlb(&model, root_index, scene);
}

}  // namespace sgf::exporter
