#include "engine/pipeline/pipeline_runner.h"

#include <algorithm>
#include <chrono>

#include "engine/graph/instances.h"
#include "engine/graph/segment_properties.h"

namespace sgf::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

template <std::size_t N>
int Argmax(const std::array<float, N>& row) {
    return static_cast<int>(std::max_element(row.begin(), row.end()) - row.begin());
}

/// The nodes the network sees: those with at least min_surfels stable surfels.
std::set<SegmentId> NetworkNodes(const graph::SceneGraph& g) {
    std::set<SegmentId> nodes;
    for (const auto& [id, p] : g.nodes()) {
        if (p.surfel_count >= g.params().min_surfels) nodes.insert(id);
    }
    return nodes;
}

}  // namespace

gnn::UpdateInput BuildUpdateInput(const Pipeline& pipe, const std::vector<SegmentId>& fed,
                                  int points_per_node, std::uint64_t seed) {
    const graph::SceneGraph& g = pipe.graph();
    gnn::UpdateInput in;
    in.graph_version = g.version();
    in.frame = pipe.frames();
    const std::set<SegmentId> nodes = NetworkNodes(g);
    in.nodes.assign(nodes.begin(), nodes.end());
    std::vector<SegmentId> feed;
    for (SegmentId id : fed) {
        if (nodes.count(id) > 0) feed.push_back(id);
    }
    in.fed = graph::BuildNodeSamples(pipe.map(), g, feed, points_per_node, seed);
    in.fed.frame = in.frame;
    for (const auto& [a, b] : g.Edges()) {
        if (nodes.count(a) == 0 || nodes.count(b) == 0) continue;
        for (const auto& e : {graph::SegmentPair{a, b}, graph::SegmentPair{b, a}}) {
            in.edges.push_back(e);
            const graph::EdgeDescriptor d = g.Descriptor(e.first, e.second);
            in.descriptors.insert(in.descriptors.end(), d.begin(), d.end());
        }
    }
    return in;
}

PipelineRunner::PipelineRunner(PipelineParams params, const gnn::Model* model, OnlineParams online)
    : params_(std::move(params)),
      pipe_(params_),
      model_(model),
      online_(online),
      fusion_(online.fusion) {
    if (model_ == nullptr) return;
    predictor_ = std::make_unique<gnn::IncrementalPredictor>(*model_);
    if (!online_.sync) worker_ = std::thread([this] { Worker(); });
}

PipelineRunner::~PipelineRunner() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    if (worker_.joinable()) worker_.join();
}

void PipelineRunner::Worker() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        wake_.wait(lock, [this] { return stop_ || request_.has_value(); });
        if (stop_) return;
        const gnn::UpdateInput in = std::move(*request_);
        request_.reset();
        lock.unlock();
        std::optional<gnn::UpdateOutput> out;
        std::exception_ptr error;
        try {
            out = RunPredictor(in);
        } catch (...) {
            error = std::current_exception();
        }
        lock.lock();
        result_ = std::move(out);
        if (error) error_ = error;
        busy_ = false;
        wake_.notify_all();
    }
}

gnn::UpdateOutput PipelineRunner::RunPredictor(const gnn::UpdateInput& in) {
    if (online_.model_mutex == nullptr) return predictor_->Update(in);
    std::lock_guard<std::mutex> lock(*online_.model_mutex);
    return predictor_->Update(in);
}

void PipelineRunner::WaitIdle() {
    if (online_.sync || !worker_.joinable()) return;
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [this] { return !busy_; });
}

StepResult PipelineRunner::Step(const RgbdFrame& frame) {
    StepResult r = pipe_.Step(frame);
    if (model_ == nullptr) return r;
    NoteGraphChanges(r.graph);
    CollectResult();
    StartUpdate();
    return r;
}

void PipelineRunner::FinishSequence() {
    const graph::GraphUpdate g = pipe_.FinishSequence();
    if (model_ != nullptr) NoteGraphChanges(g);
}

void PipelineRunner::NoteGraphChanges(const graph::GraphUpdate& g) {
    const bool running = !online_.sync && [&] {
        std::lock_guard<std::mutex> lock(mutex_);
        return busy_;
    }();
    for (const auto& [from, into] : g.merged) {
        fusion_.Merge(from, into);
        force_feed_.insert(into);
        if (running) stale_.insert({from, into});
    }
    if (running) stale_.insert(g.removed.begin(), g.removed.end());
}

