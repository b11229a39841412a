// Toilets, sinks, bathtubs, shower curtains, curtains, pictures and mirrors.
#include <algorithm>
#include <cmath>

#include "engine/synth/furniture.h"
#include "engine/synth/furniture_parts.h"
#include "engine/synth/random.h"

namespace sgf::synth {

using Eigen::Vector2f;
using Eigen::Vector3f;

Draft BuildToilet(Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kToilet;
    const float rx = rng.UniformF(0.17f, 0.2f);
    const float ry = rng.UniformF(0.21f, 0.25f);
    const float bowl_h = rng.UniformF(0.37f, 0.42f);
    const float tw = rng.UniformF(0.36f, 0.46f);
    const float td = rng.UniformF(0.15f, 0.2f);
    const float th = rng.UniformF(0.33f, 0.42f);
    const bool lid_closed = rng.Bernoulli(0.5);
    const Material white = WhiteMaterial(rng);
    const bool coloured_seat = rng.Bernoulli(0.2);
    const Material seat_m = coloured_seat ? BodyMaterial(rng, 0.6) : white;
    const Material water = GlassMaterial(rng);
    const float hl = 0.5f * (td + 2.0f * ry - 0.025f);
    const float yc = -hl + td + ry - 0.03f;
    MeshBuilder bowl(cell_m), seat(cell_m), tank(cell_m);
    bowl.Frustum(Vector3f(0, yc, 0), Vector3f(0, yc, bowl_h - 0.14f),
                 Vector2f(0.62f * rx, 0.6f * ry), Vector2f(0.85f * rx, 0.85f * ry), white, false,
                 false);
    bowl.Basin(Vector3f(0, yc, bowl_h), Vector2f(rx, ry), 0.12f, 0.03f, white, water);
    const Vector2f r_in(rx - 0.055f, ry - 0.075f), r_out(rx + 0.005f, ry + 0.005f);
    const float zs = bowl_h + 0.025f;
    seat.Frustum(Vector3f(0, yc, bowl_h), Vector3f(0, yc, zs), r_out, r_out, seat_m, false, false);
    if (lid_closed) {
        seat.Frustum(Vector3f(0, yc, zs), Vector3f(0, yc, zs + 0.02f), r_out, r_out, seat_m, false,
                     true);
    } else {
        seat.Ring(Vector3f(0, yc, zs), r_in, r_out, seat_m);
        const float y0 = -hl + td;
        seat.Box(BoxOf(-rx, y0, zs, rx, y0 + 0.025f, zs + 2.0f * ry), seat_m);
    }
    const float tz0 = bowl_h + 0.05f;
    tank.Box(BoxOf(-0.1f, -hl + td, bowl_h - 0.12f, 0.1f, yc - ry + 0.06f, tz0), white);
    tank.Box(BoxOf(-0.5f * tw, -hl, tz0, 0.5f * tw, -hl + td, tz0 + th), white);
    tank.Box(BoxOf(-0.5f * tw - 0.01f, -hl - 0.005f, tz0 + th, 0.5f * tw + 0.01f, -hl + td + 0.01f,
                   tz0 + th + 0.025f),
             white);
    tank.Cylinder(Vector3f(0, -hl + 0.5f * td, tz0 + th + 0.025f),
                  Vector3f(0, -hl + 0.5f * td, tz0 + th + 0.035f), 0.025f, white);
    d.Add("bowl", bowl);
    d.Add("seat", seat);
    d.Add("tank", tank);
    return d;
}

Vector2f SinkHoleSize(bool kitchen, const Vector2f& max_m, Rng& rng) {
    if (kitchen) {
        const float w = rng.UniformF(0.45f, 0.8f);
        const float dp = rng.UniformF(0.36f, 0.45f);
        return Vector2f(std::min(w, max_m.x()), std::min(dp, max_m.y()));
    }
    const bool round = rng.Bernoulli(0.5);
    const float w = rng.UniformF(0.4f, 0.6f);
    const float r = rng.UniformF(0.15f, 0.22f);
    if (round) {  // a square hole means a round basin whose rim covers the hole's corners
        const float rr = std::max(0.08f, std::min({r, max_m.x() / 2.9f, max_m.y() / 2.9f}));
        return Vector2f(2.0f * rr, 2.0f * rr);
    }
    const float dp = std::min(0.36f, std::max(0.2f, max_m.y()));
    return Vector2f(std::max(dp + 0.06f, std::min(w, max_m.x())), dp);
}

namespace {

void Tap(MeshBuilder& b, float y_back, const Material& m, Rng& rng) {
    const float h = rng.UniformF(0.2f, 0.33f);
    const float reach = rng.UniformF(0.12f, 0.2f);
    b.Cylinder(Vector3f(0, y_back, 0), Vector3f(0, y_back, h), 0.016f, m);
    b.Cylinder(Vector3f(0, y_back - 0.01f, h - 0.02f), Vector3f(0, y_back + reach, h - 0.02f),
               0.011f, m);
    b.Cylinder(Vector3f(0, y_back + reach, h - 0.02f), Vector3f(0, y_back + reach, h - 0.06f),
               0.011f, m);
    b.Box(BoxOf(0.016f, y_back - 0.01f, 0.5f * h, 0.07f, y_back + 0.01f, 0.5f * h + 0.02f), m);
}

}  // namespace

Draft BuildSink(const Vector2f& hole_m, bool kitchen, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kSink;
    const float hx = 0.5f * hole_m.x(), hy = 0.5f * hole_m.y();
    const float depth = kitchen ? rng.UniformF(0.16f, 0.22f) : rng.UniformF(0.12f, 0.16f);
    const Material basin_m = kitchen ? MetalMaterial(rng) : WhiteMaterial(rng);
    const Material tap_m = MetalMaterial(rng);
    MeshBuilder basin(cell_m), rim(cell_m), tap(cell_m);
    const bool round = !kitchen && std::fabs(hole_m.x() - hole_m.y()) < 1e-5f;
    float y_back = -hy - 0.05f;
    if (round) {
        basin.Basin(Vector3f::Zero(), Vector2f(hx, hy), depth, 0.015f, basin_m, basin_m);
        const float rim_r = 1.45f * hx;
        rim.Ring(Vector3f(0, 0, 0.004f), Vector2f(hx - 0.015f, hy - 0.015f), Vector2f(rim_r, rim_r),
                 basin_m);
        rim.Frustum(Vector3f::Zero(), Vector3f(0, 0, 0.004f), Vector2f(rim_r, rim_r),
                    Vector2f(rim_r, rim_r), basin_m, false, false);
        y_back = -rim_r - 0.03f;
    } else {
        const float wt = kitchen ? 0.012f : 0.02f;
        basin.Box(BoxOf(-hx, -hy, -depth - wt, hx, hy, -depth), basin_m);
        basin.Box(BoxOf(-hx, -hy, -depth, -hx + wt, hy, 0.0f), basin_m);
        basin.Box(BoxOf(hx - wt, -hy, -depth, hx, hy, 0.0f), basin_m);
        basin.Box(BoxOf(-hx + wt, -hy, -depth, hx - wt, -hy + wt, 0.0f), basin_m);
        basin.Box(BoxOf(-hx + wt, hy - wt, -depth, hx - wt, hy, 0.0f), basin_m);
        if (kitchen && hole_m.x() > 0.7f && rng.Bernoulli(0.5)) {  // double basin
            basin.Box(BoxOf(-0.5f * wt, -hy + wt, -depth, 0.5f * wt, hy - wt, -0.02f), basin_m);
        }
        const float f = 0.025f;
        SlabWithHole(rim, BoxOf(-hx - f, -hy - f, 0.0f, hx + f, hy + f, 0.006f),
                     Eigen::AlignedBox2f(Vector2f(-hx, -hy), Vector2f(hx, hy)), basin_m);
        y_back = -hy - f - 0.025f;
    }
    Tap(tap, y_back, tap_m, rng);
    d.Add("basin", basin);
    d.Add("rim", rim);
    d.Add("tap", tap);
    return d;
}

Draft BuildBathtub(float length_m, float width_m, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kBathtub;
    const float h = rng.UniformF(0.5f, 0.6f);
    const float t = rng.UniformF(0.07f, 0.1f);
    const float bottom = rng.UniformF(0.1f, 0.14f);
    const float end_t = rng.UniformF(0.1f, 0.16f);
    const Material enamel = WhiteMaterial(rng);
    const bool panel_wood = rng.Bernoulli(0.2);
    const Material panel = panel_wood ? WoodMaterial(rng) : enamel;
    const Material tap_m = MetalMaterial(rng);
    const float hx = 0.5f * length_m, hy = 0.5f * width_m;
    MeshBuilder shell(cell_m), skirt(cell_m), tap(cell_m);
    shell.Box(BoxOf(-hx, -hy, 0.0f, hx, hy - t, bottom), enamel);
    shell.Box(BoxOf(-hx, -hy, bottom, hx, -hy + t, h), enamel);
    shell.Box(BoxOf(-hx, -hy + t, bottom, -hx + end_t, hy - t, h), enamel);
    shell.Box(BoxOf(hx - t, -hy + t, bottom, hx, hy - t, h), enamel);
    skirt.Box(BoxOf(-hx, hy - t, 0.0f, hx, hy, h), panel);
    const float xt = -hx + 0.5f * end_t;
    tap.Cylinder(Vector3f(xt, 0, h), Vector3f(xt, 0, h + 0.08f), 0.015f, tap_m);
    tap.Cylinder(Vector3f(xt, 0, h + 0.07f), Vector3f(xt + 0.12f, 0, h + 0.07f), 0.012f, tap_m);
    d.Add("shell", shell);
    d.Add("front", skirt);
    d.Add("tap", tap);
    return d;
}

Draft BuildShowerCurtain(float width_m, float z0_m, float z1_m, float rod_m, Rng& rng,
                         float cell_m) {
    Draft d;
    d.class_id = cls::kShowerCurtain;
    const bool plain = rng.Bernoulli(0.5);
    const Material fabric = plain ? WhiteMaterial(rng) : FabricMaterial(rng);
    const Material rod_m_ = MetalMaterial(rng);
    const float fold = rng.UniformF(0.08f, 0.12f);
    const float hx = 0.5f * width_m;
    MeshBuilder panel(cell_m), rod(cell_m);
    panel.ZigZag(-hx, hx, z0_m, z1_m, -0.025f, 0.05f, fold, fabric, true);
    if (rod_m > 0.0f) {
        rod.Cylinder(Vector3f(-hx, 0, z1_m + 0.03f), Vector3f(-hx + rod_m, 0, z1_m + 0.03f), 0.012f,
                     rod_m_);
    }
    d.Add("panel", panel);
    d.Add("rod", rod);
    return d;
}

Draft BuildCurtain(float width_m, float z0_m, float z1_m, const Material& fabric, Rng& rng,
                   float cell_m) {
    Draft d;
    d.class_id = cls::kCurtain;
    const float depth = rng.UniformF(0.04f, 0.08f);
    const float fold = rng.UniformF(0.07f, 0.12f);
    const Material rod_m = rng.Bernoulli(0.5) ? MetalMaterial(rng) : WoodMaterial(rng);
    const float hx = 0.5f * width_m;
    MeshBuilder panel(cell_m), rod(cell_m);
    panel.ZigZag(-hx, hx, z0_m, z1_m, -0.5f * depth, depth, fold, fabric, false);
    rod.Cylinder(Vector3f(-hx - 0.03f, 0, z1_m + 0.02f), Vector3f(hx + 0.03f, 0, z1_m + 0.02f),
                 0.012f, rod_m);
    d.Add("panel", panel);
    d.Add("rod", rod);
    return d;
}

Draft BuildPicture(Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kPicture;
    const float w = rng.UniformF(0.3f, 1.2f);
    const float aspect = rng.UniformF(0.55f, 1.4f);
    const float h = std::clamp(w * aspect, 0.25f, 0.9f);
    const bool framed = rng.Bernoulli(0.8);
    const float fw = framed ? rng.UniformF(0.02f, 0.06f) : 0.0f;
    const float dp = framed ? rng.UniformF(0.025f, 0.04f) : 0.02f;
    const Material frame_m = BodyMaterial(rng, 0.5);
    const Material canvas_m = CanvasMaterial(rng);
    const float hx = 0.5f * w, hy = 0.5f * dp;
    MeshBuilder frame(cell_m), canvas(cell_m);
    if (framed) {
        frame.Box(BoxOf(-hx, -hy, 0.0f, -hx + fw, hy, h), frame_m);
        frame.Box(BoxOf(hx - fw, -hy, 0.0f, hx, hy, h), frame_m);
        frame.Box(BoxOf(-hx + fw, -hy, 0.0f, hx - fw, hy, fw), frame_m);
        frame.Box(BoxOf(-hx + fw, -hy, h - fw, hx - fw, hy, h), frame_m);
    }
    canvas.Box(BoxOf(-hx + fw, -hy, fw, hx - fw, hy - (framed ? 0.008f : 0.0f), h - fw), canvas_m,
               kFaceYNeg);
    d.Add("frame", frame);
    d.Add("canvas", canvas);
    return d;
}

Draft BuildMirror(float width_m, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kOtherFurniture;
    const float h = rng.UniformF(0.6f, 0.9f);
    const bool framed = rng.Bernoulli(0.5);
    const Material frame_m = BodyMaterial(rng, 0.4);
    Material glass = GlassMaterial(rng);
    glass.albedo = Vector3f(0.78f, 0.8f, 0.82f);
    const float hx = 0.5f * width_m, f = framed ? 0.03f : 0.0f;
    MeshBuilder frame(cell_m), pane(cell_m);
    if (framed) {
        frame.Box(BoxOf(-hx, -0.015f, 0.0f, -hx + f, 0.015f, h), frame_m);
        frame.Box(BoxOf(hx - f, -0.015f, 0.0f, hx, 0.015f, h), frame_m);
        frame.Box(BoxOf(-hx + f, -0.015f, 0.0f, hx - f, 0.015f, f), frame_m);
        frame.Box(BoxOf(-hx + f, -0.015f, h - f, hx - f, 0.015f, h), frame_m);
    }
    pane.Box(BoxOf(-hx + f, -0.015f, f, hx - f, 0.005f, h - f), glass, kFaceYNeg);
    d.Add("frame", frame);
    d.Add("glass", pane);
    return d;
}

}  // namespace sgf::synth
