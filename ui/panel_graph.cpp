// The graph panel: the scene graph in 2D at the positions the engine laid out with Graphviz
// (stable from frame to frame), segments as circles in their class colour, instances as boxes
// around their segments, edges labelled with predicate and probability.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "ui/label_layout.h"
#include "ui/panels.h"

namespace sgf::ui {
namespace {

ImU32 Col(Rgb8 c, int alpha = 255) { return IM_COL32(c.r, c.g, c.b, alpha); }

struct EdgeLabel {
    std::string text;
    ImVec2 at;     // top-left before placement
    bool touches;  // the edge touches the selected segment
};

}  // namespace

void DrawGraphPanel(ViewerState& state, const pipeline::SceneSnapshot& snap,
                    const ViewerLayout& layout) {
    ImGui::SetNextWindowPos(ImVec2(static_cast<float>(layout.width - layout.right_w), 0),
                            ImGuiCond_Always);
    ImGui::SetNextWindowSize(
        ImVec2(static_cast<float>(layout.right_w), static_cast<float>(layout.height)),
        ImGuiCond_Always);
    ImGui::Begin("Scene graph", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
                     ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    ImGui::SetNextItemWidth(120);
    ImGui::SliderFloat("threshold", &state.view.edge_threshold, 0.0f, 1.0f, "%.2f");
    ImGui::SameLine();
    ImGui::Checkbox("same part / none", &state.view.show_same_part);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRectFilled(origin, ImVec2(origin.x + avail.x, origin.y + avail.y),
                        IM_COL32(20, 22, 28, 255));
    if (snap.graph_layout.empty()) {
        ImGui::TextUnformatted(snap.model_id.empty() ? "no predictions: no graph to lay out"
                                                     : "laying out...");
        ImGui::End();
        return;
    }
    // Fit the layout into the canvas (y up in Graphviz, down on screen).
    Eigen::Vector2f lo = Eigen::Vector2f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector2f hi = -lo;
    for (const auto& [id, p] : snap.graph_layout) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const float margin = 14.0f;
    const Eigen::Vector2f extent = (hi - lo).cwiseMax(Eigen::Vector2f::Constant(1.0f));
    const float scale =
        std::min((avail.x - 2 * margin) / extent.x(), (avail.y - 2 * margin) / extent.y()) *
        state.graph_zoom;
    const auto screen = [&](const Eigen::Vector2f& p) {
        return ImVec2(origin.x + margin + (p.x() - lo.x()) * scale,
                      origin.y + margin + (hi.y() - p.y()) * scale);
    };
    std::map<SegmentId, ImVec2> at;
    for (const auto& [id, p] : snap.graph_layout) {
        if (snap.Segment(id) != nullptr) at[id] = screen(p);
    }
    const float radius = std::clamp(5.0f * state.graph_zoom, 3.0f, 14.0f);
    draw->PushClipRect(origin, ImVec2(origin.x + avail.x, origin.y + avail.y), true);
    // Instances with more than one member: a box in the instance's class colour.
    std::map<SegmentId, std::vector<SegmentId>> members;
    for (const auto& [id, s] : snap.segments) {
        if (s.predicted && at.count(id)) members[s.instance].push_back(id);
    }
    for (const auto& [inst, segs] : members) {
        if (segs.size() < 2) continue;
        ImVec2 a(1e9f, 1e9f), b(-1e9f, -1e9f);
        for (SegmentId s : segs) {
            a = ImVec2(std::min(a.x, at[s].x), std::min(a.y, at[s].y));
            b = ImVec2(std::max(b.x, at[s].x), std::max(b.y, at[s].y));
        }
        const pipeline::SnapshotSegment* head = snap.Segment(inst);
        const Rgb8 c = head ? NodeColor(*head) : Rgb8{200, 200, 200};
        draw->AddRect(ImVec2(a.x - radius - 3, a.y - radius - 3),
                      ImVec2(b.x + radius + 3, b.y + radius + 3), Col(c), 4.0f, 0, 1.5f);
    }
    // Edges, labelled where few enough to read (or touching the selection).
    std::vector<EdgeLabel> labels;
    int shown = 0;
    for (const pipeline::SnapshotEdge& e : snap.edges) {
        if (EdgeShown(e, state.view.edge_threshold, state.view.show_same_part)) ++shown;
    }
    const bool selection = state.view.selected.value() != 0;
    for (const pipeline::SnapshotEdge& e : snap.edges) {
        if (!EdgeShown(e, state.view.edge_threshold, state.view.show_same_part)) continue;
        if (!at.count(e.from) || !at.count(e.to)) continue;
        const ImVec2 a = at[e.from], b = at[e.to];
        const bool touches =
            selection && (e.from == state.view.selected || e.to == state.view.selected);
        const int k = LabelPredicate(e, state.view.edge_threshold);
        const ImU32 color = touches  ? Col(kHighlightColor)
                            : k >= 0 ? IM_COL32(200, 200, 200, 200)
                                     : IM_COL32(110, 110, 110, 140);
        draw->AddLine(a, b, color, touches ? 2.0f : 1.0f);
        // Arrow head at the object end.
        const float dx = b.x - a.x, dy = b.y - a.y, len = std::max(1e-3f, std::hypot(dx, dy));
        const ImVec2 tip(b.x - dx / len * radius, b.y - dy / len * radius);
        draw->AddTriangleFilled(
            tip, ImVec2(tip.x - dx / len * 7 - dy / len * 3, tip.y - dy / len * 7 + dx / len * 3),
            ImVec2(tip.x - dx / len * 7 + dy / len * 3, tip.y - dy / len * 7 - dx / len * 3),
            color);
        if (k >= 0 && (touches || shown <= 40)) {
            labels.push_back({PredicateLabel(e, k), ImVec2(a.x + dx / 3, a.y + dy / 3), touches});
        }
    }
    // Labels over the lines: the selection's first, each inside the canvas and none over another.
    std::stable_sort(labels.begin(), labels.end(), [](const EdgeLabel& l, const EdgeLabel& r) {
        return l.touches && !r.touches;
    });
    std::vector<LabelBox> boxes;
    for (const EdgeLabel& l : labels) {
        const ImVec2 size = ImGui::CalcTextSize(l.text.c_str());
        boxes.push_back({l.at.x, l.at.y, size.x + 4.0f, size.y});
    }
    const std::vector<bool> drawn = PlaceLabels(&boxes, {origin.x, origin.y, avail.x, avail.y});
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (!drawn[i]) continue;
        const LabelBox& b = boxes[i];
        draw->AddRectFilled(ImVec2(b.x, b.y), ImVec2(b.x + b.w, b.y + b.h),
                            IM_COL32(20, 22, 28, 200), 2.0f);
        draw->AddText(ImVec2(b.x + 2.0f, b.y), IM_COL32(230, 230, 230, 255),
                      labels[i].text.c_str());
    }
    // Nodes; a click selects the nearest one under the cursor.
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    SegmentId hovered;
    float best = radius + 2.0f;
    for (const auto& [id, p] : at) {
        const pipeline::SnapshotSegment& s = *snap.Segment(id);
        const bool selected = id == state.view.selected;
        draw->AddCircleFilled(p, radius, Col(NodeColor(s)));
        draw->AddCircle(p, radius + (selected ? 2.5f : 0.5f),
                        selected ? Col(kHighlightColor) : IM_COL32(0, 0, 0, 255), 0,
                        selected ? 3.0f : 1.0f);
        const float d = std::hypot(mouse.x - p.x, mouse.y - p.y);
        if (d < best) {
            best = d;
            hovered = id;
        }
    }
    draw->PopClipRect();
    ImGui::InvisibleButton("##canvas", ImVec2(std::max(1.0f, avail.x), std::max(1.0f, avail.y)));
    if (ImGui::IsItemHovered()) {
        if (ImGui::GetIO().MouseWheel != 0.0f) {
            state.graph_zoom = std::clamp(
                state.graph_zoom * std::pow(1.1f, ImGui::GetIO().MouseWheel), 0.3f, 4.0f);
        }
        if (hovered.value() != 0) {
            const pipeline::SnapshotSegment& s = *snap.Segment(hovered);
            ImGui::SetTooltip("segment %lld: %s %.2f", static_cast<long long>(hovered.value()),
                              ClassName(s.class_id), s.confidence);
        }
        if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
            state.view.selected = hovered;
            state.selected_edge.reset();
        }
    }
    ImGui::End();
}

}  // namespace sgf::ui
