#pragma once
/// The online pipeline (the paper's Sec. 3.2-3.3): reconstruction in the caller's thread, the
/// scene graph network in its own thread on a per-layer feature cache (gnn::IncrementalPredictor),
/// predictions fused over time and `same part` components turned into stable instances.
///
/// Threads: Step() reconstructs the frame, merges the worker's finished result (nodes merged or
/// removed since the worker took its input are skipped: their graph version no longer matches),
/// and, when the worker is idle and something changed, copies the inputs of the next update
/// (samples of the due segments, the edge list) and hands them over. The worker therefore always
/// starts from the latest graph state (latest wins) and reconstruction only waits for the copy
/// and the merge. With `sync` the update runs inline in Step: deterministic.

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include "engine/gnn/incremental.h"
#include "engine/gnn/model.h"
#include "engine/graph/fusion.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/run_outputs.h"

namespace sgf::pipeline {

/// Policy of the online prediction.
struct OnlineParams {
    bool sync = false;                 ///< run each update inline in Step (deterministic)
    graph::FusionParams fusion;        ///< temporal fusion (enabled, weight cap)
    float predicate_threshold = 0.5f;  ///< predicates listed, instances joined, from this on
    graph::InstanceRule instance_rule = graph::InstanceRule::kAverageLinkage;
    std::uint64_t sample_seed = 7;  ///< point sampling (as PredictGraph)
    bool history = false;           ///< record every node's fused class after each update
    /// Label completion radius (graph::CompleteLabels), metres; 0: segments the network did not
    /// see stay unlabelled.
    float completion_radius_m = graph::kCompletionRadiusM;
    /// When several runners share one model (batch export's jobs), each update holds this.
    std::mutex* model_mutex = nullptr;
};

/// One prediction update as the runner saw it.
struct GnnUpdateRecord {
    int frame = 0;           ///< frames processed when its inputs were taken
    int merged_at = 0;       ///< frames processed when its result was merged
    double copy_ms = 0.0;    ///< taking the inputs (blocks reconstruction)
    double merge_ms = 0.0;   ///< fusing the result (blocks reconstruction)
    int discarded = 0;       ///< nodes and edges dropped as stale at the merge
    gnn::UpdateStats stats;  ///< what the worker computed
};

/// The inputs of an update for the graph of `pipe`: every node with enough stable surfels,
/// fresh samples of `fed` (those of them that are such nodes), every directed neighbour edge
/// between the nodes with its current descriptor.
gnn::UpdateInput BuildUpdateInput(const Pipeline& pipe, const std::vector<SegmentId>& fed,
                                  int points_per_node, std::uint64_t seed);

class PipelineRunner {
public:
    /// `model` may be null (no predictions); it must outlive the runner.
    PipelineRunner(PipelineParams params, const gnn::Model* model, OnlineParams online = {});
    ~PipelineRunner();
    PipelineRunner(const PipelineRunner&) = delete;
    PipelineRunner& operator=(const PipelineRunner&) = delete;

    /// Processes one frame (see the file comment). Rethrows an error of the worker.
    StepResult Step(const RgbdFrame& frame);
    /// Ends the sequence after its last frame (Pipeline::FinishSequence); call Finish next, so
    /// that the predictions follow the graph without the segments this removes.
    void FinishSequence();
    /// Waits for the worker, merges its result, then predicts whatever is still due or changed
    /// in the current graph and merges that too: afterwards every node of the graph the network
    /// sees has a prediction of its latest inputs.
    void Finish();

    const Pipeline& pipeline() const { return pipe_; }
    const OnlineParams& online() const { return online_; }
    bool has_model() const { return model_ != nullptr; }
    /// The fused predictions and instances of the nodes and edges of the current graph. Call
    /// from the thread that steps.
    /// With `complete`, segments the network did not see are labelled by completion
    /// (OnlineParams::completion_radius_m); without, `completed` stays empty (cheaper).
    GraphPredictions Predictions(bool complete = true) const;
    /// Every update merged so far, in order.
    const std::vector<GnnUpdateRecord>& updates() const { return updates_; }
    /// The whole network over the worker's cached graph state from scratch (waits for the
    /// worker first): the reference an incremental update is compared with (bench).
    gnn::UpdateOutput RecomputeCached();
    /// The worker's current cached outputs (waits for the worker first).
    gnn::UpdateOutput CachedOutputs();

    /// Everything the runner knows, copied (the viewer's seek checkpoints): restoring it and
    /// stepping on gives what stepping on from the saved moment gave, in sync mode exactly.
    struct Checkpoint;
    /// Waits for the worker first.
    std::shared_ptr<const Checkpoint> Save();
    /// Goes back to `checkpoint` (from this runner or one with the same parameters and model).
    void Restore(const Checkpoint& checkpoint);

private:
    void Worker();
    /// Fusion and the worker's bookkeeping for a graph change: merged distributions combine;
    /// segments merged or removed while an update runs make its result stale for them.
    void NoteGraphChanges(const graph::GraphUpdate& g);
    void WaitIdle();
    /// Merges a finished result, if any. Call with the worker idle or from Step.
    void CollectResult();
    void MergeOutput(const gnn::UpdateOutput& out, GnnUpdateRecord record);
    /// Takes the inputs of the next update and starts it (inline when sync). Returns false when
    /// nothing changed since the last one or the worker is busy.
    bool StartUpdate();
    void UpdateInstances();
    /// The predictor's update, holding OnlineParams::model_mutex when given.
    gnn::UpdateOutput RunPredictor(const gnn::UpdateInput& in);

    PipelineParams params_;
    Pipeline pipe_;
    const gnn::Model* model_;
    OnlineParams online_;
    std::unique_ptr<gnn::IncrementalPredictor> predictor_;
    graph::PredictionFusion fusion_;
    graph::InstanceTracker tracker_;
    std::map<SegmentId, SegmentId> instance_;
    std::map<SegmentId, std::vector<NodeHistoryEntry>> history_;
    std::vector<GnnUpdateRecord> updates_;

    // Stepping-thread bookkeeping.
    std::set<SegmentId> predictor_nodes_;  ///< the nodes of the last update's input
    std::set<SegmentId> force_feed_;       ///< merge survivors since the last update
    std::set<SegmentId> stale_;            ///< merged or removed while an update was running
    std::uint64_t last_version_ = ~0ull;   ///< graph version of the last update's input
    double pending_copy_ms_ = 0.0;

    // Shared with the worker (guarded by mutex_).
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<gnn::UpdateInput> request_;
    std::optional<gnn::UpdateOutput> result_;
    bool busy_ = false;
    bool stop_ = false;
    std::exception_ptr error_;
    std::thread worker_;
};

}  // namespace sgf::pipeline
