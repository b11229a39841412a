#include "engine/export/graph_picture.h"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "engine/core/error.h"
#include "engine/export/graph_layout.h"

namespace sgf::exporter {
namespace {

// ---------------------------------------------------------------------------------------------
// Graphviz plumbing: its C API takes char*, reports errors through a global callback and is not
// thread-safe, so every call happens under one lock.
// ---------------------------------------------------------------------------------------------

std::mutex& GraphvizMutex() {
    static std::mutex m;
    return m;
}

std::string& GraphvizErrors() {
    static std::string errors;
    return errors;
}

int CollectError(char* message) {
    GraphvizErrors() += message;
    return 0;
}

// One context for the process, made on first use (under the lock) and never freed: Graphviz
// 2.42's pango plugin keeps a pointer to the last font name it measured, which belongs to the
// context, so after gvFreeContext the next context's first label read freed memory
// (heap-use-after-free found by AddressSanitizer in `make sanitize`).
GVC_t* GraphvizContext() {
    static GVC_t* const gvc = gvContext();
    return gvc;
}

char* C(const std::string& s) { return const_cast<char*>(s.c_str()); }

void Set(void* object, const std::string& name, const std::string& value) {
    agsafeset(object, C(name), C(value), C(std::string()));
}

std::string Hex(Rgb8 c) { return fmt::format("#{:02x}{:02x}{:02x}", c.r, c.g, c.b); }

// Black text on light fills, white on dark ones (relative luminance of sRGB).
std::string TextColor(Rgb8 c) {
    const double y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    return y > 140.0 ? "#000000" : "#ffffff";
}

// Object IDs in the order the objects are made. Graphviz's default discipline gives a named
// object the address of its interned name as ID, and agwrite and the dot layout visit
// subgraphs in ID order, so the instance clusters of graph.dot / .svg / .png came out in a
// different order from run to run of the same input. Named objects get even IDs (2, 4, ...),
// unnamed ones (edges) odd IDs, as in the default.
struct NameIds {
    Agraph_t* root = nullptr;
    /// ID 2(k+1) belongs to names[k], interned in the root graph's string dictionary (agwrite
    /// reads Graphviz's own header in front of a name, so it must be one of its strings).
    std::vector<char*> names;
    std::unordered_map<std::string, IDTYPE> ids;
    IDTYPE anonymous = 1;
};

void* IdOpen(Agraph_t* root, Agdisc_t*) { return new NameIds{root, {}, {}, 1}; }

long IdMap(void* state, int, char* name, IDTYPE* id, int create) {
    auto* s = static_cast<NameIds*>(state);
    if (name == nullptr) {
        *id = s->anonymous;
        s->anonymous += 2;
        return 1;
    }
    if (const auto it = s->ids.find(name); it != s->ids.end()) {
        *id = it->second;
        return 1;
    }
    if (create == 0) return 0;
    s->names.push_back(agstrdup(s->root, name));
    *id = 2 * static_cast<IDTYPE>(s->names.size());
    s->ids.emplace(name, *id);
    return 1;
}

long IdAlloc(void*, int, IDTYPE) { return 0; }  // no IDs chosen by the caller, as the default
void IdFree(void*, int, IDTYPE) {}  // the names go with the root graph's string dictionary

char* IdPrint(void* state, int, IDTYPE id) {
    auto* s = static_cast<NameIds*>(state);
    if (id == 0 || id % 2 != 0 || id / 2 > s->names.size()) return nullptr;
    return s->names[static_cast<std::size_t>(id / 2 - 1)];
}

void IdClose(void* state) { delete static_cast<NameIds*>(state); }
void IdRegister(void*, int, void*) {}

Agiddisc_t g_creation_order_ids = {IdOpen, IdMap, IdAlloc, IdFree, IdPrint, IdClose, IdRegister};
Agdisc_t g_discipline = {&AgMemDisc, &g_creation_order_ids, &AgIoDisc};

/// Owns a cgraph graph and its layout.
class Graph {
public:
    Graph(GVC_t* gvc, const std::string& name)
        : gvc_(gvc), g_(agopen(C(name), Agdirected, &g_discipline)) {}
    ~Graph() {
        if (laid_out_) gvFreeLayout(gvc_, g_);
        agclose(g_);
    }
    Graph(const Graph&) = delete;
    Graph& operator=(const Graph&) = delete;

