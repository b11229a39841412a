#include "engine/synth/room.h"

#include <algorithm>
#include <cmath>

#include "engine/synth/random.h"

namespace sgf::synth {

using Eigen::Vector2f;
using Eigen::Vector3f;

namespace {

float Cross(const Vector2f& a, const Vector2f& b) { return a.x() * b.y() - a.y() * b.x(); }

float Centimetres(float v) { return std::round(v * 100.0f) / 100.0f; }

/// Side-length range per room type (metres), clamped into the params' range.
void SideRange(const SceneParams& params, RoomType type, float* lo, float* hi) {
    static constexpr float kRanges[kNumRoomTypes][2] = {
        {3.0f, 6.0f}, {3.5f, 9.0f}, {3.0f, 8.0f}, {3.0f, 6.5f}, {3.0f, 4.5f}};
    const auto t = static_cast<std::size_t>(type);
    *lo = std::max(params.min_side_m, kRanges[t][0]);
    *hi = std::min(params.max_side_m, kRanges[t][1]);
    if (*lo > *hi) {
        *lo = params.min_side_m;
        *hi = params.max_side_m;
    }
}

std::vector<Vector2f> Outline(float w, float d, bool l_shape, float cut_w, float cut_d, bool mx,
                              bool my) {
    std::vector<Vector2f> p;
    if (l_shape) {
        p = {{0, 0}, {w, 0}, {w, d - cut_d}, {w - cut_w, d - cut_d}, {w - cut_w, d}, {0, d}};
    } else {
        p = {{0, 0}, {w, 0}, {w, d}, {0, d}};
    }
    for (Vector2f& v : p) {
        if (mx) v.x() = w - v.x();
        if (my) v.y() = d - v.y();
    }
    if (mx != my) std::reverse(p.begin(), p.end());  // one mirror flips the orientation
    return p;
}

}  // namespace

RoomShell MakeRoomShell(const SceneParams& params, RoomType type, Rng& rng) {
    RoomShell shell;
    shell.type = type;
    float lo = 0, hi = 0;
    SideRange(params, type, &lo, &hi);
    const float w = Centimetres(rng.UniformF(lo, hi));
    const float d = Centimetres(rng.UniformF(lo, hi));
    shell.height_m = Centimetres(rng.UniformF(params.min_height_m, params.max_height_m));
    const bool l_draw = rng.Bernoulli(params.l_shape_probability);
    const float fw = rng.UniformF(0.3f, 0.5f);
    const float fd = rng.UniformF(0.3f, 0.5f);
    const bool mx = rng.Bernoulli(0.5);
    const bool my = rng.Bernoulli(0.5);
    // Both wings of an L stay at least 2.2 m wide; small rooms and bathrooms stay rectangular.
    const float cut_w = std::min(Centimetres(fw * w), w - 2.2f);
    const float cut_d = std::min(Centimetres(fd * d), d - 2.2f);
    shell.l_shaped = l_draw && type != RoomType::kBathroom && cut_w >= 1.0f && cut_d >= 1.0f;
    shell.polygon = Outline(w, d, shell.l_shaped, cut_w, cut_d, mx, my);
    const std::size_t n = shell.polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
        WallInfo wall;
        wall.start_m = shell.polygon[i];
        wall.end_m = shell.polygon[(i + 1) % n];
        const Vector2f delta = wall.end_m - wall.start_m;
        wall.length_m = delta.norm();
        wall.dir = delta / wall.length_m;
        wall.inward = Vector2f(-wall.dir.y(), wall.dir.x());
        shell.walls.push_back(wall);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const WallInfo& next = shell.walls[(i + 1) % n];
        const bool convex = Cross(shell.walls[i].dir, next.dir) > 0.0f;
        shell.walls[i].convex_end = convex;
        shell.walls[(i + 1) % n].convex_start = convex;
    }
    return shell;
}

// ---------------------------------------------------------------------------------------------
// Openings

