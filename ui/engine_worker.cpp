#include "ui/engine_worker.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <exception>
#include <filesystem>
#include <limits>
#include <optional>
#include <utility>

#include "engine/export/export_set.h"
#include "engine/export/graph_layout.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/pipeline_runner.h"
#include "engine/pipeline/run_outputs.h"
#include "ui/scene_view.h"

namespace sgf::ui {
namespace {

using Clock = std::chrono::steady_clock;

/// While playing, label completion is redone at most this often (ms); at rest always.
constexpr double kCompletionEveryMs = 500.0;

double MsSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Start positions of new graph-panel nodes: centroids projected along the axis in which they
// spread least, 150 points per metre.
std::vector<exporter::LayoutNode> LayoutNodes(const pipeline::SceneSnapshot& snap) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f hi = -lo;
    for (const auto& [id, s] : snap.segments) {
        lo = lo.cwiseMin(s.properties.centroid_m);
        hi = hi.cwiseMax(s.properties.centroid_m);
    }
    int drop = 2;
    if (!snap.segments.empty()) (hi - lo).minCoeff(&drop);
    const int a = drop == 0 ? 1 : 0, b = drop == 2 ? 1 : 2;
    std::vector<exporter::LayoutNode> nodes;
    for (const auto& [id, s] : snap.segments) {
        if (!s.predicted) continue;
        const Eigen::Vector3f& c = s.properties.centroid_m;
        nodes.push_back({static_cast<int>(id.value()),
                         Eigen::Vector2f((c[a] - lo[a]) * 150.0f, (c[b] - lo[b]) * 150.0f)});
    }
    return nodes;
}

}  // namespace

void AddGraphLayout(pipeline::SceneSnapshot& snap,
                    const std::map<SegmentId, Eigen::Vector2f>& previous) {
    std::map<int, Eigen::Vector2f> start;
    for (const auto& [id, p] : previous) start[static_cast<int>(id.value())] = p;
    std::vector<std::pair<int, int>> edges;
    for (const pipeline::SnapshotEdge& e : snap.edges) {
        if (e.from < e.to) {
            edges.push_back({static_cast<int>(e.from.value()), static_cast<int>(e.to.value())});
        }
    }
    snap.graph_layout.clear();
    for (const auto& [id, p] : exporter::LayoutGraph(LayoutNodes(snap), edges, start)) {
        snap.graph_layout[SegmentId(id)] = p;
    }
}

// The online pipeline of `sgfusion run --sync`: the network inline, fused predictions, so the
// viewer shows what `run --sync` writes for the same frames.
std::unique_ptr<pipeline::PipelineRunner> MakeRunner(const EngineOptions& o) {
    pipeline::OnlineParams online;
    online.sync = true;
    online.history = true;
    online.completion_radius_m = o.completion_radius_m;
    return std::make_unique<pipeline::PipelineRunner>(o.params, o.model.get(), online);
}

// =============================================================================================
// Engine-thread state (touched only by the engine thread)
// =============================================================================================

struct EngineWorker::State {
    std::unique_ptr<io::FrameSource> source;
    std::unique_ptr<pipeline::PipelineRunner> runner;  // sync: deterministic replay
    const pipeline::Pipeline* pipe = nullptr;          // runner->pipeline()
    int done = -1;       // source position of the last processed frame
    bool ended = false;  // the runner's FinishSequence ran after the last frame
    std::vector<Pose> trajectory;
    std::optional<RgbdFrame> last_frame;
    pipeline::StageTimings timings;
    std::optional<pipeline::GraphPredictions> predictions;
    std::size_t predictions_updates = 0;  // runner updates merged when `predictions` was taken
    Clock::time_point completed_at;       // when its label completion was computed
    int completed_done = -1;              // `done` then
    int predicted_frame = -1;
    double gnn_ms = 0.0;
    std::map<SegmentId, Eigen::Vector2f> layout;
    struct Checkpoint {
        int done;
        std::shared_ptr<const pipeline::PipelineRunner::Checkpoint> runner;
        std::vector<Pose> trajectory;
    };
    std::deque<Checkpoint> checkpoints;
};

EngineWorker::EngineWorker(EngineOptions options)
    : options_(std::move(options)), state_(std::make_unique<State>()) {
    state_->source = io::OpenFrameSource(options_.path, options_.source);
    state_->runner = MakeRunner(options_);
    state_->pipe = &state_->runner->pipeline();
    total_ = state_->source->Size();
    speed_fps_ = options_.frames_per_second;
    latest_ = std::make_shared<pipeline::SceneSnapshot>();
    thread_ = std::thread([this] { Run(); });
}

EngineWorker::~EngineWorker() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void EngineWorker::Play() {
    std::lock_guard<std::mutex> lock(mutex_);
    playing_ = true;
    wake_.notify_all();
}

void EngineWorker::Pause() {
    std::lock_guard<std::mutex> lock(mutex_);
    playing_ = false;
    wake_.notify_all();
}

