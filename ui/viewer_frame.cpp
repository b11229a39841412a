#include "ui/viewer_frame.h"

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <glad/gl.h>
// After glad: GLFW must not pull in a GL header of its own.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>

#include "ui/gl_texture.h"
#include "ui/panels.h"

namespace sgf::ui {

// =============================================================================================
// Layout, camera, state updates
// =============================================================================================

ViewerLayout ComputeLayout(int width, int height) {
    ViewerLayout l;
    l.width = width;
    l.height = height;
    l.left_w = std::clamp(width / 4, 200, 340);
    l.right_w = std::clamp(width * 3 / 10, 200, 420);
    l.bottom_h = std::clamp(height / 4, 120, 230);
    l.view_x = l.left_w;
    l.view_y = 0;
    l.view_w = std::max(16, width - l.left_w - l.right_w);
    l.view_h = std::max(16, height - l.bottom_h);
    return l;
}

render::RenderView ViewFor(const ViewerState& state, const pipeline::SceneSnapshot& snap, int width,
                           int height) {
    render::RenderView view = state.camera.View(width, height);
    if (state.follow_camera && snap.frame >= 0) {
        // Just behind and above the sequence's camera, looking where it looks.
        Pose pose = snap.T_camera_to_world;
        pose.translation() -= pose.linear() * Eigen::Vector3d(0.0, 0.25, 0.6);
        view.T_camera_to_world = pose;
        view.near_m = 0.05f;
        view.far_m = 100.0f;
    }
    return view;
}

void ObserveSnapshot(ViewerState& state, const pipeline::SceneSnapshot& snap, double view_aspect) {
    if (!state.camera_ready && snap.surfels.size() > 0) {
        const double fov = state.camera.vertical_fov_rad;
        state.camera = DefaultOrbit(snap, fov);
        // The first framing leaves room for the map to grow; a reset shows all of it.
        if (state.camera_framed) state.camera.Fit(snap.surfels.positions, view_aspect);
        state.camera_ready = state.camera_framed = true;
    }
    if (snap.predicted_frame >= 0 && snap.predicted_frame != state.history_frame) {
        state.history_frame = snap.predicted_frame;
        for (const pipeline::SnapshotEdge& e : snap.edges) {
            if (!e.predicted) continue;
            auto& h = state.edge_history[{e.from, e.to}];
            if (!h.empty() && h.back().frame >= snap.predicted_frame) {
                // Seeking back: the history restarts from the replayed past.
                h.erase(std::remove_if(h.begin(), h.end(),
                                       [&](const EdgeHistoryPoint& p) {
                                           return p.frame >= snap.predicted_frame;
                                       }),
                        h.end());
            }
            h.push_back({snap.predicted_frame, e.probs});
        }
    }
}

// =============================================================================================
// ViewerFrame
// =============================================================================================

// (resolution scale, surfel stride) from full quality down; each level about 1.3x cheaper.
struct MovingLevel {
    double scale;
    int stride;
};
constexpr MovingLevel kMovingLevels[] = {
    {1.0, 1},  {0.85, 1}, {0.75, 1}, {0.75, 2},  {0.65, 2},  {0.6, 3},  {0.55, 4}, {0.5, 5},
    {0.45, 6}, {0.4, 8},  {0.4, 10}, {0.35, 12}, {0.35, 16}, {0.3, 20}, {0.3, 24}, {0.25, 32}};
constexpr int kNumMovingLevels = static_cast<int>(std::size(kMovingLevels));

struct ViewerFrame::Impl {
    render::GlContext* context = nullptr;
    std::unique_ptr<render::Renderer> renderer;
    ImGuiContext* imgui = nullptr;
    bool platform = false;
    GlTexture color_tex, depth_tex, segment_tex;
    int textures_frame = -2;
    int width = 0, height = 0;
    bool dragging = false;
    // The coloured surfels of the last frame: rebuilt only when the snapshot, the colour mode or
    // the selection changes (a few hundred thousand map look-ups otherwise, every UI frame).
    render::SurfelCloud cloud;
    std::uint64_t cloud_serial = 0;
    ColorMode cloud_mode = ColorMode::kRgb;
    SegmentId cloud_selected;
    int cloud_stride = 1;
    bool thin = false;  // the picture in the target is a thinned one
    // While moving, the 3D picture is drawn at a level of kMovingLevels: every stride-th surfel
    // (grown to cover the same area) at a fraction of the panel's resolution, scaled up when
    // shown. Thinning cuts the per-surfel work, the resolution the fill rate (which thinning
    // alone does not reduce). The level climbs while a redraw overruns the budget and comes
    // down one step when it has room to spare.
    int moving_level = 0;
    // What the 3D picture in the renderer's target shows: drawn again only when this changes, so
    // a still scene costs the panels alone.
    struct ViewKey {
        std::uint64_t serial = 0;
        SceneViewOptions options;
        Eigen::Matrix4d pose = Eigen::Matrix4d::Zero();
        int width = 0, height = 0;
        bool operator==(const ViewKey& o) const {
            return serial == o.serial && options == o.options && pose == o.pose &&
                   width == o.width && height == o.height;
        }
    };
    ViewKey drawn;

