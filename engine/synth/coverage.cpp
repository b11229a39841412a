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

std::vector<Eigen::Vector3d> ReachableViewpoints(const Scene& scene, const CoverageParams& params) {
    std::vector<Eigen::Vector3d> out;
    if (scene.floor_polygon.size() < 3 || params.reach_grid_m <= 0.0f || params.reach_heights < 1) {
        return out;
    }
    Eigen::AlignedBox2f plan;
    for (const Eigen::Vector2f& p : scene.floor_polygon) plan.extend(p);
    const float g = params.reach_grid_m;
    const int nx = static_cast<int>(std::floor(plan.sizes().x() / g));
    const int ny = static_cast<int>(std::floor(plan.sizes().y() / g));
    // A centred grid: equal margins on both sides.
    const Eigen::Vector2f origin =
        plan.min() + 0.5f * (plan.sizes() - Eigen::Vector2f(nx * g, ny * g));
    const float lo = params.min_camera_height_m, hi = params.max_camera_height_m;
    for (int h = 0; h < params.reach_heights; ++h) {
        const float z = params.reach_heights == 1
                            ? 0.5f * (lo + hi)
                            : lo + (hi - lo) * static_cast<float>(h) /
                                       static_cast<float>(params.reach_heights - 1);
        for (int iy = 0; iy <= ny; ++iy) {
            for (int ix = 0; ix <= nx; ++ix) {
                const Eigen::Vector2f p = origin + Eigen::Vector2f(ix * g, iy * g);
                const Eigen::Vector3d eye(p.x(), p.y(), z);
                if (IsFreePosition(scene, eye, params.reach_clearance_m)) out.push_back(eye);
            }
        }
    }
    return out;
}

CoverageCounter::CoverageCounter(const Scene& scene, const CoverageParams& params,
                                 std::uint64_t seed)
    : scene_(scene), params_(params) {
    samples_ = SampleVisibleSurface(scene, params, seed);
    observed_.assign(samples_.size(), 0);
    reachable_.assign(samples_.size(), 1);
    unseen_.resize(samples_.size());
    for (std::size_t i = 0; i < unseen_.size(); ++i) unseen_[i] = i;
    for (const SceneObject& o : scene.objects) {
        ObjectCoverage entry;
        entry.id = o.id;
        entry.class_id = o.class_id;
        report_.push_back(entry);
    }
}

namespace {

// Whether sample `s` shows in the view: in range, inside the image, at the rendered depth and
// with its object's id.
bool SeenInView(const SurfaceSample& s, std::uint32_t object_id, const Eigen::Matrix3f& R,
                const Eigen::Vector3f& t, const CameraIntrinsics& k, const DepthImage& depth_m,
                const IdImage& ids, float max_range_m, const CoverageParams& params) {
    const Eigen::Vector3f pc = R * s.position + t;
    if (pc.z() <= 0.05f || pc.z() > max_range_m) return false;
    const int u = static_cast<int>(
        std::lround(static_cast<float>(k.fx) * pc.x() / pc.z() + static_cast<float>(k.cx)));
    const int v = static_cast<int>(
        std::lround(static_cast<float>(k.fy) * pc.y() / pc.z() + static_cast<float>(k.cy)));
    if (u < 0 || v < 0 || u >= k.width || v >= k.height) return false;
    const float tol = params.depth_tolerance_m + params.depth_tolerance_rel * pc.z();
    return std::abs(depth_m.at(u, v) - pc.z()) < tol && ids.at(u, v) == object_id;
}

// World-from-camera rotation (OpenCV axes: x right, y down, z forward) looking along `f`.
Eigen::Matrix3d LookRotation(const Eigen::Vector3d& f) {
    const Eigen::Vector3d right =
        std::abs(f.z()) > 0.9 ? Eigen::Vector3d::UnitX() : f.cross(Eigen::Vector3d::UnitZ());
    Eigen::Matrix3d R;
    R.col(0) = right.normalized();
    R.col(1) = f.cross(R.col(0)).normalized();
    R.col(2) = f.normalized();
    return R;
}

}  // namespace

void CoverageCounter::AddFrame(const CameraIntrinsics& k, const Pose& T_camera_to_world,
                               const DepthImage& depth_m, const IdImage& ids, float max_range_m) {
    SGF_ASSERT(depth_m.width() == k.width && depth_m.height() == k.height);
    SGF_ASSERT(ids.width() == k.width && ids.height() == k.height);
    const Eigen::Matrix4f T = T_camera_to_world.inverse().matrix().cast<float>();
    const Eigen::Matrix3f R = T.topLeftCorner<3, 3>();
    const Eigen::Vector3f t = T.topRightCorner<3, 1>();
    std::size_t kept = 0;
    for (const std::size_t i : unseen_) {
        const SurfaceSample& s = samples_[i];
        if (SeenInView(s, scene_.objects[s.object_index].id, R, t, k, depth_m, ids, max_range_m,
                       params_)) {
            observed_[i] = 1;
        } else {
            unseen_[kept++] = i;
        }
    }
    unseen_.resize(kept);
}

