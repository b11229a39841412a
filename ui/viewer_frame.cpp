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

void ObserveSnapshot(ViewerState& state, const pipeline::SceneSnapshot& snap) {
    if (!state.camera_ready && snap.surfels.size() > 0) {
        const double fov = state.camera.vertical_fov_rad;
        state.camera = DefaultOrbit(snap, fov);
        state.camera_ready = true;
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
    bool thin = false;           // the picture in the target is a thinned one
    double ms_per_surfel = 0.0;  // measured cost of the last full or strided redraw
    // What the 3D picture in the renderer's target shows: drawn again only when this changes, so
    // a still scene costs the panels alone.
    struct ViewKey {
        std::uint64_t serial = 0;
        SceneViewOptions options;
        Eigen::Matrix4d pose = Eigen::Matrix4d::Zero();
        int width = 0, height = 0;
        bool operator==(const ViewKey& o) const {
            const SceneViewOptions &a = options, &b = o.options;
            return serial == o.serial && a.mode == b.mode && a.selected == b.selected &&
                   a.show_graph == b.show_graph && a.show_camera == b.show_camera &&
                   a.edge_threshold == b.edge_threshold && a.show_same_part == b.show_same_part &&
                   pose == o.pose && width == o.width && height == o.height;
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
    const DepthImage& d = snap.images.depth_m;
    ColorImage depth(d.width(), d.height());
    for (int y = 0; y < d.height(); ++y) {
        for (int x = 0; x < d.width(); ++x) {
            const float z = d.at(x, y);
            depth.at(x, y) = z <= 0.0f ? Rgb8{0, 0, 0} : RampColor(1.0f - z / 5.0f);
        }
    }
    depth_tex.Upload(depth);
    const Image<int>& s = snap.images.segment_ids;
    ColorImage seg(s.width(), s.height());
    for (int y = 0; y < s.height(); ++y) {
        for (int x = 0; x < s.width(); ++x) seg.at(x, y) = IdColor(s.at(x, y));
    }
    if (!seg.empty()) segment_tex.Upload(seg);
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
        const IdImage ids = renderer->ReadIds();
        const int px = std::clamp(static_cast<int>(mx), 0, ids.width() - 1);
        const int py = std::clamp(static_cast<int>(my), 0, ids.height() - 1);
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
    ObserveSnapshot(state, snap);
    ImGui_ImplOpenGL3_NewFrame();
    ImGuiIO& io = ImGui::GetIO();
    if (r.platform) {
        ImGui_ImplGlfw_NewFrame();
    } else {
        io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
        io.DeltaTime = delta_time_s;
    }
    ImGui::NewFrame();
    const ViewerLayout layout = ComputeLayout(width, height);
    r.HandleViewInput(state, snap, layout);
    if (r.platform) HandleKeys(state, commands);
    const render::RenderView view = ViewFor(state, snap, layout.view_w, layout.view_h);

    const Impl::ViewKey key{snap.serial, state.view, view.T_camera_to_world.matrix(), layout.view_w,
                            layout.view_h};
    // While the picture changes every frame (playing, dragging) a slow GL draws a thinned
    // cloud that fits 20 ms; at rest every surfel.
    const bool moving = state.playing || r.dragging;
    if (!(key == r.drawn) || snap.serial == 0 || (r.thin && !moving)) {
        const auto start = std::chrono::steady_clock::now();
        int stride = 1;
        if (moving && r.ms_per_surfel > 0.0) {
            const double full_ms = r.ms_per_surfel * static_cast<double>(snap.surfels.size());
            stride = std::clamp(static_cast<int>(std::ceil(full_ms / 20.0)), 1, 16);
        }
        if (r.cloud_serial != snap.serial || snap.serial == 0 || r.cloud_mode != state.view.mode ||
            r.cloud_selected != state.view.selected || r.cloud_stride != stride) {
            r.cloud = BuildSurfelCloud(snap, state.view, stride);
            r.cloud_stride = stride;
            r.cloud_serial = snap.serial;
            r.cloud_mode = state.view.mode;
            r.cloud_selected = state.view.selected;
        }
        DrawSceneView(*r.renderer, view, snap, state.view, &r.cloud);
        glFinish();  // the time of the picture, not of queueing it
        state.view_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        if (!r.cloud.positions.empty()) {
            r.ms_per_surfel = state.view_ms / static_cast<double>(r.cloud.positions.size());
        }
        r.drawn = key;
        r.thin = stride > 1;  // drawn again in full once things come to rest
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width, height);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    r.renderer->PresentAt(layout.view_x, layout.view_y, layout.view_w, layout.view_h, height);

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
}

ColorImage ViewerFrame::ReadView() const { return impl_->renderer->ReadColor(); }
ColorImage ViewerFrame::ReadWindow() const {
    return ReadDefaultFramebuffer(impl_->width, impl_->height);
}

}  // namespace sgf::ui