void PipelineRunner::Finish() {
    if (model_ == nullptr) return;
    WaitIdle();
    CollectResult();
    if (StartUpdate()) {
        WaitIdle();
        CollectResult();
    }
}

void PipelineRunner::CollectResult() {
    std::optional<gnn::UpdateOutput> out;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (error_) {
            const std::exception_ptr e = error_;
            error_ = nullptr;
            std::rethrow_exception(e);
        }
        if (busy_ || !result_) return;
        out = std::move(result_);
        result_.reset();
    }
    GnnUpdateRecord record;
    record.copy_ms = pending_copy_ms_;
    MergeOutput(*out, record);
    stale_.clear();
}

void PipelineRunner::MergeOutput(const gnn::UpdateOutput& out, GnnUpdateRecord record) {
    const auto start = Clock::now();
    const graph::SceneGraph& g = pipe_.graph();
    // Merge only what still refers to the same graph: skip nodes merged or removed meanwhile.
    const bool same_version = out.graph_version == g.version();
    const auto valid = [&](SegmentId id) {
        return same_version || (stale_.count(id) == 0 && g.Node(id) != nullptr);
    };
    // The segment's size now: what the prediction saw, give or take the frames it took.
    const auto Surfels = [&](SegmentId id) {
        const auto* node = g.Node(id);
        return node != nullptr ? node->surfel_count : 0;
    };
    for (std::size_t i = 0; i < out.nodes.size(); ++i) {
        if (!valid(out.nodes[i])) {
            ++record.discarded;
            continue;
        }
        fusion_.AddNode(out.nodes[i], out.class_probs.data() + i * io::kNumClasses, out.frame,
                        Surfels(out.nodes[i]));
        if (online_.history) {
            const graph::FusedClasses& f = fusion_.nodes().at(out.nodes[i]);
            const int top = Argmax(f.probs);
            history_[out.nodes[i]].push_back(
                {out.frame, top, f.probs[static_cast<std::size_t>(top)], f.weight});
        }
    }
    for (std::size_t k = 0; k < out.edges.size(); ++k) {
        if (!valid(out.edges[k].first) || !valid(out.edges[k].second)) {
            ++record.discarded;
            continue;
        }
        fusion_.AddEdge(out.edges[k], out.predicate_probs.data() + k * io::kNumPredicates,
                        out.frame,
                        std::min(Surfels(out.edges[k].first), Surfels(out.edges[k].second)));
    }
    // The fused state follows the current graph.
    const std::set<SegmentId> nodes = NetworkNodes(g);
    std::set<graph::SegmentPair> edges;
    for (const auto& [a, b] : g.Edges()) {
        edges.insert({a, b});
        edges.insert({b, a});
    }
    fusion_.Retain(nodes, edges);
    UpdateInstances();
    record.frame = out.frame;
    record.merged_at = pipe_.frames();
    record.stats = out.stats;
    record.merge_ms = MsSince(start);
    updates_.push_back(record);
}

bool PipelineRunner::StartUpdate() {
    if (!online_.sync) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (busy_ || result_) return false;
    }
    const auto start = Clock::now();
    graph::SceneGraph& g = pipe_.graph();
    std::set<SegmentId> fed(force_feed_.begin(), force_feed_.end());
    for (SegmentId id : g.DueSegments()) fed.insert(id);
    for (SegmentId id : NetworkNodes(g)) {
        if (predictor_nodes_.count(id) == 0) fed.insert(id);
    }
    if (fed.empty() && g.version() == last_version_) return false;
    gnn::UpdateInput in = BuildUpdateInput(pipe_, {fed.begin(), fed.end()}, model_->config().points,
                                           online_.sample_seed);
    g.MarkFed(in.fed.node_ids, g.frame());
    predictor_nodes_ = {in.nodes.begin(), in.nodes.end()};
    force_feed_.clear();
    last_version_ = in.graph_version;
    pending_copy_ms_ = MsSince(start);
    if (online_.sync) {
        GnnUpdateRecord record;
        record.copy_ms = pending_copy_ms_;
        MergeOutput(RunPredictor(in), record);
        return true;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        request_ = std::move(in);
        busy_ = true;
    }
    wake_.notify_all();
    return true;
}

