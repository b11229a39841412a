#include "ui/scene_view.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace sgf::ui {
namespace {

constexpr Rgb8 kUnknownGrey{110, 110, 110};
constexpr Rgb8 kStaleGrey{90, 90, 96};
constexpr Rgb8 kUpdatedOrange{255, 150, 30};

Rgb8 Hsv(double h6, double s, double v) {
    const int sector = static_cast<int>(h6) % 6;
    const double f = h6 - std::floor(h6), p = v * (1 - s), q = v * (1 - s * f),
                 t = v * (1 - s * (1 - f));
    const double rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
    auto c = [](double x) { return static_cast<std::uint8_t>(std::lround(255.0 * x)); };
    return {c(rgb[sector][0]), c(rgb[sector][1]), c(rgb[sector][2])};
}

}  // namespace

std::string_view ColorModeName(ColorMode mode) {
    switch (mode) {
        case ColorMode::kRgb:
            return "rgb";
        case ColorMode::kSegment:
            return "segment";
        case ColorMode::kSemantic:
            return "semantic";
        case ColorMode::kInstance:
            return "instance";
        case ColorMode::kPanoptic:
            return "panoptic";
        case ColorMode::kConfidence:
            return "confidence";
        case ColorMode::kEntropy:
            return "entropy";
        case ColorMode::kUpdated:
            return "updated";
    }
    return "rgb";
}

std::optional<ColorMode> ParseColorMode(std::string_view name) {
    if (name == "segments") return ColorMode::kSegment;
    for (ColorMode m : kColorModes) {
        if (ColorModeName(m) == name) return m;
    }
    return std::nullopt;
}

Rgb8 IdColor(std::int64_t id) {
    if (id <= 0) return {90, 90, 90};
    const double h = std::fmod(static_cast<double>(id) * 0.618033988749895, 1.0) * 6.0;
    const double s = 0.55 + 0.35 * std::fmod(static_cast<double>(id) * 0.371, 1.0);
    return Hsv(h, s, 0.95);
}

