#pragma once
/// The scene graph of the segments, kept up to date from InSeg's segment events: node
/// properties (recomputed only for segments that changed), neighbour edges (re-checked only for
/// them, through a grid) and the update scheduler. Synchronous and single-threaded.

#include <cstdint>
#include <map>
#include <vector>

#include "engine/core/ids.h"
#include "engine/graph/edge_descriptor.h"
#include "engine/graph/graph_params.h"
#include "engine/graph/neighbour_graph.h"
#include "engine/graph/segment_properties.h"
#include "engine/graph/update_scheduler.h"
#include "engine/recon/inseg.h"
#include "engine/recon/segment_event.h"
#include "engine/recon/surfel_map.h"

namespace sgf::graph {

/// What one ApplyFrame call changed.
struct GraphUpdate {
    std::vector<SegmentId> added;     ///< new nodes, ascending
    std::vector<SegmentId> updated;   ///< existing nodes whose properties were recomputed
    std::vector<SegmentId> removed;   ///< nodes gone (merged away, emptied, or no stable surfel)
    std::vector<SegmentPair> merged;  ///< (merged-away segment, survivor) in event order
    bool edges_changed = false;       ///< some neighbour edge appeared or disappeared
    double properties_ms = 0.0;       ///< wall-clock time of the property stage, milliseconds
    double neighbours_ms = 0.0;       ///< wall-clock time of the neighbour stage, milliseconds
};

/// Nodes = segments with at least one stable surfel; edges = neighbouring nodes.
class SceneGraph {
public:
    explicit SceneGraph(const GraphParams& params = {});

    /// Applies the events of one frame of `map`; `frame` is the frame counter (frames processed
    /// before this one, as recon::FrameResult::frame_counter). Segments named by an event (and
    /// merge survivors) are recomputed; others keep their properties and edges.
    GraphUpdate ApplyFrame(const recon::SurfelMap& map,
                           const std::vector<recon::SegmentEvent>& events, int frame);
    /// ApplyFrame with the map and events of InSeg's last frame.
    GraphUpdate ApplyFrame(const recon::InSeg& inseg);
    /// Forgets everything and rebuilds every node and edge from `map` (the reference the
    /// incremental update is tested against; also recovers from missed events).
    void Rebuild(const recon::SurfelMap& map, int frame);

    const GraphParams& params() const { return params_; }
    /// Nodes by segment id.
    const std::map<SegmentId, SegmentProperties>& nodes() const { return nodes_; }
    /// The node of `id`, nullptr when absent.
    const SegmentProperties* Node(SegmentId id) const;
    /// Neighbour edges, `a < b`, ascending.
    std::vector<SegmentPair> Edges() const { return neighbours_.Edges(); }
    const NeighbourGraph& neighbours() const { return neighbours_; }
    /// Descriptor of the directed edge a -> b (both must be nodes).
    EdgeDescriptor Descriptor(SegmentId a, SegmentId b) const;

    /// Nodes due for prediction at the last applied frame, ascending.
    std::vector<SegmentId> DueSegments() const { return scheduler_.Due(frame_); }
    /// Records that `ids` were fed to the network at frame counter `frame`.
    void MarkFed(const std::vector<SegmentId>& ids, int frame) { scheduler_.MarkFed(ids, frame); }
    const UpdateScheduler& scheduler() const { return scheduler_; }

    /// Bumped whenever a node is added or removed or an edge changes (not for property-only
    /// changes): results computed for an older version may refer to stale structure.
    std::uint64_t version() const { return version_; }
    /// Frame counter of the last ApplyFrame or Rebuild, -1 before any.
    int frame() const { return frame_; }

private:
    void UpdateNodes(const std::vector<SegmentProperties>& props, GraphUpdate* update);
    void UpdateEdges(const GraphUpdate& update, GraphUpdate* out);

    GraphParams params_;
    std::map<SegmentId, SegmentProperties> nodes_;
    NeighbourGraph neighbours_;
    UpdateScheduler scheduler_;
    std::uint64_t version_ = 0;
    int frame_ = -1;
};

}  // namespace sgf::graph
