#include "engine/eval/gt_scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/core/error.h"
#include "engine/io/frame_files.h"
#include "engine/io/frame_source.h"
#include "engine/io/image_io.h"
#include "engine/io/ply.h"
#include "engine/io/text_parse.h"

namespace sgf::eval {
namespace {

namespace fs = std::filesystem;

// A tiny deterministic generator (the same samples on every machine).
struct Lcg {
    std::uint64_t state;
    float Next() {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<float>((state >> 40) & 0xFFFFFF) / 16777216.0f;
    }
};

void SampleTriangles(const io::PlyFile& ply, const std::string& file, float spacing_m,
                     GtSurface* out) {
    const auto x = ply.Column("vertex", "x"), y = ply.Column("vertex", "y"),
               z = ply.Column("vertex", "z");
    const auto object = ply.Column("vertex", "objectId");
    const auto cls = ply.Column("vertex", "classId");
    const auto faces = ply.ListColumn("face", "vertex_indices");
    const std::size_t n = x.size();
    std::uint32_t max_id = 0;
    for (double id : object) max_id = std::max(max_id, static_cast<std::uint32_t>(id));
    out->instance_class.assign(max_id + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        out->instance_class[static_cast<std::uint32_t>(object[i])] = static_cast<int>(cls[i]);
    }
    auto vertex = [&](std::int64_t i) {
        return Eigen::Vector3f(static_cast<float>(x[i]), static_cast<float>(y[i]),
                               static_cast<float>(z[i]));
    };
    Lcg rng{0x5eedull};
    const float per_area = 1.0f / (spacing_m * spacing_m);
    for (const auto& f : faces) {
        if (f.size() != 3) continue;
        for (std::int64_t i : f) {
            if (i < 0 || static_cast<std::size_t>(i) >= n) {
                throw InputError(file, std::nullopt, "face refers to vertex " + std::to_string(i));
            }
        }
        const Eigen::Vector3f a = vertex(f[0]), b = vertex(f[1]), c = vertex(f[2]);
        const Eigen::Vector3f cross = (b - a).cross(c - a);
        const float area = 0.5f * cross.norm();
        if (area <= 0.0f) continue;
        // Expected count area * density, rounded stochastically so small triangles count too.
        const float expected = area * per_area;
        int count = static_cast<int>(expected);
        if (rng.Next() < expected - static_cast<float>(count)) ++count;
        const Eigen::Vector3f normal = cross.normalized();
        const auto id = static_cast<std::uint32_t>(object[f[0]]);
        for (int s = 0; s < count; ++s) {
            float u = rng.Next(), v = rng.Next();
            if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
            out->points.push_back(a + u * (b - a) + v * (c - a));
            out->normals.push_back(normal);
            out->instance.push_back(id);
        }
    }
}

// Only poses and instance images are needed, so frames are not decoded: pose/N.txt and
// gt/instance/N.png of every n-th frame, with the intrinsics the reader reports.
void MarkVisible(const std::string& scene_dir, const GtSurfaceParams& params, GtSurface* gt) {
    gt->visible.assign(gt->size(), 0);
    const CameraIntrinsics k = io::OpenFrameSource(scene_dir)->Info().depth_intrinsics;
    const fs::path root(scene_dir);
    const std::vector<io::NumberedFile> instance_files =
        io::ListNumberedFiles((root / "gt" / "instance").string(), "", ".png");
    for (std::size_t i = 0; i < instance_files.size();
         i += static_cast<std::size_t>(params.visibility_frame_step)) {
        const long long number = instance_files[i].number;
        const io::Depth16Image ids = io::ReadDepthImage16(instance_files[i].path, number);
        const std::string pose_path = (root / "pose" / (std::to_string(number) + ".txt")).string();
        const Eigen::Matrix4d T = io::ReadMatrix4(pose_path, number);
        if (auto why = CheckRigid(T)) throw InputError(pose_path, number, *why);
        const Pose camera_to_world = ToPose(T);
        const Pose world_to_camera = camera_to_world.inverse();
        const Eigen::Vector3f eye = camera_to_world.translation().cast<float>();
        const Eigen::Matrix3f R = world_to_camera.linear().cast<float>();
        const Eigen::Vector3f t = world_to_camera.translation().cast<float>();
        for (std::size_t s = 0; s < gt->size(); ++s) {
            if (gt->visible[s]) continue;
            const Eigen::Vector3f p = gt->points[s] + params.visibility_offset_m * gt->normals[s];
            if (gt->normals[s].dot(eye - p) <= 0.0f) continue;  // back face
            const Eigen::Vector3f c = R * p + t;
            if (c.z() <= 0.05f) continue;
            const int u = static_cast<int>(std::lround(k.fx * c.x() / c.z() + k.cx));
            const int v = static_cast<int>(std::lround(k.fy * c.y() / c.z() + k.cy));
            if (u < 0 || v < 0 || u >= ids.width() || v >= ids.height()) continue;
            if (ids.at(u, v) == gt->instance[s]) gt->visible[s] = 1;
        }
    }
}

}  // namespace

GtSurface LoadGtSurface(const std::string& scene_dir, const GtSurfaceParams& params) {
    SGF_ASSERT(params.sample_spacing_m > 0.0f && params.visibility_frame_step >= 1);
    const std::string mesh_path = (fs::path(scene_dir) / "gt" / "mesh.ply").string();
    const io::PlyFile ply = io::PlyFile::Read(mesh_path);
    GtSurface gt;
    SampleTriangles(ply, mesh_path, params.sample_spacing_m, &gt);
    MarkVisible(scene_dir, params, &gt);
    return gt;
}

}  // namespace sgf::eval
