#include "engine/core/camera.h"

#include <cmath>

#include <Eigen/SVD>

namespace sgf {

Eigen::Matrix3d CameraIntrinsics::K() const {
    Eigen::Matrix3d k;
    k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
    return k;
}

Eigen::Vector2d CameraIntrinsics::Project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Eigen::Vector3d CameraIntrinsics::Backproject(double u, double v, double z_m) const {
    return {(u - cx) / fx * z_m, (v - cy) / fy * z_m, z_m};
}

CameraIntrinsics CameraIntrinsics::Resized(int new_width, int new_height) const {
    // Pixel centres sit at integer coordinates, so the scaling is about the -0.5 image corner.
    const double sx = static_cast<double>(new_width) / width;
    const double sy = static_cast<double>(new_height) / height;
    CameraIntrinsics out = *this;
    out.width = new_width;
    out.height = new_height;
    out.fx = fx * sx;
    out.fy = fy * sy;
    out.cx = (cx + 0.5) * sx - 0.5;
    out.cy = (cy + 0.5) * sy - 0.5;
    return out;
}

bool CameraIntrinsics::IsValid() const {
    return width > 0 && height > 0 && std::isfinite(fx) && std::isfinite(fy) && fx > 0.0 &&
           fy > 0.0 && std::isfinite(cx) && std::isfinite(cy);
}

bool operator==(const CameraIntrinsics& a, const CameraIntrinsics& b) {
    return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
           a.cx == b.cx && a.cy == b.cy;
}

std::optional<std::string> CheckRigid(const Eigen::Matrix4d& T, double tolerance) {
    if (!T.allFinite()) return std::string("pose has non-finite values");
    if (T.isZero(0.0)) return std::string("pose is all zeros");
    const Eigen::RowVector4d last = T.row(3);
    if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tolerance) {
        return std::string("pose last row is not [0 0 0 1]");
    }
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    const double orth_err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orth_err > tolerance) return std::string("pose rotation is not orthonormal");
    if (std::abs(R.determinant() - 1.0) > tolerance) {
        return std::string("pose rotation is a reflection (det != 1)");
    }
    return std::nullopt;
}

Pose ToPose(const Eigen::Matrix4d& T) {
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Pose pose = Pose::Identity();
    pose.linear() = svd.matrixU() * svd.matrixV().transpose();
    pose.translation() = T.topRightCorner<3, 1>();
    return pose;
}

}  // namespace sgf
