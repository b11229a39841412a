// The inspector: the selected node (class distribution, fusion weight, properties, edges) or
// edge (distribution and history), and a table of every node.
#include <imgui.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <numeric>

#include "ui/panels.h"

namespace sgf::ui {
namespace {

constexpr ImGuiWindowFlags kPanelFlags =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
    ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;

ImVec4 ToImVec4(Rgb8 c) { return ImVec4(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, 1.0f); }

void Bar(const char* name, float p, Rgb8 color) {
    ImGui::PushStyleColor(ImGuiCol_PlotHistogram, ToImVec4(color));
    ImGui::ProgressBar(p, ImVec2(110, 0), fmt::format("{:.2f}", p).c_str());
    ImGui::PopStyleColor();
    ImGui::SameLine();
    ImGui::TextUnformatted(name);
}

void DrawNode(ViewerState& state, const pipeline::SceneSnapshot& snap, const InspectedNode& n) {
    ImGui::Text("segment %lld: %s", static_cast<long long>(n.id.value()), ClassName(n.class_id));
    if (n.predicted) {
        ImGui::Text("instance %lld, fusion weight %.1f", static_cast<long long>(n.instance.value()),
                    n.fusion_weight);
        std::vector<int> order(io::kNumClasses);
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
            return n.class_probs[static_cast<std::size_t>(a)] >
                   n.class_probs[static_cast<std::size_t>(b)];
        });
        for (int k = 0; k < 6; ++k) {
            Bar(ClassName(order[k]), n.class_probs[static_cast<std::size_t>(order[k])],
                io::ClassColor(order[k]));
        }
    } else if (n.completed) {
        ImGui::Text("instance %lld, completed from segment %lld",
                    static_cast<long long>(n.instance.value()),
                    static_cast<long long>(n.completed_from.value()));
        ImGui::Text("too small for the network: %.0f%% voted", 100.0f * n.completed_share);
    } else {
        ImGui::TextUnformatted("not predicted yet");
    }
    const graph::SegmentProperties& p = n.properties;
    ImGui::Text("%d stable surfels", p.surfel_count);
    ImGui::Text("centroid %.2f %.2f %.2f m", p.centroid_m.x(), p.centroid_m.y(), p.centroid_m.z());
    const Eigen::Vector3f size = p.bbox.Size();
    ImGui::Text("size %.2f x %.2f x %.2f m", size.x(), size.y(), size.z());
    ImGui::Text("volume %.3f m3, longest %.2f m", p.volume_m3, p.max_length_m);
    ImGui::Text("last update: frame %d", p.last_changed_frame);
    ImGui::Text("%zu edges:", n.edges.size());
    for (const InspectedEdge& e : n.edges) {
        const std::string text =
            e.predicted
                ? fmt::format("{} -> {}: {} {:.2f}", e.from.value(), e.to.value(),
                              e.label_predicate >= 0
                                  ? io::kPredicateNames[static_cast<std::size_t>(e.label_predicate)]
                                  : std::string_view("none"),
                              e.label_predicate >= 0
                                  ? e.probs[static_cast<std::size_t>(e.label_predicate)]
                                  : e.probs[io::kSamePart])
                : fmt::format("{} -> {}", e.from.value(), e.to.value());
        const bool selected = state.selected_edge && state.selected_edge->first == e.from &&
                              state.selected_edge->second == e.to;
        if (ImGui::Selectable(text.c_str(), selected))
            state.selected_edge = std::pair{e.from, e.to};
    }
    (void)snap;
}

void DrawEdge(const ViewerState& state, const pipeline::SceneSnapshot& snap) {
    const auto [from, to] = *state.selected_edge;
    const pipeline::SnapshotEdge* e = snap.Edge(from, to);
    ImGui::Separator();
    ImGui::Text("edge %lld -> %lld", static_cast<long long>(from.value()),
                static_cast<long long>(to.value()));
    if (e == nullptr || !e->predicted) {
        ImGui::TextUnformatted("no prediction");
        return;
    }
    for (int k = 0; k < io::kNumPredicates; ++k) {
        Bar(io::kPredicateNames[static_cast<std::size_t>(k)].data(),
            e->probs[static_cast<std::size_t>(k)], {120, 160, 220});
    }
    const auto it = state.edge_history.find({from, to});
    if (it == state.edge_history.end() || it->second.empty()) return;
    const int k = std::max(0, LabelPredicate(*e, 0.0f));
    std::vector<float> values;
    for (const EdgeHistoryPoint& h : it->second)
        values.push_back(h.probs[static_cast<std::size_t>(k)]);
    ImGui::PlotLines("##history", values.data(), static_cast<int>(values.size()), 0,
                     fmt::format("{} over {} predictions",
                                 io::kPredicateNames[static_cast<std::size_t>(k)], values.size())
                         .c_str(),
                     0.0f, 1.0f, ImVec2(-1, 50));
}

