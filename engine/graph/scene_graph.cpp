#include "engine/graph/scene_graph.h"

#include <algorithm>
#include <chrono>

#include "engine/core/error.h"

namespace sgf::graph {

namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Every segment an event names, plus merge survivors, ascending and unique.
std::vector<SegmentId> DirtySegments(const std::vector<recon::SegmentEvent>& events) {
    std::vector<SegmentId> ids;
    ids.reserve(events.size() + 4);
    for (const recon::SegmentEvent& e : events) {
        if (e.segment.value() > 0) ids.push_back(e.segment);
        if (e.type == recon::SegmentEvent::Type::kMerged && e.into.value() > 0)
            ids.push_back(e.into);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    return ids;
}

}  // namespace

SceneGraph::SceneGraph(const GraphParams& params)
    : params_(params),
      neighbours_(params.neighbour_inflation_m, params.index_cell_m),
      scheduler_(params) {}

const SegmentProperties* SceneGraph::Node(SegmentId id) const {
    auto it = nodes_.find(id);
    return it == nodes_.end() ? nullptr : &it->second;
}

EdgeDescriptor SceneGraph::Descriptor(SegmentId a, SegmentId b) const {
    const SegmentProperties* pa = Node(a);
    const SegmentProperties* pb = Node(b);
    SGF_ASSERT_MSG(pa != nullptr && pb != nullptr, "edge descriptor of a missing node");
    return ComputeEdgeDescriptor(*pa, *pb, params_.min_extent_m);
}

GraphUpdate SceneGraph::ApplyFrame(const recon::InSeg& inseg) {
    return ApplyFrame(inseg.map(), inseg.events(), inseg.frame_count() - 1);
}

GraphUpdate SceneGraph::ApplyFrame(const recon::SurfelMap& map,
                                   const std::vector<recon::SegmentEvent>& events, int frame) {
    frame_ = frame;
    GraphUpdate update;
    for (const recon::SegmentEvent& e : events) {
        if (e.type == recon::SegmentEvent::Type::kMerged)
            update.merged.emplace_back(e.segment, e.into);
    }
    auto t = Clock::now();
    // A segment that lost all its surfels (merged away, removed) simply has none in the map, so
    // one recompute over the dirty set covers every event type.
    UpdateNodes(ComputeSegmentProperties(map, DirtySegments(events), frame), &update);
    update.properties_ms = MsSince(t);

    t = Clock::now();
    UpdateEdges(update, &update);
    update.neighbours_ms = MsSince(t);
    if (!update.added.empty() || !update.removed.empty() || update.edges_changed) ++version_;
    return update;
}

void SceneGraph::UpdateNodes(const std::vector<SegmentProperties>& props, GraphUpdate* update) {
    for (const SegmentProperties& p : props) {
        auto it = nodes_.find(p.id);
        if (p.surfel_count == 0) {
            if (it == nodes_.end()) continue;
            nodes_.erase(it);
            scheduler_.Forget(p.id);
            update->removed.push_back(p.id);
            continue;
        }
        (it == nodes_.end() ? update->added : update->updated).push_back(p.id);
        nodes_[p.id] = p;
        scheduler_.Track(p.id, p.surfel_count);
    }
}

// Edges of a merged-away segment need no explicit move: the survivor now holds its surfels, so
// the survivor's box contains the old box and, overlap being monotone in the boxes, re-checking
// the survivor finds every former neighbour of the merged-away segment.
void SceneGraph::UpdateEdges(const GraphUpdate& nodes, GraphUpdate* out) {
    bool changed = false;
    for (SegmentId id : nodes.removed) changed |= neighbours_.Remove(id);
    for (const auto* list : {&nodes.added, &nodes.updated}) {
        for (SegmentId id : *list) changed |= neighbours_.Set(id, nodes_.at(id).bbox);
    }
    out->edges_changed = changed;
}

void SceneGraph::Rebuild(const recon::SurfelMap& map, int frame) {
    const GraphParams params = params_;
    *this = SceneGraph(params);
    frame_ = frame;
    GraphUpdate update;
    UpdateNodes(ComputeSegmentProperties(map, map.SegmentIds(), frame), &update);
    UpdateEdges(update, &update);
    version_ = 1;
}

}  // namespace sgf::graph
