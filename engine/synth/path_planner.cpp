#include "engine/synth/path_planner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <queue>

#include "engine/io/label_set.h"
#include "engine/synth/view_picker.h"

namespace sgf::synth {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kMaxWaypoints = 8;
constexpr float kWaypointSpacingM = 0.8f;  // least distance between two waypoints
constexpr float kPassageCost = 3.0f;       // cost per metre of a passage cell (see Grid)

// ---------------------------------------------------------------------------------------------
// Free-space grid
// ---------------------------------------------------------------------------------------------

struct Grid {
    Eigen::Vector2f origin;  // centre of cell (0, 0)
    float cell = 0.1f;
    int nx = 0, ny = 0;
    std::vector<char> free;
    std::vector<float> clearance_m;  // to the nearest blocked cell (free cells only)
    // Empty, or per cell: free at the grid's margin. The other free cells are passages, free
    // only at a smaller margin: walked through at kPassageCost, never a start or a waypoint.
    std::vector<char> roomy;

    int Size() const { return nx * ny; }
    bool Roomy(int i) const { return free[i] && (roomy.empty() || roomy[i]); }
    Eigen::Vector2d Center(int i) const {
        return Eigen::Vector2d(origin.x() + cell * static_cast<float>(i % nx),
                               origin.y() + cell * static_cast<float>(i / nx));
    }
};

bool BlockedAt(const Scene& scene, const TrajectoryParams& params, const Eigen::Vector2f& p,
               float clearance) {
    if (!PointInPolygon(scene.floor_polygon, p)) return true;
    if (DistanceToPolygonEdges(scene.floor_polygon, p) < clearance) return true;
    // Walls are the polygon's edges; obstacles are what a person walks around: anything
    // reaching above the ankles and below the camera's highest point.
    const float z_hi = params.max_height_m + clearance;
    for (const SceneObject& o : scene.objects) {
        if (o.class_id == io::kFloorClass || o.class_id == io::kWallClass) continue;
        const Eigen::AlignedBox3f& b = o.bounds;
        if (b.isEmpty() || b.max().z() < params.obstacle_min_height_m || b.min().z() > z_hi) {
            continue;
        }
        if (p.x() > b.min().x() - clearance && p.x() < b.max().x() + clearance &&
            p.y() > b.min().y() - clearance && p.y() < b.max().y() + clearance) {
            return true;
        }
    }
    return false;
}

// Two-pass chamfer distance to the nearest blocked cell, metres.
void ComputeClearance(Grid& g) {
    g.clearance_m.assign(g.Size(), kInf);
    for (int i = 0; i < g.Size(); ++i) {
        if (!g.free[i]) g.clearance_m[i] = 0.0f;
    }
    const float d1 = g.cell, d2 = g.cell * std::sqrt(2.0f);
    auto relax = [&](int x, int y, int dx, int dy, float d) {
        const int qx = x + dx, qy = y + dy;
        float& c = g.clearance_m[y * g.nx + x];
        if (qx < 0 || qy < 0 || qx >= g.nx || qy >= g.ny) {
            c = std::min(c, d);  // outside the grid is blocked
            return;
        }
        c = std::min(c, g.clearance_m[qy * g.nx + qx] + d);
    };
    for (int y = 0; y < g.ny; ++y) {
        for (int x = 0; x < g.nx; ++x) {
            relax(x, y, -1, 0, d1);
            relax(x, y, 0, -1, d1);
            relax(x, y, -1, -1, d2);
            relax(x, y, 1, -1, d2);
        }
    }
    for (int y = g.ny - 1; y >= 0; --y) {
        for (int x = g.nx - 1; x >= 0; --x) {
            relax(x, y, 1, 0, d1);
            relax(x, y, 0, 1, d1);
            relax(x, y, 1, 1, d2);
            relax(x, y, -1, 1, d2);
        }
    }
}

Grid BuildGrid(const Scene& scene, const TrajectoryParams& params, float clearance) {
    Grid g;
    g.cell = params.grid_cell_m;
    Eigen::Vector2f lo(kInf, kInf), hi(-kInf, -kInf);
    for (const Eigen::Vector2f& p : scene.floor_polygon) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    g.origin = lo + Eigen::Vector2f::Constant(0.5f * g.cell);
    g.nx = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / g.cell)));
    g.ny = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / g.cell)));
    g.free.assign(g.Size(), 0);
    for (int i = 0; i < g.Size(); ++i) {
        g.free[i] = BlockedAt(scene, params, g.Center(i).cast<float>(), clearance) ? 0 : 1;
    }
    ComputeClearance(g);
    return g;
}

