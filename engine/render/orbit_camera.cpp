#include "engine/render/orbit_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sgf::render {

Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
    const Eigen::Vector3d z = (target - eye).normalized();
    Eigen::Vector3d x = z.cross(up);
    if (x.norm() < 1e-9) x = z.unitOrthogonal();  // looking along up: any sideways axis
    x.normalize();
    const Eigen::Vector3d y = z.cross(x);  // points down the screen
    Pose pose = Pose::Identity();
    pose.linear().col(0) = x;
    pose.linear().col(1) = y;
    pose.linear().col(2) = z;
    pose.translation() = eye;
    return pose;
}

void OrbitCamera::Orbit(double d_yaw_rad, double d_pitch_rad) {
    constexpr double kMaxPitch = 89.0 * M_PI / 180.0;
    yaw_rad += d_yaw_rad;
    pitch_rad = std::clamp(pitch_rad + d_pitch_rad, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::Pan(double dx, double dy) {
    const Pose pose = CameraToWorld();
    target += distance_m * (dx * pose.linear().col(0) + dy * pose.linear().col(1));
}

void OrbitCamera::Zoom(double factor) { distance_m = std::clamp(distance_m * factor, 1e-3, 1e4); }

void OrbitCamera::Frame(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    target = 0.5 * (lo + hi);
    const double radius = std::max(0.5 * (hi - lo).norm(), 1e-3);
    distance_m = radius / std::sin(0.5 * vertical_fov_rad) * 1.05;
}

void OrbitCamera::Fit(const std::vector<Eigen::Vector3f>& points, double aspect, double margin) {
    if (points.empty()) return;
    // Camera axes (right, down, forward), which the target and the distance do not change.
    const Eigen::Matrix3d axes = CameraToWorld().linear();
    const Eigen::Vector3d right = axes.col(0), down = axes.col(1), forward = axes.col(2);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
    Eigen::Vector3d hi = -lo;
    for (const Eigen::Vector3f& p : points) {
        const Eigen::Vector3d d = p.cast<double>() - target;
        const Eigen::Vector3d c(d.dot(right), d.dot(down), d.dot(forward));
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
    }
    // Centred across the view; then the distance at which the widest point still fits.
    const double cx = 0.5 * (lo.x() + hi.x()), cy = 0.5 * (lo.y() + hi.y());
    target += cx * right + cy * down;
    const double tan_v = std::tan(0.5 * vertical_fov_rad), tan_h = tan_v * aspect;
    const double extent = std::max((hi - lo).norm(), 1e-3);
    double d = 0.05 * extent - lo.z();  // every point in front of the eye
    for (const Eigen::Vector3f& p : points) {
        const Eigen::Vector3d v = p.cast<double>() - target;
        const double z = v.dot(forward);
        d = std::max({d, margin * std::abs(v.dot(right)) / tan_h - z,
                      margin * std::abs(v.dot(down)) / tan_v - z});
    }
    distance_m = d;
}

Eigen::Vector3d OrbitCamera::Eye() const {
    // A frame with `up` as its third axis; yaw turns about it, pitch lifts the eye.
    const Eigen::Vector3d u = up.normalized();
    const Eigen::Vector3d a = u.unitOrthogonal();
    const Eigen::Vector3d b = u.cross(a);
    const Eigen::Vector3d horizontal = std::cos(yaw_rad) * a + std::sin(yaw_rad) * b;
    const Eigen::Vector3d dir = std::cos(pitch_rad) * horizontal + std::sin(pitch_rad) * u;
    return target + distance_m * dir;
}

Pose OrbitCamera::CameraToWorld() const { return LookAt(Eye(), target, up); }

RenderView OrbitCamera::View(int width, int height) const {
    RenderView view;
    const double f = 0.5 * height / std::tan(0.5 * vertical_fov_rad);
    view.intrinsics = {width, height, f, f, 0.5 * (width - 1), 0.5 * (height - 1)};
    view.T_camera_to_world = CameraToWorld();
    view.near_m = static_cast<float>(std::max(1e-3, distance_m * 0.01));
    view.far_m = static_cast<float>(distance_m * 100.0);
    return view;
}

}  // namespace sgf::render
