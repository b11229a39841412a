#include "engine/synth/trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/io/label_set.h"
#include "engine/render/orbit_camera.h"
#include "engine/synth/path_planner.h"
#include "engine/synth/random.h"
#include "engine/synth/view_picker.h"

namespace sgf::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double Smoothstep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3.0 - 2.0 * x);
}

// Uniform Catmull-Rom through equally spaced knots `v` (spacing 1), evaluated at `t`.
double CatmullRom1(const std::vector<double>& v, double t) {
    const int n = static_cast<int>(v.size());
    if (n == 1) return v[0];
    t = std::clamp(t, 0.0, static_cast<double>(n - 1));
    const int i = std::min(static_cast<int>(t), n - 2);
    const double u = t - i;
    const double p0 = v[std::max(i - 1, 0)], p1 = v[i], p2 = v[i + 1],
                 p3 = v[std::min(i + 2, n - 1)];
    return 0.5 * (2.0 * p1 + (-p0 + p2) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u * u +
                  (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * u * u * u);
}

// Metres walked at each frame: ease in and out over a second, constant speed between.
std::vector<double> ArcLengths(int frames, double fps, double length_m) {
    const double duration = frames / fps;
    const double ramp = std::min(1.0, 0.5 * duration);
    std::vector<double> s(frames, 0.0);
    double total = 0.0;
    for (int i = 1; i < frames; ++i) {
        const double t = i / fps;
        const double v = std::min(Smoothstep(t / ramp), Smoothstep((duration - t) / ramp));
        total += v;
        s[i] = total;
    }
    for (double& x : s) x = total > 0.0 ? x * length_m / total : 0.0;
    return s;
}

// Per-frame limiter: the look direction may not turn faster than the limits allow.
void LimitRates(std::vector<LookKey>& looks, const TrajectoryParams& params) {
    const double max_yaw = 0.8 * params.max_angular_speed_dps * kDeg / params.fps;
    const double max_pitch = 0.4 * params.max_angular_speed_dps * kDeg / params.fps;
    for (std::size_t i = 1; i < looks.size(); ++i) {
        looks[i].yaw =
            looks[i - 1].yaw + std::clamp(looks[i].yaw - looks[i - 1].yaw, -max_yaw, max_yaw);
        looks[i].pitch = looks[i - 1].pitch +
                         std::clamp(looks[i].pitch - looks[i - 1].pitch, -max_pitch, max_pitch);
    }
}

// Smoothed Gaussian noise: knots at `rate_hz` with standard deviation `sigma`.
std::vector<double> SmoothNoise(Rng& rng, int frames, double fps, double rate_hz, double sigma) {
    const int knots = static_cast<int>(std::ceil(frames / fps * rate_hz)) + 2;
    std::vector<double> v(knots);
    for (double& x : v) x = rng.Normal(0.0, sigma);
    std::vector<double> out(frames);
    for (int i = 0; i < frames; ++i) out[i] = CatmullRom1(v, i / fps * rate_hz);
    return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public
// ---------------------------------------------------------------------------------------------

bool PointInPolygon(const std::vector<Eigen::Vector2f>& poly, const Eigen::Vector2f& p) {
    bool inside = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const Eigen::Vector2f& a = poly[i];
        const Eigen::Vector2f& b = poly[j];
        if ((a.y() > p.y()) != (b.y() > p.y()) &&
            p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
            inside = !inside;
        }
    }
    return inside;
}

float DistanceToPolygonEdges(const std::vector<Eigen::Vector2f>& poly, const Eigen::Vector2f& p) {
    float best = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const Eigen::Vector2f a = poly[i], b = poly[(i + 1) % poly.size()];
        const Eigen::Vector2f ab = b - a;
        const float len_sq = ab.squaredNorm();
        const float t = len_sq > 0.0f ? std::clamp((p - a).dot(ab) / len_sq, 0.0f, 1.0f) : 0.0f;
        best = std::min(best, (a + t * ab - p).norm());
    }
    return best;
}

bool IsFreePosition(const Scene& scene, const Eigen::Vector3d& point, float clearance_m) {
    const Eigen::Vector3f p = point.cast<float>();
    if (!PointInPolygon(scene.floor_polygon, p.head<2>())) return false;
    if (DistanceToPolygonEdges(scene.floor_polygon, p.head<2>()) < clearance_m) return false;
    if (p.z() < 0.0f || p.z() > scene.wall_height_m) return false;
    for (const SceneObject& o : scene.objects) {
        if (o.bounds.isEmpty()) continue;
        const bool structural = o.class_id == io::kWallClass || o.class_id == io::kFloorClass;
        if (structural && o.bounds.sizes().minCoeff() > 0.5f) continue;  // not a thin slab
        Eigen::AlignedBox3f grown = o.bounds;
        grown.min().array() -= clearance_m;
        grown.max().array() += clearance_m;
        if (grown.contains(p)) return false;
    }
    return true;
}