// The grid at `margin` with passages: the cells free only at the smaller margin `passage`
// (none when `passage` >= `margin`). Clearances are those of the `margin` grid (0 in passages).
Grid BuildWalkGrid(const Scene& scene, const TrajectoryParams& params, float margin,
                   float passage) {
    Grid g = BuildGrid(scene, params, margin);
    if (passage >= margin) return g;
    g.roomy = g.free;
    for (int i = 0; i < g.Size(); ++i) {
        if (!g.free[i])
            g.free[i] = BlockedAt(scene, params, g.Center(i).cast<float>(), passage) ? 0 : 1;
    }
    return g;
}

long RoomyCells(const Grid& g) {
    long n = 0;
    for (int i = 0; i < g.Size(); ++i) n += g.Roomy(i) ? 1 : 0;
    return n;
}

// ---------------------------------------------------------------------------------------------
// Shortest paths and waypoints
// ---------------------------------------------------------------------------------------------

struct ShortestPaths {
    std::vector<float> dist;
    std::vector<int> parent;
};

ShortestPaths Dijkstra(const Grid& g, int source) {
    ShortestPaths sp{std::vector<float>(g.Size(), kInf), std::vector<int>(g.Size(), -1)};
    using Item = std::pair<float, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    sp.dist[source] = 0.0f;
    queue.push({0.0f, source});
    while (!queue.empty()) {
        const auto [d, i] = queue.top();
        queue.pop();
        if (d > sp.dist[i]) continue;
        const int x = i % g.nx, y = i / g.nx;
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const int qx = x + dx, qy = y + dy;
                if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= g.nx || qy >= g.ny) continue;
                const int q = qy * g.nx + qx;
                if (!g.free[q]) continue;
                // Diagonal moves must not cut a blocked corner.
                if (dx != 0 && dy != 0 && (!g.free[y * g.nx + qx] || !g.free[qy * g.nx + x])) {
                    continue;
                }
                const float cost = g.Roomy(i) && g.Roomy(q) ? 1.0f : kPassageCost;
                const float nd = d + cost * g.cell * (dx != 0 && dy != 0 ? 1.41421356f : 1.0f);
                if (nd < sp.dist[q]) {
                    sp.dist[q] = nd;
                    sp.parent[q] = i;
                    queue.push({nd, q});
                }
            }
        }
    }
    return sp;
}

// Spreads waypoints over the start cell's reachable area: farthest-point sampling, favouring
// cells with room around them, among the cells at least kWaypointSpacingM from every waypoint
// so far. (Up to generator version 6 the roomiest-scoring cell of all was taken and the spread
// stopped when it lay nearer than the spacing, although cells farther away were left: in
// furnished rooms, whose far cells are narrow aisles, walks of about a metre in 30 s.)
// `first` (the start, then any fixed waypoints) begins the list.
std::vector<int> SpreadWaypoints(const Grid& g, const ShortestPaths& from_start,
                                 const std::vector<int>& first) {
    std::vector<int> chosen = first;
    std::vector<float> nearest(g.Size(), kInf);
    for (std::size_t f = 0; f + 1 < first.size(); ++f) {
        for (int i = 0; i < g.Size(); ++i) {
            nearest[i] =
                std::min(nearest[i], static_cast<float>((g.Center(i) - g.Center(first[f])).norm()));
        }
    }
    for (int k = static_cast<int>(first.size()); k < kMaxWaypoints; ++k) {
        const Eigen::Vector2d last = g.Center(chosen.back());
        int best = -1;
        double best_score = -1.0;
        for (int i = 0; i < g.Size(); ++i) {
            if (from_start.dist[i] == kInf || !g.Roomy(i)) continue;
            nearest[i] = std::min(nearest[i], static_cast<float>((g.Center(i) - last).norm()));
            if (nearest[i] < kWaypointSpacingM) continue;
            const double score = nearest[i] * std::min(1.0f, g.clearance_m[i] / 0.7f);
            if (score > best_score) {
                best_score = score;
                best = i;
            }
        }
        if (best < 0) break;
        chosen.push_back(best);
    }
    return chosen;
}

