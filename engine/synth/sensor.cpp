#include "engine/synth/sensor.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sgf::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Inverse standard normal CDF (Acklam's rational approximation, relative error 1.2e-9).
double InverseNormalCdf(double p) {
    static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                               -2.759285104469687e+02, 1.383577518672690e+02,
                               -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                               -1.556989798598866e+02, 6.680131188771972e+01,
                               -1.328068155288572e+01};
    static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                               -2.400758277161838e+00, -2.549732539343734e+00,
                               4.374664141464968e+00,  2.938163982698783e+00};
    static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                               3.754408661907416e+00};
    auto tail = [&](double q) {
        return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
               ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    };
    constexpr double kLow = 0.02425;
    if (p < kLow) return tail(std::sqrt(-2.0 * std::log(p)));
    if (p > 1.0 - kLow) return -tail(std::sqrt(-2.0 * std::log(1.0 - p)));
    const double q = p - 0.5, r = q * q;
    return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
           (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// Per-pixel Gaussian draws from 16 random bits: a quantile table is ~30x faster than
// Box-Muller, which matters at 300k pixels and 30 frames a second.
const std::vector<float>& NormalTable() {
    static const std::vector<float> table = [] {
        std::vector<float> t(65536);
        for (int i = 0; i < 65536; ++i) {
            t[i] = static_cast<float>(InverseNormalCdf((i + 0.5) / 65536.0));
        }
        return t;
    }();
    return table;
}

float Uniform16(std::uint64_t bits) {
    return static_cast<float>(bits & 0xffff) * (1.0f / 65536.0f);
}

constexpr float kNoDepth = 1e30f;

// Depth difference to a neighbour; a missing neighbour counts as no usable neighbour.
float Gap(float z, float neighbour) {
    return neighbour <= 0.0f ? kNoDepth : std::abs(neighbour - z);
}

// Round half up after clamping: std::lround is a libm call, too slow per pixel.
std::uint16_t ToMillimetres(float z_m) {
    return static_cast<std::uint16_t>(std::clamp(z_m * 1000.0f, 0.0f, 65535.0f) + 0.5f);
}

std::uint8_t ToByte(float v) {
    return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 255.0f) + 0.5f);
}

ColorImage Blur3(const ColorImage& in) {
    ColorImage out(in.width(), in.height());
    const int w = in.width(), h = in.height();
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            int acc[3] = {0, 0, 0};
            for (int dy = -1; dy <= 1; ++dy) {
                const Rgb8* row = in.row(std::clamp(y + dy, 0, h - 1));
                for (int dx = -1; dx <= 1; ++dx) {
                    const int weight = (dx == 0 ? 2 : 1) * (dy == 0 ? 2 : 1);
                    const Rgb8 p = row[std::clamp(x + dx, 0, w - 1)];
                    acc[0] += weight * p.r;
                    acc[1] += weight * p.g;
                    acc[2] += weight * p.b;
                }
            }
            out.at(x, y) = {static_cast<std::uint8_t>((acc[0] + 8) / 16),
                            static_cast<std::uint8_t>((acc[1] + 8) / 16),
                            static_cast<std::uint8_t>((acc[2] + 8) / 16)};
        }
    }
    return out;
}

}  // namespace

float DepthNoiseSigma(const SensorParams& p, float z_m) {
    const float dz = z_m - p.noise_offset_m;
    return p.noise_base_m + p.noise_quadratic_per_m * dz * dz;
}

float QuantiseDepth(const SensorParams& p, float z_m) {
    if (p.disparity_step_per_m <= 0.0f || z_m <= 0.0f) return z_m;
    const float steps = std::floor(1.0f / (z_m * p.disparity_step_per_m) + 0.5f);
    return steps > 0.0f ? 1.0f / (steps * p.disparity_step_per_m) : z_m;
}

void RemoveGlassDepth(const DepthImage& glass_m, DepthImage* depth_m) {
    SGF_ASSERT(glass_m.width() == depth_m->width() && glass_m.height() == depth_m->height());
    for (std::size_t i = 0; i < glass_m.size(); ++i) {
        const float g = glass_m.data()[i];
        float& z = depth_m->data()[i];
        if (g > 0.0f && z > 0.0f && g <= z * 1.0001f + 0.001f) z = 0.0f;
    }
}

