#pragma once
/// The labelled glTF 2.0 binary (scene.glb) of a result: one node per object instance named
/// `<class>_<instance id>` with a child node per segment carrying its surfels, one material per
/// class colour, and the scene graph in `extras` (layout in docs/FORMATS.md, "scene.glb").
/// tinygltf stays inside gltf_writer.cpp.

#include <cstdint>
#include <vector>

#include "engine/export/result_scene.h"

namespace sgf::exporter {

/// How surfels become geometry.
struct GlbOptions {
    bool surfels_as_discs = false;  ///< triangle fans (oriented discs) instead of POINTS
    int disc_sides = 6;             ///< triangles per disc, [3, 32]
};

/// The scene as GLB bytes. Throws OutputError when the scene is too large for one GLB (4 GiB).
std::vector<std::uint8_t> SceneGlb(const ResultScene& scene, const GlbOptions& options = {});

/// Node name of an instance: `<class>_<instance id>`, e.g. "chair_12".
std::string InstanceNodeName(const InstanceRecord& instance);

}  // namespace sgf::exporter
