#include "engine/recon/frame_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
// linear in the pixel coordinates. A least-squares fit of 1/z over a window therefore recovers
// the plane exactly and averages Kinect's depth quantisation over (2r+1)^2 samples.
//
// A window centred on a pixel next to a crease or an occluding contour mixes two surfaces, and
// its normal turns gradually across the crease (no neighbouring pair differs much, so edges
// leak). Each pixel therefore takes the best of the windows that contain it: the centred one and
// the eight shifted by r along the axes and diagonals, the one whose fit has the smallest mean
// squared residual. Pixels next to a crease get a window on their side of it, and normals change
// abruptly there. All window fits come from summed-area tables of the fit moments, O(1) each.
void FramePreprocessor::ComputeNormals(FrameGeometry* out) {
    const int w = out->width(), h = out->height(), r = params_.normal_radius_px;
    const CameraIntrinsics& k = out->intrinsics;
    EnsureSize(&out->vertex_camera, w, h);
    EnsureSize(&out->normal_camera, w, h);
    const DepthImage& depth = out->depth_m;
    // Summed-area tables (with a zero first row and column) of the moments of valid pixels:
    // 1, x, y, xx, xy, yy, q, xq, yq, qq with q = 1/z (pixel coordinates relative to the centre).
    constexpr int kMoments = 10;
    const int sw = w + 1;
    sat_.assign(static_cast<std::size_t>(sw) * (h + 1) * kMoments, 0.0);
    const double ox = 0.5 * (w - 1), oy = 0.5 * (h - 1);
    for (int y = 0; y < h; ++y) {
        double row_sum[kMoments] = {};
        const float* drow = depth.row(y);
        const double* above = sat_.data() + static_cast<std::size_t>(y) * sw * kMoments;
        double* cur = sat_.data() + static_cast<std::size_t>(y + 1) * sw * kMoments;
        for (int x = 0; x < w; ++x) {
            const float z = drow[x];
            if (z > 0.0f) {
                const double px = x - ox, py = y - oy, q = 1.0 / z;
                const double m[kMoments] = {1.0,     px, py,     px * px, px * py,
                                            py * py, q,  px * q, py * q,  q * q};
                for (int c = 0; c < kMoments; ++c) row_sum[c] += m[c];
            }
            double* cell = cur + static_cast<std::size_t>(x + 1) * kMoments;
            const double* up = above + static_cast<std::size_t>(x + 1) * kMoments;
            for (int c = 0; c < kMoments; ++c) cell[c] = up[c] + row_sum[c];
        }
    }
    // The fit of the window centred on every pixel: q = a x + b y + c and its mean squared
    // residual per degree of freedom (infinite when the window has no usable fit).
    window_fit_.resize(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y) {
        const int y0 = std::max(y - r, 0), y1 = std::min(y + r, h - 1) + 1;
        for (int x = 0; x < w; ++x) {
            WindowFit& fit = window_fit_[static_cast<std::size_t>(y) * w + x];
            fit.mse = std::numeric_limits<float>::infinity();
            const int x0 = std::max(x - r, 0), x1 = std::min(x + r, w - 1) + 1;
            const double* a00 = sat_.data() + (static_cast<std::size_t>(y0) * sw + x0) * kMoments;
            const double* a01 = sat_.data() + (static_cast<std::size_t>(y0) * sw + x1) * kMoments;
            const double* a10 = sat_.data() + (static_cast<std::size_t>(y1) * sw + x0) * kMoments;
            const double* a11 = sat_.data() + (static_cast<std::size_t>(y1) * sw + x1) * kMoments;
            double m[kMoments];
            for (int c = 0; c < kMoments; ++c) m[c] = a11[c] - a01[c] - a10[c] + a00[c];
            const double n = m[0];
            if (n < params_.normal_min_samples) continue;
            const double mx = m[1] / n, my = m[2] / n, mq = m[6] / n;
            const double cxx = m[3] - m[1] * mx, cxy = m[4] - m[1] * my, cyy = m[5] - m[2] * my;
            const double cxq = m[7] - m[1] * mq, cyq = m[8] - m[2] * mq, cqq = m[9] - m[6] * mq;
            const double det = cxx * cyy - cxy * cxy;
            if (!(det > 1e-6 * (cxx + cyy) * (cxx + cyy))) continue;  // collinear samples
            const double a = (cyy * cxq - cxy * cyq) / det, b = (cxx * cyq - cxy * cxq) / det;
            fit.a = a;
            fit.b = b;
            fit.c = mq - a * mx - b * my;
            fit.mse = static_cast<float>(std::max(cqq - a * cxq - b * cyq, 0.0) / (n - 3.0));
        }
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
            // A shifted window replaces the centred one only when it fits clearly better.
            const WindowFit* centre = &window_fit_[static_cast<std::size_t>(y) * w + x];
            const WindowFit* best = centre;
            for (int sy = -r; sy <= r; sy += r) {
                const int cy = y + sy;
                if (cy < 0 || cy >= h) continue;
                for (int sx = -r; sx <= r; sx += r) {
                    const int cx = x + sx;
                    if (cx < 0 || cx >= w) continue;
                    const WindowFit& f = window_fit_[static_cast<std::size_t>(cy) * w + cx];
                    if (f.mse < best->mse) best = &f;
                }
            }
            if (best != centre && best->mse * params_.normal_window_switch_ratio > centre->mse)
                best = centre;
            if (!(best->mse < std::numeric_limits<float>::infinity())) continue;
            // The pixel must lie on the chosen plane (else it is an outlier or a thin
            // structure the window does not describe).
            const double px = x - ox, py = y - oy;
            const double q_fit = best->a * px + best->b * py + best->c;
            if (!(q_fit > 0.0) || std::abs(1.0 / q_fit - z0) > params_.normal_depth_rel * z0)
                continue;
            // q = A (x - cx) / fx + B (y - cy) / fy + C in normalised image coordinates.
            const double A = best->a * k.fx, B = best->b * k.fy;
            const double C = q_fit - A * (x - k.cx) / k.fx - B * (y - k.cy) / k.fy;
            const Eigen::Vector3d plane(A, B, C);
            const double norm = plane.norm();
            if (!(norm > 0.0)) continue;
            // (A, B, C) = n / d points away from the camera (its dot with the vertex is 1).
            n_out = (-plane / norm).cast<float>();
            if (params_.vertex_on_plane) {
                out->vertex_camera.at(x, y) =
                    Eigen::Vector3f(k.Backproject(x, y, 1.0 / q_fit).cast<float>());
            }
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