KinectSensor::KinectSensor(const SensorParams& params, const CameraIntrinsics& intrinsics,
                           std::uint64_t seed)
    : params_(params),
      intrinsics_(intrinsics),
      pixel_rng_(Rng(seed).Fork(1)),
      drift_rng_(Rng(seed).Fork(2)) {
    SGF_ASSERT(intrinsics.IsValid());
    UpdateDrift();
}

float KinectSensor::ExposureGain() const {
    return params_.clean ? 1.0f : std::exp2(exposure_stops_);
}

void KinectSensor::Advance(double dt_s) {
    time_s_ += dt_s;
    UpdateDrift();
}

// Exposure and white balance follow a Catmull-Rom curve through random knots drift_time_s
// apart: smooth from frame to frame (an auto-exposure settling), varied over a sequence.
void KinectSensor::UpdateDrift() {
    const double t = time_s_ / std::max(1e-3f, params_.drift_time_s);
    const std::size_t i = static_cast<std::size_t>(t);
    while (knots_.size() < i + 3) {
        std::array<float, 4> k;
        k[0] = static_cast<float>(drift_rng_.Normal(0.0, params_.exposure_sigma_stops));
        for (int c = 1; c < 4; ++c) {
            k[c] = static_cast<float>(drift_rng_.Normal(0.0, params_.white_balance_sigma));
        }
        knots_.push_back(k);
    }
    const float u = static_cast<float>(t - static_cast<double>(i));
    const auto& p0 = knots_[i == 0 ? 0 : i - 1];
    const auto& p1 = knots_[i];
    const auto& p2 = knots_[i + 1];
    const auto& p3 = knots_[i + 2];
    std::array<float, 4> v;
    for (int c = 0; c < 4; ++c) {
        v[c] = 0.5f * (2.0f * p1[c] + (-p0[c] + p2[c]) * u +
                       (2.0f * p0[c] - 5.0f * p1[c] + 4.0f * p2[c] - p3[c]) * u * u +
                       (-p0[c] + 3.0f * p1[c] - 3.0f * p2[c] + p3[c]) * u * u * u);
    }
    exposure_stops_ = v[0];
    for (int c = 0; c < 3; ++c) white_balance_[c] = 1.0f + v[c + 1];
}

