#pragma once
/// Comparing the network's outputs of two runs over the same graph (incremental inference tests).

#include <algorithm>
#include <cmath>

#include "engine/gnn/incremental.h"

namespace sgf::test {

/// Largest difference between two outputs over the same nodes and edges (infinity when the
/// node or edge lists, or the sizes of the distributions, differ).
inline double MaxDifference(const gnn::UpdateOutput& a, const gnn::UpdateOutput& b) {
    if (a.nodes != b.nodes || a.edges != b.edges) return INFINITY;
    if (a.class_probs.size() != b.class_probs.size()) return INFINITY;
    if (a.predicate_probs.size() != b.predicate_probs.size()) return INFINITY;
    double d = 0.0;
    for (std::size_t i = 0; i < a.class_probs.size(); ++i) {
        d = std::max(d, static_cast<double>(std::abs(a.class_probs[i] - b.class_probs[i])));
    }
    for (std::size_t i = 0; i < a.predicate_probs.size(); ++i) {
        d = std::max(d, static_cast<double>(std::abs(a.predicate_probs[i] - b.predicate_probs[i])));
    }
    return d;
}

}  // namespace sgf::test