    void UploadFrameImages(const pipeline::SceneSnapshot& snap);
    void HandleViewInput(ViewerState& state, const pipeline::SceneSnapshot& snap,
                         const ViewerLayout& layout);
};

ViewerFrame::ViewerFrame(render::GlContext& context, void* platform_window)
    : impl_(std::make_unique<Impl>()) {
    impl_->context = &context;
    impl_->renderer = std::make_unique<render::Renderer>(context);
    IMGUI_CHECKVERSION();
    impl_->imgui = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no state between runs: the same pictures every time
    io.LogFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 0.0f;
    if (platform_window != nullptr) {
        ImGui_ImplGlfw_InitForOpenGL(static_cast<GLFWwindow*>(platform_window), true);
        impl_->platform = true;
    }
    ImGui_ImplOpenGL3_Init("#version 330 core");
}

ViewerFrame::~ViewerFrame() {
    ImGui::SetCurrentContext(impl_->imgui);
    ImGui_ImplOpenGL3_Shutdown();
    if (impl_->platform) ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext(impl_->imgui);
}

void ViewerFrame::Impl::UploadFrameImages(const pipeline::SceneSnapshot& snap) {
    if (snap.frame == textures_frame) return;
    textures_frame = snap.frame;
    if (snap.images.color.empty()) return;
    color_tex.Upload(snap.images.color);
    // The engine thread colours them; a snapshot made elsewhere (headless) is coloured here.
    const pipeline::SnapshotFrameImages& im = snap.images;
    ColorImage depth_made, segments_made;
    const ColorImage* depth = &im.depth_display;
    const ColorImage* segments = &im.segments_display;
    if (depth->empty()) depth = &(depth_made = DepthPicture(im.depth_m));
    if (segments->empty()) segments = &(segments_made = SegmentPicture(im.segment_ids));
    if (!depth->empty()) depth_tex.Upload(*depth);
    if (!segments->empty()) segment_tex.Upload(*segments);
}

void ViewerFrame::Impl::HandleViewInput(ViewerState& state, const pipeline::SceneSnapshot& snap,
                                        const ViewerLayout& layout) {
    const ImGuiIO& io = ImGui::GetIO();
    const float mx = io.MousePos.x - static_cast<float>(layout.view_x);
    const float my = io.MousePos.y - static_cast<float>(layout.view_y);
    const bool inside = mx >= 0 && my >= 0 && mx < static_cast<float>(layout.view_w) &&
                        my < static_cast<float>(layout.view_h);
    if (io.WantCaptureMouse || (!inside && !dragging)) {
        dragging = false;
        return;
    }
    const ImVec2 d = io.MouseDelta;
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left) || ImGui::IsMouseDown(ImGuiMouseButton_Right)) {
        dragging = true;
    } else {
        dragging = false;
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left) && !io.KeyShift) {
        state.camera.Orbit(-d.x * 0.008, d.y * 0.008);
        state.follow_camera = false;
    } else if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
               (ImGui::IsMouseDragging(ImGuiMouseButton_Left) && io.KeyShift) ||
               ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
        state.camera.Pan(-d.x * 0.0015, -d.y * 0.0015);
        state.follow_camera = false;
    }
    if (io.MouseWheel != 0.0f) state.camera.Zoom(std::pow(0.9, io.MouseWheel));
    if (ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
        ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 0.0f).x == 0.0f &&
        ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 0.0f).y == 0.0f) {
        // A click: pick the segment under the cursor from the id buffer.
        // The target may be a reduced-resolution picture (drawn while moving).
        const IdImage ids = renderer->ReadIds();
        const float sx = static_cast<float>(ids.width()) / static_cast<float>(layout.view_w);
        const float sy = static_cast<float>(ids.height()) / static_cast<float>(layout.view_h);
        const int px = std::clamp(static_cast<int>(mx * sx), 0, ids.width() - 1);
        const int py = std::clamp(static_cast<int>(my * sy), 0, ids.height() - 1);
        const SegmentId picked(ids.at(px, py));
        state.view.selected = snap.Segment(picked) != nullptr ? picked : SegmentId();
        state.selected_edge.reset();
    }
}

namespace {

// Keys (window only; the null platform has none): space plays or pauses, R resets the view,
// F follows the camera, S steps one frame.
void HandleKeys(ViewerState& state, UiCommands* commands) {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureKeyboard) return;
    if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) {
        (state.playing ? commands->pause : commands->play) = true;
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) {
        state.camera_ready = false;
        state.follow_camera = false;
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) state.follow_camera = !state.follow_camera;
    if (ImGui::IsKeyPressed(GLFW_KEY_S, false)) commands->step = 1;
}

}  // namespace

