// Timeline, stats and export panels, and the predicate labels over the 3D view.
#include <imgui.h>

#include <algorithm>
#include <string>
#include <vector>

#include "ui/gl_texture.h"
#include "ui/label_layout.h"
#include "ui/panels.h"

namespace sgf::ui {
namespace {

constexpr ImGuiWindowFlags kPanelFlags =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
    ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;

void PlaceWindow(float x, float y, float w, float h) {
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Always);
}

void Picture(const GlTexture* tex, const char* caption, float height) {
    ImGui::BeginGroup();
    ImGui::TextUnformatted(caption);
    if (tex != nullptr && tex->width() > 0) {
        const float w = height * static_cast<float>(tex->width()) / tex->height();
        ImGui::Image(tex->ImGuiId(), ImVec2(w, height));
    } else {
        ImGui::Dummy(ImVec2(height * 4 / 3, height));
    }
    ImGui::EndGroup();
}

}  // namespace

const char* ClassName(int class_id) {
    if (class_id < 0 || class_id >= io::kNumClasses) return "unknown";
    return io::kClassNames[static_cast<std::size_t>(class_id)].data();
}

// =============================================================================================
// Timeline
// =============================================================================================

void DrawTimelinePanel(ViewerState& state, const pipeline::SceneSnapshot& snap,
                       const ViewerLayout& layout, const FrameTextures& textures,
                       UiCommands* commands) {
    PlaceWindow(static_cast<float>(layout.view_x), static_cast<float>(layout.view_h),
                static_cast<float>(layout.view_w), static_cast<float>(layout.bottom_h));
    ImGui::Begin("Timeline", nullptr, kPanelFlags);
    if (!state.has_engine) ImGui::BeginDisabled();
    if (state.playing) {
        if (ImGui::Button("Pause")) commands->pause = true;
    } else if (ImGui::Button("Play")) {
        commands->play = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("Step")) commands->step = 1;
    ImGui::SameLine();
    if (ImGui::Button("Step N")) commands->step = std::max(1, state.step_n);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    ImGui::InputInt("N", &state.step_n);
    state.step_n = std::clamp(state.step_n, 1, 10000);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    if (ImGui::SliderFloat("fps", &state.speed_fps, 0.0f, 120.0f,
                           state.speed_fps == 0.0f ? "max" : "%.0f")) {
        commands->speed_fps = state.speed_fps;
    }
    const int last = std::max(0, static_cast<int>(snap.total_frames) - 1);
    if (!ImGui::IsAnyItemActive()) state.slider_frame = std::max(0, snap.frame);
    ImGui::SetNextItemWidth(-1);
    ImGui::SliderInt("##seek", &state.slider_frame, 0, last, "frame %d");
    if (ImGui::IsItemDeactivatedAfterEdit()) commands->seek = state.slider_frame;
    if (!state.has_engine) ImGui::EndDisabled();
    ImGui::Text("frame %d of 0..%d (sequence index %lld), %d frames in the map", snap.frame, last,
                snap.frame_index, snap.frames_processed);
    const float h = std::max(32.0f, ImGui::GetContentRegionAvail().y - 20.0f);
    Picture(textures.color, "colour", h);
    ImGui::SameLine();
    Picture(textures.depth, "depth", h);
    ImGui::SameLine();
    Picture(textures.segments, "frame segments", h);
    ImGui::End();
}

// =============================================================================================
// Stats, view options, export
// =============================================================================================

