#pragma once
/// The files `sgfusion run --no-gnn` writes: segments.ply, graph.json, timing.json (formats in
/// docs/PIPELINE.md, "Outputs"), and an all-or-nothing writer for a set of files.

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/camera.h"
#include "engine/gnn/model.h"
#include "engine/graph/graph_sample.h"
#include "engine/graph/instances.h"
#include "engine/graph/label_completion.h"
#include "engine/graph/scene_graph.h"
#include "engine/io/gravity.h"
#include "engine/io/label_set.h"
#include "engine/pipeline/pipeline_params.h"
#include "engine/recon/surfel_map.h"

namespace sgf::pipeline {

/// Binary little-endian PLY of the stable surfels, vertex properties in the order of the
/// original inseg.ply: float x y z, int label, float nx ny nz, uchar red green blue, float
/// confidence, float radius (metres, world frame).
std::vector<std::uint8_t> SegmentsPly(const recon::SurfelMap& map);

/// Bytes per vertex of SegmentsPly.
inline constexpr std::size_t kSegmentsPlyVertexBytes = 3 * 4 + 4 + 3 * 4 + 3 + 4 + 4;

/// One fused update of a node: what graph.json's per-segment history lists.
struct NodeHistoryEntry {
    int frame = 0;             ///< frames processed when the prediction's inputs were taken
    int class_id = 0;          ///< argmax of the fused distribution after the update
    float probability = 0.0f;  ///< its fused probability
    float weight = 0.0f;       ///< fusion weight after the update
};

/// The network's beliefs about the graph, keyed by segment ids (what graph.json reports).
struct GraphPredictions {
    std::string model_id;
    float predicate_threshold = 0.5f;  ///< a predicate is listed when at least this probable
    /// How `instance` was formed from `same part` (at `predicate_threshold`).
    graph::InstanceRule instance_rule = graph::InstanceRule::kAverageLinkage;
    std::map<SegmentId, std::array<float, io::kNumClasses>> node_probs;
    std::map<SegmentId, float> node_weight;  ///< fusion weight (1 for a single prediction)
    std::map<std::pair<SegmentId, SegmentId>, std::array<float, io::kNumPredicates>> edge_probs;
    std::map<std::pair<SegmentId, SegmentId>, float> edge_weight;
    std::map<SegmentId, SegmentId> instance;   ///< segment -> instance id (a segment id)
    std::map<SegmentId, int> node_last_frame;  ///< frames processed at the last update
    std::map<SegmentId, std::vector<NodeHistoryEntry>> history;  ///< when recorded
    /// Segments the network did not predict that took a label from their neighbours
    /// (graph::CompleteLabels), and the radius used (0: completion off).
    std::map<SegmentId, graph::CompletedLabel> completed;
    float completion_radius_m = 0.0f;
};

/// Fills `p->completed` with graph::CompleteLabels over the stable surfels of `map` (segment
/// ids resolved by `resolve`), from the argmax class and instance of every predicted node.
void CompletePredictions(const recon::SurfelMap& map,
                         const std::function<SegmentId(SegmentId)>& resolve, float radius_m,
                         GraphPredictions* p);

/// Predictions of `model` output `p` for the graph of `sample`, with instances from `same part`.
GraphPredictions MakeGraphPredictions(
    const graph::GraphSample& sample, const gnn::Prediction& p, const std::string& model_id,
    float predicate_threshold = 0.5f,
    graph::InstanceRule instance_rule = graph::InstanceRule::kAverageLinkage);

/// The network's predictions for the current graph of `pipe` (nodes with enough stable
/// surfels, `model.config().points` sampled points each, a fixed sampling seed).
GraphPredictions PredictGraph(const recon::SurfelMap& map, const graph::SceneGraph& graph,
                              const gnn::Model& model);

/// graph.json text: scan id, frames processed, parameters, segments with their properties and
/// neighbour edges with the 11-d descriptor of from -> to. Without predictions one entry per
/// neighbour pair (from < to); with them one entry per direction, class and predicate
/// distributions, fusion weights, instances and the label sets (docs/FORMATS.md). With `world`,
/// a `world` object says how the source turned the input poses (gravity alignment); with
/// `trajectory`, the camera pose of every processed frame.
std::string GraphJson(const graph::SceneGraph& graph, const PipelineParams& params,
                      const std::string& scan_id, int frames_processed, int indent = 1,
                      const GraphPredictions* predictions = nullptr,
                      const io::GravityAlignment* world = nullptr,
                      const std::vector<Pose>* trajectory = nullptr);

/// The scan id of a sequence path: its last component without a trailing slash or extension.
std::string ScanIdFromPath(const std::string& path);

/// Writes every (path, bytes) pair or none (io::WriteFilesAtomic). Throws OutputError naming the
/// file.
void WriteFilesAtomic(const std::vector<std::pair<std::string, std::vector<std::uint8_t>>>& files);

/// Creates `dir` (and parents) and checks that a file can be created in it (io::PrepareOutputDir).
/// Throws OutputError.
void PrepareOutputDir(const std::string& dir);

}  // namespace sgf::pipeline
