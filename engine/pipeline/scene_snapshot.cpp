#include "engine/pipeline/scene_snapshot.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace sgf::pipeline {
namespace {

void CopySurfels(const Pipeline& pipe, SnapshotSurfels* out) {
    const recon::SurfelMap& map = pipe.map();
    const std::size_t n = map.StableCount();
    out->positions.reserve(n);
    out->normals.reserve(n);
    out->colors.reserve(n);
    out->radii_m.reserve(n);
    out->segments.reserve(n);
    out->last_seen.reserve(n);
    for (std::size_t i = 0; i < map.size(); ++i) {
        if (!map.stable(i)) continue;
        out->positions.push_back(map.positions()[i]);
        out->normals.push_back(map.normals()[i]);
        out->colors.push_back(map.colors()[i]);
        out->radii_m.push_back(map.radii_m()[i]);
        out->segments.push_back(pipe.inseg().ResolveSegment(map.label(i)));
        out->last_seen.push_back(map.last_seen()[i]);
    }
}

SnapshotSegment MakeSegment(const graph::SegmentProperties& p,
                            const GraphPredictions* predictions) {
    SnapshotSegment s;
    s.properties = p;
    s.instance = p.id;
    if (predictions == nullptr) return s;
    const auto it = predictions->node_probs.find(p.id);
    if (it == predictions->node_probs.end()) {
        if (const auto c = predictions->completed.find(p.id); c != predictions->completed.end()) {
            s.completed = true;
            s.class_id = c->second.class_id;
            s.instance = c->second.instance;
            s.completed_from = c->second.source;
            s.completed_share = c->second.share;
        }
        return s;
    }
    s.predicted = true;
    s.class_probs = it->second;
    s.class_id = static_cast<int>(std::max_element(it->second.begin(), it->second.end()) -
                                  it->second.begin());
    s.confidence = it->second[static_cast<std::size_t>(s.class_id)];
    double h = 0.0;
    for (float q : it->second) {
        if (q > 0.0f) h -= q * std::log(static_cast<double>(q));
    }
    s.entropy = static_cast<float>(h / std::log(static_cast<double>(io::kNumClasses)));
    if (const auto w = predictions->node_weight.find(p.id); w != predictions->node_weight.end()) {
        s.fusion_weight = w->second;
    }
    if (const auto inst = predictions->instance.find(p.id); inst != predictions->instance.end()) {
        s.instance = inst->second;
    }
    return s;
}

void AddEdge(SegmentId from, SegmentId to, const GraphPredictions* predictions,
             std::vector<SnapshotEdge>* out) {
    SnapshotEdge e;
    e.from = from;
    e.to = to;
    if (predictions != nullptr) {
        if (const auto it = predictions->edge_probs.find({from, to});
            it != predictions->edge_probs.end()) {
            e.predicted = true;
            e.probs = it->second;
            if (const auto w = predictions->edge_weight.find({from, to});
                w != predictions->edge_weight.end()) {
                e.fusion_weight = w->second;
            }
        }
    }
    out->push_back(e);
}

std::uint64_t NextSerial() {
    static std::atomic<std::uint64_t> serials{0};
    return ++serials;
}

void SortEdges(std::vector<SnapshotEdge>* edges) {
    std::sort(edges->begin(), edges->end(), [](const SnapshotEdge& x, const SnapshotEdge& y) {
        return std::pair{x.from, x.to} < std::pair{y.from, y.to};
    });
}

void CopyPredictionInfo(const GraphPredictions* predictions, SceneSnapshot* snap) {
    if (predictions == nullptr) return;
    snap->model_id = predictions->model_id;
    snap->predicate_threshold = predictions->predicate_threshold;
}

}  // namespace

const SnapshotSegment* SceneSnapshot::Segment(SegmentId id) const {
    const auto it = segments.find(id);
    return it == segments.end() ? nullptr : &it->second;
}

const SnapshotEdge* SceneSnapshot::Edge(SegmentId from, SegmentId to) const {
    const auto it = std::lower_bound(edges.begin(), edges.end(), std::pair{from, to},
                                     [](const SnapshotEdge& e, const auto& k) {
                                         return std::pair{e.from, e.to} < k;
                                     });
    return it != edges.end() && it->from == from && it->to == to ? &*it : nullptr;
}