void MaxFrameStep(const std::vector<Pose>& poses, double* translation_m, double* rotation_deg) {
    *translation_m = 0.0;
    *rotation_deg = 0.0;
    for (std::size_t i = 1; i < poses.size(); ++i) {
        *translation_m =
            std::max(*translation_m, (poses[i].translation() - poses[i - 1].translation()).norm());
        const Eigen::AngleAxisd step(poses[i - 1].linear().transpose() * poses[i].linear());
        *rotation_deg = std::max(*rotation_deg, std::abs(step.angle()) / kDeg);
    }
}

double WalkLength(const std::vector<Pose>& poses) {
    double length = 0.0;
    for (std::size_t i = 1; i < poses.size(); ++i) {
        length += (poses[i].translation() - poses[i - 1].translation()).head<2>().norm();
    }
    return length;
}

namespace {

// Camera positions: the planned walk, eased in and out, at a slowly swaying height.
std::vector<Eigen::Vector3d> Eyes(const Scene& scene, const TrajectoryParams& params, Rng& rng,
                                  const WalkFocus* focus) {
    const int frames = params.frames;
    const double duration = frames / params.fps;
    const double budget = 0.8 * params.max_speed_mps * std::max(0.0, duration - 1.0);
    Rng path_rng = rng.Fork(1);
    const WalkPath walk = PlanWalk(scene, params, budget, path_rng, focus);
    const std::vector<double> along =
        ArcLengths(frames, params.fps, std::min(budget, walk.Length()));
    const double lo = params.min_height_m, hi = params.max_height_m;
    const double amp = std::max(0.0, std::min(0.12, 0.5 * (hi - lo) - 0.03));
    const double mid = std::clamp(rng.Uniform(1.3, 1.5), lo + amp + 0.03, hi - amp - 0.03);
    const double period = rng.Uniform(10.0, 14.0), phase = rng.Uniform(0.0, 2.0 * kPi);
    std::vector<Eigen::Vector3d> eyes(frames);
    for (int i = 0; i < frames; ++i) {
        const double t = i / params.fps;
        eyes[i] << walk.At(along[i]), mid + amp * std::sin(2.0 * kPi * t / period + phase);
    }
    return eyes;
}

// Look directions: keyframes by the view picker, interpolated and rate-limited per frame.
std::vector<LookKey> Looks(const Scene& scene, const TrajectoryParams& params,
                           const std::vector<Eigen::Vector3d>& eyes, Rng& rng,
                           const WalkFocus* focus) {
    const int frames = static_cast<int>(eyes.size());
    const double duration = frames / params.fps;
    Rng pick_rng = rng.Fork(2);
    ViewPicker picker(scene, params, rng.Fork(4).NextU64(), focus);
    const int keys = static_cast<int>(std::ceil(duration / params.look_interval_s)) + 1;
    std::vector<double> key_yaw, key_pitch;
    LookKey previous;
    for (int k = 0; k < keys; ++k) {
        const int f =
            std::min(frames - 1, static_cast<int>(k * params.look_interval_s * params.fps));
        previous = picker.Pick(eyes[f], k ? &previous : nullptr, pick_rng);
        key_yaw.push_back(previous.yaw);
        key_pitch.push_back(previous.pitch);
    }
    std::vector<LookKey> looks(frames);
    for (int i = 0; i < frames; ++i) {
        const double t = i / params.fps / params.look_interval_s;
        looks[i] = {CatmullRom1(key_yaw, t), CatmullRom1(key_pitch, t)};
    }
    LimitRates(looks, params);
    return looks;
}

}  // namespace

std::vector<Pose> GenerateTrajectory(const Scene& scene, const TrajectoryParams& params,
                                     std::uint64_t seed, const WalkFocus* focus) {
    SGF_ASSERT(params.fps > 0.0 && params.look_interval_s > 0.0f);
    const int frames = params.frames;
    if (frames <= 0) return {};
    Rng rng(seed);
    const std::vector<Eigen::Vector3d> eyes = Eyes(scene, params, rng, focus);
    const std::vector<LookKey> looks = Looks(scene, params, eyes, rng, focus);
    Rng shake_rng = rng.Fork(3);
    std::vector<std::vector<double>> shake(6);
    for (int c = 0; c < 6; ++c) {
        const double sigma = c < 3 ? params.shake_translation_m : params.shake_rotation_deg * kDeg;
        shake[c] = SmoothNoise(shake_rng, frames, params.fps, params.shake_frequency_hz, sigma);
    }
    std::vector<Pose> poses(frames);
    for (int i = 0; i < frames; ++i) {
        const double cp = std::cos(looks[i].pitch);
        const Eigen::Vector3d dir(cp * std::cos(looks[i].yaw), cp * std::sin(looks[i].yaw),
                                  std::sin(looks[i].pitch));
        Pose pose = render::LookAt(eyes[i], eyes[i] + dir, Eigen::Vector3d::UnitZ());
        const Eigen::Matrix3d jitter = (Eigen::AngleAxisd(shake[3][i], Eigen::Vector3d::UnitX()) *
                                        Eigen::AngleAxisd(shake[4][i], Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(shake[5][i], Eigen::Vector3d::UnitZ()))
                                           .toRotationMatrix();
        pose.linear() = pose.linear() * jitter;
        pose.translation() += Eigen::Vector3d(shake[0][i], shake[1][i], shake[2][i]);
        poses[i] = pose;
    }
    return poses;
}

}  // namespace sgf::synth