    Agraph_t* get() const { return g_; }

    std::string Render(const std::string& format) {
        char* data = nullptr;
        unsigned int length = 0;
        if (gvRenderData(gvc_, g_, C(format), &data, &length) != 0 || !data) {
            Fail("graph." + format, "rendering failed");
        }
        std::string out(data, length);
        gvFreeRenderData(data);
        return out;
    }
    /// The DOT source (agwrite through a memory stream).
    std::string Source() {
        char* data = nullptr;
        std::size_t length = 0;
        FILE* stream = open_memstream(&data, &length);
        if (!stream) Fail("graph.dot", "no memory stream");
        const int status = agwrite(g_, stream);
        std::fclose(stream);
        std::string out(data ? data : "", length);
        std::free(data);
        if (status != 0) Fail("graph.dot", "writing DOT failed");
        return out;
    }
    void Layout(const std::string& engine) {
        if (gvLayout(gvc_, g_, C(engine)) != 0) Fail("graph.svg", "layout failed");
        laid_out_ = true;
    }
    [[noreturn]] static void Fail(const std::string& file, const std::string& what) {
        std::string errors = GraphvizErrors();
        while (!errors.empty() && (errors.back() == '\n' || errors.back() == ' '))
            errors.pop_back();
        throw OutputError(file, "Graphviz: " + what + (errors.empty() ? "" : ": " + errors));
    }

private:
    GVC_t* gvc_;
    Agraph_t* g_;
    bool laid_out_ = false;
};

// Predicates with probabilities, one per line; `skip` (-1: none) left out.
std::string EdgeLabel(const ResultScene& scene, const EdgeRecord& e, int skip = -1) {
    std::string label;
    for (int p : e.predicates) {
        if (p == skip) continue;
        if (!label.empty()) label += "\\n";
        label += scene.predicate_names[p];
        if (p < static_cast<int>(e.predicate_probs.size())) {
            label += fmt::format(" {:.2f}", e.predicate_probs[p]);
        }
    }
    return label;
}

int SamePartId(const ResultScene& scene) {
    const auto it =
        std::find(scene.predicate_names.begin(), scene.predicate_names.end(), "same part");
    return it == scene.predicate_names.end() ? -1
                                             : static_cast<int>(it - scene.predicate_names.begin());
}

// Without predictions there is nothing to rank by and the neighbour graph is dense (hundreds of
// edges, a minute of `dot` layout): nodes are pinned at their centroids instead, projected along
// the axis in which the centroids spread least, scaled to 12 inches across.
std::map<int, std::string> SpatialPositions(const ResultScene& scene) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f hi = -lo;
    for (const SegmentRecord& s : scene.segments) {
        lo = lo.cwiseMin(s.centroid_m);
        hi = hi.cwiseMax(s.centroid_m);
    }
    int drop = 0;
    (hi - lo).minCoeff(&drop);
    const int a = drop == 0 ? 1 : 0;
    const int b = drop == 2 ? 1 : 2;
    const float extent = std::max({hi[a] - lo[a], hi[b] - lo[b], 0.1f});
    const float kInchesPerMetre = 12.0f / extent;  // neato reads pos in inches
    std::map<int, std::string> pos;
    for (const SegmentRecord& s : scene.segments) {
        pos[s.id] = fmt::format("{:.3f},{:.3f}!", (s.centroid_m[a] - lo[a]) * kInchesPerMetre,
                                (s.centroid_m[b] - lo[b]) * kInchesPerMetre);
    }
    return pos;
}

float TopProbability(const EdgeRecord& e) {
    float top = 0.0f;
    for (int p : e.predicates) {
        top = std::max(
            top, p < static_cast<int>(e.predicate_probs.size()) ? e.predicate_probs[p] : 1.0f);
    }
    return top;
}

// The edges with predicates to draw: all of them up to `max`, else the most probable.
// `dot` time grows faster than the edge count (2800 labelled edges: over three minutes per
// layout) and such a picture is unreadable anyway; the files keep every relationship.
std::set<const EdgeRecord*> DrawnEdges(const ResultScene& scene, std::size_t max,
                                       std::size_t* with_predicates) {
    std::vector<const EdgeRecord*> edges;
    for (const EdgeRecord& e : scene.edges) {
        if (!e.predicates.empty()) edges.push_back(&e);
    }
    *with_predicates = edges.size();
    std::stable_sort(edges.begin(), edges.end(), [](const EdgeRecord* a, const EdgeRecord* b) {
        return TopProbability(*a) > TopProbability(*b);
    });
    if (edges.size() > max) edges.resize(max);
    return {edges.begin(), edges.end()};
}

/// What a picture shows: the drawn edges and segments, and what was left out.
struct Selection {
    bool predicted = false;
    std::set<const EdgeRecord*> edges;  ///< with predictions: those drawn
    std::size_t with_predicates = 0;    ///< edges with predicates in all
    std::set<int> segments;             ///< segment ids drawn
    std::size_t hidden = 0;             ///< segments left out
};

Selection Select(const ResultScene& scene, const GraphPictureOptions& options) {
    Selection sel;
    sel.predicted = scene.HasPredictions();
    if (sel.predicted) sel.edges = DrawnEdges(scene, options.max_drawn_edges, &sel.with_predicates);
    // With predictions, segments the network did not see (too small) and that no drawn edge
    // touches are left out: a row of grey circles would dominate the picture.
    for (const SegmentRecord& seg : scene.segments) {
        if (!sel.predicted || !seg.class_probs.empty()) sel.segments.insert(seg.id);
    }
    for (const EdgeRecord* e : sel.edges) sel.segments.insert({e->from, e->to});
    sel.hidden = scene.segments.size() - sel.segments.size();
    return sel;
}

void SetGraphAttributes(const ResultScene& scene, const Selection& sel, Agraph_t* g) {
    Set(g, "label",
        fmt::format(
            "{}: {} segments, {} instances, {} frames{}{}{}", scene.scan_id, scene.segments.size(),
            scene.instances.size(), scene.frames,
            scene.model.empty() ? std::string(", no predictions") : ", model " + scene.model,
            sel.edges.size() < sel.with_predicates
                ? fmt::format(" (the {} most probable of {} edges with predicates drawn)",
                              sel.edges.size(), sel.with_predicates)
                : std::string(),
            sel.hidden > 0 ? fmt::format("; {} segment{} without a prediction left out", sel.hidden,
                                         sel.hidden == 1 ? "" : "s")
                           : std::string()));
    Set(g, "labelloc", "t");
    Set(g, "fontname", "Helvetica");
    Set(g, "rankdir", "TB");
    // Graphviz 2.43's default ranking frees memory twice in gvFreeLayout when labelled edges
    // cross cluster boundaries (17 of 20 random instance graphs crashed; none of 40 with
    // newrank): the global ranking avoids that code. (2.43 tests only that newrank is set.)
    Set(g, "newrank", "true");
    Set(g, "nodesep", "0.3");
    Set(g, "ranksep", "0.6");
    Set(g, "size", "30,30");  // inches; only ever shrinks a huge graph (PNG at most 2880 px)
    if (!sel.predicted) Set(g, "splines", "false");
    agattr(g, AGNODE, C("shape"), C("circle"));
    agattr(g, AGNODE, C("style"), C("filled"));
    agattr(g, AGNODE, C("fontname"), C("Helvetica"));
    agattr(g, AGNODE, C("fontsize"), C("10"));
    agattr(g, AGNODE, C("width"), C("0.45"));
    agattr(g, AGNODE, C("fixedsize"), C("true"));
    agattr(g, AGNODE, C("penwidth"), C("0.8"));
    agattr(g, AGEDGE, C("fontname"), C("Helvetica"));
    agattr(g, AGEDGE, C("fontsize"), C("9"));
}

// A box per instance of known class (an instance of unknown class is one segment the network
// did not see, or none ran: a box would add nothing), a circle per drawn segment.
std::map<int, Agnode_t*> AddSegments(const ResultScene& scene, const Selection& sel, Agraph_t* g) {
    const std::map<int, std::string> pinned =
        sel.predicted ? std::map<int, std::string>() : SpatialPositions(scene);
    int max_surfels = 1;
    for (const SegmentRecord& s : scene.segments) max_surfels = std::max(max_surfels, s.surfels);
    std::map<int, Agnode_t*> nodes;
    for (const InstanceRecord& inst : scene.instances) {
        if (std::none_of(inst.segments.begin(), inst.segments.end(),
                         [&sel](int id) { return sel.segments.count(id) > 0; })) {
            continue;
        }
        Agraph_t* parent = g;
        if (sel.predicted && inst.class_id >= 0) {
            parent = agsubg(g, C(fmt::format("cluster_instance_{}", inst.id)), 1);
            Set(parent, "label", fmt::format("{}_{}", inst.class_name, inst.id));
            Set(parent, "style", "rounded");
            Set(parent, "color", Hex(scene.ClassColor(inst.class_id)));
            Set(parent, "penwidth", "1.6");
            Set(parent, "fontname", "Helvetica");
            Set(parent, "fontsize", "11");
        }
        for (int id : inst.segments) {
            if (!sel.segments.count(id)) continue;
            const SegmentRecord& s = *scene.FindSegment(id);
            Agnode_t* n = agnode(parent, C(fmt::format("s{}", id)), 1);
            const Rgb8 fill = scene.ClassColor(s.class_id);
            Set(n, "label", std::to_string(id));
            Set(n, "fillcolor", Hex(fill));
            Set(n, "fontcolor", TextColor(fill));
            const float p =
                s.class_id >= 0 && !s.class_probs.empty() ? s.class_probs[s.class_id] : 0.0f;
            Set(n, "tooltip",
                fmt::format("segment {}: {}{} ({} surfels)", id, s.class_name,
                            s.class_probs.empty() ? "" : fmt::format(" {:.2f}", p), s.surfels));
            if (!sel.predicted) {
                // Area by surfel count, so the big structures stand out of the crowd.
                const double w = 0.12 + 0.5 * std::sqrt(static_cast<double>(s.surfels) /
                                                        std::max(1, max_surfels));
                Set(n, "pos", pinned.at(id));
                Set(n, "width", fmt::format("{:.2f}", w));
                Set(n, "fontsize", fmt::format("{:.0f}", std::clamp(w * 22.0, 5.0, 12.0)));
            }
            nodes[id] = n;
        }
    }
    return nodes;
}

void AddEdges(const ResultScene& scene, const Selection& sel, const std::map<int, Agnode_t*>& nodes,
              Agraph_t* g) {
    for (const EdgeRecord& e : scene.edges) {
        if (sel.predicted && !sel.edges.count(&e)) continue;  // "none", or beyond the cap
        Agedge_t* edge = agedge(g, nodes.at(e.from), nodes.at(e.to), nullptr, 1);
        if (!sel.predicted) {
            Set(edge, "dir", "none");
            Set(edge, "color", "#d4d4d4");
            Set(edge, "penwidth", "0.4");
            continue;
        }
        if (scene.FindSegment(e.from)->instance == scene.FindSegment(e.to)->instance) {
            // The "same part" links that made the instance: quiet.
            const std::string rest = EdgeLabel(scene, e, SamePartId(scene));
            Set(edge, "style", "dashed");
            Set(edge, "color", "#909090");
            Set(edge, "tooltip", EdgeLabel(scene, e));
            if (rest.empty()) {
                Set(edge, "arrowhead", "none");
            } else {
                Set(edge, "label", rest);
            }
            continue;
        }
        Set(edge, "label", EdgeLabel(scene, e));
        Set(edge, "color", "#404040");
    }
}

/// Builds the graph; returns the Graphviz layout engine to use.
std::string BuildGraph(const ResultScene& scene, const GraphPictureOptions& options, Agraph_t* g) {
    const Selection sel = Select(scene, options);
    SetGraphAttributes(scene, sel, g);
    AddEdges(scene, sel, AddSegments(scene, sel, g), g);
    return sel.predicted ? "dot" : "neato";
}

}  // namespace

