#pragma once
/// The viewer's engine thread: owns the frame source and the online pipeline (PipelineRunner in
/// sync mode: the network inline on its feature cache, fused predictions, as `run --sync`),
/// plays, steps and seeks (deterministic replay from runner checkpoints) and publishes
/// immutable SceneSnapshots. The UI thread only sends commands and reads the latest snapshot.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "engine/gnn/model.h"
#include "engine/graph/label_completion.h"
#include "engine/io/frame_source.h"
#include "engine/pipeline/pipeline_params.h"
#include "engine/pipeline/scene_snapshot.h"

namespace sgf::ui {

/// Lays out the graph panel of `snap` (its predicted nodes and their edges) with Graphviz,
/// starting from `previous` positions (points) and, for new nodes, from their centroids
/// projected along the axis in which they spread least.
void AddGraphLayout(pipeline::SceneSnapshot& snap,
                    const std::map<SegmentId, Eigen::Vector2f>& previous = {});

/// What the engine runs.
struct EngineOptions {
    std::string path;                         ///< sequence folder or file
    io::SourceOptions source;                 ///< stride, range, depth limits
    pipeline::PipelineParams params;          ///< the pipeline's parameters
    std::shared_ptr<const gnn::Model> model;  ///< null: no predictions
    int checkpoint_every = 60;                ///< frames between pipeline checkpoints
    int max_checkpoints = 16;                 ///< oldest beyond this are thinned out
    double frames_per_second = 30.0;          ///< playback speed, 0: as fast as possible
    bool graph_layout = true;                 ///< compute the graph panel's 2D layout
    /// Label completion radius (pipeline::OnlineParams::completion_radius_m); 0: off.
    float completion_radius_m = graph::kCompletionRadiusM;
};

/// The engine thread. Commands are asynchronous and cheap; the state they lead to is
/// deterministic: at rest on frame N the snapshot is the online pipeline after frames 0..N
/// with its fused predictions (what `run --sync` writes after those frames).
class EngineWorker {
public:
    /// Opens the source (throws InputError on a bad path) and starts the thread, paused before
    /// the first frame.
    explicit EngineWorker(EngineOptions options);
    ~EngineWorker();
    EngineWorker(const EngineWorker&) = delete;
    EngineWorker& operator=(const EngineWorker&) = delete;

    void Play();
    void Pause();
    /// Processes `n` more frames, then pauses.
    void Step(int n);
    /// Goes to source position `frame` (clamped) and pauses.
    void Seek(int frame);
    /// Playback speed in frames per second, 0: as fast as possible.
    void SetSpeed(double frames_per_second);
    /// Writes the current state into folder `dir` on the engine thread: graph.json, and with
    /// `full` also segments.ply and the export set (scene.glb, graph.svg, ...). The outcome is
    /// reported by TakeMessage().
    void RequestExport(const std::string& dir, bool full);
    /// The last export's one-line outcome, then "" until the next.
    std::string TakeMessage();

    /// The latest published snapshot (never null: an empty one before the first frame).
    std::shared_ptr<const pipeline::SceneSnapshot> Latest() const;
    /// Frames of the source.
    std::size_t total_frames() const { return total_; }
    bool playing() const;
    /// True when no frame, prediction or publication is pending (paused at the target, or at
    /// the end of the sequence).
    bool Idle() const;
    /// The last error of the engine thread ("" when none); the thread stops on an error.
    std::string Error() const;
    /// Frames processed per second over the last second of playing.
    double EngineFps() const { return engine_fps_.load(); }
    /// Frames read and processed since the start (replays included).
    long long FramesProcessed() const { return processed_total_.load(); }

private:
    struct State;
    void Run();
    std::string Export(const std::string& dir, bool full);

    EngineOptions options_;
    std::size_t total_ = 0;
    std::unique_ptr<State> state_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::shared_ptr<const pipeline::SceneSnapshot> latest_;
    int target_ = -1;           // source position to reach (guarded by mutex_)
    bool playing_ = false;      // guarded by mutex_
    bool busy_ = false;         // work in flight (guarded by mutex_)
    bool stop_ = false;         // guarded by mutex_
    double speed_fps_ = 30.0;   // guarded by mutex_
    std::string error_;         // guarded by mutex_
    std::string export_dir_;    // pending export, "" none (guarded by mutex_)
    bool export_full_ = false;  // guarded by mutex_
    std::string message_;       // guarded by mutex_
    std::atomic<double> engine_fps_{0.0};
    std::atomic<long long> processed_total_{0};
    std::thread thread_;
};

}  // namespace sgf::ui
