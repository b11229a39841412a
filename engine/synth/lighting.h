#pragma once
/// Bakes the scene's lights into vertex colours: the renderer then draws them unshaded
/// (DrawStyle{.shaded = false}), so every frame sees the same, view-independent shading.

#include "engine/render/render_types.h"
#include "engine/synth/scene.h"

namespace sgf::synth {

/// How albedo turns into observed colour.
struct LightingParams {
    float falloff_distance_m = 2.5f;  ///< a light's contribution halves at this distance, metres
    float max_gain = 1.25f;           ///< total light is clamped to this (over-exposure), >= 0
};

/// Lambert shading of one vertex: ambient + sum_i intensity_i max(0, n.l_i) / (1 + (d_i/d0)^2),
/// clamped to [0, max_gain]. `normal` is unit length, positions in metres.
float LightAt(const Scene& scene, const LightingParams& params, const Eigen::Vector3f& position_m,
              const Eigen::Vector3f& normal);

/// Scene::CombinedMesh() with its albedo vertex colours replaced by lit colours
/// (albedo * LightAt, clamped to 255). Parts without normals get per-face normals.
render::Mesh BakeLighting(const Scene& scene, const LightingParams& params = {});

}  // namespace sgf::synth