void DrawStatsPanel(ViewerState& state, const pipeline::SceneSnapshot& snap,
                    const ViewerLayout& layout, UiCommands* commands) {
    const float top = static_cast<float>(layout.height) * 0.55f;
    PlaceWindow(0, top, static_cast<float>(layout.left_w), static_cast<float>(layout.height) - top);
    ImGui::Begin("View and stats", nullptr, kPanelFlags);
    int mode = static_cast<int>(state.view.mode);
    ImGui::SetNextItemWidth(120);
    if (ImGui::BeginCombo("colour", ColorModeName(state.view.mode).data())) {
        for (ColorMode m : kColorModes) {
            if (ImGui::Selectable(ColorModeName(m).data(), static_cast<int>(m) == mode)) {
                state.view.mode = m;
            }
        }
        ImGui::EndCombo();
    }
    ImGui::Checkbox("graph", &state.view.show_graph);
    ImGui::SameLine();
    ImGui::Checkbox("labels", &state.show_labels);
    ImGui::SameLine();
    ImGui::Checkbox("camera", &state.view.show_camera);
    if (ImGui::Button("Reset view")) {
        state.camera_ready = false;
        state.follow_camera = false;
    }
    ImGui::SameLine();
    ImGui::Checkbox("follow camera", &state.follow_camera);
    // From outside the room (the orbit), the near walls face away: hiding them shows the room.
    ImGui::Checkbox("hide back faces", &state.view.cull_back_faces);
    ImGui::Separator();
    const pipeline::StageTimings& t = snap.timings;
    ImGui::Text("segmentation %6.1f ms", t.preprocess_ms + t.segmentation_ms);
    ImGui::Text("fusion       %6.1f ms", t.fusion_ms + t.propagation_ms);
    ImGui::Text("nodes        %6.1f ms", t.properties_ms);
    ImGui::Text("edges        %6.1f ms", t.neighbours_ms);
    ImGui::Text("GNN          %6.1f ms", snap.gnn_ms);
    ImGui::Text("UI %.0f fps, engine %.1f fps",
                state.has_engine ? state.ui_fps : ImGui::GetIO().Framerate, state.engine_fps);
    if (state.has_engine) {  // clocks: live only
        ImGui::Text("3D view %.1f ms at %.0f%%, panels %.1f ms", state.view_ms,
                    100.0 * state.view_scale, state.panels_ms);
    }
    ImGui::Text("%zu stable of %zu surfels", snap.surfels.size(), snap.map_surfels);
    ImGui::Text("%zu segments, %zu edges", snap.segments.size(), snap.edges.size());
    if (snap.model_id.empty()) {
        ImGui::TextUnformatted("no predictions");
    } else {
        ImGui::Text("predicted at frame %d", snap.predicted_frame);
    }
    ImGui::Separator();
    if (ImGui::Button("glTF")) commands->export_gltf = true;
    ImGui::SameLine();
    if (ImGui::Button("graph JSON")) commands->export_json = true;
    ImGui::SameLine();
    if (ImGui::Button("PNG view")) commands->export_view_png = true;
    ImGui::SameLine();
    if (ImGui::Button("PNG window")) commands->export_window_png = true;
    if (!state.status.empty()) ImGui::TextWrapped("%s", state.status.c_str());
    ImGui::End();
}

// =============================================================================================
// Predicate labels in 3D
// =============================================================================================

void DrawEdgeLabels(const ViewerState& state, const pipeline::SceneSnapshot& snap,
                    const ViewerLayout& layout, const render::RenderView& view) {
    if (!state.view.show_graph) return;
    ImDrawList* draw = ImGui::GetForegroundDrawList();
    const ImVec2 lo(static_cast<float>(layout.view_x), static_cast<float>(layout.view_y));
    const ImVec2 hi(lo.x + static_cast<float>(layout.view_w),
                    lo.y + static_cast<float>(layout.view_h));
    draw->PushClipRect(lo, hi, true);
    const bool selection = state.view.selected.value() != 0;
    std::vector<std::string> texts;
    std::vector<LabelBox> boxes;
    for (const pipeline::SnapshotEdge& e : snap.edges) {
        if (boxes.size() >= 200) break;  // candidates for the 40 drawn
        if (selection && e.from != state.view.selected && e.to != state.view.selected) continue;
        const int k = LabelPredicate(e, state.view.edge_threshold);
        if (!e.predicted || k < 0) continue;
        const pipeline::SnapshotSegment* a = snap.Segment(e.from);
        const pipeline::SnapshotSegment* b = snap.Segment(e.to);
        if (a == nullptr || b == nullptr) continue;
        // The label sits a third of the way from the subject, so the two directions of a pair
        // do not overlap.
        const Eigen::Vector3f p =
            a->properties.centroid_m + (b->properties.centroid_m - a->properties.centroid_m) / 3.0f;
        const auto px = ProjectToView(view, p);
        // Only labels whose anchor is in the view: the clamp below would bring others in.
        if (!px || px->x() < 0 || px->y() < 0 || px->x() >= hi.x - lo.x || px->y() >= hi.y - lo.y) {
            continue;
        }
        const std::string text = PredicateLabel(e, k);
        const ImVec2 size = ImGui::CalcTextSize(text.c_str());
        boxes.push_back({lo.x + px->x() - 2, lo.y + px->y() - 1, size.x + 4, size.y + 2});
        texts.push_back(text);
    }
    // Each inside the view and none over another; at most 40.
    const std::vector<bool> shown = PlaceLabels(&boxes, {lo.x, lo.y, hi.x - lo.x, hi.y - lo.y});
    int drawn = 0;
    for (std::size_t i = 0; i < boxes.size() && drawn < 40; ++i) {
        if (!shown[i]) continue;
        const LabelBox& b = boxes[i];
        draw->AddRectFilled(ImVec2(b.x, b.y), ImVec2(b.x + b.w, b.y + b.h), IM_COL32(0, 0, 0, 160));
        draw->AddText(ImVec2(b.x + 2, b.y + 1), IM_COL32(255, 255, 255, 255), texts[i].c_str());
        ++drawn;
    }
    draw->PopClipRect();
}

}  // namespace sgf::ui
