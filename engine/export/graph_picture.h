#pragma once
/// The scene graph drawn as in the paper's figures, through the Graphviz C library: segments as
/// circles filled with their class colour, grouped into one box per object instance, edges from
/// subject to object labelled with their predicates and probabilities. Without predictions the
/// neighbour edges are drawn grey and unlabelled. Graphviz stays inside graph_picture.cpp.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/export/result_scene.h"

namespace sgf::exporter {

/// How much to draw.
struct GraphPictureOptions {
    /// At most this many edges with predicates are drawn, the most probable first; the picture
    /// says so when it leaves some out (`dot` time grows faster than the edge count).
    std::size_t max_drawn_edges = 300;
};

/// graph.dot (the DOT source, no layout), graph.svg and graph.png of one scene.
struct GraphPictures {
    std::string dot;
    std::string svg;
    std::vector<std::uint8_t> png;
};

/// Lays out (Graphviz `dot`) and renders the graph. Thread-safe (Graphviz is not: calls are
/// serialised). Throws OutputError when Graphviz fails.
GraphPictures DrawGraph(const ResultScene& scene, const GraphPictureOptions& options = {});

}  // namespace sgf::exporter
