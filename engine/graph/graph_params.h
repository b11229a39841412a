#pragma once
/// Every parameter of the graph layer: segment properties, the neighbour graph and the update
/// scheduler. Defaults and their sources are documented in docs/PIPELINE.md.

namespace sgf::graph {

/// Parameters of graph::SceneGraph.
struct GraphParams {
    float neighbour_inflation_m = 0.5f;  ///< each bounding box is inflated by this on every side;
                                         ///< inflated boxes that overlap are neighbours (boxes
                                         ///< up to 2x this apart connect), metres, >= 0
    float index_cell_m = 1.0f;           ///< cell size of the neighbour search grid, metres, > 0
    int min_surfels = 512;               ///< segments with fewer stable surfels are never due for
                                         ///< prediction, >= 1
    float refeed_change_ratio = 0.1f;    ///< due again when the stable surfel count changed by
                                         ///< this share of the count last fed, > 0
    int refeed_timeout_frames = 60;      ///< due again when not fed for this many processed
                                         ///< frames, >= 1
    int sample_points = 512;             ///< stable surfels sampled per segment for the network
    float min_extent_m = 1e-3f;          ///< bbox sides are clamped to at least this before
                                         ///< logs and ratios (flat segments), metres, > 0
};

}  // namespace sgf::graph