Rgb8 RampColor(float t) {
    // Piecewise linear through dark blue, teal, green and yellow (viridis-like).
    static constexpr float kStops[4][3] = {
        {68, 1, 84}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    const float x = std::clamp(t, 0.0f, 1.0f) * 3.0f;
    const int k = std::min(2, static_cast<int>(x));
    const float f = x - static_cast<float>(k);
    auto mix = [&](int c) {
        // Rounds half up like std::lround on these non-negative values, without its cost (it
        // runs for every pixel of the timeline's depth picture).
        return static_cast<std::uint8_t>(kStops[k][c] * (1 - f) + kStops[k + 1][c] * f + 0.5f);
    };
    return {mix(0), mix(1), mix(2)};
}

Rgb8 NodeColor(const pipeline::SnapshotSegment& segment) {
    return segment.predicted ? io::ClassColor(segment.class_id)
                             : IdColor(segment.properties.id.value());
}

Rgb8 SurfelColor(const pipeline::SceneSnapshot& snap, std::size_t i, ColorMode mode) {
    const SegmentId seg = snap.surfels.segments[i];
    switch (mode) {
        case ColorMode::kRgb:
            return snap.surfels.colors[i];
        case ColorMode::kSegment:
            return IdColor(seg.value());
        case ColorMode::kUpdated:
            return snap.surfels.last_seen[i] == snap.frames_processed - 1 ? kUpdatedOrange
                                                                          : kStaleGrey;
        default:
            break;
    }
    const pipeline::SnapshotSegment* s = snap.Segment(seg);
    if (s == nullptr || !(s->predicted || s->completed)) return kUnknownGrey;
    switch (mode) {
        case ColorMode::kSemantic:
            return io::ClassColor(s->class_id);
        case ColorMode::kInstance:
            return IdColor(s->instance.value());
        case ColorMode::kPanoptic:
            return s->class_id == io::kWallClass || s->class_id == io::kFloorClass
                       ? io::ClassColor(s->class_id)
                       : IdColor(s->instance.value());
        case ColorMode::kConfidence:  // a completed label has no belief of the network's
            return s->predicted ? RampColor(s->confidence) : kUnknownGrey;
        case ColorMode::kEntropy:
            return s->predicted ? RampColor(s->entropy) : kUnknownGrey;
        default:
            return kUnknownGrey;
    }
}

int LabelPredicate(const pipeline::SnapshotEdge& edge, float threshold) {
    int best = -1;
    for (int k = 0; k < io::kNumPredicates; ++k) {
        const float p = edge.probs[static_cast<std::size_t>(k)];
        if (k == io::kSamePart || p < threshold) continue;
        if (best < 0 || p > edge.probs[static_cast<std::size_t>(best)]) best = k;
    }
    return best;
}

std::string PredicateLabel(const pipeline::SnapshotEdge& edge, int k) {
    const auto i = static_cast<std::size_t>(k);
    return fmt::format("{} {:.2f}", io::kPredicateNames[i], edge.probs[i]);
}

bool EdgeShown(const pipeline::SnapshotEdge& edge, float threshold, bool same_part_and_none) {
    if (!edge.predicted) return false;
    return same_part_and_none || LabelPredicate(edge, threshold) >= 0;
}

render::OrbitCamera DefaultOrbit(const pipeline::SceneSnapshot& snap, double vertical_fov_rad) {
    render::OrbitCamera orbit;
    orbit.vertical_fov_rad = vertical_fov_rad;
    const Pose first = snap.trajectory.empty() ? snap.T_camera_to_world : snap.trajectory.front();
    // Datasets have no common world up; the first camera's -y is up as it was held.
    orbit.up = -(first.linear() * Eigen::Vector3d::UnitY());
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f hi = -lo;
    for (const Eigen::Vector3f& p : snap.surfels.positions) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    if (snap.surfels.size() == 0) {
        lo = first.translation().cast<float>() - Eigen::Vector3f::Constant(1.0f);
        hi = lo + Eigen::Vector3f::Constant(2.0f);
    }
    orbit.Frame(lo.cast<double>(), hi.cast<double>());
    const Eigen::Vector3d back = -(first.linear() * Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d u = orbit.up.normalized();
    const Eigen::Vector3d a = u.unitOrthogonal(), b = u.cross(a);
    orbit.yaw_rad = std::atan2(back.dot(b), back.dot(a));
    orbit.pitch_rad = 35.0 * M_PI / 180.0;
    orbit.distance_m *= 0.85;
    return orbit;
}

namespace {

void AddLine(render::LineSet* lines, const Eigen::Vector3f& a, const Eigen::Vector3f& b, Rgb8 c) {
    lines->positions.push_back(a);
    lines->positions.push_back(b);
    lines->colors.push_back(c);
    lines->colors.push_back(c);
}

render::LineSet CameraLines(const pipeline::SceneSnapshot& snap) {
    render::LineSet lines;
    for (std::size_t k = 1; k < snap.trajectory.size(); ++k) {
        AddLine(&lines, snap.trajectory[k - 1].translation().cast<float>(),
                snap.trajectory[k].translation().cast<float>(), {90, 200, 255});
    }
    if (!snap.intrinsics.IsValid()) return lines;
    // The frustum at 0.3 m: the image corners back-projected.
    const CameraIntrinsics& k = snap.intrinsics;
    const double depth = 0.3;
    const Eigen::Vector3f eye = snap.T_camera_to_world.translation().cast<float>();
    Eigen::Vector3f corners[4];
    const double us[4] = {0, static_cast<double>(k.width), static_cast<double>(k.width), 0};
    const double vs[4] = {0, 0, static_cast<double>(k.height), static_cast<double>(k.height)};
    for (int c = 0; c < 4; ++c) {
        const Eigen::Vector3d p((us[c] - k.cx) / k.fx * depth, (vs[c] - k.cy) / k.fy * depth,
                                depth);
        corners[c] = (snap.T_camera_to_world * p).cast<float>();
    }
    const Rgb8 frustum{255, 255, 255};
    for (int c = 0; c < 4; ++c) {
        AddLine(&lines, eye, corners[c], frustum);
        AddLine(&lines, corners[c], corners[(c + 1) % 4], frustum);
    }
    return lines;
}

void DrawGraph(render::Renderer& renderer, const pipeline::SceneSnapshot& snap,
               const SceneViewOptions& options) {
    render::LineSet lines;
    for (const pipeline::SnapshotEdge& e : snap.edges) {
        const pipeline::SnapshotSegment* a = snap.Segment(e.from);
        const pipeline::SnapshotSegment* b = snap.Segment(e.to);
        if (a == nullptr || b == nullptr) continue;
        const bool touches = options.selected.value() != 0 &&
                             (e.from == options.selected || e.to == options.selected);
        if (e.predicted) {
            if (!EdgeShown(e, options.edge_threshold, options.show_same_part)) continue;
            AddLine(&lines, a->properties.centroid_m, b->properties.centroid_m,
                    touches ? kHighlightColor : Rgb8{235, 235, 235});
        } else if (touches) {
            AddLine(&lines, a->properties.centroid_m, b->properties.centroid_m,
                    touches ? kHighlightColor : Rgb8{150, 150, 150});
        }
    }
    renderer.Draw(lines, {.shaded = false, .line_width_px = 1.5f, .depth_test = false});
    render::PointSet nodes;
    for (const auto& [id, s] : snap.segments) {
        nodes.positions.push_back(s.properties.centroid_m);
        nodes.colors.push_back(id == options.selected ? kHighlightColor : NodeColor(s));
        nodes.ids.push_back(static_cast<std::uint32_t>(id.value()));
    }
    renderer.Draw(nodes, {.shaded = false, .point_size_px = 7.0f, .depth_test = false});
}

}  // namespace

ColorImage DepthPicture(const DepthImage& d) {
    ColorImage depth(d.width(), d.height());
    for (int y = 0; y < d.height(); ++y) {
        for (int x = 0; x < d.width(); ++x) {
            const float z = d.at(x, y);
            depth.at(x, y) = z <= 0.0f ? Rgb8{0, 0, 0} : RampColor(1.0f - z / 5.0f);
        }
    }
    return depth;
}

ColorImage SegmentPicture(const Image<int>& s) {
    ColorImage seg(s.width(), s.height());
    std::unordered_map<int, Rgb8> colors;  // a few hundred segments over many pixels
    for (int y = 0; y < s.height(); ++y) {
        for (int x = 0; x < s.width(); ++x) {
            const int id = s.at(x, y);
            auto it = colors.find(id);
            if (it == colors.end()) it = colors.emplace(id, IdColor(id)).first;
            seg.at(x, y) = it->second;
        }
    }
    return seg;
}

void MakeDisplayImages(pipeline::SnapshotFrameImages& images) {
    if (images.depth_display.empty()) images.depth_display = DepthPicture(images.depth_m);
    if (images.segments_display.empty()) {
        images.segments_display = SegmentPicture(images.segment_ids);
    }
}

render::SurfelCloud BuildSurfelCloud(const pipeline::SceneSnapshot& snap,
                                     const SceneViewOptions& options, int stride) {
    render::SurfelCloud cloud;
    const std::size_t n = snap.surfels.size();
    const std::size_t step = static_cast<std::size_t>(std::max(1, stride));
    const float grow = std::sqrt(static_cast<float>(step));
    const std::size_t m = (n + step - 1) / step;
    cloud.positions.reserve(m);
    cloud.normals.reserve(m);
    cloud.radii_m.reserve(m);
    cloud.colors.reserve(m);
    cloud.ids.reserve(m);
    for (std::size_t i = 0; i < n; i += step) {
        const SegmentId seg = snap.surfels.segments[i];
        cloud.positions.push_back(snap.surfels.positions[i]);
        cloud.normals.push_back(snap.surfels.normals[i]);
        cloud.radii_m.push_back(snap.surfels.radii_m[i] * grow);
        cloud.colors.push_back(options.selected.value() != 0 && seg == options.selected
                                   ? kHighlightColor
                                   : SurfelColor(snap, i, options.mode));
        cloud.ids.push_back(static_cast<std::uint32_t>(seg.value()));
    }
    return cloud;
}

void DrawSceneView(render::Renderer& renderer, const render::RenderView& view,
                   const pipeline::SceneSnapshot& snap, const SceneViewOptions& options,
                   const render::SurfelCloud* cloud) {
    renderer.BeginFrame(view, {24, 26, 32});
    const render::DrawStyle surfels{.ambient = 0.55f, .cull_back_faces = options.cull_back_faces};
    if (cloud != nullptr) {
        renderer.Draw(*cloud, surfels);
    } else {
        renderer.Draw(BuildSurfelCloud(snap, options), surfels);
    }
    if (options.show_camera) {
        renderer.Draw(CameraLines(snap), {.shaded = false, .line_width_px = 1.5f});
    }
    if (options.show_graph) DrawGraph(renderer, snap, options);
}

std::optional<Eigen::Vector2f> ProjectToView(const render::RenderView& view,
                                             const Eigen::Vector3f& p_world) {
    const Eigen::Vector3d p = view.T_camera_to_world.inverse() * p_world.cast<double>();
    if (p.z() <= view.near_m) return std::nullopt;
    const CameraIntrinsics& k = view.intrinsics;
    return Eigen::Vector2f(static_cast<float>(k.fx * p.x() / p.z() + k.cx + 0.5),
                           static_cast<float>(k.fy * p.y() / p.z() + k.cy + 0.5));
}

}  // namespace sgf::ui
