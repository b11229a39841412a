#include "engine/graph/graph_sample.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "engine/core/error.h"
#include "engine/io/image_io.h"
#include "engine/io/label_set.h"

namespace sgf::graph {
namespace {

constexpr char kMagic[8] = {'S', 'G', 'F', 'G', 'R', 'P', 'H', '3'};

// ---------------------------------------------------------------------------------------------
// Little-endian byte writer and bounds-checked reader.
// ---------------------------------------------------------------------------------------------

class Writer {
public:
    void U32(std::uint32_t v) {
        for (int b = 0; b < 4; ++b) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
    }
    void I32(int v) { U32(static_cast<std::uint32_t>(v)); }
    void I64(std::int64_t v) {
        U32(static_cast<std::uint32_t>(static_cast<std::uint64_t>(v)));
        U32(static_cast<std::uint32_t>(static_cast<std::uint64_t>(v) >> 32));
    }
    void F32(float v) { U32(std::bit_cast<std::uint32_t>(v)); }
    void Str(const std::string& s) {
        U32(static_cast<std::uint32_t>(s.size()));
        bytes_.insert(bytes_.end(), s.begin(), s.end());
    }
    void Raw(const void* data, std::size_t n) {
        const auto* p = static_cast<const std::uint8_t*>(data);
        for (std::size_t k = 0; k < n; ++k) bytes_.push_back(p[k]);
    }
    std::vector<std::uint8_t>& bytes() { return bytes_; }

private:
    std::vector<std::uint8_t> bytes_;
};

class Reader {
public:
    Reader(const std::string& path, std::vector<std::uint8_t> bytes)
        : path_(path), bytes_(std::move(bytes)) {}
    std::uint32_t U32() {
        Need(4);
        std::uint32_t v = 0;
        for (int b = 0; b < 4; ++b) v |= static_cast<std::uint32_t>(bytes_[pos_ + b]) << (8 * b);
        pos_ += 4;
        return v;
    }
    int I32() { return static_cast<int>(U32()); }
    std::int64_t I64() {
        const std::uint64_t lo = U32();
        const std::uint64_t hi = U32();
        return static_cast<std::int64_t>(lo | (hi << 32));
    }
    float F32() { return std::bit_cast<float>(U32()); }
    std::string Str() {
        const std::size_t n = Count(1);
        std::string s(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
        pos_ += n;
        return s;
    }
    /// A count read from the file, checked against the bytes left (each element >= `unit`).
    std::size_t Count(std::size_t unit) {
        const std::size_t n = U32();
        if (unit > 0 && n > (bytes_.size() - pos_) / unit) Fail("truncated or corrupt");
        return n;
    }
    void Raw(void* out, std::size_t n) {
        Need(n);
        std::memcpy(out, bytes_.data() + pos_, n);
        pos_ += n;
    }
    bool AtEnd() const { return pos_ == bytes_.size(); }
    [[noreturn]] void Fail(const std::string& why) const {
        throw InputError(path_, std::nullopt, "graph cache: " + why);
    }

private:
    void Need(std::size_t n) const {
        if (bytes_.size() - pos_ < n) Fail("truncated");
    }
    std::string path_;
    std::vector<std::uint8_t> bytes_;
    std::size_t pos_ = 0;
};

template <typename T>
void WriteFloats(Writer& w, const std::vector<T>& v) {
    static_assert(sizeof(T) == 4);
    w.U32(static_cast<std::uint32_t>(v.size()));
    for (T x : v) w.U32(std::bit_cast<std::uint32_t>(x));
}

template <typename T>
std::vector<T> ReadFloats(Reader& r) {
    static_assert(sizeof(T) == 4);
    std::vector<T> v(r.Count(4));
    for (T& x : v) x = std::bit_cast<T>(r.U32());
    return v;
}

float SafeLog(float x, float floor) { return std::log(std::max(x, floor)); }

}  // namespace

std::array<float, kNodeGeometrySize> NodeGeometry(const SegmentProperties& p, float min_extent_m) {
    const Eigen::Vector3f size = p.bbox.Size().cwiseMax(min_extent_m);
    return {p.std_m.x(),
            p.std_m.y(),
            p.std_m.z(),
            std::log(size.x()),
            std::log(size.y()),
            std::log(size.z()),
            std::log(size.x() * size.y() * size.z()),
            SafeLog(size.maxCoeff(), min_extent_m)};
}

namespace {

void AppendNode(const recon::SurfelMap& map, const SceneGraph& graph, SegmentId id,
                const SegmentProperties& p, std::uint64_t seed, GraphSample* s) {
    s->node_ids.push_back(id);
    s->node_surfels.push_back(p.surfel_count);
    const auto geometry = NodeGeometry(p, graph.params().min_extent_m);
    s->node_geometry.insert(s->node_geometry.end(), geometry.begin(), geometry.end());
    const SegmentSample sample = SampleStableSurfels(map, id, s->points_per_node, seed);
    for (std::size_t k = 0; k < sample.positions.size(); ++k) {
        const Eigen::Vector3f& x = sample.positions[k];
        const Eigen::Vector3f& n = sample.normals[k];
        const Rgb8 c = sample.colors[k];
        s->points.insert(s->points.end(), {x.x(), x.y(), x.z(), c.r / 255.0f, c.g / 255.0f,
                                           c.b / 255.0f, n.x(), n.y(), n.z()});
    }
}

}  // namespace

GraphSample BuildNodeSamples(const recon::SurfelMap& map, const SceneGraph& graph,
                             const std::vector<SegmentId>& ids, int points_per_node,
                             std::uint64_t seed) {
    SGF_ASSERT(points_per_node > 0);
    GraphSample s;
    s.frame = graph.frame() + 1;
    s.points_per_node = points_per_node;
    for (SegmentId id : ids) {
        const SegmentProperties* p = graph.Node(id);
        if (p == nullptr || p->surfel_count <= 0) continue;
        AppendNode(map, graph, id, *p, seed, &s);
    }
    return s;
}

GraphSample BuildGraphSample(const recon::SurfelMap& map, const SceneGraph& graph,
                             int points_per_node, std::uint64_t seed, bool all_nodes) {
    SGF_ASSERT(points_per_node > 0);
    GraphSample s;
    s.frame = graph.frame() + 1;
    s.points_per_node = points_per_node;
    std::map<SegmentId, int> index;
    for (const auto& [id, p] : graph.nodes()) {
        if (!all_nodes && p.surfel_count < graph.params().min_surfels) continue;
        if (p.surfel_count <= 0) continue;
        index[id] = static_cast<int>(s.node_ids.size());
        AppendNode(map, graph, id, p, seed, &s);
    }
    for (const auto& [a, b] : graph.Edges()) {
        const auto ia = index.find(a);
        const auto ib = index.find(b);
        if (ia == index.end() || ib == index.end()) continue;
        for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
            s.edge_from.push_back(index[from]);
            s.edge_to.push_back(index[to]);
            const EdgeDescriptor d = graph.Descriptor(from, to);
            s.edge_descriptor.insert(s.edge_descriptor.end(), d.begin(), d.end());
        }
    }
    return s;
}

GraphSample SubsampleEdges(const GraphSample& s, double share, std::uint64_t seed) {
    GraphSample out = s;
    out.edge_from.clear();
    out.edge_to.clear();
    out.edge_descriptor.clear();
    out.edge_predicates.clear();
    for (std::size_t e = 0; e < s.edges(); ++e) {
        const auto a = s.node_ids[static_cast<std::size_t>(s.edge_from[e])].value();
        const auto b = s.node_ids[static_cast<std::size_t>(s.edge_to[e])].value();
        std::uint64_t z = seed ^
                          (static_cast<std::uint64_t>(std::min(a, b)) * 0x9e3779b97f4a7c15ull) ^
                          (static_cast<std::uint64_t>(std::max(a, b)) * 0xc2b2ae3d27d4eb4full);
        z = (z ^ (z >> 31)) * 0xbf58476d1ce4e5b9ull;
        z ^= z >> 29;
        if (static_cast<double>(z % 1000000) >= share * 1000000.0) continue;
        out.edge_from.push_back(s.edge_from[e]);
        out.edge_to.push_back(s.edge_to[e]);
        const auto d =
            s.edge_descriptor.begin() + static_cast<std::ptrdiff_t>(e * kEdgeDescriptorSize);
        out.edge_descriptor.insert(out.edge_descriptor.end(), d, d + kEdgeDescriptorSize);
        if (s.labelled()) {
            const auto p =
                s.edge_predicates.begin() + static_cast<std::ptrdiff_t>(e * io::kNumPredicates);
            out.edge_predicates.insert(out.edge_predicates.end(), p, p + io::kNumPredicates);
        }
    }
    return out;
}

void WriteGraphSamples(const std::string& path, const std::vector<GraphSample>& graphs) {
    Writer w;
    w.Raw(kMagic, sizeof(kMagic));
    w.U32(static_cast<std::uint32_t>(graphs.size()));
    for (const GraphSample& g : graphs) {
        w.Str(g.scan_id);
        w.I32(g.frame);
        w.I32(g.points_per_node);
        w.U32(static_cast<std::uint32_t>(g.node_ids.size()));
        for (SegmentId id : g.node_ids) w.I64(id.value());
        WriteFloats(w, g.node_surfels);
        WriteFloats(w, g.points);
        WriteFloats(w, g.node_geometry);
        WriteFloats(w, g.edge_from);
        WriteFloats(w, g.edge_to);
        WriteFloats(w, g.edge_descriptor);
        WriteFloats(w, g.node_class);
        WriteFloats(w, g.node_instance);
        w.U32(static_cast<std::uint32_t>(g.edge_predicates.size()));
        w.Raw(g.edge_predicates.data(), g.edge_predicates.size());
        WriteFloats(w, g.surfel_segment);
        WriteFloats(w, g.surfel_instance);
        WriteFloats(w, g.surfel_position);
        WriteFloats(w, g.instance_class);
    }
    io::WriteFileAtomic(path, w.bytes());
}

std::vector<GraphSample> ReadGraphSamples(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, std::nullopt, "cannot open graph cache");
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
    Reader r(path, std::move(bytes));
    char magic[sizeof(kMagic)];
    r.Raw(magic, sizeof(magic));
    if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) r.Fail("not a graph cache file");
    std::vector<GraphSample> graphs(r.Count(16));
    for (GraphSample& g : graphs) {
        g.scan_id = r.Str();
        g.frame = r.I32();
        g.points_per_node = r.I32();
        g.node_ids.resize(r.Count(8));
        for (SegmentId& id : g.node_ids) id = SegmentId(r.I64());
        g.node_surfels = ReadFloats<int>(r);
        g.points = ReadFloats<float>(r);
        g.node_geometry = ReadFloats<float>(r);
        g.edge_from = ReadFloats<int>(r);
        g.edge_to = ReadFloats<int>(r);
        g.edge_descriptor = ReadFloats<float>(r);
        g.node_class = ReadFloats<int>(r);
        g.node_instance = ReadFloats<std::uint32_t>(r);
        g.edge_predicates.resize(r.Count(1));
        r.Raw(g.edge_predicates.data(), g.edge_predicates.size());
        g.surfel_segment = ReadFloats<std::int32_t>(r);
        g.surfel_instance = ReadFloats<std::uint32_t>(r);
        g.surfel_position = ReadFloats<float>(r);
        g.instance_class = ReadFloats<int>(r);

        const std::size_t n = g.node_ids.size(), e = g.edge_from.size();
        const bool consistent =
            g.points_per_node > 0 && g.node_surfels.size() == n &&
            g.points.size() == n * static_cast<std::size_t>(g.points_per_node) * kPointChannels &&
            g.node_geometry.size() == n * kNodeGeometrySize && g.edge_to.size() == e &&
            g.edge_descriptor.size() == e * kEdgeDescriptorSize &&
            (g.node_class.empty() || (g.node_class.size() == n && g.node_instance.size() == n &&
                                      g.edge_predicates.size() == e * io::kNumPredicates)) &&
            g.surfel_segment.size() == g.surfel_instance.size() &&
            (g.surfel_position.empty() || g.surfel_position.size() == 3 * g.surfel_segment.size());
        if (!consistent) r.Fail("inconsistent sizes in graph '" + g.scan_id + "'");
        for (std::size_t k = 0; k < e; ++k) {
            if (g.edge_from[k] < 0 || g.edge_to[k] < 0 ||
                static_cast<std::size_t>(g.edge_from[k]) >= n ||
                static_cast<std::size_t>(g.edge_to[k]) >= n) {
                r.Fail("edge index out of range in graph '" + g.scan_id + "'");
            }
        }
        for (int c : g.node_class) {
            if (c != kUnknownClass && (c < 0 || c >= io::kNumClasses))
                r.Fail("class id out of range");
        }
    }
    if (!r.AtEnd()) r.Fail("trailing bytes");
    return graphs;
}

}  // namespace sgf::graph
