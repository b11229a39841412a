#pragma once
/// The neighbour graph of the segments: two segments are neighbours when their bounding boxes,
/// each inflated by a margin, overlap. Maintained incrementally through a uniform grid over the
/// inflated boxes, so changing one segment re-checks only the segments in its cells.

#include <cstdint>
#include <map>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/core/ids.h"
#include "engine/graph/segment_properties.h"

namespace sgf::graph {

/// An undirected edge, `a < b`.
using SegmentPair = std::pair<SegmentId, SegmentId>;

/// True when `a` and `b`, each inflated by `inflation_m` on every side, overlap (closed
/// intervals: boxes exactly 2 * inflation_m apart touch and connect). Empty boxes never do.
bool BoxesAreNeighbours(const Box3f& a, const Box3f& b, float inflation_m);

/// Segments and their neighbour edges.
class NeighbourGraph {
public:
    /// `inflation_m`: margin added to each box, metres, >= 0; `cell_m`: grid cell, metres, > 0.
    NeighbourGraph(float inflation_m, float cell_m);

    /// Inserts segment `id` or moves it to `box` (non-empty) and re-checks its edges against the
    /// segments in the grid cells the inflated box covers. Returns true when its edges changed.
    bool Set(SegmentId id, const Box3f& box);
    /// Removes segment `id` and its edges; returns true when it was present.
    bool Remove(SegmentId id);

    bool Contains(SegmentId id) const { return entries_.count(id) != 0; }
    /// Neighbours of `id`, ascending (empty when absent).
    const std::set<SegmentId>& Neighbours(SegmentId id) const;
    /// Every edge once, `a < b`, ascending.
    std::vector<SegmentPair> Edges() const;
    std::size_t EdgeCount() const { return edge_count_; }
    /// Segments in the graph.
    std::size_t size() const { return entries_.size(); }
    float inflation_m() const { return inflation_m_; }

private:
    struct CellRange {
        Eigen::Vector3i lo = Eigen::Vector3i::Zero(), hi = Eigen::Vector3i::Constant(-1);
        friend bool operator==(const CellRange&, const CellRange&) = default;
    };
    struct Entry {
        Box3f box;
        CellRange cells;
        bool oversized = false;  ///< too many cells: kept in oversized_ instead of the grid
        std::set<SegmentId> neighbours;
    };

    CellRange CellsOf(const Box3f& box) const;
    static std::uint64_t CellKey(int x, int y, int z);
    void Insert(SegmentId id, Entry* entry);
    void Erase(SegmentId id, const Entry& entry);
    std::vector<SegmentId> Candidates(SegmentId id, const Entry& entry) const;
    void Unlink(SegmentId a, SegmentId b);

    float inflation_m_;
    float cell_m_;
    std::map<SegmentId, Entry> entries_;
    std::unordered_map<std::uint64_t, std::vector<SegmentId>> cells_;
    std::vector<SegmentId> oversized_;  ///< segments checked against every query
    std::size_t edge_count_ = 0;
};

/// All pairs, O(n^2): the reference the grid is tested against.
std::vector<SegmentPair> BruteForceNeighbours(const std::map<SegmentId, Box3f>& boxes,
                                              float inflation_m);

}  // namespace sgf::graph