SegmentId SceneSnapshot::LargestSegment() const {
    SegmentId best;
    int most = 0;
    for (const auto& [id, s] : segments) {
        if (s.properties.surfel_count > most) {
            most = s.properties.surfel_count;
            best = id;
        }
    }
    return best;
}

std::shared_ptr<SceneSnapshot> MakeSceneSnapshot(const Pipeline& pipe,
                                                 const GraphPredictions* predictions,
                                                 SnapshotContext context) {
    auto snap = std::make_shared<SceneSnapshot>();
    snap->serial = NextSerial();
    snap->frame = context.frame;
    snap->total_frames = context.total_frames;
    snap->frames_processed = pipe.frames();
    snap->trajectory = std::move(context.trajectory);
    snap->timings = context.timings;
    snap->gnn_ms = context.gnn_ms;
    snap->map_surfels = pipe.map().size();
    if (context.last_frame != nullptr) {
        const RgbdFrame& f = *context.last_frame;
        snap->frame_index = f.index.value();
        snap->intrinsics = f.intrinsics;
        snap->T_camera_to_world = f.T_camera_to_world;
        snap->images.color = f.color;
        snap->images.depth_m = f.depth_m;
        snap->images.segment_ids = pipe.inseg().frame_segment_ids();
    }
    CopySurfels(pipe, &snap->surfels);
    for (const auto& [id, p] : pipe.graph().nodes()) {
        snap->segments.emplace(id, MakeSegment(p, predictions));
    }
    for (const auto& [a, b] : pipe.graph().Edges()) {
        AddEdge(a, b, predictions, &snap->edges);
        if (predictions != nullptr) AddEdge(b, a, predictions, &snap->edges);
    }
    SortEdges(&snap->edges);
    CopyPredictionInfo(predictions, snap.get());
    if (predictions != nullptr) snap->predicted_frame = context.predicted_frame;
    return snap;
}

std::shared_ptr<SceneSnapshot> MakeSceneSnapshot(SavedScene scene,
                                                 const GraphPredictions* predictions) {
    auto snap = std::make_shared<SceneSnapshot>();
    snap->serial = NextSerial();
    snap->frame = scene.frames - 1;
    snap->frame_index = scene.frames - 1;
    snap->total_frames = static_cast<std::size_t>(std::max(scene.frames, 0));
    snap->frames_processed = scene.frames;
    if (!scene.trajectory.empty()) {
        snap->T_camera_to_world = scene.trajectory.back();
    } else {
        // A camera held level in the outputs' z-up world, looking along the diagonal of x and
        // y (OpenCV axes: its y points down), so that views derived from it (ui::DefaultOrbit)
        // stand upright and look across a corner, as into a room.
        const double h = std::sqrt(0.5);
        Eigen::Matrix3d r;
        r.col(0) = Eigen::Vector3d(h, -h, 0.0);
        r.col(1) = -Eigen::Vector3d::UnitZ();
        r.col(2) = Eigen::Vector3d(h, h, 0.0);
        snap->T_camera_to_world.linear() = r;
    }
    snap->trajectory = std::move(scene.trajectory);
    snap->surfels = std::move(scene.surfels);
    snap->surfels.last_seen.resize(snap->surfels.size(), 0);
    snap->map_surfels = snap->surfels.size();
    for (const graph::SegmentProperties& p : scene.nodes) {
        snap->segments.emplace(p.id, MakeSegment(p, predictions));
    }
    std::sort(scene.edges.begin(), scene.edges.end());
    scene.edges.erase(std::unique(scene.edges.begin(), scene.edges.end()), scene.edges.end());
    for (const auto& [a, b] : scene.edges) AddEdge(a, b, predictions, &snap->edges);
    CopyPredictionInfo(predictions, snap.get());
    if (predictions != nullptr) snap->predicted_frame = scene.frames - 1;
    return snap;
}

}  // namespace sgf::pipeline
