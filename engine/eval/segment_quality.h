#pragma once
/// How well reconstructed segments match ground-truth instances (issue: InSeg quality):
/// purity, under-segmentation, instance coverage and the paper's segment-to-instance matching.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/eval/gt_scene.h"

namespace sgf::eval {

/// Thresholds of the segment metrics.
struct SegmentQualityParams {
    float assign_distance_m = 0.05f;      ///< a surfel takes the instance of the nearest GT sample
                                          ///< within this distance; farther surfels are unassigned
    float coverage_radius_m = 0.04f;      ///< a visible GT sample is covered by a surfel this close
    float second_instance_share = 0.10f;  ///< under-segmented: another instance holds more
    float match_min_share = 0.5f;         ///< paper: >= 50% of the segment on the instance
    float match_max_other_share = 0.10f;  ///< paper: no other instance above 10% of the segment
};

/// Per-instance coverage.
struct InstanceCoverage {
    std::uint32_t instance = 0;
    int class_id = 0;
    std::size_t visible_samples = 0;
    std::size_t covered_samples = 0;
};

/// One under-segmented segment: its assigned surfels by instance, largest first.
struct MixedSegment {
    struct Part {
        std::uint32_t instance = 0;
        int class_id = 0;
        std::size_t surfels = 0;
    };
    std::int64_t segment = 0;
    std::size_t surfels = 0;  ///< assigned surfels (on some instance's GT surface)
    std::vector<Part> instances;
};

/// The metrics over one scene (or, after Accumulate, several).
struct SegmentQuality {
    double purity = 0.0;                ///< surfel-weighted mean majority share, [0,1]
    double undersegmentation = 0.0;     ///< share of segments with a second instance > 10%
    double coverage = 0.0;              ///< mean over instances of covered visible GT surface
    double matched_surfel_share = 0.0;  ///< share of assigned surfels in matched segments
    double unassigned_share = 0.0;      ///< surfels with no GT surface nearby (noise, outliers)
    /// Stable surfels of no segment (label 0: boundary pixels no region took), as a share of
    /// all stable surfels given; they are outside every figure above but coverage.
    double unlabelled_share = 0.0;
    std::size_t unlabelled = 0;               ///< their count
    std::size_t segments = 0;                 ///< segments with at least one assigned surfel
    std::size_t surfels = 0;                  ///< surfels evaluated
    std::vector<InstanceCoverage> instances;  ///< instances with visible surface
    std::vector<MixedSegment> mixed;          ///< the under-segmented segments (one scene only)
};

/// Scores segmented surfels (`positions` with `segment` labels, 0 = unlabelled and skipped)
/// against `gt`.
SegmentQuality EvaluateSegments(const GtSurface& gt, const std::vector<Eigen::Vector3f>& positions,
                                const std::vector<std::int64_t>& segment,
                                const SegmentQualityParams& params = {});

/// Combines per-scene results: purity and matched share weighted by surfels, under-
/// segmentation by segments, coverage by instances.
SegmentQuality Combine(const std::vector<SegmentQuality>& scenes);

/// Under-segmented segments that join the same two classes (those of their two largest
/// instances; class_a <= class_b, equal for two objects of one class).
struct MixedClassPair {
    int class_a = 0;
    int class_b = 0;
    std::size_t segments = 0;
    std::size_t surfels = 0;  ///< assigned surfels of those segments
};

/// The mixed segments of `scenes` grouped by MixedClassPair: most segments first, then most
/// surfels, then by class ids.
std::vector<MixedClassPair> MixedByClasses(const std::vector<SegmentQuality>& scenes);

}  // namespace sgf::eval
