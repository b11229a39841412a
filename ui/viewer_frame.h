#pragma once
/// One frame of the viewer's window: the 3D view, then the Dear ImGui panels (timeline, graph,
/// inspector, stats) over a SceneSnapshot. The same code draws into a GLFW window and, with
/// ImGui on a null platform, into an OSMesa buffer (`sgfusion snapshot --ui`).

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/pipeline/scene_snapshot.h"
#include "engine/render/gl_context.h"
#include "engine/render/orbit_camera.h"
#include "engine/render/renderer.h"
#include "ui/scene_view.h"

namespace sgf::ui {

/// What the panels ask of the engine and the application this frame.
struct UiCommands {
    bool play = false;
    bool pause = false;
    int step = 0;             ///< frames to step, 0: none
    int seek = -1;            ///< source position to go to, -1: none
    double speed_fps = -1.0;  ///< new playback speed, < 0: unchanged
    bool export_gltf = false;
    bool export_json = false;
    bool export_view_png = false;
    bool export_window_png = false;
};

/// One point of an edge's history: its predicate distribution at a prediction.
struct EdgeHistoryPoint {
    int frame = 0;
    std::array<float, io::kNumPredicates> probs{};
};

/// Everything the viewer remembers between frames (the UI's own state, never the engine's).
struct ViewerState {
    SceneViewOptions view;  ///< colour mode, selection, overlays, edge filter
    std::optional<std::pair<SegmentId, SegmentId>> selected_edge;
    render::OrbitCamera camera;
    bool camera_ready = false;   ///< false: frame the scene on the next snapshot with surfels
    bool camera_framed = false;  ///< framed once: a reset frames the whole map tightly
    bool follow_camera = false;  ///< view from just behind the sequence's camera
    bool playing = false;
    float speed_fps = 30.0f;  ///< playback speed, 0: as fast as possible
    int step_n = 10;          ///< frames of the "step N" button
    bool show_labels = true;  ///< predicate labels in 3D
    std::map<std::pair<SegmentId, SegmentId>, std::vector<EdgeHistoryPoint>> edge_history;
    int history_frame = -1;  ///< predicted_frame last added to edge_history
    std::string status;      ///< last message (exports, errors)
    double engine_fps = 0.0;
    double ui_fps = 0.0;             ///< window frames drawn over the last second
    double view_ms = 0.0;            ///< time of the last 3D view redraw, milliseconds
    double moving_budget_ms = 12.0;  ///< what a 3D redraw may take while playing or dragging
    double view_scale = 1.0;         ///< resolution of the last 3D redraw, fraction of the panel's
    double cloud_ms = 0.0;           ///< time of the last coloured-cloud rebuild, milliseconds
    double panels_ms = 0.0;          ///< building and rendering the panels in the last frame, ms
    double frame_ms = 0.0;           ///< median time between window frames over the last second, ms
    double swap_ms = 0.0;            ///< waiting for the last buffer swap, ms
    bool has_engine = true;          ///< false: a still picture (headless), the timeline is inert
    float graph_zoom = 1.0f;         ///< graph panel scale on top of fitting the layout
    int slider_frame = 0;            ///< the seek slider's value while dragged
};

/// Pixel rectangles of the window's parts (row 0 at the top).
struct ViewerLayout {
    int width = 0, height = 0;   ///< framebuffer
    int view_x = 0, view_y = 0;  ///< 3D view origin
    int view_w = 0, view_h = 0;  ///< 3D view size
    int left_w = 0, right_w = 0, bottom_h = 0;
};
/// The layout of a `width` x `height` window: inspector and stats left, graph right, timeline
/// below the 3D view.
ViewerLayout ComputeLayout(int width, int height);

/// The render view of the 3D panel for `state` (orbit or follow-the-camera).
render::RenderView ViewFor(const ViewerState& state, const pipeline::SceneSnapshot& snap, int width,
                           int height);
/// Records the snapshot's edge predictions in the state's history (once per prediction), frames
/// the camera on the first snapshot with surfels (after a reset, tightly on the whole map for a
/// 3D view `view_aspect` = width / height) and drops a selection that no longer exists.
void ObserveSnapshot(ViewerState& state, const pipeline::SceneSnapshot& snap, double view_aspect);

/// GL and ImGui resources of the viewer on one context (current on the calling thread).
class ViewerFrame {
public:
    /// Creates the renderer and the ImGui context (no ini file, default font) with the OpenGL 3
    /// backend. `platform_window` (a GLFWwindow*) or null: a null platform (headless).
    ViewerFrame(render::GlContext& context, void* platform_window);
    ~ViewerFrame();
    ViewerFrame(const ViewerFrame&) = delete;
    ViewerFrame& operator=(const ViewerFrame&) = delete;

    /// Draws one frame into the default framebuffer (`width` x `height`). Headless callers pass
    /// `delta_time_s` (the window takes its own clock).
    void Draw(const pipeline::SceneSnapshot& snap, ViewerState& state, UiCommands* commands,
              int width, int height, float delta_time_s = 1.0f / 60.0f);
    /// The 3D view of the last Draw over `snap` and `state` at the panel's full resolution with
    /// every surfel: drawn again first when the last picture was a reduced one (while moving).
    ColorImage ReadView(const pipeline::SceneSnapshot& snap, const ViewerState& state);
    /// The whole window as last drawn (call before swapping buffers).
    ColorImage ReadWindow() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace sgf::ui
