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
/// with no free cell gives a one-point path at the freest place. With `focus`, the first
/// waypoints after the start are the free cells (passages included) nearest to its places
/// (within 0.3 m).
WalkPath PlanWalk(const Scene& scene, const TrajectoryParams& params, double max_length_m, Rng& rng,
                  const WalkFocus* focus = nullptr);

/// Where to stand to see `targets` (samples of one object), best first, at most `count`:
/// free floor positions (IsFreePosition at `clearance_m`, 0.2 m apart) ranked by how many
/// targets are in sight from an eye `eye_height_m` above them: 0.5-3.5 m away, facing the eye
/// (not at a grazing angle), inside the room and not behind a closed primitive
/// (ClosedPrimitiveBoxes). Ties go to the position nearest 1.2 m from the targets' centre.
/// Positions that see no target are left out. A coarse test: panels and open faces do not
/// hide, so callers check the best ones by rendering.
std::vector<Eigen::Vector2d> FocusPlaces(const Scene& scene,
                                         const std::vector<SurfaceSample>& targets,
                                         float clearance_m, double eye_height_m, int count);

/// Centripetal Catmull-Rom through `points`, `per_segment` samples per segment (end included).
std::vector<Eigen::Vector2d> CatmullRom(const std::vector<Eigen::Vector2d>& points,
                                        int per_segment);

}  // namespace sgf::synth
