#pragma once
/// Scene graph metrics at segment level (3DSSG protocol), semantic mIoU on surfels and panoptic
/// quality (wall and floor as stuff, instances from predicted `same part`), accumulated over
/// scenes.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/gnn/model.h"
#include "engine/graph/graph_sample.h"
#include "engine/graph/instances.h"
#include "engine/io/label_set.h"

namespace sgf::eval {

/// Thresholds of the scene graph metrics.
struct GraphMetricParams {
    float same_part_threshold = 0.5f;  ///< instances: same part edges at least this probable
    graph::InstanceRule instance_rule = graph::InstanceRule::kAverageLinkage;  ///< how they join
    float pq_match_iou = 0.5f;  ///< panoptic match threshold (unique matching)
    /// The nearest-neighbour panoptic figures (the paper's "NN mapping"): a surfel whose segment
    /// has no prediction takes that of the nearest predicted surfel within this radius. 0 = off
    float pq_nn_radius_m = 0.1f;
};

/// Counters over one or more scenes; Finish() turns them into the reported figures.
struct GraphMetricCounts {
    std::int64_t nodes = 0, node_r1 = 0, node_r3 = 0;
    std::int64_t predicate_pairs = 0, predicate_r1 = 0, predicate_r2 = 0;
    std::int64_t triplets = 0, triplet_r1 = 0, triplet_r3 = 0;
    /// Segment-level class counts: [truth][prediction] over labelled nodes.
    std::vector<std::vector<double>> confusion =
        std::vector<std::vector<double>>(io::kNumClasses, std::vector<double>(io::kNumClasses, 0));
    /// Surfel-level semantic counts per class.
    std::array<std::int64_t, io::kNumClasses> surfel_tp{}, surfel_fp{}, surfel_fn{};
    /// Panoptic sums per class; pq_nn_*: the same with nearest-neighbour mapping.
    std::array<double, io::kNumClasses> pq_iou{}, pq_nn_iou{};
    std::array<std::int64_t, io::kNumClasses> pq_tp{}, pq_fp{}, pq_fn{};
    std::array<std::int64_t, io::kNumClasses> pq_nn_tp{}, pq_nn_fp{}, pq_nn_fn{};
    int nn_scenes = 0;  ///< scenes whose surfel positions allowed the nearest-neighbour figures
    int scenes = 0;

    void Add(const GraphMetricCounts& o);
};

/// The figures of the issue (recalls in [0,1], PQ/SQ/RQ in percent as in the literature).
struct GraphMetrics {
    double object_r1 = 0, object_r3 = 0;
    double predicate_r1 = 0, predicate_r2 = 0;
    double relationship_r1 = 0, relationship_r3 = 0;
    double segment_miou = 0;  ///< mean over classes of segment-level IoU
    double miou = 0;          ///< semantic mIoU on surfels
    double pq = 0, sq = 0, rq = 0;
    /// PQ / SQ / RQ with surfels of unpredicted segments mapped to the nearest predicted surfel
    /// (GraphMetricParams::pq_nn_radius_m); -1 when no scene had surfel positions.
    double pq_nn = -1, sq_nn = -1, rq_nn = -1;
    std::array<double, io::kNumClasses> class_iou{};   ///< segment level, -1 when absent
    std::array<double, io::kNumClasses> surfel_iou{};  ///< surfel level, -1 when absent
    /// Panoptic figures per class (percent, -1 when the class has no instance on either side)
    /// and the matches behind them: true positives (IoU > 0.5), unmatched predictions (fp) and
    /// unmatched ground truth (fn).
    std::array<double, io::kNumClasses> class_pq{}, class_sq{}, class_rq{};
    std::array<std::int64_t, io::kNumClasses> class_pq_tp{}, class_pq_fp{}, class_pq_fn{};
    int scenes = 0;
    std::int64_t nodes = 0, predicate_pairs = 0, triplets = 0;
};

/// Scores one labelled graph (with surfel-level ground truth) and its prediction.
GraphMetricCounts ScoreGraph(const graph::GraphSample& sample, const gnn::Prediction& prediction,
                             const GraphMetricParams& params = {});

GraphMetrics Finish(const GraphMetricCounts& counts);

/// The prediction a perfect network would make on `sample`'s segments (eval mode "oracle"):
/// each node gets, with probability 1, the class of the ground-truth instance that holds most of
/// its surfels (wall when it has none); each edge gets its ground-truth predicates where they are
/// known and `same part` exactly when both ends have the same majority instance. Scoring it
/// bounds what better classes and `same part` could reach with these segments.
gnn::Prediction OraclePrediction(const graph::GraphSample& sample);

/// JSON object with the keys of the issue (object_r1 ... rq, plus per-class IoUs).
std::string GraphMetricsJson(const GraphMetrics& m);

}  // namespace sgf::eval