void DrawTable(ViewerState& state, const pipeline::SceneSnapshot& snap) {
    if (!ImGui::CollapsingHeader(
            fmt::format("Segments ({})###segments", snap.segments.size()).c_str())) {
        return;
    }
    if (!ImGui::BeginTable("nodes", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY,
                           ImVec2(0, 200))) {
        return;
    }
    ImGui::TableSetupColumn("id");
    ImGui::TableSetupColumn("class");
    ImGui::TableSetupColumn("p");
    ImGui::TableSetupColumn("surfels");
    ImGui::TableHeadersRow();
    for (const auto& [id, s] : snap.segments) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        if (ImGui::Selectable(std::to_string(id.value()).c_str(), id == state.view.selected,
                              ImGuiSelectableFlags_SpanAllColumns)) {
            state.view.selected = id;
            state.selected_edge.reset();
        }
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(ClassName(s.class_id));
        ImGui::TableNextColumn();
        ImGui::Text("%.2f", s.confidence);
        ImGui::TableNextColumn();
        ImGui::Text("%d", s.properties.surfel_count);
    }
    ImGui::EndTable();
}

nlohmann::json Vec(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::optional<InspectedNode> InspectNode(const pipeline::SceneSnapshot& snap, SegmentId id,
                                         float threshold) {
    const pipeline::SnapshotSegment* s = snap.Segment(id);
    if (s == nullptr) return std::nullopt;
    InspectedNode n;
    n.id = id;
    n.predicted = s->predicted;
    n.completed = s->completed;
    n.completed_from = s->completed_from;
    n.completed_share = s->completed_share;
    n.class_id = s->class_id;
    n.class_probs = s->class_probs;
    n.fusion_weight = s->fusion_weight;
    n.instance = s->instance;
    n.properties = s->properties;
    for (const pipeline::SnapshotEdge& e : snap.edges) {
        if (e.from != id && e.to != id) continue;
        n.edges.push_back({e.from, e.to, e.predicted,
                           e.predicted ? LabelPredicate(e, threshold) : -1, e.probs,
                           e.fusion_weight});
    }
    // Relationships first, the most probable on top; then `same part` / none, then unpredicted.
    const auto rank = [](const InspectedEdge& e) {
        if (!e.predicted) return -2.0f;
        if (e.label_predicate < 0) return -1.0f + e.probs[io::kSamePart] * 0.5f;
        return e.probs[static_cast<std::size_t>(e.label_predicate)];
    };
    std::stable_sort(
        n.edges.begin(), n.edges.end(),
        [&](const InspectedEdge& a, const InspectedEdge& b) { return rank(a) > rank(b); });
    return n;
}

std::string SelectionJson(const ViewerState& state, const pipeline::SceneSnapshot& snap) {
    nlohmann::json j = {{"frame", snap.frame},
                        {"frames_processed", snap.frames_processed},
                        {"mode", std::string(ColorModeName(state.view.mode))},
                        {"predicted_frame", snap.predicted_frame},
                        {"selected", nullptr}};
    if (const auto n = InspectNode(snap, state.view.selected, state.view.edge_threshold)) {
        nlohmann::json edges = nlohmann::json::array();
        for (const InspectedEdge& e : n->edges) {
            nlohmann::json je = {
                {"from", e.from.value()}, {"to", e.to.value()}, {"predicted", e.predicted}};
            if (e.predicted) {
                je["predicate_probs"] = e.probs;
                je["label"] =
                    e.label_predicate >= 0
                        ? std::string(
                              io::kPredicateNames[static_cast<std::size_t>(e.label_predicate)])
                        : std::string("none");
                je["fusion_weight"] = e.fusion_weight;
            }
            edges.push_back(je);
        }
        const graph::SegmentProperties& p = n->properties;
        j["selected"] = {
            {"id", n->id.value()},
            {"predicted", n->predicted},
            {"label_source", n->predicted ? "network" : (n->completed ? "completion" : "none")},
            {"class", ClassName(n->class_id)},
            {"class_probs", n->class_probs},
            {"fusion_weight", n->fusion_weight},
            {"instance", n->instance.value()},
            {"surfels", p.surfel_count},
            {"centroid_m", Vec(p.centroid_m)},
            {"bbox_size_m", Vec(p.bbox.Size())},
            {"volume_m3", p.volume_m3},
            {"last_changed_frame", p.last_changed_frame},
            {"edges", edges}};
    }
    if (state.selected_edge) {
        j["selected_edge"] = {{"from", state.selected_edge->first.value()},
                              {"to", state.selected_edge->second.value()}};
    }
    return j.dump(1);
}

void DrawInspectorPanel(ViewerState& state, const pipeline::SceneSnapshot& snap,
                        const ViewerLayout& layout) {
    ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
    ImGui::SetNextWindowSize(
        ImVec2(static_cast<float>(layout.left_w), static_cast<float>(layout.height) * 0.55f),
        ImGuiCond_Always);
    ImGui::Begin("Inspector", nullptr, kPanelFlags);
    if (const auto n = InspectNode(snap, state.view.selected, state.view.edge_threshold)) {
        DrawNode(state, snap, *n);
    } else {
        ImGui::TextWrapped("Click a segment in the 3D view or the graph, or a row below.");
    }
    if (state.selected_edge) DrawEdge(state, snap);
    DrawTable(state, snap);
    ImGui::End();
}

}  // namespace sgf::ui
