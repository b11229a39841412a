#pragma once
/// The walking path of a trajectory: a free-space grid over the floor, waypoints spread over
/// it, grid shortest paths between them, and a Catmull-Rom spline through the result.

#include <vector>

#include <Eigen/Core>

#include "engine/synth/random.h"
#include "engine/synth/scene.h"
#include "engine/synth/trajectory.h"

namespace sgf::synth {

/// A 2D path parametrised by arc length.
class WalkPath {
public:
    WalkPath() = default;
    /// Samples of a smooth curve, metres, at most a few centimetres apart.
    explicit WalkPath(std::vector<Eigen::Vector2d> samples);
    /// Total length, metres.
    double Length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
    /// The point `s_m` metres along the path (clamped to [0, Length()]).
    Eigen::Vector2d At(double s_m) const;

private:
    std::vector<Eigen::Vector2d> samples_;
    std::vector<double> cumulative_;
};

/// Plans a walk of at most `max_length_m` through the free space of `scene` (floor cells at
/// least params.clearance_m + a margin away from walls and obstacles). Never fails: a room
/// with no free cell gives a one-point path at the freest place.
WalkPath PlanWalk(const Scene& scene, const TrajectoryParams& params, double max_length_m,
                  Rng& rng);

/// Centripetal Catmull-Rom through `points`, `per_segment` samples per segment (end included).
std::vector<Eigen::Vector2d> CatmullRom(const std::vector<Eigen::Vector2d>& points,
                                        int per_segment);

}  // namespace sgf::synth
