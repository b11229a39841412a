#pragma once
/// Label completion: segments the network never saw (fewer surfels than the scheduler's
/// minimum, so never a node of a prediction) take the class and instance of the predicted
/// segments next to them, so that the labelled map has no holes where an object's small
/// pieces are (a basin wall of a sink, the side of a shelf board).
///
/// Each surfel of such a segment finds the nearest surfel of a labelled segment within a
/// radius and votes for that segment's (instance, class). The segment takes the label with the
/// most votes; a segment none of whose surfels has a labelled surfel within the radius stays
/// unlabelled. One pass: a completed segment does not pass its label on. This is the paper's
/// nearest-neighbour mapping of predictions onto the scan, done per segment so that a segment
/// keeps one label.

#include <map>
#include <vector>

#include <Eigen/Core>

#include "engine/core/ids.h"

namespace sgf::graph {

/// Default completion radius of `sgfusion run` and `eval`, metres.
inline constexpr float kCompletionRadiusM = 0.1f;

/// What a labelled segment says.
struct SegmentLabel {
    int class_id = -1;
    SegmentId instance;
};

/// The label a segment took from its neighbours.
struct CompletedLabel {
    int class_id = -1;
    SegmentId instance;
    SegmentId source;    ///< the labelled segment that gave most of the winning votes
    float share = 0.0f;  ///< winning votes / surfels of the segment, (0, 1]
};

/// Completed labels of every segment in `segments` (one id per surfel, 0 = none) that is not
/// in `labelled`. `positions[i]` is surfel i's position (metres). `radius_m` <= 0 completes
/// nothing. Ties go to the lower instance id, then the lower class id.
std::map<SegmentId, CompletedLabel> CompleteLabels(
    const std::vector<Eigen::Vector3f>& positions, const std::vector<SegmentId>& segments,
    const std::map<SegmentId, SegmentLabel>& labelled, float radius_m);

}  // namespace sgf::graph
