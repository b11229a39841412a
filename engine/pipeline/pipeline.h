#pragma once
/// The synchronous pipeline: one posed RGB-D frame in, the updated surfel map and scene graph
/// out. Deterministic and single-threaded; tests, `sgfusion run --sync`, `bench` and stepping in
/// the viewer use it directly (the threaded PipelineRunner wraps it).

#include "engine/core/rgbd_frame.h"
#include "engine/graph/scene_graph.h"
#include "engine/pipeline/pipeline_params.h"
#include "engine/pipeline/stage_timings.h"
#include "engine/recon/inseg.h"

namespace sgf::pipeline {

/// What one Step did.
struct StepResult {
    recon::FrameResult recon;  ///< reconstruction counts and stage times
    graph::GraphUpdate graph;  ///< nodes and edges that changed
    StageTimings timings;      ///< every stage but read_ms (the caller's), milliseconds
};

/// Reconstruction, then the graph layer, frame by frame.
class Pipeline {
public:
    explicit Pipeline(PipelineParams params = {});

    /// Processes one frame. Throws InputError when the frame is unusable (sizes, intrinsics).
    StepResult Step(const RgbdFrame& frame);

    const PipelineParams& params() const { return params_; }
    const recon::InSeg& inseg() const { return inseg_; }
    /// Ends the sequence after its last frame (recon::InSeg::FinishSequence) and updates the
    /// graph with the segments that removes. Stepping afterwards continues the sequence.
    graph::GraphUpdate FinishSequence();
    /// The segmented surfel map.
    const recon::SurfelMap& map() const { return inseg_.map(); }
    const graph::SceneGraph& graph() const { return graph_; }
    /// Mutable graph, for feeding bookkeeping (SceneGraph::MarkFed).
    graph::SceneGraph& graph() { return graph_; }
    /// Frames processed so far.
    int frames() const { return inseg_.frame_count(); }

private:
    PipelineParams params_;
    recon::InSeg inseg_;
    graph::SceneGraph graph_;
};

}  // namespace sgf::pipeline
