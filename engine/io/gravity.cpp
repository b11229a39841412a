#include "engine/io/gravity.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "engine/core/point_cloud.h"

namespace sgf::io {

const char* GravityModeName(GravityMode mode) {
    switch (mode) {
        case GravityMode::kAuto:
            return "auto";
        case GravityMode::kEstimate:
            return "estimate";
        case GravityMode::kKeep:
            return "keep";
    }
    return "auto";
}

bool ParseGravityMode(const std::string& name, GravityMode* mode) {
    for (GravityMode m : {GravityMode::kAuto, GravityMode::kEstimate, GravityMode::kKeep}) {
        if (name == GravityModeName(m)) {
            *mode = m;
            return true;
        }
    }
    return false;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

}  // namespace

GravityEstimate EstimateUp(const std::vector<RgbdFrame>& frames, const GravityParams& params) {
    GravityEstimate out;
    out.frames = static_cast<int>(frames.size());
    if (frames.empty()) return out;

    // Prior: the cameras' image up, averaged over the frames.
    const Eigen::Vector3d image_up = params.image_up_in_camera.normalized();
    Eigen::Vector3d prior = Eigen::Vector3d::Zero();
    for (const RgbdFrame& f : frames) prior += f.T_camera_to_world.linear() * image_up;
    if (prior.norm() < 1e-6) prior = frames.front().T_camera_to_world.linear() * image_up;
    prior.normalize();

    // Surface normals in the input world, each weighted by the area its pixel sample covers
    // (proportional to the squared distance from the camera).
    std::vector<Eigen::Vector3d> normals;
    std::vector<double> weights;
    BackprojectParams bp;
    bp.pixel_step = std::max(1, params.pixel_step);
    for (const RgbdFrame& f : frames) {
        const OrientedPointCloud cloud = BackprojectFrame(f, bp);
        const Eigen::Vector3d centre = f.T_camera_to_world.translation();
        for (std::size_t k = 0; k < cloud.size(); ++k) {
            const Eigen::Vector3d n = cloud.normals[k].cast<double>();
            const double d2 = (cloud.positions[k].cast<double>() - centre).squaredNorm();
            if (!n.allFinite() || !std::isfinite(d2)) continue;
            normals.push_back(n);
            weights.push_back(d2);
        }
    }
    double total = 0.0;
    for (double w : weights) total += w;

    Eigen::Vector3d up = prior;
    if (total > 0.0) {
        for (double cone_deg : {35.0, 20.0, 10.0}) {
            const double cos_min = std::cos(cone_deg * kPi / 180.0);
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();
            double used = 0.0;
            for (std::size_t k = 0; k < normals.size(); ++k) {
                if (normals[k].dot(up) >= cos_min) {
                    sum += weights[k] * normals[k];
                    used += weights[k];
                }
            }
            if (used < params.min_support * total || sum.norm() < 1e-9) break;
            up = sum.normalized();
            out.support = used / total;
            out.from_surfaces = true;
        }
    }
    out.up_in_input = up;
    out.tilt_deg = AngleDeg(up, Eigen::Vector3d::UnitZ());
    return out;
}

Pose RotationUpToZ(const Eigen::Vector3d& up) {
    Pose T = Pose::Identity();
    T.linear() = Eigen::Quaterniond::FromTwoVectors(up.normalized(), Eigen::Vector3d::UnitZ())
                     .toRotationMatrix();
    return T;
}

}  // namespace sgf::io
