#include "engine/graph/neighbour_graph.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace sgf::graph {

namespace {

// Boxes covering more cells than this (a runaway outlier) are kept out of the grid and checked
// against every query instead, so one bad box cannot flood the hash map.
constexpr std::int64_t kMaxCellsPerBox = 4096;
// Cell coordinates are clamped to 21 bits each so they pack into one 64-bit key.
constexpr int kCellLimit = (1 << 20) - 1;

int CellCoord(float x_m, float cell_m) {
    const float c = std::floor(x_m / cell_m);
    return static_cast<int>(
        std::clamp(c, static_cast<float>(-kCellLimit), static_cast<float>(kCellLimit)));
}

const std::set<SegmentId> kNoNeighbours;

}  // namespace

bool BoxesAreNeighbours(const Box3f& a, const Box3f& b, float inflation_m) {
    if (a.Empty() || b.Empty()) return false;
    const float gap = 2.0f * inflation_m;
    for (int k = 0; k < 3; ++k) {
        if (a.min_m[k] - b.max_m[k] > gap || b.min_m[k] - a.max_m[k] > gap) return false;
    }
    return true;
}

NeighbourGraph::NeighbourGraph(float inflation_m, float cell_m)
    : inflation_m_(inflation_m), cell_m_(cell_m) {
    SGF_ASSERT(inflation_m >= 0.0f);
    SGF_ASSERT(cell_m > 0.0f);
}

NeighbourGraph::CellRange NeighbourGraph::CellsOf(const Box3f& box) const {
    CellRange r;
    for (int k = 0; k < 3; ++k) {
        r.lo[k] = CellCoord(box.min_m[k] - inflation_m_, cell_m_);
        r.hi[k] = CellCoord(box.max_m[k] + inflation_m_, cell_m_);
    }
    return r;
}

std::uint64_t NeighbourGraph::CellKey(int x, int y, int z) {
    const auto u = [](int v) { return static_cast<std::uint64_t>(v + kCellLimit) & 0x1fffffu; };
    return (u(x) << 42) | (u(y) << 21) | u(z);
}

void NeighbourGraph::Insert(SegmentId id, Entry* e) {
    const Eigen::Vector3i span = e->cells.hi - e->cells.lo + Eigen::Vector3i::Ones();
    const std::int64_t n = std::int64_t{span.x()} * span.y() * span.z();
    e->oversized = n > kMaxCellsPerBox;
    if (e->oversized) {
        oversized_.push_back(id);
        return;
    }
    for (int x = e->cells.lo.x(); x <= e->cells.hi.x(); ++x)
        for (int y = e->cells.lo.y(); y <= e->cells.hi.y(); ++y)
            for (int z = e->cells.lo.z(); z <= e->cells.hi.z(); ++z)
                cells_[CellKey(x, y, z)].push_back(id);
}

void NeighbourGraph::Erase(SegmentId id, const Entry& e) {
    if (e.oversized) {
        oversized_.erase(std::find(oversized_.begin(), oversized_.end(), id));
        return;
    }
    for (int x = e.cells.lo.x(); x <= e.cells.hi.x(); ++x)
        for (int y = e.cells.lo.y(); y <= e.cells.hi.y(); ++y)
            for (int z = e.cells.lo.z(); z <= e.cells.hi.z(); ++z) {
                auto it = cells_.find(CellKey(x, y, z));
                SGF_ASSERT(it != cells_.end());
                auto& list = it->second;
                list.erase(std::find(list.begin(), list.end(), id));
                if (list.empty()) cells_.erase(it);
            }
}

std::vector<SegmentId> NeighbourGraph::Candidates(SegmentId id, const Entry& e) const {
    std::vector<SegmentId> out(oversized_.begin(), oversized_.end());
    if (e.oversized) {
        // Its cells are not in the grid; every segment is a candidate.
        for (const auto& [other, entry] : entries_) out.push_back(other);
    } else {
        for (int x = e.cells.lo.x(); x <= e.cells.hi.x(); ++x)
            for (int y = e.cells.lo.y(); y <= e.cells.hi.y(); ++y)
                for (int z = e.cells.lo.z(); z <= e.cells.hi.z(); ++z) {
                    auto it = cells_.find(CellKey(x, y, z));
                    if (it != cells_.end())
                        out.insert(out.end(), it->second.begin(), it->second.end());
                }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    out.erase(std::remove(out.begin(), out.end(), id), out.end());
    return out;
}

void NeighbourGraph::Unlink(SegmentId a, SegmentId b) {
    entries_.at(a).neighbours.erase(b);
    entries_.at(b).neighbours.erase(a);
    --edge_count_;
}

bool NeighbourGraph::Set(SegmentId id, const Box3f& box) {
    SGF_ASSERT(!box.Empty() && box.min_m.allFinite() && box.max_m.allFinite());
    auto [it, inserted] = entries_.try_emplace(id);
    Entry& e = it->second;
    const CellRange cells = CellsOf(box);
    if (inserted || !(cells == e.cells)) {
        if (!inserted) Erase(id, e);
        e.cells = cells;
        Insert(id, &e);
    }
    e.box = box;

    std::set<SegmentId> now;
    for (SegmentId other : Candidates(id, e)) {
        if (BoxesAreNeighbours(box, entries_.at(other).box, inflation_m_)) now.insert(other);
    }
    if (now == e.neighbours) return false;
    const std::set<SegmentId> before = e.neighbours;
    for (SegmentId other : before) {
        if (now.count(other) == 0) Unlink(id, other);
    }
    for (SegmentId other : now) {
        if (before.count(other) != 0) continue;
        e.neighbours.insert(other);
        entries_.at(other).neighbours.insert(id);
        ++edge_count_;
    }
    return true;
}

bool NeighbourGraph::Remove(SegmentId id) {
    auto it = entries_.find(id);
    if (it == entries_.end()) return false;
    const std::set<SegmentId> neighbours = it->second.neighbours;
    for (SegmentId other : neighbours) Unlink(id, other);
    Erase(id, it->second);
    entries_.erase(it);
    return true;
}

const std::set<SegmentId>& NeighbourGraph::Neighbours(SegmentId id) const {
    auto it = entries_.find(id);
    return it == entries_.end() ? kNoNeighbours : it->second.neighbours;
}

std::vector<SegmentPair> NeighbourGraph::Edges() const {
    std::vector<SegmentPair> out;
    out.reserve(edge_count_);
    for (const auto& [id, e] : entries_) {
        for (auto it = e.neighbours.upper_bound(id); it != e.neighbours.end(); ++it)
            out.emplace_back(id, *it);
    }
    return out;
}

std::vector<SegmentPair> BruteForceNeighbours(const std::map<SegmentId, Box3f>& boxes,
                                              float inflation_m) {
    std::vector<SegmentPair> out;
    for (auto a = boxes.begin(); a != boxes.end(); ++a) {
        for (auto b = std::next(a); b != boxes.end(); ++b) {
            if (BoxesAreNeighbours(a->second, b->second, inflation_m))
                out.emplace_back(a->first, b->first);
        }
    }
    return out;
}

}  // namespace sgf::graph
