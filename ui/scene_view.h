#pragma once
/// The viewer's 3D picture of a SceneSnapshot: surfel splats in one of the colour modes, the
/// scene graph (nodes at segment centroids, edges as lines), the camera frustum and trajectory.
/// The window and `sgfusion snapshot` both draw through DrawSceneView, so they show the same.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/pipeline/scene_snapshot.h"
#include "engine/render/orbit_camera.h"
#include "engine/render/renderer.h"

namespace sgf::ui {

/// How surfels are coloured.
enum class ColorMode {
    kRgb,         ///< observed colour
    kSegment,     ///< a colour per segment
    kSemantic,    ///< predicted class (grey: not predicted)
    kInstance,    ///< a colour per object instance
    kPanoptic,    ///< wall and floor by class, objects by instance
    kConfidence,  ///< probability of the predicted class, dark blue (0) to yellow (1)
    kEntropy,     ///< normalised class entropy, dark blue (0) to yellow (1)
    kUpdated,     ///< orange where fused in the current frame, grey elsewhere
};

/// The modes in menu order, and their command-line names.
inline constexpr ColorMode kColorModes[] = {
    ColorMode::kRgb,      ColorMode::kSegment,    ColorMode::kSemantic, ColorMode::kInstance,
    ColorMode::kPanoptic, ColorMode::kConfidence, ColorMode::kEntropy,  ColorMode::kUpdated};
/// "rgb", "segment", "semantic", "instance", "panoptic", "confidence", "entropy", "updated".
std::string_view ColorModeName(ColorMode mode);
/// The mode named `name` (also "segments" for kSegment), nullopt for an unknown name.
std::optional<ColorMode> ParseColorMode(std::string_view name);

/// The highlight of the selected segment (shaded towards darker by the lighting).
inline constexpr Rgb8 kHighlightColor{255, 0, 255};

/// What the 3D view shows besides the surfels.
struct SceneViewOptions {
    ColorMode mode = ColorMode::kRgb;
    SegmentId selected;            ///< highlighted segment, 0: none
    bool show_graph = true;        ///< nodes and edges in 3D
    bool show_camera = true;       ///< frustum of the current camera and the trajectory
    float edge_threshold = 0.5f;   ///< predicted edges: drawn when a predicate reaches this
    bool show_same_part = false;   ///< predicted edges: also `same part` and `none` ones
    bool cull_back_faces = false;  ///< surfels facing away left out (render::DrawStyle)
    /// Every field: the viewer redraws its 3D view when any of them changes.
    friend bool operator==(const SceneViewOptions&, const SceneViewOptions&) = default;
};

/// A well-spread colour per id (golden-ratio hues), grey for 0.
Rgb8 IdColor(std::int64_t id);
/// Colour of scalar `t` in [0,1] on a blue-green-yellow ramp.
Rgb8 RampColor(float t);
/// The timeline's false-colour pictures: depth (black where missing) and frame segments.
ColorImage DepthPicture(const DepthImage& depth_m);
ColorImage SegmentPicture(const Image<int>& segment_ids);
/// Fills `images.depth_display` and `images.segments_display` with those, if not made yet.
void MakeDisplayImages(pipeline::SnapshotFrameImages& images);
/// Colour of stable surfel `i` of `snap` in `mode`.
Rgb8 SurfelColor(const pipeline::SceneSnapshot& snap, std::size_t i, ColorMode mode);
/// Display colour of a graph node (its class, or its segment colour without a prediction).
Rgb8 NodeColor(const pipeline::SnapshotSegment& segment);

/// The predicate an edge is labelled with: the most probable one other than `same part` that
/// reaches `threshold`, -1 when none does (a `same part` or `none` edge).
int LabelPredicate(const pipeline::SnapshotEdge& edge, float threshold);
/// The text an edge's label shows for predicate `k`: its name and probability ("standing on 0.93").
std::string PredicateLabel(const pipeline::SnapshotEdge& edge, int k);
/// The predicted edges drawn in the graph views: those with a label predicate, and with
/// `same_part_and_none` also the others.
bool EdgeShown(const pipeline::SnapshotEdge& edge, float threshold, bool same_part_and_none);

/// A default orbit around the snapshot's surfels, looking from behind the first camera.
render::OrbitCamera DefaultOrbit(const pipeline::SceneSnapshot& snap, double vertical_fov_rad);

/// The snapshot's surfels coloured for `options` (mode and selection), each with its segment id;
/// every `stride`-th only (a cheaper picture while playing on a slow GL), radii scaled up to
/// cover about the same area.
render::SurfelCloud BuildSurfelCloud(const pipeline::SceneSnapshot& snap,
                                     const SceneViewOptions& options, int stride = 1);

/// Draws the picture (BeginFrame included). Surfels carry their segment id in the id buffer
/// (Renderer::ReadIds picks segments). `cloud`: BuildSurfelCloud(snap, options) when the caller
/// keeps it between frames, null: built here.
void DrawSceneView(render::Renderer& renderer, const render::RenderView& view,
                   const pipeline::SceneSnapshot& snap, const SceneViewOptions& options,
                   const render::SurfelCloud* cloud = nullptr);

/// Pixel position of world point `p_world` in `view`, nullopt behind the camera.
std::optional<Eigen::Vector2f> ProjectToView(const render::RenderView& view,
                                             const Eigen::Vector3f& p_world);

}  // namespace sgf::ui
