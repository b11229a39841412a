#pragma once
/// The files `sgfusion run --no-gnn` writes: segments.ply, graph.json, timing.json (formats in
/// docs/PIPELINE.md, "Outputs"), and an all-or-nothing writer for a set of files.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/graph/scene_graph.h"
#include "engine/pipeline/pipeline_params.h"
#include "engine/recon/surfel_map.h"

namespace sgf::pipeline {

/// Binary little-endian PLY of the stable surfels, vertex properties in the order of the
/// original inseg.ply: float x y z, int label, float nx ny nz, uchar red green blue, float
/// confidence, float radius (metres, world frame).
std::vector<std::uint8_t> SegmentsPly(const recon::SurfelMap& map);

/// Bytes per vertex of SegmentsPly.
inline constexpr std::size_t kSegmentsPlyVertexBytes = 3 * 4 + 4 + 3 * 4 + 3 + 4 + 4;

/// graph.json text: scan id, frames processed, parameters, segments with their properties and
/// neighbour edges (a < b) with the 11-d descriptor of a -> b.
std::string GraphJson(const graph::SceneGraph& graph, const PipelineParams& params,
                      const std::string& scan_id, int frames_processed, int indent = 1);

/// The scan id of a sequence path: its last component without a trailing slash or extension.
std::string ScanIdFromPath(const std::string& path);

/// Writes every (path, bytes) pair or none: all go to temporary names in their folders first and
/// are renamed into place only when all were written. Throws OutputError naming the file.
void WriteFilesAtomic(const std::vector<std::pair<std::string, std::vector<std::uint8_t>>>& files);

/// Creates `dir` (and parents) and checks that a file can be created in it. Throws OutputError.
void PrepareOutputDir(const std::string& dir);

}  // namespace sgf::pipeline
