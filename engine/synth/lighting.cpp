#include "engine/synth/lighting.h"

#include <algorithm>
#include <cmath>

namespace sgf::synth {
namespace {

// Area-weighted vertex normals from the faces, for meshes that come without normals.
std::vector<Eigen::Vector3f> FaceNormals(const render::Mesh& mesh) {
    std::vector<Eigen::Vector3f> normals(mesh.positions.size(), Eigen::Vector3f::Zero());
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
        const Eigen::Vector3f n =
            (mesh.positions[b] - mesh.positions[a]).cross(mesh.positions[c] - mesh.positions[a]);
        normals[a] += n;
        normals[b] += n;
        normals[c] += n;
    }
    for (Eigen::Vector3f& n : normals) {
        const float len = n.norm();
        n = len > 0.0f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
    }
    return normals;
}

std::uint8_t Scale(std::uint8_t albedo, float gain) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(albedo * gain), 0L, 255L));
}

}  // namespace

float LightAt(const Scene& scene, const LightingParams& params, const Eigen::Vector3f& position_m,
              const Eigen::Vector3f& normal) {
    float light = scene.ambient;
    const float inv_d0_sq = 1.0f / (params.falloff_distance_m * params.falloff_distance_m);
    for (const PointLight& l : scene.lights) {
        const Eigen::Vector3f to_light = l.position_m - position_m;
        const float d_sq = to_light.squaredNorm();
        if (d_sq <= 1e-8f) continue;
        const float cos_incidence = normal.dot(to_light) / std::sqrt(d_sq);
        if (cos_incidence <= 0.0f) continue;
        light += l.intensity * cos_incidence / (1.0f + d_sq * inv_d0_sq);
    }
    return std::clamp(light, 0.0f, params.max_gain);
}

render::Mesh BakeLighting(const Scene& scene, const LightingParams& params) {
    render::Mesh mesh = scene.CombinedMesh();
    if (mesh.normals.size() != mesh.positions.size()) mesh.normals = FaceNormals(mesh);
    if (mesh.colors.size() != mesh.positions.size()) {
        mesh.colors.assign(mesh.positions.size(), Rgb8{180, 180, 180});
    }
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const float gain = LightAt(scene, params, mesh.positions[i], mesh.normals[i]);
        Rgb8& c = mesh.colors[i];
        c = {Scale(c.r, gain), Scale(c.g, gain), Scale(c.b, gain)};
    }
    return mesh;
}

}  // namespace sgf::synth