void EngineWorker::Step(int n) {
    std::lock_guard<std::mutex> lock(mutex_);
    playing_ = false;
    target_ = std::min(static_cast<int>(total_) - 1, std::max(target_, -1) + std::max(n, 0));
    busy_ = true;
    wake_.notify_all();
}

void EngineWorker::Seek(int frame) {
    std::lock_guard<std::mutex> lock(mutex_);
    playing_ = false;
    target_ = std::clamp(frame, 0, static_cast<int>(total_) - 1);
    busy_ = true;
    wake_.notify_all();
}

void EngineWorker::SetSpeed(double frames_per_second) {
    std::lock_guard<std::mutex> lock(mutex_);
    speed_fps_ = std::max(0.0, frames_per_second);
}

void EngineWorker::RequestExport(const std::string& dir, bool full) {
    std::lock_guard<std::mutex> lock(mutex_);
    export_dir_ = dir;
    export_full_ = full;
    busy_ = true;
    wake_.notify_all();
}

std::string EngineWorker::TakeMessage() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::exchange(message_, std::string());
}

std::shared_ptr<const pipeline::SceneSnapshot> EngineWorker::Latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
}

bool EngineWorker::playing() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return playing_;
}

bool EngineWorker::Idle() const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_.empty() || stop_) return true;
    const bool at_end = latest_->frame >= static_cast<int>(total_) - 1;
    return !busy_ && (!playing_ || at_end);
}

std::string EngineWorker::Error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
}

// =============================================================================================
// The engine thread
// =============================================================================================

std::string EngineWorker::Export(const std::string& dir, bool full) {
    State& s = *state_;
    try {
        pipeline::PrepareOutputDir(dir);
        const std::filesystem::path out(dir);
        // Taken afresh: while playing, the shown completion may be a few updates old.
        std::optional<pipeline::GraphPredictions> predictions;
        if (options_.model && s.done >= 0) predictions = s.runner->Predictions();
        const std::string json = pipeline::GraphJson(
            s.pipe->graph(), options_.params, pipeline::ScanIdFromPath(options_.path),
            s.pipe->frames(), 1, predictions ? &*predictions : nullptr, &s.source->Gravity(),
            &s.trajectory);
        std::vector<std::pair<std::string, std::vector<std::uint8_t>>> files = {
            {(out / "graph.json").string(), {json.begin(), json.end()}}};
        if (full)
            files.push_back(
                {(out / "segments.ply").string(), pipeline::SegmentsPly(s.pipe->map())});
        pipeline::WriteFilesAtomic(files);
        if (!full) return "wrote " + (out / "graph.json").string();
        exporter::ExportResult(dir, dir);
        return "wrote " + (out / "scene.glb").string() + " and the export set";
    } catch (const std::exception& e) {
        return std::string("export failed: ") + e.what();
    }
}