void KinectSensor::DropGrazingAndEdges(const DepthImage& depth, Image<std::uint8_t>* keep) {
    const int w = depth.width(), h = depth.height();
    std::vector<float> rx(w), ry(h);
    for (int u = 0; u < w; ++u) rx[u] = static_cast<float>((u - intrinsics_.cx) / intrinsics_.fx);
    for (int v = 0; v < h; ++v) ry[v] = static_cast<float>((v - intrinsics_.cy) / intrinsics_.fy);
    const float cos_start = std::cos(params_.grazing_start_deg * static_cast<float>(kPi) / 180.0f);
    const float cos_max = std::cos(params_.grazing_max_deg * static_cast<float>(kPi) / 180.0f);
    const float cos_start_sq = cos_start * cos_start;
    const float fx = static_cast<float>(intrinsics_.fx), fy = static_cast<float>(intrinsics_.fy);
    if (ray_sq_.size() != static_cast<std::size_t>(w) * h) {
        ray_sq_.resize(static_cast<std::size_t>(w) * h);
        for (int v = 0; v < h; ++v) {
            for (int u = 0; u < w; ++u) ray_sq_[v * w + u] = rx[u] * rx[u] + ry[v] * ry[v] + 1.0f;
        }
    }
    const std::vector<float>& ray_sq = ray_sq_;
    Image<std::uint8_t>& edge = edge_;
    std::vector<int> edge_pixels;
    // Neighbours are clamped at the border, so the outermost pixels are tested too.
    for (int v = 0; v < h; ++v) {
        const int vu = std::max(v - 1, 0), vd = std::min(v + 1, h - 1);
        const float* up = depth.row(vu);
        const float* mid = depth.row(v);
        const float* down = depth.row(vd);
        for (int u = 0; u < w; ++u) {
            const int ul = std::max(u - 1, 0), ur = std::min(u + 1, w - 1);
            const float z = mid[u];
            if (z <= 0.0f) continue;
            const float jump = params_.edge_jump_m + params_.edge_jump_rel * z;
            const float zl = mid[ul], zr = mid[ur], zu = up[u], zd = down[u];
            float a, b;  // slopes dz/dx_n and dz/dy_n, see below
            const float max_gap = std::max(std::max(std::abs(zl - z), std::abs(zr - z)),
                                           std::max(std::abs(zu - z), std::abs(zd - z)));
            if (max_gap <= jump && std::min(std::min(zl, zr), std::min(zu, zd)) > 0.0f && ul != u &&
                ur != u && vu != v && vd != v) {
                // The common case, a continuous surface: central differences.
                a = 0.5f * (zr - zl) * fx;
                b = 0.5f * (zd - zu) * fy;
            } else {
                // A discontinuity jumps on one side only; a steep but continuous surface
                // changes on both. Slopes use the smoother side, so edges get a sound normal.
                const float dl = ul == u ? kNoDepth : Gap(z, zl);
                const float dr = ur == u ? kNoDepth : Gap(z, zr);
                const float du_gap = vu == v ? kNoDepth : Gap(z, zu);
                const float dd = vd == v ? kNoDepth : Gap(z, zd);
                if ((std::max(dl, dr) > jump && std::min(dl, dr) <= jump) ||
                    (std::max(du_gap, dd) > jump && std::min(du_gap, dd) <= jump)) {
                    edge_pixels.push_back(v * w + u);
                }
                if (std::min(dl, dr) == kNoDepth || std::min(du_gap, dd) == kNoDepth) continue;
                a = (dl <= dr ? z - zl : zr - z) * fx;
                b = (du_gap <= dd ? z - zu : zd - z) * fy;
            }
            // With P = z r, r = (x_n, y_n, 1), the normal is parallel to (-a, -b, a x_n + b y_n
            // + z) where a = dz/dx_n and b = dz/dy_n, and its dot product with r is z: the
            // angle needs no cross product.
            const float nz = a * rx[u] + b * ry[v] + z;
            const float norms_sq = (a * a + b * b + nz * nz) * ray_sq[v * w + u];
            if (z * z >= cos_start_sq * norms_sq) continue;
            const float cos_angle = z / std::sqrt(norms_sq);
            const float p_drop =
                cos_angle <= cos_max ? 1.0f : (cos_start - cos_angle) / (cos_start - cos_max);
            if (Uniform16(pixel_rng_.NextU64()) < p_drop) keep->at(u, v) = 0;
        }
    }
    // Edge pixels and a band around them go missing at random, less often farther out:
    // `edge` holds the Chebyshev distance to the nearest edge pixel, up to the band width.
    const int band = std::max(1, params_.edge_width_px);
    edge = Image<std::uint8_t>(w, h, static_cast<std::uint8_t>(std::min(band, 255)));
    for (int i : edge_pixels) {
        const int u = i % w, v = i / w;
        for (int y = std::max(0, v - band + 1); y <= std::min(h - 1, v + band - 1); ++y) {
            for (int x = std::max(0, u - band + 1); x <= std::min(w - 1, u + band - 1); ++x) {
                const int d = std::max(std::abs(x - u), std::abs(y - v));
                std::uint8_t& e = edge.at(x, y);
                e = std::min<std::uint8_t>(e, static_cast<std::uint8_t>(d));
            }
        }
    }
    for (int i : edge_pixels) {
        const int u = i % w, v = i / w;
        for (int y = std::max(0, v - band + 1); y <= std::min(h - 1, v + band - 1); ++y) {
            for (int x = std::max(0, u - band + 1); x <= std::min(w - 1, u + band - 1); ++x) {
                std::uint8_t& e = edge.at(x, y);
                if (e >= band) continue;  // visited already
                const float p =
                    params_.edge_drop_probability * (1.0f - static_cast<float>(e) / band);
                e = static_cast<std::uint8_t>(band);
                if (depth.at(x, y) > 0.0f && Uniform16(pixel_rng_.NextU64()) < p)
                    keep->at(x, y) = 0;
            }
        }
    }
}

