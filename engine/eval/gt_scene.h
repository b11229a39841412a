#pragma once
/// Ground truth of a generated scene, read back from its folder (gt/mesh.ply, gt/instance/,
/// pose/, intrinsic/): the labelled surface as dense samples, and which samples were seen.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace sgf::eval {

/// Area-weighted samples of the ground-truth surface.
struct GtSurface {
    std::vector<Eigen::Vector3f> points;   ///< world metres
    std::vector<Eigen::Vector3f> normals;  ///< unit, outward
    std::vector<std::uint32_t> instance;   ///< object id per sample (>= 1)
    std::vector<std::uint8_t> visible;     ///< 1 when seen in at least one frame
    std::vector<int> instance_class;       ///< class id indexed by object id (0: unused)
    std::size_t size() const { return points.size(); }
};

/// How densely and how the surface is sampled and tested for visibility.
struct GtSurfaceParams {
    float sample_spacing_m = 0.02f;     ///< about one sample per spacing^2 of surface
    int visibility_frame_step = 5;      ///< test every n-th frame's instance image, >= 1
    float visibility_offset_m = 0.01f;  ///< samples are lifted along the normal before projection
};

/// Reads `scene_dir`/gt/mesh.ply (per-vertex objectId, classId), samples its triangles with a
/// fixed seed, and marks samples visible when some frame's instance image shows their object at
/// their pixel and they face that camera. Throws InputError on missing or malformed files.
GtSurface LoadGtSurface(const std::string& scene_dir, const GtSurfaceParams& params = {});

}  // namespace sgf::eval
