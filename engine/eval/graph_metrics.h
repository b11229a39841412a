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
#include "engine/graph/label_completion.h"
#include "engine/io/label_set.h"

namespace sgf::eval {

/// Thresholds of the scene graph metrics.
struct GraphMetricParams {
    float same_part_threshold = 0.5f;  ///< instances: same part edges at least this probable
    graph::InstanceRule instance_rule = graph::InstanceRule::kAverageLinkage;  ///< how they join
    float pq_match_iou = 0.5f;  ///< panoptic match threshold (unique matching)
    /// Label completion as `sgfusion run` does it (graph::CompleteLabels, radius in metres; 0 =
    /// off): segments without a prediction take the label of the predicted segments next to
    /// them. The surfel-level figures (mIoU, PQ) score the completed map; the `network` ones
    /// score only the segments the network predicted.
    float completion_radius_m = graph::kCompletionRadiusM;
    /// The nearest-neighbour panoptic figures (the paper's "NN mapping"): a surfel still without
    /// a label after completion takes that of the nearest labelled surfel within this radius.
    /// 0 = off
    float pq_nn_radius_m = 0.1f;
};

/// Per-class sums behind PQ, SQ and RQ: summed IoU of the matches, matches (tp), unmatched
/// predictions (fp) and unmatched ground truth (fn).
struct PanopticCounts {
    std::array<double, io::kNumClasses> iou{};
    std::array<std::int64_t, io::kNumClasses> tp{}, fp{}, fn{};
    void Add(const PanopticCounts& o);
};

/// Per-class surfel counts behind the semantic IoU.
struct SurfelCounts {
    std::array<std::int64_t, io::kNumClasses> tp{}, fp{}, fn{};
    void Add(const SurfelCounts& o);
};

/// Counters over one or more scenes; Finish() turns them into the reported figures.
struct GraphMetricCounts {
    std::int64_t nodes = 0, node_r1 = 0, node_r3 = 0;
    std::int64_t predicate_pairs = 0, predicate_r1 = 0, predicate_r2 = 0;
    std::int64_t triplets = 0, triplet_r1 = 0, triplet_r3 = 0;
    /// Segment-level class counts: [truth][prediction] over labelled nodes.
    std::vector<std::vector<double>> confusion =
        std::vector<std::vector<double>>(io::kNumClasses, std::vector<double>(io::kNumClasses, 0));
    /// Surfel-level semantic and panoptic counts of the labelled map (completion included);
    /// `*_network`: of the network's predictions alone; `panoptic_nn`: with nearest-neighbour
    /// mapping on top of completion.
    SurfelCounts surfel, surfel_network;
    PanopticCounts panoptic, panoptic_network, panoptic_nn;
    int nn_scenes = 0;  ///< scenes whose surfel positions allowed the nearest-neighbour figures
    int scenes = 0;

    void Add(const GraphMetricCounts& o);
};

/// The figures of the issue (recalls in [0,1], PQ/SQ/RQ in percent as in the literature).
struct GraphMetrics {
    double object_r1 = 0, object_r3 = 0;
    double predicate_r1 = 0, predicate_r2 = 0;
    double relationship_r1 = 0, relationship_r3 = 0;
    double segment_miou = 0;        ///< mean over classes of segment-level IoU
    double miou = 0;                ///< semantic mIoU on the surfels of the labelled map
    double pq = 0, sq = 0, rq = 0;  ///< panoptic quality of the labelled map
    /// mIoU, PQ, SQ and RQ of the segments the network predicted, without completion.
    double miou_network = 0, pq_network = 0, sq_network = 0, rq_network = 0;
    /// PQ / SQ / RQ with surfels still unlabelled mapped to the nearest labelled surfel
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