GraphPictures DrawGraph(const ResultScene& scene, const GraphPictureOptions& options) {
    std::lock_guard<std::mutex> lock(GraphvizMutex());
    GraphvizErrors().clear();
    agseterrf(&CollectError);
    agseterr(AGERR);  // warnings (font fallbacks and the like) are not failures
    GVC_t* gvc = GraphvizContext();
    if (!gvc) Graph::Fail("graph.svg", "no Graphviz context");
    GraphPictures out;
    {
        // One layout for both pictures: a second layout in the same process comes out
        // differently from run to run in Graphviz 2.43 (state kept between layouts), and the
        // PNG stays at Graphviz's 96 dpi because dpi is read at layout time and would scale
        // the SVG too.
        Graph graph(gvc, "scene_graph");
        const std::string engine = BuildGraph(scene, options, graph.get());
        out.dot = graph.Source();  // before the layout adds positions
        graph.Layout(engine);
        out.svg = graph.Render("svg");
        const std::string png = graph.Render("png");
        out.png.assign(png.begin(), png.end());
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Interactive layout (the viewer's graph panel)
// ---------------------------------------------------------------------------------------------

std::map<int, Eigen::Vector2f> LayoutGraph(const std::vector<LayoutNode>& nodes,
                                           const std::vector<std::pair<int, int>>& edges,
                                           const std::map<int, Eigen::Vector2f>& previous) {
    std::map<int, Eigen::Vector2f> out;
    if (nodes.empty()) return out;
    std::lock_guard<std::mutex> lock(GraphvizMutex());
    GraphvizErrors().clear();
    agseterrf(&CollectError);
    agseterr(AGERR);
    GVC_t* gvc = gvContext();
    if (!gvc) Graph::Fail("graph layout", "no Graphviz context");
    try {
        Graph graph(gvc, "layout");
        Agraph_t* g = graph.get();
        Set(g, "overlap", "false");
        Set(g, "start", "7");  // fixed seed: equal inputs, equal layout
        Set(g, "maxiter", "300");
        agattr(g, AGNODE, C("shape"), C("circle"));
        agattr(g, AGNODE, C("width"), C("0.3"));
        agattr(g, AGNODE, C("fixedsize"), C("true"));
        agattr(g, AGNODE, C("label"), C(""));
        std::map<int, Agnode_t*> by_id;
        for (const LayoutNode& n : nodes) {
            Agnode_t* node = agnode(g, C(fmt::format("n{}", n.id)), 1);
            const auto it = previous.find(n.id);
            const Eigen::Vector2f p = it != previous.end() ? it->second : n.hint_pt;
            // neato reads start positions in inches.
            Set(node, "pos", fmt::format("{:.3f},{:.3f}", p.x() / 72.0f, p.y() / 72.0f));
            by_id[n.id] = node;
        }
        for (const auto& [a, b] : edges) {
            const auto ia = by_id.find(a), ib = by_id.find(b);
            if (ia == by_id.end() || ib == by_id.end() || a == b) continue;
            agedge(g, ia->second, ib->second, nullptr, 1);
        }
        graph.Layout("neato");
        for (const auto& [id, node] : by_id) {
            out[id] = Eigen::Vector2f(static_cast<float>(ND_coord(node).x),
                                      static_cast<float>(ND_coord(node).y));
        }
    } catch (...) {
        gvFreeContext(gvc);
        throw;
    }
    gvFreeContext(gvc);
    return out;
}

}  // namespace sgf::exporter
