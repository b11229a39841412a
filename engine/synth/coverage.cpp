#include "engine/synth/coverage.h"

#include <algorithm>
#include <cmath>

#include "engine/io/label_set.h"
#include "engine/synth/random.h"
#include "engine/synth/trajectory.h"

namespace sgf::synth {
namespace {

struct Triangle {
    Eigen::Vector3f a, b, c, normal;
    float area = 0.0f;
    int part = 0;    // index into the object's parts
    int solid = -1;  // index into that part's solids, -1: on none
};

std::vector<Triangle> Triangles(const SceneObject& object) {
    std::vector<Triangle> out;
    for (std::size_t pi = 0; pi < object.parts.size(); ++pi) {
        const ObjectPart& part = object.parts[pi];
        const render::Mesh& m = part.mesh;
        const bool has_normals = m.normals.size() == m.positions.size();
        std::size_t si = 0;  // solids are in triangle order
        for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
            const std::uint32_t i = m.indices[t], j = m.indices[t + 1], k = m.indices[t + 2];
            Triangle tri{m.positions[i], m.positions[j], m.positions[k], {}, 0.0f};
            const Eigen::Vector3f n = (tri.b - tri.a).cross(tri.c - tri.a);
            tri.area = 0.5f * n.norm();
            if (tri.area <= 1e-10f) continue;
            tri.normal = n.normalized();
            // Winding may be either way; the mesh's own normals say which side is out.
            if (has_normals && tri.normal.dot(m.normals[i] + m.normals[j] + m.normals[k]) < 0.0f) {
                tri.normal = -tri.normal;
            }
            const auto number = static_cast<std::uint32_t>(t / 3);
            while (si < part.solids.size() && part.solids[si].end_triangle <= number) ++si;
            tri.part = static_cast<int>(pi);
            tri.solid = si < part.solids.size() && part.solids[si].first_triangle <= number
                            ? static_cast<int>(si)
                            : -1;
            out.push_back(tri);
        }
    }
    return out;
}

bool HasSolids(const SceneObject& object) {
    for (const ObjectPart& part : object.parts) {
        if (!part.solids.empty()) return true;
    }
    return false;
}

// Whether `q` lies where no camera can look: inside a closed primitive of any object (the
// mattress on its bed frame, the doors on a fridge's body, a box on a table) other than the one
// the sample is on, or, for objects without closed primitives, inside another object's box
// unless that is a wall or floor thicker than a slab. `has_solids[i]`: whether object i has
// closed primitives (all false: the version 1 rule, whole boxes only).
bool InsideSolid(const Scene& scene, const std::vector<char>& has_solids, const Triangle& on,
                 std::size_t self, const Eigen::Vector3f& q) {
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneObject& o = scene.objects[i];
        if (o.bounds.isEmpty() || !o.bounds.contains(q)) continue;
        if (!has_solids[i]) {
            if (i == self) continue;
            const bool structural = o.class_id == io::kWallClass || o.class_id == io::kFloorClass;
            if (structural && o.bounds.sizes().minCoeff() > 0.5f) continue;  // not a thin slab
            return true;
        }
        for (std::size_t pi = 0; pi < o.parts.size(); ++pi) {
            const std::vector<Solid>& solids = o.parts[pi].solids;
            for (std::size_t si = 0; si < solids.size(); ++si) {
                const bool own = i == self && static_cast<int>(pi) == on.part &&
                                 static_cast<int>(si) == on.solid;
                if (!own && solids[si].box.contains(q)) return true;
            }
        }
    }
    return false;
}

// Whether any camera of the trajectory could see the sample's side of the surface.
bool CouldBeVisible(const Scene& scene, const CoverageParams& params,
                    const std::vector<char>& has_solids, std::size_t self, const Triangle& on,
                    const Eigen::Vector3f& p) {
    const Eigen::Vector3f& n = on.normal;
    if (n.z() < -0.7f && p.z() < params.min_camera_height_m) return false;
    if (n.z() > 0.7f && p.z() > params.max_camera_height_m) return false;
    const Eigen::Vector3f q = p + params.contact_offset_m * n;
    if (q.z() < 0.0f || q.z() > scene.wall_height_m) return false;
    if (!PointInPolygon(scene.floor_polygon, q.head<2>())) return false;
    return !InsideSolid(scene, has_solids, on, self, q);
}

}  // namespace