int CoverageCounter::MarkReachable(render::Renderer& renderer, const render::Mesh& mesh,
                                   float max_range_m) {
    const std::vector<Eigen::Vector3d> eyes = ReachableViewpoints(scene_, params_);
    if (eyes.empty()) return 0;  // no reachable positions known: every sample counts
    const int px = std::max(params_.reach_view_px, 8);
    // A 90 degree square view: f = half the size over tan(45 deg).
    const double f = 0.5 * px;
    const CameraIntrinsics k{px, px, f, f, 0.5 * (px - 1), 0.5 * (px - 1)};
    std::fill(reachable_.begin(), reachable_.end(), 0);
    std::vector<std::size_t> pending(samples_.size());
    for (std::size_t i = 0; i < pending.size(); ++i) pending[i] = i;
    const Eigen::Vector3d directions[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                          -Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(),
                                          -Eigen::Vector3d::UnitZ()};
    int views = 0;
    for (const Eigen::Vector3d& eye : eyes) {
        for (const Eigen::Vector3d& dir : directions) {
            if (pending.empty()) return views;
            render::RenderView view;
            view.intrinsics = k;
            view.T_camera_to_world = Pose::Identity();
            view.T_camera_to_world.linear() = LookRotation(dir);
            view.T_camera_to_world.translation() = eye;
            view.near_m = 0.05f;
            view.far_m = 50.0f;
            renderer.BeginFrame(view);
            renderer.Draw(mesh, {.shaded = false});
            const DepthImage depth = renderer.ReadDepth();
            const IdImage ids = renderer.ReadIds();
            ++views;
            const Eigen::Matrix3f R = view.T_camera_to_world.linear().transpose().cast<float>();
            const Eigen::Vector3f t = (-(R.cast<double>() * eye)).cast<float>();
            std::size_t kept = 0;
            for (const std::size_t i : pending) {
                const SurfaceSample& s = samples_[i];
                if (SeenInView(s, scene_.objects[s.object_index].id, R, t, k, depth, ids,
                               max_range_m, params_)) {
                    reachable_[i] = 1;
                } else {
                    pending[kept++] = i;
                }
            }
            pending.resize(kept);
        }
    }
    return views;
}

std::vector<ObjectCoverage> CoverageCounter::Report() const {
    std::vector<ObjectCoverage> out = report_;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
        ObjectCoverage& c = out[samples_[i].object_index];
        c.samples += reachable_[i] || observed_[i];
        c.observed += observed_[i];
    }
    return out;
}

std::vector<SurfaceSample> CoverageCounter::Unobserved(std::uint32_t object_index) const {
    std::vector<SurfaceSample> out;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
        if (samples_[i].object_index == object_index && reachable_[i] && !observed_[i]) {
            out.push_back(samples_[i]);
        }
    }
    return out;
}

int CoverageCounter::CountNewlyObserved(std::uint32_t object_index, const CameraIntrinsics& k,
                                        const Pose& T_camera_to_world, const DepthImage& depth_m,
                                        const IdImage& ids, float max_range_m) const {
    SGF_ASSERT(depth_m.width() == k.width && depth_m.height() == k.height);
    SGF_ASSERT(ids.width() == k.width && ids.height() == k.height);
    const Eigen::Matrix4f T = T_camera_to_world.inverse().matrix().cast<float>();
    const Eigen::Matrix3f R = T.topLeftCorner<3, 3>();
    const Eigen::Vector3f t = T.topRightCorner<3, 1>();
    const std::uint32_t id = scene_.objects[object_index].id;
    int n = 0;
    for (const std::size_t i : unseen_) {
        const SurfaceSample& s = samples_[i];
        if (s.object_index == object_index &&
            SeenInView(s, id, R, t, k, depth_m, ids, max_range_m, params_)) {
            ++n;
        }
    }
    return n;
}

double MeanCoverage(const std::vector<ObjectCoverage>& coverage) {
    if (coverage.empty()) return 0.0;
    double sum = 0.0;
    for (const ObjectCoverage& c : coverage) sum += c.Fraction();
    return sum / static_cast<double>(coverage.size());
}

}  // namespace sgf::synth