void PipelineRunner::UpdateInstances() {
    std::vector<SegmentId> ids;
    std::vector<int> top;
    std::map<SegmentId, int> index;
    for (const auto& [id, f] : fusion_.nodes()) {
        index[id] = static_cast<int>(ids.size());
        ids.push_back(id);
        top.push_back(Argmax(f.probs));
    }
    std::vector<graph::SamePartEdge> same_part;
    for (const auto& [key, f] : fusion_.edges()) {
        const auto a = index.find(key.first), b = index.find(key.second);
        if (a == index.end() || b == index.end()) continue;
        same_part.push_back({a->second, b->second, f.probs[io::kSamePart]});
    }
    const std::vector<SegmentId> component = graph::InstancesFromSamePart(
        ids, top, same_part, online_.predicate_threshold, online_.instance_rule);
    std::map<SegmentId, SegmentId> components;
    std::map<SegmentId, int> surfels;
    std::set<SegmentId> alive;
    for (std::size_t i = 0; i < ids.size(); ++i) components[ids[i]] = component[i];
    for (const auto& [id, p] : pipe_.graph().nodes()) {
        alive.insert(id);
        surfels[id] = p.surfel_count;
    }
    instance_ = tracker_.Assign(components, surfels, alive);
}

GraphPredictions PipelineRunner::Predictions(bool complete) const {
    GraphPredictions p;
    if (model_ == nullptr) return p;
    p.model_id = model_->id();
    p.predicate_threshold = online_.predicate_threshold;
    p.instance_rule = online_.instance_rule;
    const graph::SceneGraph& g = pipe_.graph();
    for (const auto& [id, f] : fusion_.nodes()) {
        if (g.Node(id) == nullptr || instance_.count(id) == 0) continue;
        p.node_probs[id] = f.probs;
        p.node_weight[id] = f.weight;
        p.instance[id] = instance_.at(id);
        p.node_last_frame[id] = f.last_frame;
        if (const auto h = history_.find(id); h != history_.end()) p.history[id] = h->second;
    }
    for (const auto& [key, f] : fusion_.edges()) {
        if (p.node_probs.count(key.first) == 0 || p.node_probs.count(key.second) == 0) continue;
        p.edge_probs[key] = f.probs;
        p.edge_weight[key] = f.weight;
    }
    if (!complete) return p;
    const recon::InSeg& inseg = pipe_.inseg();
    CompletePredictions(
        pipe_.map(), [&inseg](SegmentId id) { return inseg.ResolveSegment(id); },
        online_.completion_radius_m, &p);
    return p;
}

struct PipelineRunner::Checkpoint {
    Pipeline pipe;
    std::optional<gnn::IncrementalPredictor> predictor;
    graph::PredictionFusion fusion;
    graph::InstanceTracker tracker;
    std::map<SegmentId, SegmentId> instance;
    std::map<SegmentId, std::vector<NodeHistoryEntry>> history;
    std::vector<GnnUpdateRecord> updates;
    std::set<SegmentId> predictor_nodes;
    std::set<SegmentId> force_feed;
    std::uint64_t last_version;
};

std::shared_ptr<const PipelineRunner::Checkpoint> PipelineRunner::Save() {
    WaitIdle();
    CollectResult();
    std::optional<gnn::IncrementalPredictor> predictor;
    if (predictor_) predictor = *predictor_;
    return std::make_shared<const Checkpoint>(
        Checkpoint{pipe_, std::move(predictor), fusion_, tracker_, instance_, history_, updates_,
                   predictor_nodes_, force_feed_, last_version_});
}

void PipelineRunner::Restore(const Checkpoint& c) {
    WaitIdle();
    {
        std::lock_guard<std::mutex> lock(mutex_);
        result_.reset();
        error_ = nullptr;
    }
    pipe_ = c.pipe;
    if (predictor_ && c.predictor) *predictor_ = *c.predictor;
    fusion_ = c.fusion;
    tracker_ = c.tracker;
    instance_ = c.instance;
    history_ = c.history;
    updates_ = c.updates;
    predictor_nodes_ = c.predictor_nodes;
    force_feed_ = c.force_feed;
    stale_.clear();
    last_version_ = c.last_version;
}

gnn::UpdateOutput PipelineRunner::RecomputeCached() {
    WaitIdle();
    CollectResult();
    return predictor_ ? predictor_->Recompute() : gnn::UpdateOutput{};
}

gnn::UpdateOutput PipelineRunner::CachedOutputs() {
    WaitIdle();
    CollectResult();
    return predictor_ ? predictor_->Current() : gnn::UpdateOutput{};
}

}  // namespace sgf::pipeline