namespace {

bool TryOpening(RoomShell* shell, Opening op, float width, Rng& rng) {
    // Walls are drawn in proportion to their length.
    float total = 0.0f;
    for (const WallInfo& w : shell->walls) total += w.length_m;
    const float pick = rng.UniformF(0.0f, total);
    const float place = rng.UniformF(0.0f, 1.0f);
    float acc = 0.0f;
    op.wall = 0;
    for (std::size_t i = 0; i < shell->walls.size(); ++i) {
        acc += shell->walls[i].length_m;
        op.wall = static_cast<int>(i);
        if (pick < acc) break;
    }
    const float clearance = op.door ? 0.35f : 0.3f;
    const float room = shell->walls[static_cast<std::size_t>(op.wall)].length_m - 2.0f * clearance;
    if (room < width) return false;
    op.s0_m = Centimetres(clearance + place * (room - width));
    op.s1_m = op.s0_m + width;
    for (const Opening& o : shell->openings) {
        if (o.wall == op.wall && op.s0_m < o.s1_m + 0.4f && o.s0_m < op.s1_m + 0.4f) return false;
    }
    shell->openings.push_back(op);
    return true;
}

}  // namespace

void ChooseOpenings(RoomShell* shell, Rng& rng) {
    const RoomType type = shell->type;
    const float h = shell->height_m;
    const bool bath = type == RoomType::kBathroom;
    const bool second_door =
        (type == RoomType::kLivingRoom || type == RoomType::kOffice) && rng.Bernoulli(0.25);
    const int doors = second_door ? 2 : 1;
    const int windows = bath                         ? rng.UniformInt(0, 1)
                        : type == RoomType::kKitchen ? rng.UniformInt(1, 2)
                                                     : rng.UniformInt(1, 3);
    for (int i = 0; i < doors; ++i) {
        const float width = bath ? rng.UniformF(0.7f, 0.85f) : rng.UniformF(0.8f, 0.95f);
        const float top = std::min(h - 0.15f, rng.UniformF(2.0f, 2.15f));
        for (int attempt = 0; attempt < 40; ++attempt) {
            if (TryOpening(shell, Opening{0, 0, 0, 0.0f, Centimetres(top), true}, width, rng))
                break;
        }
    }
    for (int i = 0; i < windows; ++i) {
        const float width = bath ? rng.UniformF(0.5f, 0.8f) : rng.UniformF(0.8f, 1.8f);
        const float sill = bath                         ? rng.UniformF(1.2f, 1.45f)
                           : type == RoomType::kKitchen ? rng.UniformF(1.0f, 1.15f)
                                                        : rng.UniformF(0.6f, 1.0f);
        const float top = std::min(h - 0.25f, rng.UniformF(1.9f, 2.3f));
        if (top - sill < 0.45f) continue;
        for (int attempt = 0; attempt < 20; ++attempt) {
            const Opening op{0, 0, 0, Centimetres(sill), Centimetres(top), false};
            if (TryOpening(shell, op, Centimetres(width), rng)) break;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Walls and floor

Placement WallPlacement(const WallInfo& wall) {
    Placement p;
    p.quarter_turns = QuarterTurnsOf(wall.dir);
    p.offset_m = Vector3f(wall.start_m.x(), wall.start_m.y(), 0.0f);
    return p;
}

Draft BuildWall(const RoomShell& shell, int index, const Material& paint, float cell_m) {
    Draft d;
    d.class_id = cls::kWall;
    const WallInfo& wall = shell.walls[static_cast<std::size_t>(index)];
    const float t = shell.thickness_m, h = shell.height_m;
    // A convex end is closed by extending this slab over the corner square.
    const float end = wall.length_m + (wall.convex_end ? t : 0.0f);
    std::vector<Opening> ops;
    for (const Opening& o : shell.openings) {
        if (o.wall == index) ops.push_back(o);
    }
    std::sort(ops.begin(), ops.end(),
              [](const Opening& a, const Opening& b) { return a.s0_m < b.s0_m; });
    MeshBuilder b(cell_m);
    const unsigned coarse = kFaceYNeg | kFaceZNeg;
    float cursor = 0.0f;
    for (const Opening& o : ops) {
        b.Box(BoxOf(cursor, -t, 0.0f, o.s0_m, 0.0f, h), paint, coarse);
        if (o.z0_m > 0.0f) b.Box(BoxOf(o.s0_m, -t, 0.0f, o.s1_m, 0.0f, o.z0_m), paint, coarse);
        b.Box(BoxOf(o.s0_m, -t, o.z1_m, o.s1_m, 0.0f, h), paint, coarse);
        cursor = o.s1_m;
    }
    b.Box(BoxOf(cursor, -t, 0.0f, end, 0.0f, h), paint, coarse);
    d.Add("wall", b);
    return d;
}

Draft BuildFloor(const RoomShell& shell, const Material& material, float cell_m) {
    Draft d;
    d.class_id = cls::kFloor;
    // Grid cells between the outline's distinct coordinates; cells inside make the floor, and
    // neighbours share edges exactly (no T-junctions).
    std::vector<float> xs, ys;
    for (const Vector2f& p : shell.polygon) {
        xs.push_back(p.x());
        ys.push_back(p.y());
    }
    std::sort(xs.begin(), xs.end());
    std::sort(ys.begin(), ys.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
    MeshBuilder b(cell_m);
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
        for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
            const Vector2f centre(0.5f * (xs[i] + xs[i + 1]), 0.5f * (ys[j] + ys[j + 1]));
            if (!OutlineContains(shell.polygon, centre)) continue;
            b.Quad(Vector3f(xs[i], ys[j], 0.0f), Vector3f(xs[i + 1] - xs[i], 0, 0),
                   Vector3f(0, ys[j + 1] - ys[j], 0), Vector3f::UnitZ(), material);
        }
    }
    d.Add("floor", b);
    return d;
}

// ---------------------------------------------------------------------------------------------
// Doors and windows

namespace {

/// Boards covering the reveal of an opening (the faces inside the wall thickness).
void Lining(MeshBuilder& b, const Opening& o, float t, const Material& m) {
    b.Box(BoxOf(o.s0_m, -t, o.z0_m, o.s0_m + 0.012f, 0.0f, o.z1_m), m);
    b.Box(BoxOf(o.s1_m - 0.012f, -t, o.z0_m, o.s1_m, 0.0f, o.z1_m), m);
    b.Box(BoxOf(o.s0_m + 0.012f, -t, o.z1_m - 0.012f, o.s1_m - 0.012f, 0.0f, o.z1_m), m);
    if (o.z0_m > 0.0f) {
        b.Box(BoxOf(o.s0_m + 0.012f, -t, o.z0_m, o.s1_m - 0.012f, 0.0f, o.z0_m + 0.012f), m);
    }
}

}  // namespace

Draft BuildDoor(const RoomShell& shell, const Opening& o, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kDoor;
    const float t = shell.thickness_m;
    const bool wood = rng.Bernoulli(0.55);
    const Material panel_m = wood ? WoodMaterial(rng) : WhiteMaterial(rng);
    const bool white_frame = rng.Bernoulli(0.6);
    const Material frame_m = white_frame ? WhiteMaterial(rng) : panel_m;
    const Material handle_m = MetalMaterial(rng);
    const float cw = rng.UniformF(0.05f, 0.08f);
    const float cd = rng.UniformF(0.015f, 0.025f);
    const float zh = rng.UniformF(0.95f, 1.05f);
    const bool raised = rng.Bernoulli(0.5);
    const bool hinge_left = rng.Bernoulli(0.5);
    MeshBuilder frame(cell_m), panel(cell_m), handle(cell_m);
    const float top = o.z1_m;
    frame.Box(BoxOf(o.s0_m - cw, 0.0f, 0.0f, o.s0_m, cd, top + cw), frame_m);
    frame.Box(BoxOf(o.s1_m, 0.0f, 0.0f, o.s1_m + cw, cd, top + cw), frame_m);
    frame.Box(BoxOf(o.s0_m, 0.0f, top, o.s1_m, cd, top + cw), frame_m);
    Lining(frame, o, t, frame_m);
    const float yf = -0.5f * t + 0.02f;
    panel.Box(BoxOf(o.s0_m + 0.014f, yf - 0.04f, 0.008f, o.s1_m - 0.014f, yf, top - 0.014f),
              panel_m);
    if (raised) {
        const float x0 = o.s0_m + 0.12f, x1 = o.s1_m - 0.12f;
        panel.Box(BoxOf(x0, yf, 0.15f, x1, yf + 0.008f, zh - 0.12f), panel_m);
        panel.Box(BoxOf(x0, yf, zh + 0.12f, x1, yf + 0.008f, top - 0.15f), panel_m);
    }
    const float sh = hinge_left ? o.s1_m - 0.07f : o.s0_m + 0.07f;
    const float lever = hinge_left ? -0.12f : 0.12f;
    handle.Cylinder(Vector3f(sh, yf, zh), Vector3f(sh, yf + 0.05f, zh), 0.025f, handle_m);
    handle.Box(BoxOf(std::min(sh, sh + lever), yf + 0.04f, zh - 0.01f, std::max(sh, sh + lever),
                     yf + 0.06f, zh + 0.01f),
               handle_m);
    d.Add("frame", frame);
    d.Add("panel", panel);
    d.Add("handle", handle);
    return d;
}

Draft BuildWindow(const RoomShell& shell, const Opening& o, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kWindow;
    const float t = shell.thickness_m;
    const double colour = rng.Uniform();
    const Material frame_m = colour < 0.6   ? WhiteMaterial(rng)
                             : colour < 0.8 ? WoodMaterial(rng)
                                            : DarkMaterial(rng);
    const Material lining_m = WhiteMaterial(rng);
    const Material glass_m = GlassMaterial(rng);
    const float fw = rng.UniformF(0.04f, 0.07f);
    const int verticals = (o.s1_m - o.s0_m) > 1.2f ? rng.UniformInt(1, 2) : rng.UniformInt(0, 1);
    const bool horizontal = rng.Bernoulli(0.3);
    MeshBuilder lining(cell_m), frame(cell_m), glass(cell_m), sill(cell_m);
    Lining(lining, o, t, lining_m);
    const float y0 = -0.5f * t - 0.03f, y1 = -0.5f * t + 0.03f;
    const float x0 = o.s0_m + 0.012f, x1 = o.s1_m - 0.012f;
    const float z0 = o.z0_m + 0.012f, z1 = o.z1_m - 0.012f;
    frame.Box(BoxOf(x0, y0, z0, x0 + fw, y1, z1), frame_m);
    frame.Box(BoxOf(x1 - fw, y0, z0, x1, y1, z1), frame_m);
    frame.Box(BoxOf(x0 + fw, y0, z0, x1 - fw, y1, z0 + fw), frame_m);
    frame.Box(BoxOf(x0 + fw, y0, z1 - fw, x1 - fw, y1, z1), frame_m);
    const float gx0 = x0 + fw, gx1 = x1 - fw, gz0 = z0 + fw, gz1 = z1 - fw;
    for (int i = 1; i <= verticals; ++i) {
        const float x =
            gx0 + (gx1 - gx0) * static_cast<float>(i) / static_cast<float>(verticals + 1);
        frame.Box(BoxOf(x - 0.015f, y0 + 0.01f, gz0, x + 0.015f, y1 - 0.01f, gz1), frame_m);
    }
    if (horizontal) {
        const float z = gz0 + 0.62f * (gz1 - gz0);
        frame.Box(BoxOf(gx0, y0 + 0.01f, z - 0.015f, gx1, y1 - 0.01f, z + 0.015f), frame_m);
    }
    glass.Box(BoxOf(gx0, -0.5f * t - 0.004f, gz0, gx1, -0.5f * t + 0.004f, gz1), glass_m);
    sill.Box(BoxOf(o.s0_m - 0.04f, -0.5f * t, o.z0_m - 0.03f, o.s1_m + 0.04f, 0.05f, o.z0_m),
             lining_m);
    d.Add("lining", lining);
    d.Add("frame", frame);
    d.Add("glass", glass);
    d.Add("sill", sill);
    return d;
}

// ---------------------------------------------------------------------------------------------
// Polygon queries

bool OutlineContains(const std::vector<Vector2f>& polygon, const Vector2f& p) {
    bool inside = false;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const Vector2f& a = polygon[i];
        const Vector2f& b = polygon[j];
        if ((a.y() > p.y()) != (b.y() > p.y()) &&
            p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
            inside = !inside;
        }
    }
    return inside;
}

float OutlineDistance(const std::vector<Vector2f>& polygon, const Vector2f& p) {
    float best = 1e30f;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vector2f a = polygon[i], b = polygon[(i + 1) % n];
        const Vector2f ab = b - a;
        const float f = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
        best = std::min(best, (a + f * ab - p).norm());
    }
    return best;
}

}  // namespace sgf::synth
