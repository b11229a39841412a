#pragma once
/// A hand-held scanning trajectory through a generated room: a smooth walk between free
/// waypoints, looking at the objects from several sides, with a small hand shake.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/core/camera.h"
#include "engine/synth/coverage.h"
#include "engine/synth/scene.h"

namespace sgf::synth {

/// What the trajectory may vary; every field has a documented default.
struct TrajectoryParams {
    int frames = 900;                     ///< poses generated (30 s at 30 Hz), >= 0
    double fps = 30.0;                    ///< frame rate, Hz
    float min_height_m = 1.0f;            ///< camera height above the floor, metres
    float max_height_m = 1.8f;            ///< metres
    float clearance_m = 0.3f;             ///< kept from walls and object boxes, metres
    float max_speed_mps = 0.5f;           ///< translation speed limit, m/s
    float max_angular_speed_dps = 40.0f;  ///< rotation speed limit, degrees/s
    float look_interval_s = 1.2f;         ///< a new look-at target this often, seconds
    float min_pitch_deg = -55.0f;         ///< steepest downward look, degrees (negative = down)
    float max_pitch_deg = 10.0f;          ///< highest upward look, degrees
    float pitch_down_deg = 12.0f;         ///< tilt when nothing new is in view, degrees down
    float horizontal_fov_deg = 62.7f;     ///< of the camera (Kinect), for choosing views
    float vertical_fov_deg = 49.1f;       ///< degrees
    float shake_translation_m = 0.01f;    ///< hand shake, standard deviation per axis, metres
    float shake_rotation_deg = 0.5f;      ///< hand shake, standard deviation per axis, degrees
    float shake_frequency_hz = 1.5f;      ///< knots of the smoothed shake noise, Hz
    float grid_cell_m = 0.1f;             ///< free-space grid used for planning, metres
    float obstacle_min_height_m = 0.15f;  ///< objects lower than this can be walked over, m
    /// The view picker treats samples behind furniture (a sight line through the box of a
    /// closed primitive) as hidden, so a look from above does not count the bottom shelf.
    bool picker_occlusion = false;
};

/// Objects a walk must look at: the focused candidates of the choice of walk
/// (CaptureParams::walk_focus_candidates) target what the best walk so far left at risk of
/// staying below half coverage.
struct WalkFocus {
    /// Per object, the samples of its visible surface still to be seen (all of one object).
    /// The view picker counts them with the weight of `weight` objects each.
    std::vector<std::vector<SurfaceSample>> targets;
    /// Floor positions (world x, y) the walk passes first, in this order.
    std::vector<Eigen::Vector2d> places;
    float weight = 8.0f;
};

/// Camera-to-world poses (OpenCV axes, world z up, metres), one per frame at `params.fps`.
/// Deterministic in (scene, params, seed, focus). With `focus`, the walk first passes its
/// places and the view picker favours its targets.
std::vector<Pose> GenerateTrajectory(const Scene& scene, const TrajectoryParams& params,
                                     std::uint64_t seed, const WalkFocus* focus = nullptr);

/// True when `point` (world, metres) lies inside the floor polygon at least `clearance_m` from
/// its edges, between the floor and the wall top, and outside every object's box grown by
/// `clearance_m` (the floor and wall boxes count only where they are thin slabs).
bool IsFreePosition(const Scene& scene, const Eigen::Vector3d& point, float clearance_m);

/// True when `p` is inside the polygon (even-odd rule).
bool PointInPolygon(const std::vector<Eigen::Vector2f>& polygon, const Eigen::Vector2f& p);

/// Distance from `p` to the nearest polygon edge, metres.
float DistanceToPolygonEdges(const std::vector<Eigen::Vector2f>& polygon, const Eigen::Vector2f& p);

/// The largest frame-to-frame translation (metres) and rotation (degrees) of `poses`.
void MaxFrameStep(const std::vector<Pose>& poses, double* translation_m, double* rotation_deg);

/// Metres the camera walks over `poses`, along the floor (the horizontal path, shake included).
double WalkLength(const std::vector<Pose>& poses);

}  // namespace sgf::synth
