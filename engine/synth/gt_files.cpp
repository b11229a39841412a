#include "engine/synth/gt_files.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/io/label_set.h"

namespace sgf::synth {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(
    SensorParams, clean, min_range_m, max_range_m, noise_base_m, noise_quadratic_per_m,
    noise_offset_m, disparity_step_per_m, grazing_start_deg, grazing_max_deg, edge_jump_m,
    edge_jump_rel, edge_drop_probability, edge_width_px, dropout_blobs_per_frame,
    dropout_radius_min_px, dropout_radius_max_px, color_noise_sigma, exposure_sigma_stops,
    white_balance_sigma, drift_time_s, blur, glass_no_depth)

namespace {

using nlohmann::json;

// Floats printed as their shortest decimal (0.3, not 0.30000001192092896).
double Num(float v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.7g", static_cast<double>(v));
    return std::strtod(buf, nullptr);
}

std::string Label(int class_id) {
    SGF_ASSERT(class_id >= 0 && class_id < io::kNumClasses);
    return std::string(io::kClassNames[class_id]);
}

std::string HexColor(Rgb8 c) {
    char buf[8];
    std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", c.r, c.g, c.b);
    return buf;
}

json Vec3(const Eigen::Vector3f& v) { return {Num(v.x()), Num(v.y()), Num(v.z())}; }

json SceneParamsJson(const SceneParams& p) {
    return {{"room_type", p.room_type},
            {"min_side_m", Num(p.min_side_m)},
            {"max_side_m", Num(p.max_side_m)},
            {"min_height_m", Num(p.min_height_m)},
            {"max_height_m", Num(p.max_height_m)},
            {"l_shape_probability", Num(p.l_shape_probability)},
            {"mesh_cell_m", Num(p.mesh_cell_m)}};
}

json TrajectoryJson(const TrajectoryParams& p) {
    json j = {{"frames", p.frames},
              {"fps", p.fps},
              {"min_height_m", Num(p.min_height_m)},
              {"max_height_m", Num(p.max_height_m)},
              {"clearance_m", Num(p.clearance_m)},
              {"max_speed_mps", Num(p.max_speed_mps)},
              {"max_angular_speed_dps", Num(p.max_angular_speed_dps)},
              {"look_interval_s", Num(p.look_interval_s)},
              {"min_pitch_deg", Num(p.min_pitch_deg)},
              {"max_pitch_deg", Num(p.max_pitch_deg)},
              {"pitch_down_deg", Num(p.pitch_down_deg)},
              {"horizontal_fov_deg", Num(p.horizontal_fov_deg)},
              {"vertical_fov_deg", Num(p.vertical_fov_deg)},
              {"shake_translation_m", Num(p.shake_translation_m)},
              {"shake_rotation_deg", Num(p.shake_rotation_deg)},
              {"shake_frequency_hz", Num(p.shake_frequency_hz)},
              {"grid_cell_m", Num(p.grid_cell_m)},
              {"obstacle_min_height_m", Num(p.obstacle_min_height_m)}};
    if (p.picker_occlusion) j["picker_occlusion"] = true;  // absent when off: files keep bytes
    return j;
}

// Every field, floats printed as their shortest decimal (Num).
json SensorJson(const SensorParams& p) {
    json j = p;
    if (!p.glass_no_depth) j.erase("glass_no_depth");  // absent when off: older files keep bytes
    for (auto& item : j.items()) {
        if (item.value().is_number_float()) item.value() = Num(item.value().get<float>());
    }
    return j;
}

json CoverageJson(const std::vector<ObjectCoverage>& coverage, const CoverageParams& p) {
    json objects = json::array();
    double min_fraction = 1.0;
    for (const ObjectCoverage& c : coverage) {
        objects.push_back({{"id", c.id},
                           {"label", Label(c.class_id)},
                           {"samples", c.samples},
                           {"observed", c.observed},
                           {"fraction", Num(static_cast<float>(c.Fraction()))}});
        min_fraction = std::min(min_fraction, c.Fraction());
    }
    return {{"params",
             {{"samples_per_m2", Num(p.samples_per_m2)},
              {"min_samples", p.min_samples},
              {"max_samples", p.max_samples},
              {"contact_offset_m", Num(p.contact_offset_m)},
              {"depth_tolerance_m", Num(p.depth_tolerance_m)},
              {"depth_tolerance_rel", Num(p.depth_tolerance_rel)}}},
            {"mean", Num(static_cast<float>(MeanCoverage(coverage)))},
            {"min", coverage.empty() ? 0.0 : Num(static_cast<float>(min_fraction))},
            {"objects", objects}};
}

template <typename T>
void Append(std::vector<std::uint8_t>& out, const T& value) {
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
    out.insert(out.end(), bytes, bytes + sizeof(T));
}

}  // namespace

std::vector<std::uint8_t> EncodeLabelledPly(const Scene& scene, const render::Mesh& mesh) {
    const std::size_t n = mesh.positions.size();
    SGF_ASSERT(mesh.normals.size() == n && mesh.colors.size() == n && mesh.ids.size() == n);
    static_assert(std::endian::native == std::endian::little, "PLY is written little-endian");
    const std::string header = "ply\nformat binary_little_endian 1.0\ncomment sgfusion synth " +
                               std::string(kGeneratorVersion) + "\nelement vertex " +
                               std::to_string(n) +
                               "\nproperty float x\nproperty float y\nproperty float z\n"
                               "property float nx\nproperty float ny\nproperty float nz\n"
                               "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                               "property ushort objectId\nproperty ushort classId\n"
                               "element face " +
                               std::to_string(mesh.indices.size() / 3) +
                               "\nproperty list uchar int vertex_indices\nend_header\n";
    std::vector<std::uint8_t> out(header.begin(), header.end());
    out.reserve(out.size() + n * 31 + mesh.indices.size() / 3 * 13);
    for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) Append(out, mesh.positions[i][k]);
        for (int k = 0; k < 3; ++k) Append(out, mesh.normals[i][k]);
        Append(out, mesh.colors[i].r);
        Append(out, mesh.colors[i].g);
        Append(out, mesh.colors[i].b);
        const SceneObject* o = scene.Find(mesh.ids[i]);
        Append(out, static_cast<std::uint16_t>(mesh.ids[i]));
        Append(out, static_cast<std::uint16_t>(o ? o->class_id : 0));
    }
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        Append(out, static_cast<std::uint8_t>(3));
        for (int k = 0; k < 3; ++k) Append(out, static_cast<std::int32_t>(mesh.indices[t + k]));
    }
    return out;
}

