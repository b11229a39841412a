#pragma once
/// An immutable copy of what the viewer and the offscreen renderer show of a pipeline state:
/// stable surfels, graph nodes with their properties and predictions, neighbour edges, the
/// camera and its trajectory, stage times and the current frame's images. Built on the engine
/// thread, then shared read-only (`std::shared_ptr<const SceneSnapshot>`) with the UI thread,
/// which never touches the Pipeline.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/camera.h"
#include "engine/core/ids.h"
#include "engine/core/image.h"
#include "engine/core/rgbd_frame.h"
#include "engine/graph/segment_properties.h"
#include "engine/io/label_set.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/run_outputs.h"
#include "engine/pipeline/stage_timings.h"

namespace sgf::pipeline {

/// The stable surfels of the map, as parallel arrays.
struct SnapshotSurfels {
    std::vector<Eigen::Vector3f> positions;  ///< world, metres
    std::vector<Eigen::Vector3f> normals;    ///< world, unit length
    std::vector<Rgb8> colors;                ///< observed colour
    std::vector<float> radii_m;              ///< disc radius, metres
    std::vector<SegmentId> segments;         ///< resolved segment (after merges), 0 = none
    std::vector<std::int32_t> last_seen;     ///< frame counter when last fused
    std::size_t size() const { return positions.size(); }
};

/// One graph node (a segment with stable surfels) and what the network believes about it.
struct SnapshotSegment {
    graph::SegmentProperties properties;
    bool predicted = false;  ///< false: the network has not seen it
    /// Not predicted, but labelled by completion (class_id and instance from `completed_from`,
    /// graph::CompleteLabels); confidence and entropy stay 0.
    bool completed = false;
    SegmentId completed_from;   ///< the predicted segment the label came from
    float completed_share = 0;  ///< share of its surfels that voted for that label
    std::array<float, io::kNumClasses> class_probs{};  ///< fused distribution (when predicted)
    int class_id = -1;                                 ///< argmax of class_probs, -1: unknown
    float fusion_weight = 0.0f;                        ///< of the prediction, 0 without
    SegmentId instance;                                ///< instance (smallest member id); itself
    float confidence = 0.0f;  ///< probability of class_id, [0,1]; 0 without prediction
    float entropy = 0.0f;     ///< class entropy divided by log(kNumClasses), [0,1]
};

/// One directed neighbour edge; with predictions both directions are present.
struct SnapshotEdge {
    SegmentId from, to;
    bool predicted = false;
    std::array<float, io::kNumPredicates> probs{};  ///< predicate probabilities (when predicted)
    float fusion_weight = 0.0f;
};

/// The current frame as read, and the segmentation's view of it.
struct SnapshotFrameImages {
    ColorImage color;        ///< registered to depth
    DepthImage depth_m;      ///< metres, 0 invalid
    Image<int> segment_ids;  ///< working-level global segment per pixel, 0 none
    /// False-colour pictures of depth_m and segment_ids for display. A front end fills them on
    /// its engine thread so the drawing thread only uploads them; empty: not made yet.
    ColorImage depth_display;
    ColorImage segments_display;
};

/// Everything the viewer draws of one pipeline state. Plain data, no references into the engine.
struct SceneSnapshot {
    std::uint64_t serial = 0;      ///< unique per MakeSceneSnapshot call in a process, from 1
    int frame = -1;                ///< position of the current frame in the source, -1: none yet
    long long frame_index = -1;    ///< the current frame's index in its sequence
    std::size_t total_frames = 0;  ///< frames of the source
    int frames_processed = 0;      ///< Pipeline::frames()
    CameraIntrinsics intrinsics;   ///< of the current frame
    Pose T_camera_to_world = Pose::Identity();  ///< current camera, metres
    std::vector<Pose> trajectory;               ///< poses of the processed frames, in order
    SnapshotSurfels surfels;
    std::map<SegmentId, SnapshotSegment> segments;
    std::vector<SnapshotEdge> edges;  ///< ascending (from, to)
    std::string model_id;             ///< empty: no predictions
    float predicate_threshold = 0.5f;
    int predicted_frame = -1;     ///< source position the predictions were made at, -1: none
    std::size_t map_surfels = 0;  ///< all surfels of the map (stable or not)
    StageTimings timings;         ///< of the current frame's Step, milliseconds
    double gnn_ms = 0.0;          ///< of the last prediction, milliseconds
    SnapshotFrameImages images;
    /// 2D positions of the graph panel's nodes (points, Graphviz units), filled by the runner.
    std::map<SegmentId, Eigen::Vector2f> graph_layout;

    /// The node `id`, nullptr when absent.
    const SnapshotSegment* Segment(SegmentId id) const;
    /// The directed edge from -> to, nullptr when absent.
    const SnapshotEdge* Edge(SegmentId from, SegmentId to) const;
    /// The node with the most stable surfels (ties: smaller id), 0 when there is none.
    SegmentId LargestSegment() const;
};

/// What the pipeline does not know about the state it is in.
struct SnapshotContext {
    int frame = -1;                ///< source position of the last processed frame
    std::size_t total_frames = 0;  ///< frames of the source
    const RgbdFrame* last_frame =
        nullptr;                   ///< the last processed frame (images, pose); may be null
    std::vector<Pose> trajectory;  ///< poses so far
    StageTimings timings;          ///< of the last Step
    double gnn_ms = 0.0;           ///< of the last prediction
    int predicted_frame = -1;      ///< source position of `predictions`
};

/// Copies the state of `pipe` and `predictions` (may be null: none yet).
std::shared_ptr<SceneSnapshot> MakeSceneSnapshot(const Pipeline& pipe,
                                                 const GraphPredictions* predictions,
                                                 SnapshotContext context);

/// A finished run as its files keep it (segments.ply and graph.json, read back by the caller):
/// what MakeSceneSnapshot needs without a pipeline.
struct SavedScene {
    SnapshotSurfels surfels;  ///< stable surfels; last_seen may be empty (then all 0)
    std::vector<graph::SegmentProperties> nodes;
    std::vector<std::pair<SegmentId, SegmentId>> edges;  ///< directed neighbour edges, any order
    int frames = 0;                                      ///< frames the run processed
    std::vector<Pose> trajectory;                        ///< may be empty
};

/// The snapshot of the last state of a saved run, with `predictions` (may be null: none). The
/// current camera is the trajectory's last pose; without one, a level camera looking along the
/// diagonal of +x and +y in the z-up world that `run` writes its outputs in. No intrinsics, images
/// or timings.
std::shared_ptr<SceneSnapshot> MakeSceneSnapshot(SavedScene scene,
                                                 const GraphPredictions* predictions);

}  // namespace sgf::pipeline