void ViewerFrame::Draw(const pipeline::SceneSnapshot& snap, ViewerState& state,
                       UiCommands* commands, int width, int height, float delta_time_s) {
    Impl& r = *impl_;
    ImGui::SetCurrentContext(r.imgui);
    r.width = width;
    r.height = height;
    const ViewerLayout layout = ComputeLayout(width, height);
    ObserveSnapshot(state, snap,
                    layout.view_h > 0 ? static_cast<double>(layout.view_w) / layout.view_h : 1.0);
    ImGui_ImplOpenGL3_NewFrame();
    ImGuiIO& io = ImGui::GetIO();
    if (r.platform) {
        ImGui_ImplGlfw_NewFrame();
    } else {
        io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
        io.DeltaTime = delta_time_s;
    }
    ImGui::NewFrame();
    r.HandleViewInput(state, snap, layout);
    if (r.platform) HandleKeys(state, commands);
    const render::RenderView view = ViewFor(state, snap, layout.view_w, layout.view_h);

    const Impl::ViewKey key{snap.serial, state.view, view.T_camera_to_world.matrix(), layout.view_w,
                            layout.view_h};
    // While the picture changes every frame (playing, dragging) a slow GL draws a thinned cloud
    // at a reduced resolution that fits the budget; at rest every surfel at full resolution.
    const bool moving = state.playing || r.dragging;
    if (!(key == r.drawn) || snap.serial == 0 || (r.thin && !moving)) {
        const double budget_ms = state.moving_budget_ms;
        const auto start = std::chrono::steady_clock::now();
        const MovingLevel level = moving ? kMovingLevels[r.moving_level] : kMovingLevels[0];
        const int stride = level.stride;
        const double scale = level.scale;
        if (r.cloud_serial != snap.serial || snap.serial == 0 || r.cloud_mode != state.view.mode ||
            r.cloud_selected != state.view.selected || r.cloud_stride != stride) {
            const auto cloud_start = std::chrono::steady_clock::now();
            r.cloud = BuildSurfelCloud(snap, state.view, stride);
            state.cloud_ms = std::chrono::duration<double, std::milli>(
                                 std::chrono::steady_clock::now() - cloud_start)
                                 .count();
            r.cloud_stride = stride;
            r.cloud_serial = snap.serial;
            r.cloud_mode = state.view.mode;
            r.cloud_selected = state.view.selected;
        }
        const render::RenderView drawn_view =
            scale < 1.0
                ? ViewFor(state, snap,
                          std::max(16, static_cast<int>(std::lround(layout.view_w * scale))),
                          std::max(16, static_cast<int>(std::lround(layout.view_h * scale))))
                : view;
        const auto draw_start = std::chrono::steady_clock::now();
        DrawSceneView(*r.renderer, drawn_view, snap, state.view, &r.cloud);
        glFinish();  // the time of the picture, not of queueing it
        const auto end = std::chrono::steady_clock::now();
        state.view_ms = std::chrono::duration<double, std::milli>(end - start).count();
        const double draw_ms = std::chrono::duration<double, std::milli>(end - draw_start).count();
        if (moving) {
            if (draw_ms > budget_ms) {
                // Overrun: one level per 1.3x over budget, at least one.
                const int up =
                    std::max(1, static_cast<int>(std::log(draw_ms / budget_ms) / std::log(1.3)));
                r.moving_level = std::min(kNumMovingLevels - 1, r.moving_level + up);
            } else if (draw_ms < 0.6 * budget_ms) {
                r.moving_level = std::max(0, r.moving_level - 1);
            }
        }
        state.view_scale = scale;
        r.drawn = key;
        r.thin = stride > 1 || scale < 1.0;  // drawn again in full once things come to rest
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width, height);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    r.renderer->PresentAt(layout.view_x, layout.view_y, layout.view_w, layout.view_h, height);

    const auto panels_start = std::chrono::steady_clock::now();
    r.UploadFrameImages(snap);
    const FrameTextures textures{&r.color_tex, &r.depth_tex, &r.segment_tex};
    DrawInspectorPanel(state, snap, layout);
    DrawStatsPanel(state, snap, layout, commands);
    DrawGraphPanel(state, snap, layout);
    DrawTimelinePanel(state, snap, layout, textures, commands);
    if (state.show_labels) DrawEdgeLabels(state, snap, layout, view);
    ImGui::Render();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width, height);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glFinish();
    state.panels_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - panels_start)
            .count();
}

ColorImage ViewerFrame::ReadView(const pipeline::SceneSnapshot& snap, const ViewerState& state) {
    Impl& r = *impl_;
    if (r.thin) {
        const ViewerLayout layout = ComputeLayout(r.width, r.height);
        const render::RenderView view = ViewFor(state, snap, layout.view_w, layout.view_h);
        const render::SurfelCloud full = BuildSurfelCloud(snap, state.view, 1);
        DrawSceneView(*r.renderer, view, snap, state.view, &full);
        r.drawn = {};  // the window shows the reduced picture: the next frame draws afresh
    }
    return r.renderer->ReadColor();
}
ColorImage ViewerFrame::ReadWindow() const {
    return ReadDefaultFramebuffer(impl_->width, impl_->height);
}

}  // namespace sgf::ui