void KinectSensor::DropBlobs(Image<std::uint8_t>* keep) {
    const int w = keep->width(), h = keep->height();
    const int max_blobs = static_cast<int>(std::lround(2.0f * params_.dropout_blobs_per_frame));
    const int blobs = max_blobs > 0 ? pixel_rng_.UniformInt(0, max_blobs) : 0;
    const double scale = w / 640.0;
    for (int b = 0; b < blobs; ++b) {
        const double cx = pixel_rng_.Uniform(0.0, w), cy = pixel_rng_.Uniform(0.0, h);
        const double r = scale * pixel_rng_.Uniform(params_.dropout_radius_min_px,
                                                    params_.dropout_radius_max_px);
        const double aspect = pixel_rng_.Uniform(0.5, 1.0), angle = pixel_rng_.Uniform(0.0, kPi);
        const double ca = std::cos(angle), sa = std::sin(angle);
        const int x0 = std::max(0, static_cast<int>(cx - r)),
                  x1 = std::min(w - 1, static_cast<int>(cx + r));
        const int y0 = std::max(0, static_cast<int>(cy - r)),
                  y1 = std::min(h - 1, static_cast<int>(cy + r));
        for (int y = y0; y <= y1; ++y) {
            for (int x = x0; x <= x1; ++x) {
                const double dx = x - cx, dy = y - cy;
                const double a = (ca * dx + sa * dy) / r, c = (-sa * dx + ca * dy) / (r * aspect);
                if (a * a + c * c <= 1.0) keep->at(x, y) = 0;
            }
        }
    }
}

Image<std::uint16_t> KinectSensor::MeasureDepth(const DepthImage& depth_m) {
    SGF_ASSERT(depth_m.width() == intrinsics_.width && depth_m.height() == intrinsics_.height);
    Image<std::uint16_t> out(depth_m.width(), depth_m.height(), 0);
    if (params_.clean) {
        for (std::size_t i = 0; i < depth_m.size(); ++i)
            out.data()[i] = ToMillimetres(depth_m.data()[i]);
        return out;
    }
    Image<std::uint8_t> keep(depth_m.width(), depth_m.height(), 1);
    DropGrazingAndEdges(depth_m, &keep);
    DropBlobs(&keep);
    const std::vector<float>& normal = NormalTable();
    for (std::size_t i = 0; i < depth_m.size(); ++i) {
        const float z = depth_m.data()[i];
        if (z <= 0.0f || !keep.data()[i]) continue;
        if (z < params_.min_range_m || z > params_.max_range_m) continue;
        const float noisy = z + DepthNoiseSigma(params_, z) * normal[pixel_rng_.NextU64() >> 48];
        out.data()[i] = ToMillimetres(QuantiseDepth(params_, noisy));
    }
    return out;
}

ColorImage KinectSensor::MeasureColor(const ColorImage& color) {
    if (params_.clean) return color;
    const ColorImage in = params_.blur ? Blur3(color) : color;
    std::array<std::array<float, 256>, 3> lut;
    const float gain = ExposureGain();
    for (int c = 0; c < 3; ++c) {
        for (int i = 0; i < 256; ++i) lut[c][i] = static_cast<float>(i) * gain * white_balance_[c];
    }
    const std::vector<float>& normal = NormalTable();
    const float sigma = params_.color_noise_sigma;
    ColorImage out(in.width(), in.height());
    for (std::size_t i = 0; i < in.size(); ++i) {
        const Rgb8 p = in.data()[i];
        const std::uint64_t bits = pixel_rng_.NextU64();
        out.data()[i] = {ToByte(lut[0][p.r] + sigma * normal[bits & 0xffff]),
                         ToByte(lut[1][p.g] + sigma * normal[(bits >> 16) & 0xffff]),
                         ToByte(lut[2][p.b] + sigma * normal[(bits >> 32) & 0xffff])};
    }
    return out;
}

}  // namespace sgf::synth
