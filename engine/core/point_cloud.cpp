#include "engine/core/point_cloud.h"

#include <cmath>

namespace sgf {

void OrientedPointCloud::Append(const OrientedPointCloud& other) {
    positions.insert(positions.end(), other.positions.begin(), other.positions.end());
    normals.insert(normals.end(), other.normals.begin(), other.normals.end());
    colors.insert(colors.end(), other.colors.begin(), other.colors.end());
    radii_m.insert(radii_m.end(), other.radii_m.begin(), other.radii_m.end());
}

bool OrientedPointCloud::Bounds(Eigen::Vector3f* lo, Eigen::Vector3f* hi) const {
    if (positions.empty()) return false;
    Eigen::Vector3f l = positions.front(), h = positions.front();
    for (const auto& p : positions) {
        l = l.cwiseMin(p);
        h = h.cwiseMax(p);
    }
    *lo = l;
    *hi = h;
    return true;
}

OrientedPointCloud BackprojectFrame(const RgbdFrame& frame, const BackprojectParams& params) {
    SGF_ASSERT(params.pixel_step >= 1);
    const DepthImage& depth = frame.depth_m;
    const CameraIntrinsics& k = frame.intrinsics;
    const int s = params.pixel_step;
    const bool has_color =
        frame.color.width() == depth.width() && frame.color.height() == depth.height();
    const Eigen::Matrix3f R = frame.T_camera_to_world.linear().cast<float>();
    const Eigen::Vector3f t = frame.T_camera_to_world.translation().cast<float>();
    auto point = [&](int u, int v) {
        return k.Backproject(u, v, depth.at(u, v)).cast<float>().eval();
    };
    OrientedPointCloud cloud;
    for (int v = s; v + s < depth.height(); v += s) {
        for (int u = s; u + s < depth.width(); u += s) {
            const float z = depth.at(u, v);
            if (z <= 0.0f) continue;
            const float zl = depth.at(u - s, v), zr = depth.at(u + s, v);
            const float zu = depth.at(u, v - s), zd = depth.at(u, v + s);
            if (zl <= 0 || zr <= 0 || zu <= 0 || zd <= 0) continue;
            const float jump = params.max_depth_jump_m * z;
            if (std::abs(zl - zr) > 2 * jump || std::abs(zu - zd) > 2 * jump) continue;
            const Eigen::Vector3f p = point(u, v);
            Eigen::Vector3f n =
                (point(u + s, v) - point(u - s, v)).cross(point(u, v + s) - point(u, v - s));
            if (n.squaredNorm() < 1e-20f) continue;
            n.normalize();
            if (n.dot(p) > 0.0f) n = -n;  // face the camera
            cloud.positions.push_back(R * p + t);
            cloud.normals.push_back(R * n);
            cloud.colors.push_back(has_color ? frame.color.at(u, v) : Rgb8{180, 180, 180});
            // Half the diagonal of the pixel footprint, so neighbouring discs overlap.
            cloud.radii_m.push_back(0.75f * s * z / static_cast<float>(0.5 * (k.fx + k.fy)));
        }
    }
    return cloud;
}

}  // namespace sgf
