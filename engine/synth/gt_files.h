#pragma once
/// The ground-truth files of a written scene: labelled PLY mesh, 3DSSG-style objects.json and
/// relationships.json, and scene.json with every parameter (formats in docs/DATASET.md).

#include <cstdint>
#include <string>
#include <vector>

#include "engine/render/render_types.h"
#include "engine/synth/dataset_writer.h"

namespace sgf::synth {

/// Binary little-endian PLY of `mesh` (positions, normals and colours per vertex, ids = object
/// ids) with per-vertex `objectId` and `classId` (ushort) looked up in `scene`.
std::vector<std::uint8_t> EncodeLabelledPly(const Scene& scene, const render::Mesh& mesh);

/// {"scans":[{"scan": SCAN, "objects":[{"id":"1","label":"chair","class_id":4,...}]}]}.
std::string ObjectsJson(const Scene& scene, const std::string& scan);

/// {"scans":[{"scan": SCAN, "objects":{"1":"chair"}, "relationships":[[s, o, p, "name"]]}]}.
std::string RelationshipsJson(const Scene& scene, const std::string& scan);

/// scene.json: generator version, seeds, room, every parameter, intrinsics, frame count and the
/// coverage per object. Contains no timings, so reruns are byte-identical.
/// `result` gives the frame count, the walk's length, the coverage and the choice of walk.
std::string SceneJson(const Scene& scene, const CaptureParams& params,
                      const SceneIdentity& identity, const CameraIntrinsics& intrinsics,
                      const SceneWriteResult& result);

/// Sensor parameters from a JSON object with the keys of scene.json's `sensor_params`
/// (docs/DATASET.md); keys it lacks keep their defaults. Throws InputError naming `source`
/// for invalid JSON, an unknown key, a wrong type or a value out of range.
SensorParams SensorParamsFromJson(const std::string& text, const std::string& source);

}  // namespace sgf::synth