// The roomy cell with the largest clearance in the connected free area with the most roomy
// cells (ties: the lower index), or -1 when no cell is roomy.
int RoomiestCellOfLargestArea(const Grid& g) {
    std::vector<char> seen(static_cast<std::size_t>(g.Size()), 0);
    int best = -1;
    long best_cells = 0;
    for (int i = 0; i < g.Size(); ++i) {
        if (!g.Roomy(i) || seen[i]) continue;
        const ShortestPaths area = Dijkstra(g, i);
        long cells = 0;
        int roomy = i;
        for (int q = 0; q < g.Size(); ++q) {
            if (area.dist[q] == kInf || !g.Roomy(q)) continue;
            seen[q] = 1;
            ++cells;
            if (g.clearance_m[q] > g.clearance_m[roomy]) roomy = q;
        }
        if (cells > best_cells) {
            best_cells = cells;
            best = roomy;
        }
    }
    return best;
}

std::vector<int> CellPath(const ShortestPaths& from, int to) {
    std::vector<int> cells;
    for (int c = to; c >= 0; c = from.parent[c]) cells.push_back(c);
    std::reverse(cells.begin(), cells.end());
    return cells;
}

// Orders waypoints into an open path by cheapest insertion, in their spread order, leaving out
// each one whose insertion would take the walk past the budget (up to generator version 6 the
// first such one ended the walk's planning); returns the grid cells of the walk.
std::vector<int> OrderWalk(const Grid& g, const std::vector<int>& waypoints, double budget_m) {
    std::vector<ShortestPaths> sp;
    for (int w : waypoints) sp.push_back(Dijkstra(g, w));
    auto dist = [&](int a, int b) { return static_cast<double>(sp[a].dist[waypoints[b]]); };
    std::vector<int> order = {0};
    double length = 0.0;
    for (int k = 1; k < static_cast<int>(waypoints.size()); ++k) {
        double best_add = std::numeric_limits<double>::infinity();
        int best_pos = 0;
        for (int pos = 0; pos <= static_cast<int>(order.size()); ++pos) {
            double add = 0.0;
            if (pos == 0) {
                add = dist(k, order.front());
            } else if (pos == static_cast<int>(order.size())) {
                add = dist(order.back(), k);
            } else {
                add = dist(order[pos - 1], k) + dist(k, order[pos]) -
                      dist(order[pos - 1], order[pos]);
            }
            if (add < best_add) {
                best_add = add;
                best_pos = pos;
            }
        }
        if (order.size() >= 2 && length + best_add > budget_m) continue;
        order.insert(order.begin() + best_pos, k);
        length += best_add;
    }
    std::vector<int> cells = {waypoints[order.front()]};
    for (std::size_t i = 1; i < order.size(); ++i) {
        const std::vector<int> leg = CellPath(sp[order[i - 1]], waypoints[order[i]]);
        cells.insert(cells.end(), leg.begin() + 1, leg.end());
    }
    return cells;
}

// Control points every `step_m` along the cell path, cut at `max_length_m`; in passages and
// next to them every cell, so that the spline does not cut their corners.
std::vector<Eigen::Vector2d> ControlPoints(const Grid& g, const std::vector<int>& cells,
                                           double max_length_m, double step_m) {
    std::vector<Eigen::Vector2d> points = {g.Center(cells.front())};
    double along = 0.0, since_last = 0.0;
    for (std::size_t i = 1; i < cells.size() && along < max_length_m; ++i) {
        const double d = (g.Center(cells[i]) - g.Center(cells[i - 1])).norm();
        along += d;
        since_last += d;
        const bool passage = !g.Roomy(cells[i]) || !g.Roomy(cells[i - 1]) ||
                             (i + 1 < cells.size() && !g.Roomy(cells[i + 1]));
        if (passage || since_last >= step_m || i + 1 == cells.size() || along >= max_length_m) {
            points.push_back(g.Center(cells[i]));
            since_last = 0.0;
        }
    }
    return points;
}

}  // namespace

