#pragma once
/// An orbit camera (turntable around a target), as in every point-cloud viewer.

#include <vector>

#include <Eigen/Core>

#include "engine/render/render_types.h"

namespace sgf::render {

/// Orbits `target` at `distance_m`, z-up world by default. Angles in radians.
class OrbitCamera {
public:
    Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< world point looked at, metres
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();     ///< world up direction (unit)
    double yaw_rad = 0.0;                              ///< rotation about `up`
    double pitch_rad = 0.5;                            ///< elevation above the horizon
    double distance_m = 3.0;                           ///< from target to eye, > 0
    double vertical_fov_rad = 1.0;                     ///< of the generated intrinsics

    /// Rotates by mouse-like deltas (radians); pitch stays within +-89 degrees.
    void Orbit(double d_yaw_rad, double d_pitch_rad);
    /// Moves the target in the view plane by (dx, dy) in units of the distance.
    void Pan(double dx, double dy);
    /// Multiplies the distance by `factor` (> 0).
    void Zoom(double factor);
    /// Frames the axis-aligned box [lo, hi] so it fills the view.
    void Frame(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
    /// Keeps the direction of view and moves the target across it and the distance along it so
    /// that every one of `points` lies inside a picture `aspect` (width / height) wide, with
    /// `margin` (>= 1) to spare, as tightly as that allows. No change when `points` is empty.
    void Fit(const std::vector<Eigen::Vector3f>& points, double aspect, double margin = 1.05);
    /// Eye position in world coordinates.
    Eigen::Vector3d Eye() const;
    /// Camera-to-world pose (OpenCV axes: +z towards the target, +y down the screen).
    Pose CameraToWorld() const;
    /// A view of `width` x `height` pixels from this camera.
    RenderView View(int width, int height) const;
};

/// Camera-to-world pose of a camera at `eye` looking at `target` with `up` towards screen top.
Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);

}  // namespace sgf::render