std::vector<SurfaceSample> SampleVisibleSurface(const Scene& scene, const CoverageParams& params,
                                                std::uint64_t seed, std::vector<int>* per_object) {
    Rng rng(seed);
    std::vector<SurfaceSample> samples;
    if (per_object) per_object->assign(scene.objects.size(), 0);
    std::vector<char> has_solids(scene.objects.size(), 0);
    for (std::size_t i = 0; i < scene.objects.size() && params.primitive_contacts; ++i) {
        has_solids[i] = HasSolids(scene.objects[i]) ? 1 : 0;
    }
    for (std::size_t oi = 0; oi < scene.objects.size(); ++oi) {
        const std::vector<Triangle> tris = Triangles(scene.objects[oi]);
        if (tris.empty()) continue;
        std::vector<float> cdf;
        float total = 0.0f;
        for (const Triangle& t : tris) cdf.push_back(total += t.area);
        const int n = std::clamp(static_cast<int>(std::lround(total * params.samples_per_m2)),
                                 params.min_samples, params.max_samples);
        for (int s = 0; s < n; ++s) {
            const float pick = static_cast<float>(rng.Uniform()) * total;
            const std::size_t ti = std::min<std::size_t>(
                std::lower_bound(cdf.begin(), cdf.end(), pick) - cdf.begin(), tris.size() - 1);
            const Triangle& t = tris[ti];
            float u = static_cast<float>(rng.Uniform()), v = static_cast<float>(rng.Uniform());
            if (u + v > 1.0f) {
                u = 1.0f - u;
                v = 1.0f - v;
            }
            const Eigen::Vector3f p = t.a + u * (t.b - t.a) + v * (t.c - t.a);
            if (!CouldBeVisible(scene, params, has_solids, oi, t, p)) continue;
            samples.push_back({p, t.normal, static_cast<std::uint32_t>(oi)});
            if (per_object) ++(*per_object)[oi];
        }
    }
    return samples;
}

CoverageCounter::CoverageCounter(const Scene& scene, const CoverageParams& params,
                                 std::uint64_t seed)
    : scene_(scene), params_(params) {
    std::vector<int> counts;
    unobserved_ = SampleVisibleSurface(scene, params, seed, &counts);
    for (std::size_t oi = 0; oi < scene.objects.size(); ++oi) {
        ObjectCoverage entry;
        entry.id = scene.objects[oi].id;
        entry.class_id = scene.objects[oi].class_id;
        entry.samples = counts[oi];
        report_.push_back(entry);
    }
}

void CoverageCounter::AddFrame(const CameraIntrinsics& k, const Pose& T_camera_to_world,
                               const DepthImage& depth_m, const IdImage& ids, float max_range_m) {
    SGF_ASSERT(depth_m.width() == k.width && depth_m.height() == k.height);
    SGF_ASSERT(ids.width() == k.width && ids.height() == k.height);
    const Eigen::Matrix4f T = T_camera_to_world.inverse().matrix().cast<float>();
    const Eigen::Matrix3f R = T.topLeftCorner<3, 3>();
    const Eigen::Vector3f t = T.topRightCorner<3, 1>();
    const float fx = static_cast<float>(k.fx), fy = static_cast<float>(k.fy);
    const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < unobserved_.size(); ++i) {
        const SurfaceSample& s = unobserved_[i];
        const Eigen::Vector3f pc = R * s.position + t;
        bool seen = false;
        if (pc.z() > 0.05f && pc.z() <= max_range_m) {
            const int u = static_cast<int>(std::lround(fx * pc.x() / pc.z() + cx));
            const int v = static_cast<int>(std::lround(fy * pc.y() / pc.z() + cy));
            if (u >= 0 && v >= 0 && u < k.width && v < k.height) {
                const float tol = params_.depth_tolerance_m + params_.depth_tolerance_rel * pc.z();
                seen = std::abs(depth_m.at(u, v) - pc.z()) < tol &&
                       ids.at(u, v) == scene_.objects[s.object_index].id;
            }
        }
        if (seen) {
            ++report_[s.object_index].observed;
        } else {
            unobserved_[kept++] = s;
        }
    }
    unobserved_.resize(kept);
}

std::vector<ObjectCoverage> CoverageCounter::Report() const { return report_; }

double MeanCoverage(const std::vector<ObjectCoverage>& coverage) {
    if (coverage.empty()) return 0.0;
    double sum = 0.0;
    for (const ObjectCoverage& c : coverage) sum += c.Fraction();
    return sum / static_cast<double>(coverage.size());
}

}  // namespace sgf::synth