std::vector<Eigen::Vector2d> FocusPlaces(const Scene& scene,
                                         const std::vector<SurfaceSample>& targets,
                                         float clearance_m, double eye_height_m, int count) {
    if (targets.empty() || count <= 0) return {};
    // At most 48 targets, evenly over the list, and only the boxes near them.
    std::vector<SurfaceSample> t;
    const std::size_t step = (targets.size() + 47) / 48;
    for (std::size_t i = 0; i < targets.size(); i += step) t.push_back(targets[i]);
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    for (const SurfaceSample& s : t) centre += s.position;
    centre /= static_cast<float>(t.size());
    constexpr float kNear = 0.5f, kFar = 3.5f, kStep = 0.2f;
    const Eigen::AlignedBox3f region(centre - Eigen::Vector3f(kFar + 0.5f, kFar + 0.5f, 10.0f),
                                     centre + Eigen::Vector3f(kFar + 0.5f, kFar + 0.5f, 10.0f));
    std::vector<Eigen::AlignedBox3f> near;
    for (const Eigen::AlignedBox3f& b : ClosedPrimitiveBoxes(scene)) {
        if (b.intersects(region)) near.push_back(b);
    }
    struct Place {
        Eigen::Vector2d at;
        int seen;
        double off;
    };
    std::vector<Place> places;
    const int reach = static_cast<int>(std::ceil(kFar / kStep));
    for (int iy = -reach; iy <= reach; ++iy) {
        for (int ix = -reach; ix <= reach; ++ix) {
            const Eigen::Vector2d at(centre.x() + kStep * ix, centre.y() + kStep * iy);
            const double across = (at - centre.head<2>().cast<double>()).norm();
            if (across > kFar) continue;
            const double off = std::abs(across - 1.2);
            if (!IsFreePosition(scene, Eigen::Vector3d(at.x(), at.y(), 0.5), clearance_m)) continue;
            const Eigen::Vector3f eye(static_cast<float>(at.x()), static_cast<float>(at.y()),
                                      static_cast<float>(eye_height_m));
            int seen = 0;
            for (const SurfaceSample& s : t) {
                const Eigen::Vector3f d = eye - s.position;
                const float dist = d.norm();
                if (dist < kNear || dist > kFar || s.normal.dot(d) < 0.25f * dist) continue;
                if (!SightStaysInRoom(scene, at, s.position.head<2>().cast<double>())) continue;
                if (SightBlocked(eye, s.position, near)) continue;
                ++seen;
            }
            if (seen > 0) places.push_back({at, seen, off});
        }
    }
    std::stable_sort(places.begin(), places.end(), [](const Place& a, const Place& b) {
        return a.seen > b.seen || (a.seen == b.seen && a.off < b.off);
    });
    std::vector<Eigen::Vector2d> out;
    for (std::size_t i = 0; i < places.size() && static_cast<int>(i) < count; ++i) {
        out.push_back(places[i].at);
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Public
// ---------------------------------------------------------------------------------------------

WalkPath::WalkPath(std::vector<Eigen::Vector2d> samples) : samples_(std::move(samples)) {
    SGF_ASSERT(!samples_.empty());
    cumulative_.resize(samples_.size(), 0.0);
    for (std::size_t i = 1; i < samples_.size(); ++i) {
        cumulative_[i] = cumulative_[i - 1] + (samples_[i] - samples_[i - 1]).norm();
    }
}

Eigen::Vector2d WalkPath::At(double s_m) const {
    SGF_ASSERT(!samples_.empty());
    if (s_m <= 0.0 || samples_.size() == 1) return samples_.front();
    if (s_m >= Length()) return samples_.back();
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s_m);
    const std::size_t i = static_cast<std::size_t>(it - cumulative_.begin());
    const double seg = cumulative_[i] - cumulative_[i - 1];
    const double t = seg > 0.0 ? (s_m - cumulative_[i - 1]) / seg : 0.0;
    return samples_[i - 1] + t * (samples_[i] - samples_[i - 1]);
}

std::vector<Eigen::Vector2d> CatmullRom(const std::vector<Eigen::Vector2d>& points,
                                        int per_segment) {
    if (points.size() < 2) return points;
    std::vector<Eigen::Vector2d> out = {points.front()};
    const int n = static_cast<int>(points.size());
    for (int i = 0; i + 1 < n; ++i) {
        const Eigen::Vector2d p0 = points[std::max(i - 1, 0)], p1 = points[i], p2 = points[i + 1],
                              p3 = points[std::min(i + 2, n - 1)];
        // Centripetal knots (alpha = 0.5) avoid cusps and overshoot at sharp turns.
        auto knot = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
            return std::max(std::sqrt((b - a).norm()), 1e-4);
        };
        const double t0 = 0.0, t1 = t0 + knot(p0, p1), t2 = t1 + knot(p1, p2),
                     t3 = t2 + knot(p2, p3);
        for (int k = 1; k <= per_segment; ++k) {
            const double t = t1 + (t2 - t1) * k / per_segment;
            const Eigen::Vector2d a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0);
            const Eigen::Vector2d a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
            const Eigen::Vector2d a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
            const Eigen::Vector2d b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
            const Eigen::Vector2d b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
            out.push_back(((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1));
        }
    }
    return out;
}