std::string ObjectsJson(const Scene& scene, const std::string& scan) {
    json objects = json::array();
    for (const SceneObject& o : scene.objects) {
        objects.push_back({{"id", std::to_string(o.id)},
                           {"label", Label(o.class_id)},
                           {"class_id", o.class_id},
                           {"global_id", std::to_string(o.class_id)},
                           {"ply_color", HexColor(io::ClassColor(o.class_id))},
                           {"parts", o.parts.size()},
                           {"bbox_min_m", Vec3(o.bounds.min())},
                           {"bbox_max_m", Vec3(o.bounds.max())}});
    }
    const json j = {{"scans", json::array({{{"scan", scan}, {"objects", objects}}})}};
    return j.dump(1) + "\n";
}

std::string RelationshipsJson(const Scene& scene, const std::string& scan) {
    json names = json::object();
    for (const SceneObject& o : scene.objects) names[std::to_string(o.id)] = Label(o.class_id);
    json rels = json::array();
    for (const Relationship& r : scene.relationships) {
        SGF_ASSERT(r.predicate_id >= 0 && r.predicate_id < io::kNumPredicates);
        rels.push_back({r.subject, r.object, r.predicate_id,
                        std::string(io::kPredicateNames[r.predicate_id])});
    }
    const json j = {
        {"scans", json::array({{{"scan", scan}, {"objects", names}, {"relationships", rels}}})}};
    return j.dump(1) + "\n";
}

