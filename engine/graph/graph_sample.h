#pragma once
/// The network's view of a scene graph, free of LibTorch: per node a point sample and geometric
/// features, per directed edge the 11-d descriptor, and (for training and evaluation) the
/// ground-truth labels. Also the binary cache format of extracted training graphs.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/ids.h"
#include "engine/graph/edge_descriptor.h"
#include "engine/graph/scene_graph.h"
#include "engine/recon/surfel_map.h"

namespace sgf::graph {

/// Channels stored per sampled point: world xyz (metres), rgb in [0,1], unit normal.
inline constexpr int kPointChannels = 9;
/// Geometric node features: std (3, m), log bbox size (3), log volume, log max length.
inline constexpr int kNodeGeometrySize = 8;
/// Ground-truth class of a node that matches no instance (ignored by losses and metrics).
inline constexpr int kUnknownClass = -1;

/// One graph: nodes are segments with at least `min_surfels` stable surfels, edges are the
/// neighbour pairs between them in both directions.
struct GraphSample {
    std::string scan_id;
    int frame = 0;                       ///< frames processed when the graph was taken
    int points_per_node = 0;             ///< P
    std::vector<SegmentId> node_ids;     ///< N segment ids, ascending
    std::vector<int> node_surfels;       ///< stable surfels per node
    std::vector<float> points;           ///< N x P x kPointChannels, world frame
    std::vector<float> node_geometry;    ///< N x kNodeGeometrySize
    std::vector<int> edge_from;          ///< E node indices
    std::vector<int> edge_to;            ///< E node indices
    std::vector<float> edge_descriptor;  ///< E x kEdgeDescriptorSize (from -> to)

    // Ground truth (empty when unlabelled).
    std::vector<int> node_class;                ///< N class ids or kUnknownClass
    std::vector<std::uint32_t> node_instance;   ///< N instance ids, 0 when unmatched
    std::vector<std::uint8_t> edge_predicates;  ///< E x kNumPredicates multi-hot; edges with an
                                                ///< unmatched end carry kEdgeIgnored in slot 0

    // Surfel-level ground truth of the map the graph was taken from (evaluation: semantic mIoU
    // and panoptic quality). Empty when not recorded.
    std::vector<std::int32_t> surfel_segment;    ///< segment label of each stable surfel
    std::vector<std::uint32_t> surfel_instance;  ///< its GT instance, 0 when off the GT surface
    std::vector<float> surfel_position;  ///< 3 per surfel (world, metres), or empty (then the
                                         ///< nearest-neighbour panoptic figures are not scored)
    std::vector<int> instance_class;     ///< class id by GT instance id (0: unused)

    std::size_t nodes() const { return node_ids.size(); }
    std::size_t edges() const { return edge_from.size(); }
    bool labelled() const { return !node_class.empty(); }
};

/// Marks an edge whose labels are unknown (an end matches no instance).
inline constexpr std::uint8_t kEdgeIgnored = 255;

/// Node geometry features of `p` (sides clamped to `min_extent_m`).
std::array<float, kNodeGeometrySize> NodeGeometry(const SegmentProperties& p, float min_extent_m);

/// Builds the sample of the current graph: nodes with at least graph.params().min_surfels
/// stable surfels (all nodes when `all_nodes`), `points_per_node` sampled surfels each
/// (deterministic in `seed`).
GraphSample BuildGraphSample(const recon::SurfelMap& map, const SceneGraph& graph,
                             int points_per_node, std::uint64_t seed, bool all_nodes = false);

/// The node part of a sample (ids, surfel counts, points, geometry; no edges) for the nodes
/// `ids` of `graph` (ids that are not nodes or have no stable surfel are left out), sampled as
/// BuildGraphSample does. The inputs of an incremental prediction update.
GraphSample BuildNodeSamples(const recon::SurfelMap& map, const SceneGraph& graph,
                             const std::vector<SegmentId>& ids, int points_per_node,
                             std::uint64_t seed);

/// A copy of `s` that keeps about `share` of its neighbour pairs (both directions of a pair stay
/// or go together), chosen by a hash of the pair's segment ids and `seed` (the paper's "50% of
/// edges" evaluation).
GraphSample SubsampleEdges(const GraphSample& s, double share, std::uint64_t seed);

/// Writes graphs to `path` atomically in the project's binary cache format (versioned, little
/// endian). Throws OutputError.
void WriteGraphSamples(const std::string& path, const std::vector<GraphSample>& graphs);
/// Reads a cache file. Throws InputError naming the file on a truncated, foreign or
/// inconsistent file.
std::vector<GraphSample> ReadGraphSamples(const std::string& path);

}  // namespace sgf::graph
