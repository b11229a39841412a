#pragma once
/// Ground-truth labels for reconstructed segments and their edges (the paper's Sec. 5 rule):
/// a segment takes an instance when at least 50% of its surfels lie on it and no other instance
/// holds more than 10%; segment edges inherit their instances' relationships, and segments of
/// one instance are linked by `same part`.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/ids.h"
#include "engine/eval/gt_scene.h"
#include "engine/graph/graph_sample.h"

namespace sgf::eval {

/// One relationship of gt/relationships.json: `subject predicate object`.
struct GtRelationship {
    std::uint32_t subject = 0;
    std::uint32_t object = 0;
    int predicate = 0;
};

/// Reads `scene_dir`/gt/relationships.json (3DSSG layout). Throws InputError.
std::vector<GtRelationship> LoadGtRelationships(const std::string& scene_dir);

/// The instance of the nearest GT sample within `max_distance_m` of each position, 0 when none.
std::vector<std::uint32_t> AssignInstances(const GtSurface& gt,
                                           const std::vector<Eigen::Vector3f>& positions,
                                           float max_distance_m);

/// Thresholds of the segment-to-instance rule.
struct MatchParams {
    float min_share = 0.5f;        ///< at least this share of the segment on the instance
    float max_other_share = 0.1f;  ///< no other instance above this share
};

/// Matches segments to instances from per-surfel segment labels and instances (0 = none; surfels
/// without an instance count towards the segment's size). Unmatched segments map to 0.
std::map<SegmentId, std::uint32_t> MatchSegments(const std::vector<std::int64_t>& segment,
                                                 const std::vector<std::uint32_t>& instance,
                                                 const MatchParams& params = {});

/// Fills the labels of `sample` from the matches, the instances' classes and relationships.
void LabelGraphSample(const std::map<SegmentId, std::uint32_t>& matches,
                      const std::vector<int>& instance_class,
                      const std::vector<GtRelationship>& relationships, graph::GraphSample* sample);

}  // namespace sgf::eval
