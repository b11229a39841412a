#pragma once
/// 2D positions for drawing a scene graph interactively (the viewer's graph panel), from the
/// Graphviz `neato` layout engine. Positions of nodes placed before are the start of the next
/// layout, so the picture stays put from frame to frame. Graphviz stays inside graph_picture.cpp
/// (one lock for every Graphviz call).

#include <map>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace sgf::exporter {

/// One node to place.
struct LayoutNode {
    int id = 0;
    Eigen::Vector2f hint_pt = Eigen::Vector2f::Zero();  ///< start position when new, points
};

/// Places `nodes` joined by undirected `edges` (ids from `nodes`). `previous` (points) seeds
/// the nodes placed before; new nodes start at their hint. Deterministic for equal inputs.
/// Thread-safe (Graphviz calls are serialised). Throws OutputError when Graphviz fails.
std::map<int, Eigen::Vector2f> LayoutGraph(const std::vector<LayoutNode>& nodes,
                                           const std::vector<std::pair<int, int>>& edges,
                                           const std::map<int, Eigen::Vector2f>& previous);

}  // namespace sgf::exporter
