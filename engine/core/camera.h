#pragma once
/// Pinhole camera model (OpenCV convention: x right, y down, camera looks along +z) and poses.

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sgf {

/// Camera-to-world rigid transform in metres.
using Pose = Eigen::Isometry3d;

/// Pinhole intrinsics of an image of `width` x `height` pixels.
struct CameraIntrinsics {
    int width = 0;    ///< pixels
    int height = 0;   ///< pixels
    double fx = 0.0;  ///< focal length, pixels
    double fy = 0.0;  ///< focal length, pixels
    double cx = 0.0;  ///< principal point, pixels (pixel centres at integer coordinates)
    double cy = 0.0;  ///< principal point, pixels

    /// The 3x3 camera matrix K.
    Eigen::Matrix3d K() const;
    /// Projects a camera-space point (z > 0) to pixel coordinates.
    Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const;
    /// The camera-space point at pixel (u, v) and depth `z_m` along the optical axis.
    Eigen::Vector3d Backproject(double u, double v, double z_m) const;
    /// Intrinsics of the same camera with the image resized to `new_width` x `new_height`.
    CameraIntrinsics Resized(int new_width, int new_height) const;
    /// True when sizes are positive and focal lengths are finite and positive.
    bool IsValid() const;
    friend bool operator==(const CameraIntrinsics& a, const CameraIntrinsics& b);
};

/// Why `T` is not a usable camera pose (non-finite, not rigid, bad last row), or nullopt.
/// `tolerance` bounds |R^T R - I| and |det R - 1|.
std::optional<std::string> CheckRigid(const Eigen::Matrix4d& T, double tolerance = 1e-3);

/// Re-orthonormalises the rotation of a pose that passed CheckRigid (removes float noise).
Pose ToPose(const Eigen::Matrix4d& T);

}  // namespace sgf
