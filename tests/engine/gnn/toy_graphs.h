#pragma once
// Small hand-made graphs for the network tests: three shapes that a network can tell apart
// (a horizontal patch, a vertical patch, a ball), fully connected, `same part` between nodes of
// one shape.

#include <cmath>
#include <cstdint>
#include <random>

#include "engine/gnn/gnn_config.h"
#include "engine/graph/graph_sample.h"
#include "engine/io/label_set.h"

namespace sgf::testing {

inline constexpr int kToyClasses[3] = {io::kFloorClass, io::kWallClass, 4 /* chair */};

/// A graph of `nodes` segments with `points` stored points each; node k has shape k % 3.
inline graph::GraphSample ToyGraph(int nodes, int points, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    graph::GraphSample g;
    g.scan_id = "toy";
    g.points_per_node = points;
    for (int i = 0; i < nodes; ++i) {
        const int shape = i % 3;
        g.node_ids.push_back(SegmentId(i + 1));
        g.node_surfels.push_back(points);
        g.node_class.push_back(kToyClasses[shape]);
        g.node_instance.push_back(static_cast<std::uint32_t>(shape + 1));
        const float cx = 2.0f * i, size = 0.3f + 0.1f * (i % 4);
        for (int p = 0; p < points; ++p) {
            float x = u(rng), y = u(rng), z = u(rng), nx = 0, ny = 0, nz = 1;
            if (shape == 0) z = 0.0f;                     // floor-like patch
            if (shape == 1) x = 0.0f, nx = 1.0f, nz = 0;  // wall-like patch
            if (shape == 2) {                             // ball
                const float r = std::sqrt(x * x + y * y + z * z) + 1e-6f;
                x /= r, y /= r, z /= r, nx = x, ny = y, nz = z;
            }
            const float shade = 0.2f + 0.3f * shape;
            g.points.insert(g.points.end(),
                            {cx + size * x, size * y, size * z, shade, shade, shade, nx, ny, nz});
        }
        const float sx = shape == 1 ? 0.001f : size, sz = shape == 0 ? 0.001f : size;
        g.node_geometry.insert(
            g.node_geometry.end(),
            {sx / 2, size / 2, sz / 2, std::log(2 * sx), std::log(2 * size), std::log(2 * sz),
             std::log(8 * sx * size * sz), std::log(2 * size)});
    }
    for (int a = 0; a < nodes; ++a) {
        for (int b = 0; b < nodes; ++b) {
            if (a == b) continue;
            g.edge_from.push_back(a);
            g.edge_to.push_back(b);
            for (int k = 0; k < graph::kEdgeDescriptorSize; ++k) {
                g.edge_descriptor.push_back(k < 3 ? 2.0f * (a - b) * (k == 0) : 0.0f);
            }
            for (int p = 0; p < io::kNumPredicates; ++p) {
                g.edge_predicates.push_back(p == io::kSamePart && a % 3 == b % 3 ? 1 : 0);
            }
        }
    }
    return g;
}

/// A network small enough for unit tests.
inline gnn::NetworkConfig TinyConfig(gnn::Attention attention = gnn::Attention::kFat) {
    gnn::NetworkConfig c;
    c.name = "tiny";
    c.attention = attention;
    c.points = 32;
    c.node_dim = 40;
    c.edge_dim = 32;
    c.hidden_dim = 48;
    c.heads = 2;
    c.layers = 2;
    c.dropout = 0.0f;
    return c;
}

}  // namespace sgf::testing
