#pragma once
/// The scene graph in the file formats of the field (layouts in docs/FORMATS.md):
/// 3DSSG-style objects.json and relationships.json (object = instance), the original system's
/// predictions.json (per segment and edge, ln p), and semantic.ply (a ScanNet-style labelled
/// cloud with semantic and instance ids per point).

#include <cstdint>
#include <string>
#include <vector>

#include "engine/export/result_scene.h"

namespace sgf::exporter {

/// A probability below this is written as ln(kMinProbability) in predictions.json (JSON has no
/// -infinity).
inline constexpr float kMinProbability = 1e-30f;

/// NYU40 id of each built-in class (ScanNet's *_vh_clean_2.labels.ply `label`), 0 for unknown.
int Nyu40Id(const std::string& class_name);

/// 3DSSG objects.json: `{"scans": [{"scan": ID, "objects": [{"id", "label", ...}]}]}`.
std::string ObjectsJson(const ResultScene& scene);

/// 3DSSG relationships.json: `{"scans": [{"scan": ID, "objects": {id: label},
/// "relationships": [[subject, object, predicate_id, predicate], ...]}]}` between instances.
std::string RelationshipsJson(const ResultScene& scene);

/// The original's predictions.json: `{ID: {"nodes": {seg: {class: ln p}}, "edges": {"a_b":
/// {predicate: ln p}}}}`; nodes and edges without probabilities are left out.
std::string PredictionsJson(const ResultScene& scene);

/// semantic.ply: binary PLY, per surfel x y z, nx ny nz, red green blue (class colour), ushort
/// label (NYU40 id), int class_id (-1 unknown), int instance (-1 none), int segment (0 none).
std::vector<std::uint8_t> SemanticPly(const ResultScene& scene);

/// Bytes per vertex of SemanticPly.
inline constexpr std::size_t kSemanticPlyVertexBytes = 6 * 4 + 3 + 2 + 3 * 4;

/// An instance-level relationship: segment edges between two instances, merged.
struct InstanceRelationship {
    int subject = 0;  ///< instance id
    int object = 0;   ///< instance id
    int predicate = 0;
    float probability = 0.0f;  ///< the highest of the merged segment edges
};

/// Relationships between different instances, one per (subject, object, predicate), sorted.
std::vector<InstanceRelationship> InstanceRelationships(const ResultScene& scene);

}  // namespace sgf::exporter
