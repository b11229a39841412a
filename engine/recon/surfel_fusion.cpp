#include "engine/recon/surfel_fusion.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace sgf::recon {

namespace {

constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

}  // namespace

// Each surfel lands in one cell of an index map `scale` times finer than the working level, the
// nearest one winning. The scale x scale block of a working pixel therefore holds the nearest
// surfels of up to scale^2 sub-pixel positions, so surfels seen from slightly other viewpoints do
// not hide each other. A positive float's bits grow with its value, so one 64-bit min keeps the
// nearest surfel together with its depth.
int SurfelFusion::Splat(const FrameGeometry& g, const SurfelMap& map) {
    const int s = params_.index_map_scale;
    index_width_ = g.width() * s;
    index_height_ = g.height() * s;
    index_.assign(static_cast<std::size_t>(index_width_) * index_height_, kEmpty);
    const Pose T_world_to_camera = g.T_camera_to_world.inverse();
    const Eigen::Matrix3f R = T_world_to_camera.rotation().cast<float>();
    const Eigen::Vector3f t = T_world_to_camera.translation().cast<float>();
    const Eigen::Vector3f eye = g.T_camera_to_world.translation().cast<float>();
    const float fx = static_cast<float>(g.intrinsics.fx) * s;
    const float fy = static_cast<float>(g.intrinsics.fy) * s;
    const float cx = (static_cast<float>(g.intrinsics.cx) + 0.5f) * s;
    const float cy = (static_cast<float>(g.intrinsics.cy) + 0.5f) * s;
    const auto& pos = map.positions();
    const auto& nrm = map.normals();
    int splatted = 0;
    // Chunks wholly behind the camera or projecting beside the index map hold no surfel that
    // could land in it (a box in front of the camera projects into the hull of its corners).
    // The surfels are then visited in index order (sequential memory), skipping those chunks.
    const std::vector<SurfelMap::Chunk>& chunks = map.chunks();
    chunk_visible_.assign(chunks.size(), 0);
    for (std::size_t c = 0; c < chunks.size(); ++c) {
        const SurfelMap::Chunk& chunk = chunks[c];
        if (chunk.surfels == 0) continue;
        float u0 = std::numeric_limits<float>::max(), v0 = u0, u1 = -u0, v1 = -u0;
        int in_front = 0;
        for (int k = 0; k < 8; ++k) {
            const Eigen::Vector3f pc =
                R * chunk.bounds.corner(static_cast<Eigen::AlignedBox3f::CornerType>(k)) + t;
            if (pc.z() <= 0.0f) continue;
            ++in_front;
            const float u = fx * pc.x() / pc.z() + cx, v = fy * pc.y() / pc.z() + cy;
            u0 = std::min(u0, u);
            u1 = std::max(u1, u);
            v0 = std::min(v0, v);
            v1 = std::max(v1, v);
        }
        if (in_front == 0) continue;
        // A pixel of margin against rounding between the corners' and the surfels' projections.
        if (in_front == 8 &&
            (u1 < -1.0f || v1 < -1.0f || u0 >= static_cast<float>(index_width_) + 1.0f ||
             v0 >= static_cast<float>(index_height_) + 1.0f)) {
            continue;
        }
        chunk_visible_[c] = 1;
    }
    const std::vector<std::uint32_t>& chunk_of = map.chunk_of();
    for (std::size_t i = 0; i < pos.size(); ++i) {
        if (!chunk_visible_[chunk_of[i]]) continue;
        const Eigen::Vector3f pc = R * pos[i] + t;
        if (pc.z() <= 0.0f) continue;
        const float inv_z = 1.0f / pc.z();
        const float u = fx * pc.x() * inv_z + cx, v = fy * pc.y() * inv_z + cy;
        if (!(u >= 0.0f && v >= 0.0f && u < index_width_ && v < index_height_)) continue;
        if (nrm[i].dot(pos[i] - eye) >= 0.0f) continue;  // back-facing
        const std::size_t cell =
            static_cast<std::size_t>(v) * index_width_ + static_cast<std::size_t>(u);
        const std::uint64_t key =
            (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(pc.z())) << 32) | i;
        index_[cell] = std::min(index_[cell], key);
        ++splatted;
    }
    return splatted;
}

std::int32_t SurfelFusion::FindMatch(const FrameGeometry& g, const SurfelMap& map, int x,
                                     int y) const {
    const int s = params_.index_map_scale;
    const std::size_t p = static_cast<std::size_t>(y) * g.width() + x;
    const float z = g.depth_m.data()[p];
    const Eigen::Vector3f& n = g.normal_world.data()[p];
    float best = params_.assoc_depth_rel * z + params_.assoc_depth_abs_m;
    std::int32_t match = -1;
    for (int dy = 0; dy < s; ++dy) {
        const std::uint64_t* row =
            index_.data() + static_cast<std::size_t>(y * s + dy) * index_width_ + x * s;
        for (int dx = 0; dx < s; ++dx) {
            const std::uint64_t key = row[dx];
            if (key == kEmpty) continue;
            const float zs = std::bit_cast<float>(static_cast<std::uint32_t>(key >> 32));
            const float dz = std::abs(zs - z);
            if (dz >= best) continue;
            const auto i = static_cast<std::int32_t>(key & 0xffffffffu);
            if (map.normals()[static_cast<std::size_t>(i)].dot(n) <= params_.assoc_normal_dot_min)
                continue;
            best = dz;
            match = i;
        }
    }
    return match;
}

