#include "engine/recon/frame_geometry.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace sgf::recon {

namespace {

template <typename T>
void EnsureSize(Image<T>* image, int width, int height, const T& fill = T{}) {
    if (image->width() != width || image->height() != height) {
        *image = Image<T>(width, height, fill);
    }
}

void EnsureSize(Image<Eigen::Vector3f>* image, int width, int height) {
    EnsureSize(image, width, height, Eigen::Vector3f(Eigen::Vector3f::Zero()));
}

// Solves the 3x3 symmetric system [a b c; b d e; c e f] x = r by Cramer's rule; false when it is
// (nearly) singular, i.e. the window's pixels do not span a plane.
bool Solve3(const double m[6], const double r[3], double x[3]) {
    const double a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5];
    const double c00 = d * f - e * e, c01 = c * e - b * f, c02 = b * e - c * d;
    const double det = a * c00 + b * c01 + c * c02;
    if (std::abs(det) < 1e-9) return false;
    const double c11 = a * f - c * c, c12 = b * c - a * e, c22 = a * d - b * b;
    x[0] = (c00 * r[0] + c01 * r[1] + c02 * r[2]) / det;
    x[1] = (c01 * r[0] + c11 * r[1] + c12 * r[2]) / det;
    x[2] = (c02 * r[0] + c12 * r[1] + c22 * r[2]) / det;
    return true;
}