void EngineWorker::Run() {
    State& s = *state_;
    Clock::time_point last_publish = Clock::now() - std::chrono::hours(1);
    Clock::time_point next_frame_time = Clock::now();
    Clock::time_point fps_window = Clock::now();
    long long fps_frames = 0;
    try {
        while (true) {
            int target = 0;
            bool playing = false;
            double speed = 0.0;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                const int last = static_cast<int>(total_) - 1;
                wake_.wait(lock, [&] {
                    return stop_ || target_ != s.done || (playing_ && s.done < last) || busy_;
                });
                if (stop_) return;
                if (playing_) {
                    if (s.done >= last) {
                        playing_ = false;
                    } else {
                        target_ = s.done + 1;
                    }
                }
                if (!export_dir_.empty()) {
                    const std::string dir = std::exchange(export_dir_, std::string());
                    const bool full = export_full_;
                    lock.unlock();
                    const std::string message = Export(dir, full);
                    lock.lock();
                    message_ = message;
                    busy_ = target_ != s.done || playing_;
                    continue;
                }
                if (target_ == s.done && !busy_) continue;
                busy_ = true;
                target = target_;
                playing = playing_;
                speed = speed_fps_;
            }
            if (playing && speed > 0.0) {
                std::this_thread::sleep_until(next_frame_time);
                next_frame_time =
                    std::max(next_frame_time, Clock::now() - std::chrono::seconds(1)) +
                    std::chrono::microseconds(static_cast<long long>(1e6 / speed));
            } else {
                next_frame_time = Clock::now();
            }
            // Seeking back: restart from the newest checkpoint at or before the target.
            if (target < s.done) {
                while (!s.checkpoints.empty() && s.checkpoints.back().done > target) {
                    s.checkpoints.pop_back();
                }
                if (s.checkpoints.empty()) {
                    s.runner = MakeRunner(options_);
                    s.pipe = &s.runner->pipeline();
                    s.done = -1;
                    s.trajectory.clear();
                } else {
                    s.runner->Restore(*s.checkpoints.back().runner);
                    s.done = s.checkpoints.back().done;
                    s.trajectory = s.checkpoints.back().trajectory;
                }
                s.ended = false;
                s.predictions.reset();
                s.predicted_frame =
                    s.runner->updates().empty() ? -1 : s.runner->updates().back().merged_at - 1;
                s.last_frame.reset();
            }
            if (target > s.done) {
                const int next = s.done + 1;
                const Clock::time_point read_start = Clock::now();
                RgbdFrame frame = s.source->Read(static_cast<std::size_t>(next));
                const double read_ms = MsSince(read_start);
                const std::size_t updates_before = s.runner->updates().size();
                s.timings = s.runner->Step(frame).timings;
                if (s.runner->updates().size() > updates_before) {
                    s.gnn_ms = s.runner->updates().back().stats.total_ms;
                    s.predicted_frame = next;
                }
                s.timings.read_ms = read_ms;
                s.trajectory.push_back(frame.T_camera_to_world);
                s.last_frame = std::move(frame);
                s.done = next;
                ++processed_total_;
                ++fps_frames;
                if (MsSince(fps_window) > 1000.0) {
                    engine_fps_ = fps_frames * 1000.0 / MsSince(fps_window);
                    fps_window = Clock::now();
                    fps_frames = 0;
                }
                if ((s.done + 1) % options_.checkpoint_every == 0 &&
                    (s.checkpoints.empty() || s.checkpoints.back().done < s.done)) {
                    s.checkpoints.push_back({s.done, s.runner->Save(), s.trajectory});
                    // Keep memory bounded: drop every second old checkpoint.
                    if (static_cast<int>(s.checkpoints.size()) > options_.max_checkpoints) {
                        for (std::size_t k = 1; k < s.checkpoints.size() - 1; k += 1) {
                            s.checkpoints.erase(s.checkpoints.begin() + static_cast<long>(k));
                        }
                    }
                }
            }
            if (!s.ended && s.done == static_cast<int>(total_) - 1) {
                // After the last frame the map is the one `run` ends with (the fragments still
                // too young for the fragment rule dropped).
                s.runner->FinishSequence();
                s.ended = true;
            }
            if (playing && s.done >= static_cast<int>(total_) - 1) {
                // The end: playback stops and the last frame is a resting one (predicted).
                std::lock_guard<std::mutex> lock(mutex_);
                playing_ = false;
                playing = false;
            }
            const bool at_rest = s.done == target && !playing;
            // The runner predicts inline as frames are processed (what is due); at rest the
            // fused state is the one `run --sync` would have after these frames.
            const bool predict_now = options_.model && s.done >= 0 && s.predicted_frame == s.done;
            if (options_.model && s.done >= 0) {
                // The fused predictions change when an update merges: they are taken then and
                // at rest. Label completion (a few ms on a room) is redone at rest, when it is
                // what `run --sync` writes, and at most every kCompletionEveryMs while
                // playing; in between the last one is kept.
                const std::size_t updates = s.runner->updates().size();
                const bool complete =
                    !s.predictions || (at_rest ? s.completed_done != s.done
                                               : MsSince(s.completed_at) > kCompletionEveryMs);
                if (!s.predictions || updates != s.predictions_updates || (at_rest && complete)) {
                    pipeline::GraphPredictions p = s.runner->Predictions(complete);
                    if (complete) {
                        s.completed_at = Clock::now();
                        s.completed_done = s.done;
                    } else {
                        p.completed = std::move(s.predictions->completed);
                        p.completion_radius_m = s.predictions->completion_radius_m;
                    }
                    s.predictions = std::move(p);
                    s.predictions_updates = updates;
                }
            }
            if (at_rest || playing || predict_now || MsSince(last_publish) > 100.0) {
                pipeline::SnapshotContext ctx;
                ctx.frame = s.done;
                ctx.total_frames = total_;
                ctx.last_frame = s.last_frame ? &*s.last_frame : nullptr;
                ctx.trajectory = s.trajectory;
                ctx.timings = s.timings;
                ctx.gnn_ms = s.gnn_ms;
                ctx.predicted_frame = s.predicted_frame;
                std::shared_ptr<pipeline::SceneSnapshot> snap = pipeline::MakeSceneSnapshot(
                    *s.pipe, s.predictions ? &*s.predictions : nullptr, std::move(ctx));
                MakeDisplayImages(snap->images);
                if (options_.graph_layout && (predict_now || at_rest)) {
                    AddGraphLayout(*snap, s.layout);
                    s.layout = snap->graph_layout;
                }
                snap->graph_layout = s.layout;
                last_publish = Clock::now();
                std::lock_guard<std::mutex> lock(mutex_);
                latest_ = std::move(snap);
                if (s.done == target_ && (!playing_ || s.done >= static_cast<int>(total_) - 1)) {
                    busy_ = false;
                }
            }
        }
    } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = e.what();
        busy_ = false;
        playing_ = false;
    }
}

}  // namespace sgf::ui
