#pragma once
/// Chooses where a trajectory looks: at each keyframe the direction (within the turn the
/// speed limit allows) that shows the most not-yet-seen surface, each object's surface
/// weighted equally, so small objects count as much as walls.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/synth/coverage.h"
#include "engine/synth/random.h"
#include "engine/synth/scene.h"
#include "engine/synth/trajectory.h"

namespace sgf::synth {

/// True when the floor-plan segment from `eye` to just short of `target` stays inside the
/// room (walls of L-shaped rooms block it).
bool SightStaysInRoom(const Scene& scene, const Eigen::Vector2d& eye,
                      const Eigen::Vector2d& target);

/// True when the segment a -> b meets `box`.
bool SegmentHitsBox(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                    const Eigen::AlignedBox3f& box);

/// The boxes of every closed primitive (Solid) of the scene, shrunk by 3 mm so that a point
/// on a face is not inside its own box: what furniture hides behind.
std::vector<Eigen::AlignedBox3f> ClosedPrimitiveBoxes(const Scene& scene);

/// True when the sight line from `eye` to 2 cm short of `target` crosses one of `boxes`.
bool SightBlocked(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                  const std::vector<Eigen::AlignedBox3f>& boxes);

/// A look direction.
struct LookKey {
    double yaw = 0.0;    ///< radians about +z from +x (unwrapped along a trajectory)
    double pitch = 0.0;  ///< radians, positive up
};

/// Greedy next-best-view over coarse surface samples. Walls of L-shaped rooms block the view;
/// furniture does only with TrajectoryParams::picker_occlusion (sight lines tested against the
/// boxes of closed primitives once per keyframe).
class ViewPicker {
public:
    /// With `focus`, the samples of its objects weigh WalkFocus::weight times as much.
    ViewPicker(const Scene& scene, const TrajectoryParams& params, std::uint64_t seed,
               const WalkFocus* focus = nullptr);
    /// The look for the next keyframe at `eye` (world, metres); `previous` is the last one,
    /// or null for the first. Marks what it shows as seen.
    LookKey Pick(const Eigen::Vector3d& eye, const LookKey* previous, Rng& rng);

private:
    double Gain(const Eigen::Vector3d& eye, const LookKey& look, bool mark);
    /// With TrajectoryParams::picker_occlusion: marks in hidden_ the unseen samples within
    /// reach of `eye` whose sight line crosses a closed primitive's box.
    void MarkHidden(const Eigen::Vector3d& eye);

    const Scene& scene_;
    const TrajectoryParams& params_;
    std::vector<SurfaceSample> samples_;
    std::vector<float> weight_;  // 1 / samples of the sample's object
    std::vector<char> seen_;
    std::vector<char> hidden_;                // from the current eye (picker_occlusion)
    std::vector<Eigen::AlignedBox3f> boxes_;  // closed primitives, shrunk (picker_occlusion)
};

}  // namespace sgf::synth
