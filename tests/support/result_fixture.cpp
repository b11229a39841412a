#include "tests/support/result_fixture.h"

#include <Eigen/Core>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

namespace sgf::test {
namespace {

using nlohmann::json;

struct Point {
    Eigen::Vector3f p;
    Eigen::Vector3f n;
    std::uint8_t r, g, b;
    int label;
};

// A grid of nu x nv points from `origin` along `du` and `dv` (metres), normal `n`.
void Grid(int label, int nu, int nv, const Eigen::Vector3f& origin, const Eigen::Vector3f& du,
          const Eigen::Vector3f& dv, const Eigen::Vector3f& n, std::vector<Point>* out) {
    for (int v = 0; v < nv; ++v) {
        for (int u = 0; u < nu; ++u) {
            const auto c = static_cast<std::uint8_t>(40 + 20 * label + u);
            out->push_back(
                {origin + u * du + v * dv, n, c, static_cast<std::uint8_t>(200 - v), 90, label});
        }
    }
}

std::vector<Point> FixturePoints() {
    const Eigen::Vector3f x = Eigen::Vector3f::UnitX(), y = Eigen::Vector3f::UnitY(),
                          z = Eigen::Vector3f::UnitZ();
    std::vector<Point> pts;
    Grid(1, 10, 10, {0, 0, 0}, 0.1f * x, 0.1f * y, z, &pts);            // floor
    Grid(2, 8, 8, {-0.05f, 0, 0.05f}, 0.1f * y, 0.1f * z, x, &pts);     // wall
    Grid(3, 5, 5, {0.2f, 0.2f, 0.45f}, 0.08f * x, 0.08f * y, z, &pts);  // chair seat
    Grid(4, 5, 5, {0.15f, 0.2f, 0.5f}, 0.08f * y, 0.08f * z, x, &pts);  // chair back
    Grid(5, 6, 6, {0.5f, 0.5f, 0.75f}, 0.06f * x, 0.06f * y, z, &pts);  // table
    Grid(0, 7, 1, {0.9f, 0.9f, 1.5f}, 0.01f * x, 0.01f * y, z, &pts);   // no segment
    Grid(99, 3, 1, {0.9f, 0.1f, 1.5f}, 0.01f * x, 0.01f * y, z, &pts);  // unknown label
    return pts;
}

void PutU32(std::uint32_t v, std::string* out) {
    for (int b = 0; b < 4; ++b) out->push_back(static_cast<char>(v >> (8 * b)));
}
void PutF32(float v, std::string* out) { PutU32(std::bit_cast<std::uint32_t>(v), out); }

std::string SegmentsPly(const std::vector<Point>& pts) {
    std::string out = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                      std::to_string(pts.size()) +
                      "\nproperty float x\nproperty float y\nproperty float z\nproperty int label\n"
                      "property float nx\nproperty float ny\nproperty float nz\n"
                      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                      "property float confidence\nproperty float radius\nend_header\n";
    for (const Point& q : pts) {
        for (int k = 0; k < 3; ++k) PutF32(q.p[k], &out);
        PutU32(static_cast<std::uint32_t>(q.label), &out);
        for (int k = 0; k < 3; ++k) PutF32(q.n[k], &out);
        out.push_back(static_cast<char>(q.r));
        out.push_back(static_cast<char>(q.g));
        out.push_back(static_cast<char>(q.b));
        PutF32(5.0f, &out);
        PutF32(0.02f, &out);
    }
    return out;
}

std::vector<float> Spread(int n, std::map<int, float> peaks) {
    float rest = 1.0f;
    for (const auto& [k, p] : peaks) rest -= p;
    std::vector<float> out(n, rest / static_cast<float>(n - peaks.size()));
    for (const auto& [k, p] : peaks) out[k] = p;
    return out;
}

json Vec(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

const char* FixtureClass(int id) {
    switch (id) {
        case 1:
            return "floor";
        case 2:
            return "wall";
        case 5:
            return "table";
        default:
            return "chair";
    }
}

int FixtureInstance(int id) { return id == 4 ? 3 : id; }

const std::vector<std::pair<int, int>> kEdges = {{3, 1}, {4, 3}, {5, 1}, {2, 1}, {4, 1}};
const std::array<const char*, 8> kPredicates = {"supported by", "attached to",  "standing on",
                                                "hanging on",   "connected to", "part of",
                                                "build in",     "same part"};
const std::array<const char*, 20> kClasses = {
    "wall",         "floor",          "cabinet",   "bed",     "chair",   "sofa",          "table",
    "door",         "window",         "bookshelf", "picture", "counter", "desk",          "curtain",
    "refrigerator", "shower curtain", "toilet",    "sink",    "bathtub", "otherfurniture"};

}  // namespace

std::vector<float> FixtureClassProbs(int id) {
    switch (id) {
        case 1:
            return Spread(20, {{1, 0.9f}});
        case 2:
            return Spread(20, {{0, 0.8f}});
        case 3:
            return Spread(20, {{4, 0.7f}, {5, 0.2f}});
        case 4:
            return Spread(20, {{4, 0.6f}});
        default:
            return Spread(20, {{6, 0.75f}, {18, 0.0f}});  // one exact zero: ln p clamps
    }
}

// Predicates are independent (one sigmoid each): a low base with peaks, not a distribution.
std::vector<float> FixturePredicateProbs(int from, int to) {
    std::vector<float> p(8, 0.05f);
    if (from == 3 && to == 1) p[2] = 0.9f;
    if (from == 4 && to == 3) p[1] = 0.6f, p[7] = 0.8f;
    if (from == 5 && to == 1) p[2] = 0.85f;
    if (from == 4 && to == 1) p[2] = 0.7f;
    return p;
}

void WriteResultFixture(const std::string& dir, const ResultFixtureOptions& options) {
    std::filesystem::create_directories(dir);
    const std::vector<Point> pts = FixturePoints();
    {
        std::ofstream ply(std::filesystem::path(dir) / "segments.ply", std::ios::binary);
        ply << SegmentsPly(pts);
    }
    std::map<int, std::vector<Eigen::Vector3f>> by_label;
    for (const Point& q : pts) by_label[q.label].push_back(q.p);

    json segments = json::array();
    std::map<int, Eigen::Vector3f> centroids;
    for (int id : kFixtureSegments) {
        const auto& ps = by_label.at(id);
        Eigen::Vector3f lo = ps.front(), hi = ps.front(), sum = Eigen::Vector3f::Zero();
        for (const auto& p : ps) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
            sum += p;
        }
        const Eigen::Vector3f c = sum / static_cast<float>(ps.size());
        Eigen::Vector3f var = Eigen::Vector3f::Zero();
        for (const auto& p : ps) var += (p - c).cwiseAbs2();
        centroids[id] = c;
        const Eigen::Vector3f size = hi - lo;
        json s = {{"id", id},
                  {"surfels", ps.size()},
                  {"centroid_m", Vec(c)},
                  {"std_m", Vec((var / static_cast<float>(ps.size())).cwiseSqrt())},
                  {"bbox_min_m", Vec(lo)},
                  {"bbox_max_m", Vec(hi)},
                  {"bbox_size_m", Vec(size)},
                  {"max_length_m", size.maxCoeff()},
                  {"volume_m3", size.prod()},
                  {"last_changed_frame", 2},
                  {"due", false}};
        if (options.predictions) {
            s["class"] = FixtureClass(id);
            s["class_probs"] = FixtureClassProbs(id);
            s["fusion_weight"] = 3.0f + id;
            s["instance"] = FixtureInstance(id);
        }
        segments.push_back(s);
    }
    json edges = json::array();
    for (const auto& [a, b] : kEdges) {
        json d = json::array();
        const Eigen::Vector3f dc = centroids[a] - centroids[b];
        for (int k = 0; k < 3; ++k) d.push_back(dc[k]);
        for (int k = 0; k < 8; ++k) d.push_back(0.0f);
        json e = {{"from", a}, {"to", b}, {"descriptor", d}};
        if (options.predictions) {
            const std::vector<float> p = FixturePredicateProbs(a, b);
            json names = json::array();
            for (int k = 0; k < 8; ++k) {
                if (p[k] > 0.5f) names.push_back(kPredicates[k]);
            }
            e["predicate_probs"] = p;
            e["predicates"] = names;
            e["fusion_weight"] = 2.0f;
        }
        edges.push_back(e);
    }
    json graph = {
        {"scan_id", kFixtureScan},  {"frames", 3},
        {"params", json::object()}, {"descriptor_layout", "c_from-c_to (3, m), 8 zeros (fixture)"},
        {"segments", segments},     {"edges", edges}};
    if (options.predictions) {
        graph["model"] = kFixtureModel;
        graph["predicate_threshold"] = 0.5;
        graph["labels"] = {{"classes", kClasses}, {"predicates", kPredicates}};
        graph["instances"] =
            json::array({{{"id", 1}, {"class", "floor"}, {"segments", json::array({1})}},
                         {{"id", 2}, {"class", "wall"}, {"segments", json::array({2})}},
                         {{"id", 3}, {"class", "chair"}, {"segments", json::array({3, 4})}},
                         {{"id", 5}, {"class", "table"}, {"segments", json::array({5})}}});
        if (options.trajectory) {
            json poses = json::array();
            for (int f = 0; f < 3; ++f) {
                const double c = std::cos(0.3 * f), s = std::sin(0.3 * f);
                poses.push_back({{c, -s, 0.0, 0.1 * f},
                                 {s, c, 0.0, 0.0},
                                 {0.0, 0.0, 1.0, 1.2},
                                 {0.0, 0.0, 0.0, 1.0}});
            }
            graph["trajectory"] = poses;
        }
    }
    std::ofstream(std::filesystem::path(dir) / "graph.json") << graph.dump(1);
}

}  // namespace sgf::test