// The general case of a 2x2 block: invalid children or children at different depths.
void MergeChildren(const float child[4], const Rgb8 child_color[4], float depth_rel,
                   float* out_depth, Rgb8* out_color) {
    float sorted[4];
    int n = 0;
    for (int c = 0; c < 4; ++c) {
        const float z = child[c];
        if (z <= 0.0f) continue;
        int k = n++;
        while (k > 0 && sorted[k - 1] > z) {
            sorted[k] = sorted[k - 1];
            --k;
        }
        sorted[k] = z;
    }
    if (n == 0) {
        *out_depth = 0.0f;
        *out_color = {};
        return;
    }
    // The lower median: with two depth layers in one block it keeps the nearer surface.
    const float ref = sorted[(n - 1) / 2];
    const float tol = depth_rel * ref;
    float sum = 0.0f;
    int r = 0, g = 0, b = 0, used = 0;
    for (int k = 0; k < 4; ++k) {
        if (child[k] <= 0.0f || std::abs(child[k] - ref) > tol) continue;
        sum += child[k];
        r += child_color[k].r;
        g += child_color[k].g;
        b += child_color[k].b;
        ++used;
    }
    *out_depth = sum / static_cast<float>(used);
    *out_color = {static_cast<std::uint8_t>(r / used), static_cast<std::uint8_t>(g / used),
                  static_cast<std::uint8_t>(b / used)};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Pyramid
// ---------------------------------------------------------------------------------------------

void DownsampleDepthColor(const DepthImage& depth, const ColorImage& color, float depth_rel,
                          DepthImage* out_depth, ColorImage* out_color) {
    const int w = depth.width() / 2, h = depth.height() / 2;
    EnsureSize(out_depth, w, h);
    EnsureSize(out_color, w, h);
    for (int y = 0; y < h; ++y) {
        const float* d0 = depth.row(2 * y);
        const float* d1 = depth.row(2 * y + 1);
        const Rgb8* c0 = color.row(2 * y);
        const Rgb8* c1 = color.row(2 * y + 1);
        float* od = out_depth->row(y);
        Rgb8* oc = out_color->row(y);
        for (int x = 0; x < w; ++x) {
            const float child[4] = {d0[2 * x], d0[2 * x + 1], d1[2 * x], d1[2 * x + 1]};
            const Rgb8 child_color[4] = {c0[2 * x], c0[2 * x + 1], c1[2 * x], c1[2 * x + 1]};
            // Fast path: four valid children that agree are simply averaged.
            const float lo = std::min(std::min(child[0], child[1]), std::min(child[2], child[3]));
            const float hi = std::max(std::max(child[0], child[1]), std::max(child[2], child[3]));
            if (lo > 0.0f && hi - lo <= depth_rel * lo) {
                od[x] = 0.25f * (child[0] + child[1] + child[2] + child[3]);
                const auto avg = [](int a, int b, int c, int d) {
                    return static_cast<std::uint8_t>((a + b + c + d) >> 2);
                };
                oc[x] = {
                    avg(child_color[0].r, child_color[1].r, child_color[2].r, child_color[3].r),
                    avg(child_color[0].g, child_color[1].g, child_color[2].g, child_color[3].g),
                    avg(child_color[0].b, child_color[1].b, child_color[2].b, child_color[3].b)};
                continue;
            }
            MergeChildren(child, child_color, depth_rel, &od[x], &oc[x]);
        }
    }
}

const DepthImage& FramePreprocessor::LevelDepth(int level) const {
    SGF_ASSERT(level >= 0 && level <= params_.working_level && input_depth_ != nullptr);
    return level == 0 ? *input_depth_ : depth_levels_[static_cast<std::size_t>(level)];
}

void FramePreprocessor::Process(const RgbdFrame& frame, FrameGeometry* out) {
    SGF_ASSERT(params_.working_level >= 0 && params_.normal_radius_px >= 1);
    SGF_ASSERT(frame.color.width() == frame.depth_m.width() &&
               frame.color.height() == frame.depth_m.height());
    const int levels = params_.working_level;
    depth_levels_.resize(static_cast<std::size_t>(levels) + 1);
    color_levels_.resize(static_cast<std::size_t>(levels) + 1);
    input_depth_ = &frame.depth_m;
    const DepthImage* depth = &frame.depth_m;
    const ColorImage* color = &frame.color;
    for (int l = 1; l <= levels; ++l) {
        const auto i = static_cast<std::size_t>(l);
        DownsampleDepthColor(*depth, *color, params_.downsample_depth_rel, &depth_levels_[i],
                             &color_levels_[i]);
        depth = &depth_levels_[i];
        color = &color_levels_[i];
    }
    const int w = depth->width(), h = depth->height();
    out->level = levels;
    out->intrinsics = frame.intrinsics.Resized(w, h);
    out->T_camera_to_world = frame.T_camera_to_world;
    EnsureSize(&out->depth_m, w, h);
    out->color = *color;  // same size every frame: a copy into existing storage
    const float* src = depth->data();
    float* dst = out->depth_m.data();
    for (std::size_t i = 0; i < out->depth_m.size(); ++i) {
        const float z = src[i];
        dst[i] = (z >= params_.depth_min_m && z <= params_.depth_max_m) ? z : 0.0f;
    }
    if (params_.bilateral_filter) {
        cv::Mat in(h, w, CV_32F, out->depth_m.data());
        cv::Mat filtered;
        const int diameter = 2 * static_cast<int>(std::ceil(2.0f * params_.bilateral_sigma_px)) + 1;
        cv::bilateralFilter(in, filtered, diameter, params_.bilateral_sigma_m,
                            params_.bilateral_sigma_px);
        // Invalid pixels stay invalid; valid ones take the filtered depth.
        for (int y = 0; y < h; ++y) {
            const float* f = filtered.ptr<float>(y);
            float* d = out->depth_m.row(y);
            for (int x = 0; x < w; ++x) d[x] = d[x] > 0.0f ? f[x] : 0.0f;
        }
    }
    ComputeNormals(out);
    ToWorld(out);
}

// ---------------------------------------------------------------------------------------------
// Vertex and normal maps
// ---------------------------------------------------------------------------------------------

// A plane n.X = d seen through pixel ray (u', v', 1) has inverse depth 1/z = (n / d).(u', v', 1),
// linear in the pixel coordinates. A least-squares fit of 1/z over the window therefore recovers
// the plane exactly and averages Kinect's depth quantisation over (2r+1)^2 samples.
void FramePreprocessor::ComputeNormals(FrameGeometry* out) {
    const int w = out->width(), h = out->height(), r = params_.normal_radius_px;
    const CameraIntrinsics& k = out->intrinsics;
    EnsureSize(&out->vertex_camera, w, h);
    EnsureSize(&out->normal_camera, w, h);
    EnsureSize(&inv_depth_, w, h);
    const DepthImage& depth = out->depth_m;
    for (std::size_t i = 0; i < depth.size(); ++i) {
        const float z = depth.data()[i];
        inv_depth_.data()[i] = z > 0.0f ? 1.0f / z : 0.0f;
    }
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const float z0 = depth.at(x, y);
            Eigen::Vector3f& n_out = out->normal_camera.at(x, y);
            n_out.setZero();
            out->vertex_camera.at(x, y) =
                z0 > 0.0f ? Eigen::Vector3f(k.Backproject(x, y, z0).cast<float>())
                          : Eigen::Vector3f::Zero();
            if (z0 <= 0.0f) continue;
            const float tol = params_.normal_depth_rel * z0, w0 = inv_depth_.at(x, y);
            // Window offsets are small integers: their moments are exact in int.
            int suu = 0, suv = 0, su = 0, svv = 0, sv = 0, n = 0;
            float ru = 0.0f, rv = 0.0f, r1 = 0.0f;
            for (int dy = std::max(-r, -y); dy <= std::min(r, h - 1 - y); ++dy) {
                const float* row = depth.row(y + dy);
                const float* irow = inv_depth_.row(y + dy);
                for (int dx = std::max(-r, -x); dx <= std::min(r, w - 1 - x); ++dx) {
                    const float z = row[x + dx];
                    if (z <= 0.0f || std::abs(z - z0) > tol) continue;
                    const float iw = irow[x + dx] - w0;
                    suu += dx * dx, suv += dx * dy, su += dx;
                    svv += dy * dy, sv += dy, ++n;
                    ru += iw * static_cast<float>(dx), rv += iw * static_cast<float>(dy);
                    r1 += iw;
                }
            }
            if (n < params_.normal_min_samples) continue;
            const double m[6] = {double(suu), double(suv), double(su),
                                 double(svv), double(sv),  double(n)};
            const double rhs[3] = {ru, rv, r1};
            double abc[3];
            if (!Solve3(m, rhs, abc)) continue;
            const double A = abc[0] * k.fx, B = abc[1] * k.fy;
            const double C = abc[2] + w0 - A * (x - k.cx) / k.fx - B * (y - k.cy) / k.fy;
            const Eigen::Vector3d plane(A, B, C);
            const double norm = plane.norm();
            if (!(norm > 0.0)) continue;
            // (A, B, C) = n / d points away from the camera (its dot with the vertex is 1).
            n_out = (-plane / norm).cast<float>();
        }
    }
}

void FramePreprocessor::ToWorld(FrameGeometry* out) const {
    const int w = out->width(), h = out->height();
    EnsureSize(&out->vertex_world, w, h);
    EnsureSize(&out->normal_world, w, h);
    const Eigen::Matrix3f R = out->T_camera_to_world.rotation().cast<float>();
    const Eigen::Vector3f t = out->T_camera_to_world.translation().cast<float>();
    const std::size_t n = out->depth_m.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector3f& v = out->vertex_camera.data()[i];
        const Eigen::Vector3f& nc = out->normal_camera.data()[i];
        out->vertex_world.data()[i] =
            out->depth_m.data()[i] > 0.0f ? Eigen::Vector3f(R * v + t) : Eigen::Vector3f::Zero();
        out->normal_world.data()[i] = R * nc;
    }
}

}  // namespace sgf::recon