std::int32_t SurfelFusion::FindCover(const FrameGeometry& g, const SurfelMap& map, int x, int y,
                                     float radius) const {
    const int s = params_.index_map_scale;
    const std::size_t p = static_cast<std::size_t>(y) * g.width() + x;
    const float z = g.depth_m.data()[p];
    const Eigen::Vector3f& n = g.normal_world.data()[p];
    const Eigen::Vector3f& v = g.vertex_world.data()[p];
    const float window = params_.assoc_depth_rel * z + params_.assoc_depth_abs_m;
    const float max_radius = params_.cover_radius_ratio * radius;
    const int y0 = std::max(y - 1, 0) * s, y1 = std::min(y + 2, g.height()) * s;
    const int x0 = std::max(x - 1, 0) * s, x1 = std::min(x + 2, g.width()) * s;
    float best = std::numeric_limits<float>::max();
    std::int32_t cover = -1;
    for (int cy = y0; cy < y1; ++cy) {
        const std::uint64_t* row = index_.data() + static_cast<std::size_t>(cy) * index_width_;
        for (int cx = x0; cx < x1; ++cx) {
            const std::uint64_t key = row[cx];
            if (key == kEmpty) continue;
            const float zs = std::bit_cast<float>(static_cast<std::uint32_t>(key >> 32));
            if (std::abs(zs - z) >= window) continue;
            const auto i = static_cast<std::size_t>(key & 0xffffffffu);
            const float r = map.radii_m()[i];
            if (r > max_radius) continue;
            const Eigen::Vector3f& ns = map.normals()[i];
            if (ns.dot(n) <= params_.assoc_normal_dot_min) continue;
            const Eigen::Vector3f d = v - map.positions()[i];
            const float along = d.dot(ns);
            const float in_plane = d.squaredNorm() - along * along;
            if (in_plane > r * r || in_plane >= best) continue;
            best = in_plane;
            cover = static_cast<std::int32_t>(i);
        }
    }
    return cover;
}

FusionStats SurfelFusion::Process(const FrameGeometry& g, std::int32_t frame, SurfelMap* map,
                                  PixelSurfels* pixels) {
    SGF_ASSERT(params_.index_map_scale >= 1);
    FusionStats stats;
    stats.removed_surfels =
        static_cast<int>(map->RemoveStale(frame, params_.unstable_timeout_frames));
    stats.splatted_surfels = Splat(g, *map);
    const int w = g.width(), h = g.height();
    if (pixels->surfel.width() != w || pixels->surfel.height() != h) {
        pixels->surfel = Image<std::int32_t>(w, h);
        pixels->is_new = Image<std::uint8_t>(w, h);
        pixels->covered = Image<std::uint8_t>(w, h);
    }
    const float f = 0.5f * static_cast<float>(g.intrinsics.fx + g.intrinsics.fy);
    const auto new_radius = [&](std::size_t p) {
        const Eigen::Vector3f& vc = g.vertex_camera.data()[p];
        const float cos_view =
            std::max(std::abs(g.normal_camera.data()[p].dot(vc)) / vc.norm(), 0.3f);
        return params_.radius_scale * g.depth_m.data()[p] / f / cos_view;
    };
    // Matches and covers are decided on the map as splatted, before any pixel fuses into it, so
    // they do not depend on the order of the pixels. (A surfel lies in one pixel's cells, so a
    // match never sees another pixel's fusion anyway; a cover looks into the neighbours' cells.)
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + x;
            pixels->is_new.data()[p] = 0;
            pixels->covered.data()[p] = 0;
            pixels->surfel.data()[p] = -1;
            if (!g.Usable(p)) continue;
            std::int32_t match = FindMatch(g, *map, x, y);
            if (match < 0 && params_.cover_radius_ratio > 0.0f) {
                match = FindCover(g, *map, x, y, new_radius(p));
                pixels->covered.data()[p] = match >= 0 ? 1 : 0;
            }
            pixels->surfel.data()[p] = match;
        }
    }
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + x;
            if (!g.Usable(p)) continue;
            if (pixels->covered.data()[p]) {
                ++stats.covered_px;
                continue;
            }
            const float radius = new_radius(p);
            const std::int32_t match = pixels->surfel.data()[p];
            if (match >= 0) {
                map->Fuse(static_cast<std::size_t>(match), g.vertex_world.data()[p],
                          g.normal_world.data()[p], g.color.data()[p], radius, 1.0f, frame,
                          params_.confidence_max, params_.stable_confidence);
                ++stats.associated_px;
                continue;
            }
            Surfel s;
            s.position = g.vertex_world.data()[p];
            s.normal = g.normal_world.data()[p];
            s.color = g.color.data()[p];
            s.radius_m = radius;
            s.confidence = 1.0f;
            s.stable = s.confidence >= params_.stable_confidence;
            s.first_seen = s.last_seen = frame;
            pixels->surfel.data()[p] = static_cast<std::int32_t>(map->Add(s));
            pixels->is_new.data()[p] = 1;
            ++stats.new_surfels;
        }
    }
    return stats;
}

}  // namespace sgf::recon
