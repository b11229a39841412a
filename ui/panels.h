#pragma once
/// The viewer's Dear ImGui panels: immediate-mode free functions over explicit state. Each reads
/// the snapshot, changes only ViewerState and asks the engine through UiCommands.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/pipeline/scene_snapshot.h"
#include "ui/viewer_frame.h"

namespace sgf::ui {

class GlTexture;

/// The current frame's colour, depth and segmentation images (textures owned by the caller).
struct FrameTextures {
    GlTexture* color = nullptr;
    GlTexture* depth = nullptr;
    GlTexture* segments = nullptr;
};

/// Play, pause, step, seek slider, speed, frame counter and the frame's images; bottom strip.
void DrawTimelinePanel(ViewerState& state, const pipeline::SceneSnapshot& snap,
                       const ViewerLayout& layout, const FrameTextures& textures,
                       UiCommands* commands);
/// Colour mode, overlays, camera buttons, stage times, counts and export buttons; left, below
/// the inspector.
void DrawStatsPanel(ViewerState& state, const pipeline::SceneSnapshot& snap,
                    const ViewerLayout& layout, UiCommands* commands);
/// The selected node or edge, and a table of all nodes; left, top.
void DrawInspectorPanel(ViewerState& state, const pipeline::SceneSnapshot& snap,
                        const ViewerLayout& layout);
/// The 2D scene graph (layout from the snapshot), threshold slider and `same part` toggle;
/// right.
void DrawGraphPanel(ViewerState& state, const pipeline::SceneSnapshot& snap,
                    const ViewerLayout& layout);
/// Predicate labels of the shown edges at their 3D midpoints, over the 3D view.
void DrawEdgeLabels(const ViewerState& state, const pipeline::SceneSnapshot& snap,
                    const ViewerLayout& layout, const render::RenderView& view);

/// One edge of the inspected node as the inspector shows it.
struct InspectedEdge {
    SegmentId from, to;
    bool predicted = false;
    int label_predicate = -1;  ///< LabelPredicate at the panel's threshold
    std::array<float, io::kNumPredicates> probs{};
    float fusion_weight = 0.0f;
};

/// What the inspector shows of a node (the panel draws this, `dump-selection` writes it).
struct InspectedNode {
    SegmentId id;
    bool predicted = false;
    bool completed = false;     ///< labelled by completion, not by the network
    SegmentId completed_from;   ///< when completed: the predicted segment the label came from
    float completed_share = 0;  ///< when completed: share of its surfels that voted so
    int class_id = -1;
    std::array<float, io::kNumClasses> class_probs{};
    float fusion_weight = 0.0f;
    SegmentId instance;
    graph::SegmentProperties properties;  ///< surfel count, centroid, bbox, last update, ...
    std::vector<InspectedEdge> edges;     ///< edges from and to the node
};

/// The inspector's view of node `id`, nullopt when the snapshot has no such node.
std::optional<InspectedNode> InspectNode(const pipeline::SceneSnapshot& snap, SegmentId id,
                                         float threshold);
/// JSON of the selection as shown: frame, colour mode, selected node (InspectNode) or edge.
std::string SelectionJson(const ViewerState& state, const pipeline::SceneSnapshot& snap);

/// Short text of a class id ("unknown" for -1).
const char* ClassName(int class_id);

}  // namespace sgf::ui
