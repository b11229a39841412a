#pragma once
/// What `sgfusion export` works from: the files of a result folder (segments.ply and graph.json as
/// `sgfusion run` writes them; docs/FORMATS.md, "Outputs") read back as plain data, with or
/// without predictions. Exporting from files keeps export decoupled from the pipeline.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/image.h"

namespace sgf::io {
class PlyFile;
}  // namespace sgf::io

namespace sgf::exporter {

/// Class name of a segment without a prediction.
inline constexpr std::string_view kUnknownClass = "unknown";
/// Display colour of kUnknownClass (grey).
inline constexpr Rgb8 kUnknownColor{160, 160, 160};
/// A predicate counts as predicted when its probability reaches this, where graph.json has
/// probabilities but no `predicates` list nor `predicate_threshold`.
inline constexpr float kPredicateThreshold = 0.5f;

/// The stable surfels of segments.ply, one entry per vertex.
struct Surfels {
    std::vector<Eigen::Vector3f> positions_m;  ///< world frame, metres
    std::vector<Eigen::Vector3f> normals;      ///< world frame (unit as written)
    std::vector<Rgb8> colors;                  ///< observed colour, sRGB
    std::vector<int> labels;                   ///< segment id, 0 = in no segment
    std::vector<float> radii_m;                ///< disc radius, metres
    std::size_t size() const { return positions_m.size(); }
};

/// One graph node (segment) of graph.json.
struct SegmentRecord {
    int id = 0;
    int surfels = 0;  ///< surfel count graph.json gives
    Eigen::Vector3f centroid_m = Eigen::Vector3f::Zero();
    Eigen::Vector3f bbox_min_m = Eigen::Vector3f::Zero();
    Eigen::Vector3f bbox_max_m = Eigen::Vector3f::Zero();
    Eigen::Vector3f std_m = Eigen::Vector3f::Zero();  ///< per-axis std (zero when not given)
    std::string class_name{kUnknownClass};            ///< predicted class, or kUnknownClass
    int class_id = -1;               ///< index in ResultScene::class_names, -1: unknown
    std::vector<float> class_probs;  ///< fused distribution in class order; empty: none
    float fusion_weight = 0.0f;      ///< fusion weight of the prediction, 0 without
    int instance = 0;                ///< id of the instance it belongs to
    /// Where the class came from: "network" (a prediction), "completion" (taken from the
    /// predicted segments next to it, graph.json `completed_from`), empty: not given.
    std::string label_source;
    int completed_from = 0;        ///< the predicted segment a completed label came from, 0: none
    float completed_share = 0.0f;  ///< share of its surfels that voted for that label
};

/// One directed edge of graph.json (from -> to; predicates read "from PREDICATE to").
struct EdgeRecord {
    int from = 0;
    int to = 0;
    std::vector<float> predicate_probs;  ///< fused probabilities in predicate order; empty: none
    std::vector<int> predicates;         ///< predicted predicate ids, ascending
    float fusion_weight = 0.0f;          ///< 0 without a prediction
};

/// An object instance: segments joined by "same part" (or one segment alone).
struct InstanceRecord {
    int id = 0;
    std::string class_name{kUnknownClass};
    int class_id = -1;          ///< index in ResultScene::class_names, -1: unknown
    std::vector<int> segments;  ///< member segment ids, ascending, never empty
};

/// A predicted relationship between two segments: `subject PREDICATE object`.
struct Relationship {
    int subject = 0;           ///< segment id
    int object = 0;            ///< segment id
    int predicate = 0;         ///< predicate id
    float probability = 0.0f;  ///< of this predicate
    const EdgeRecord* edge = nullptr;
};

/// A result folder read back.
struct ResultScene {
    std::string scan_id;
    std::string source;  ///< the source sequence (graph.json `source`, else the scan id)
    std::string model;   ///< id of the model that predicted, empty: none ran
    int frames = 0;      ///< frames processed
    float predicate_threshold = kPredicateThreshold;  ///< graph.json `predicate_threshold`
    std::vector<std::string> class_names;      ///< graph.json `labels`, else the built-in set
    std::vector<std::string> predicate_names;  ///< graph.json `labels`, else the built-in set
    std::vector<SegmentRecord> segments;       ///< ascending id
    std::vector<EdgeRecord> edges;             ///< file order
    std::vector<InstanceRecord> instances;     ///< ascending id; every segment in exactly one
    std::vector<Eigen::Matrix4d> trajectory;   ///< T_camera_to_world (metres); may be empty
    Surfels surfels;

    /// True when any segment or edge carries predicted probabilities.
    bool HasPredictions() const;
    /// The segment with id `id`, or nullptr.
    const SegmentRecord* FindSegment(int id) const;
    /// The instance with id `id`, or nullptr.
    const InstanceRecord* FindInstance(int id) const;
    /// Display colour of class `class_id` (-1: kUnknownColor): the ScanNet palette by name,
    /// for names outside it a fixed colour derived from the name.
    Rgb8 ClassColor(int class_id) const;
    /// Name of class `class_id`, kUnknownClass for -1.
    std::string ClassName(int class_id) const;
    /// Every predicted relationship, edge by edge in file order, predicates ascending.
    std::vector<Relationship> Relationships() const;
    /// Indices into `surfels` of each segment, by position in `segments`; surfels whose label
    /// is 0 or names no segment are in `unassigned`.
    struct SurfelGroups {
        std::vector<std::vector<std::uint32_t>> by_segment;
        std::vector<std::uint32_t> unassigned;
    };
    SurfelGroups GroupSurfels() const;
};

/// Reads `dir`/segments.ply and `dir`/graph.json. Throws InputError naming the file and reason
/// (missing, not a PLY, malformed JSON, a missing or mistyped field, an inconsistency).
ResultScene ReadResultDir(const std::string& dir);

/// Parses graph.json text (`graph_name` labels errors) and segments.ply (`ply_name`).
ResultScene ParseResult(const std::string& graph_json, const std::string& graph_name,
                        const io::PlyFile& ply, const std::string& ply_name);

}  // namespace sgf::exporter
