#include "engine/synth/view_picker.h"

#include <algorithm>
#include <cmath>

namespace sgf::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

bool SegmentsCross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
    auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
        return u.x() * v.y() - u.y() * v.x();
    };
    const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
    const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

}  // namespace

bool SightStaysInRoom(const Scene& scene, const Eigen::Vector2d& eye,
                      const Eigen::Vector2d& target) {
    const auto& poly = scene.floor_polygon;
    // Stop short of the target: wall samples lie on the polygon itself.
    const Eigen::Vector2d end = eye + 0.97 * (target - eye);
    for (std::size_t i = 0; i < poly.size(); ++i) {
        if (SegmentsCross(eye, end, poly[i].cast<double>(),
                          poly[(i + 1) % poly.size()].cast<double>())) {
            return false;
        }
    }
    return true;
}

bool SegmentHitsBox(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                    const Eigen::AlignedBox3f& box) {
    float t0 = 0.0f, t1 = 1.0f;
    for (int k = 0; k < 3; ++k) {
        const float d = b[k] - a[k];
        if (std::abs(d) < 1e-9f) {
            if (a[k] < box.min()[k] || a[k] > box.max()[k]) return false;
            continue;
        }
        float u = (box.min()[k] - a[k]) / d, v = (box.max()[k] - a[k]) / d;
        if (u > v) std::swap(u, v);
        t0 = std::max(t0, u);
        t1 = std::min(t1, v);
        if (t0 > t1) return false;
    }
    return true;
}

std::vector<Eigen::AlignedBox3f> ClosedPrimitiveBoxes(const Scene& scene) {
    std::vector<Eigen::AlignedBox3f> boxes;
    for (const SceneObject& o : scene.objects) {
        for (const ObjectPart& part : o.parts) {
            for (const Solid& solid : part.solids) {
                Eigen::AlignedBox3f b = solid.box;
                b.min().array() += 0.003f;  // a sample on a face is not behind its own box
                b.max().array() -= 0.003f;
                if (!b.isEmpty()) boxes.push_back(b);
            }
        }
    }
    return boxes;
}

bool SightBlocked(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                  const std::vector<Eigen::AlignedBox3f>& boxes) {
    const Eigen::Vector3f d = target - eye;
    const float dist = d.norm();
    if (dist < 0.05f) return false;
    const Eigen::Vector3f end = eye + d * ((dist - 0.02f) / dist);  // stop short of the face
    for (const Eigen::AlignedBox3f& box : boxes) {
        if (SegmentHitsBox(eye, end, box)) return true;
    }
    return false;
}

ViewPicker::ViewPicker(const Scene& scene, const TrajectoryParams& params, std::uint64_t seed,
                       const WalkFocus* focus)
    : scene_(scene), params_(params) {
    // Coarse samples: enough to rank directions, cheap enough for dozens per keyframe.
    CoverageParams coarse;
    coarse.samples_per_m2 = 40.0f;
    coarse.min_samples = 12;
    coarse.max_samples = 300;
    coarse.min_camera_height_m = params.min_height_m;
    coarse.max_camera_height_m = params.max_height_m;
    coarse.primitive_contacts = false;  // version 1 trajectories (see CoverageParams)
    std::vector<int> counts;
    samples_ = SampleVisibleSurface(scene, coarse, seed, &counts);
    for (const SurfaceSample& s : samples_) weight_.push_back(1.0f / counts[s.object_index]);
    if (focus != nullptr) {
        // The focused targets join the coarse samples (which may leave out what lies inside
        // another object's box, such as objects on shelves), each object weighing `weight`.
        for (const std::vector<SurfaceSample>& t : focus->targets) {
            for (const SurfaceSample& s : t) {
                samples_.push_back(s);
                weight_.push_back(focus->weight / static_cast<float>(t.size()));
            }
        }
    }
    seen_.assign(samples_.size(), 0);
    hidden_.assign(samples_.size(), 0);
    if (params.picker_occlusion) boxes_ = ClosedPrimitiveBoxes(scene);
}

void ViewPicker::MarkHidden(const Eigen::Vector3d& eye) {
    const Eigen::Vector3f e = eye.cast<float>();
    for (std::size_t i = 0; i < samples_.size(); ++i) {
        hidden_[i] = 0;
        if (seen_[i]) continue;
        if ((samples_[i].position - e).norm() > 4.0f) continue;
        hidden_[i] = SightBlocked(e, samples_[i].position, boxes_) ? 1 : 0;
    }
}

double ViewPicker::Gain(const Eigen::Vector3d& eye, const LookKey& look, bool mark) {
    const double cp = std::cos(look.pitch);
    const Eigen::Vector3d f(cp * std::cos(look.yaw), cp * std::sin(look.yaw), std::sin(look.pitch));
    const Eigen::Vector3d right = f.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d down = f.cross(right);
    // A margin inside the image: samples at the border are seen only for a moment.
    const double tx = 0.85 * std::tan(0.5 * params_.horizontal_fov_deg * kDeg);
    const double ty = 0.85 * std::tan(0.5 * params_.vertical_fov_deg * kDeg);
    double gain = 0.0;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
        if (seen_[i] || hidden_[i]) continue;
        const Eigen::Vector3d d = samples_[i].position.cast<double>() - eye;
        const double z = d.dot(f);
        if (z < 0.5 || z > 4.0) continue;
        if (std::abs(d.dot(right)) > tx * z || std::abs(d.dot(down)) > ty * z) continue;
        const double dist = d.norm();
        if (-samples_[i].normal.cast<double>().dot(d) < 0.25 * dist) continue;  // grazing/back
        if (!SightStaysInRoom(scene_, eye.head<2>(),
                              samples_[i].position.head<2>().cast<double>())) {
            continue;
        }
        gain += weight_[i];
        if (mark) seen_[i] = 1;
    }
    return gain;
}

LookKey ViewPicker::Pick(const Eigen::Vector3d& eye, const LookKey* previous, Rng& rng) {
    const double reach = 0.8 * params_.max_angular_speed_dps * kDeg * params_.look_interval_s;
    if (!boxes_.empty()) MarkHidden(eye);
    std::vector<double> yaws;
    if (previous) {
        for (int j = -4; j <= 4; ++j) yaws.push_back(previous->yaw + reach * j / 4.0);
    } else {
        for (int j = 0; j < 16; ++j) yaws.push_back(2.0 * kPi * j / 16.0);
    }
    const double lo = params_.min_pitch_deg * kDeg, hi = params_.max_pitch_deg * kDeg;
    LookKey best{yaws.front(), std::clamp(-params_.pitch_down_deg * kDeg, lo, hi)};
    double best_score = -1.0;
    for (double yaw : yaws) {
        for (double pitch_deg : {-45.0, -28.0, -12.0, 8.0}) {
            const LookKey look{yaw, std::clamp(pitch_deg * kDeg, lo, hi)};
            const double turn = previous ? std::abs(yaw - previous->yaw) : 0.0;
            // Ties go to smaller turns; the jitter varies scans of one room between seeds.
            const double score = Gain(eye, look, false) * rng.Uniform(0.95, 1.05) - 1e-3 * turn;
            if (score > best_score) {
                best_score = score;
                best = look;
            }
        }
    }
    if (best_score <= 1e-3 && previous) {
        // Everything in reach was seen: keep sweeping the way the camera was turning.
        return {previous->yaw + 0.5 * reach, std::clamp(-params_.pitch_down_deg * kDeg, lo, hi)};
    }
    Gain(eye, best, true);
    return best;
}

}  // namespace sgf::synth