std::string SceneJson(const Scene& scene, const CaptureParams& params,
                      const SceneIdentity& identity, const CameraIntrinsics& k,
                      const SceneWriteResult& result) {
    const int frames = result.frames;
    const double walk_length_m = result.walk_length_m;
    const std::vector<ObjectCoverage>& coverage = result.coverage;
    json polygon = json::array();
    for (const Eigen::Vector2f& p : scene.floor_polygon)
        polygon.push_back({Num(p.x()), Num(p.y())});
    json lights = json::array();
    for (const PointLight& l : scene.lights) {
        lights.push_back({{"position_m", Vec3(l.position_m)}, {"intensity", Num(l.intensity)}});
    }
    json j = {
        {"generator", "sgfusion synth"},
        {"generator_version", kGeneratorVersion},
        {"scan", identity.scan},
        {"dataset_seed", identity.dataset_seed},
        {"scene_index", identity.index},
        {"scene_seed", identity.scene_seed},
        {"room_type", RoomTypeName(scene.room_type)},
        {"room_order", RoomOrderName(params.room_order)},
        {"l_shaped", scene.l_shaped},
        {"floor_polygon_m", polygon},
        {"wall_height_m", Num(scene.wall_height_m)},
        {"objects", scene.objects.size()},
        {"relationships", scene.relationships.size()},
        {"ambient", Num(scene.ambient)},
        {"lights", lights},
        {"frames", frames},
        {"fps", params.trajectory.fps},
        {"walk_length_m", Num(static_cast<float>(walk_length_m))},
        {"width", params.width},
        {"height", params.height},
        {"intrinsics", {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}}},
        {"depth_scale", 1000},
        {"jpeg_quality", params.jpeg_quality},
        {"scene_params", SceneParamsJson(params.scene)},
        {"trajectory_params", TrajectoryJson(params.trajectory)},
        {"sensor_params", SensorJson(params.sensor)},
        {"lighting_params",
         {{"falloff_distance_m", Num(params.lighting.falloff_distance_m)},
          {"max_gain", Num(params.lighting.max_gain)}}},
        {"coverage", CoverageJson(coverage, params.coverage)},
    };
    if (params.walk_candidates > 1) {  // absent otherwise, so single walks keep their bytes
        j["walk_choice"] = {{"candidates", params.walk_candidates},
                            {"score_stride_frames", WalkScoreStride(params)},
                            {"score_width", WalkScoreWidth(params)},
                            {"score_coverage", Num(params.walk_score_coverage)},
                            {"focus_candidates", params.walk_focus_candidates},
                            {"focus_walks", result.focus_walks},
                            {"chosen", result.chosen_walk},
                            {"chosen_picker_occlusion", result.chosen_picker_occlusion},
                            {"chosen_focus_objects", result.chosen_focus}};
    }
    return j.dump(2) + "\n";
}

SensorParams SensorParamsFromJson(const std::string& text, const std::string& source) {
    SensorParams p;
    try {
        const json j = json::parse(text);
        if (!j.is_object()) throw InputError(source, std::nullopt, "not a JSON object");
        const json known = SensorParams{};
        for (const auto& item : j.items()) {
            if (!known.contains(item.key())) {
                throw InputError(source, std::nullopt, "unknown key " + item.key());
            }
        }
        p = j.get<SensorParams>();
    } catch (const json::exception& e) {
        throw InputError(source, std::nullopt, e.what());
    }
    const auto require = [&](bool ok, const char* rule) {
        if (!ok) throw InputError(source, std::nullopt, rule);
    };
    require(p.min_range_m > 0.0f && p.max_range_m > p.min_range_m,
            "needs 0 < min_range_m < max_range_m");
    require(p.noise_base_m >= 0.0f && p.noise_quadratic_per_m >= 0.0f && p.noise_offset_m >= 0.0f &&
                p.disparity_step_per_m >= 0.0f,
            "noise and disparity_step_per_m must be at least 0");
    require(p.grazing_start_deg >= 0.0f && p.grazing_start_deg <= p.grazing_max_deg &&
                p.grazing_max_deg <= 90.0f,
            "needs 0 <= grazing_start_deg <= grazing_max_deg <= 90");
    require(p.edge_jump_m >= 0.0f && p.edge_jump_rel >= 0.0f, "edge_jump_* must be at least 0");
    require(p.edge_drop_probability >= 0.0f && p.edge_drop_probability <= 1.0f,
            "edge_drop_probability must be within [0, 1]");
    require(p.edge_width_px >= 0 && p.edge_width_px <= 32, "edge_width_px must be within [0, 32]");
    require(p.dropout_blobs_per_frame >= 0.0f && p.dropout_radius_min_px >= 0.0f &&
                p.dropout_radius_min_px <= p.dropout_radius_max_px,
            "needs dropout_blobs_per_frame >= 0 and 0 <= dropout_radius_min_px <= "
            "dropout_radius_max_px");
    require(p.color_noise_sigma >= 0.0f && p.exposure_sigma_stops >= 0.0f &&
                p.white_balance_sigma >= 0.0f,
            "colour noise, exposure and white balance sigmas must be at least 0");
    require(p.drift_time_s > 0.0f, "drift_time_s must be above 0");
    return p;
}

}  // namespace sgf::synth