WalkPath PlanWalk(const Scene& scene, const TrajectoryParams& params, double max_length_m, Rng& rng,
                  const WalkFocus* focus) {
    SGF_ASSERT(scene.floor_polygon.size() >= 3);
    // Plan with a margin so the spline's corner cutting and the shake keep the clearance. A
    // passage narrower than that margin, whose cells are still the clearance plus three
    // standard deviations of the shake from everything, may be walked through (at a cost, and
    // without cutting its corners) to reach the free space behind it.
    const float c = params.clearance_m;
    const float passage = c + 3.0f * params.shake_translation_m;  // the shake stays clear
    // Margins from the largest down, for crowded rooms; each grid built once, when first asked.
    const std::array<float, 4> margins = {c + 0.1f, c, 0.5f * c, 0.05f};
    std::array<std::optional<Grid>, 4> grids;
    auto walk_grid = [&](std::size_t k) -> const Grid& {
        if (!grids[k]) {
            grids[k] = BuildWalkGrid(scene, params, margins[k], std::min(margins[k], passage));
        }
        return *grids[k];
    };
    Grid grid;
    for (std::size_t k = 0; k < margins.size(); ++k) {
        grid = walk_grid(k);
        if (RoomyCells(grid) > 0) break;
    }
    std::vector<int> candidates;
    float best_clearance = 0.0f;
    for (int i = 0; i < grid.Size(); ++i) {
        if (grid.Roomy(i)) best_clearance = std::max(best_clearance, grid.clearance_m[i]);
    }
    for (int i = 0; i < grid.Size(); ++i) {
        if (grid.Roomy(i) && grid.clearance_m[i] >= 0.5f * best_clearance) candidates.push_back(i);
    }
    if (candidates.empty()) {
        // Nothing free at all: stand at the polygon's vertex mean.
        Eigen::Vector2d mean = Eigen::Vector2d::Zero();
        for (const Eigen::Vector2f& p : scene.floor_polygon) mean += p.cast<double>();
        return WalkPath({mean / static_cast<double>(scene.floor_polygon.size())});
    }
    const int start = candidates[static_cast<std::size_t>(
        rng.UniformInt(0, static_cast<int>(candidates.size()) - 1))];
    const ShortestPaths from_start = Dijkstra(grid, start);
    std::vector<int> first = {start};
    if (focus != nullptr) {
        for (const Eigen::Vector2d& place : focus->places) {
            if (static_cast<int>(first.size()) >= kMaxWaypoints) break;
            int nearest = -1;
            double nearest_d = 0.3;
            for (int i = 0; i < grid.Size(); ++i) {
                // Passages too: what a focused walk must see may be seen only from one.
                if (from_start.dist[i] == kInf || !grid.free[i]) continue;
                const double d = (grid.Center(i) - place).norm();
                if (d <= nearest_d) {
                    nearest_d = d;
                    nearest = i;
                }
            }
            if (nearest >= 0 && std::find(first.begin(), first.end(), nearest) == first.end()) {
                first.push_back(nearest);
            }
        }
    }
    std::vector<int> waypoints = SpreadWaypoints(grid, from_start, first);
    if (waypoints.size() < 2) {
        // The start's pocket of free space has no cell kWaypointSpacingM away: the camera would
        // only turn on the spot for the whole scan (generator version 5 and before). Start instead
        // at the roomiest cell of the largest connected free area, on the first grid (largest
        // clearance first) where that area has somewhere to walk to.
        for (std::size_t k = 0; k < margins.size(); ++k) {
            const Grid& g = walk_grid(k);
            const int roomy = RoomiestCellOfLargestArea(g);
            if (roomy < 0) continue;
            std::vector<int> spread = SpreadWaypoints(g, Dijkstra(g, roomy), {roomy});
            if (spread.size() < 2) continue;
            grid = g;
            waypoints = std::move(spread);
            break;
        }
    }
    const std::vector<int> cells = OrderWalk(grid, waypoints, max_length_m);
    const std::vector<Eigen::Vector2d> control = ControlPoints(grid, cells, max_length_m, 0.4);
    return WalkPath(CatmullRom(control, 20));
}

}  // namespace sgf::synth
