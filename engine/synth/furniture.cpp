// Tables, desks, chairs, sofas and beds.
#include "engine/synth/furniture.h"

#include <algorithm>
#include <cmath>

#include "engine/io/label_set.h"
#include "engine/synth/furniture_parts.h"
#include "engine/synth/random.h"

namespace sgf::synth {

static_assert(io::kClassNames[cls::kCabinet] == "cabinet");
static_assert(io::kClassNames[cls::kCounter] == "counter");
static_assert(io::kClassNames[cls::kRefrigerator] == "refrigerator");
static_assert(io::kClassNames[cls::kShowerCurtain] == "shower curtain");
static_assert(io::kClassNames[cls::kOtherFurniture] == "otherfurniture");

using Eigen::Vector2f;
using Eigen::Vector3f;

void Draft::Add(const std::string& name, MeshBuilder& builder) {
    if (builder.empty()) return;
    std::vector<Solid> solids = builder.Solids();
    parts.push_back(ObjectPart{name, builder.Take(), std::move(solids)});
}

Eigen::AlignedBox3f Draft::Bounds() const {
    Eigen::AlignedBox3f box;
    for (const ObjectPart& part : parts) {
        for (const Vector3f& p : part.mesh.positions) box.extend(p);
    }
    return box;
}

void AddLegs(MeshBuilder& b, float hx, float hy, float size_m, float z0, float z1, bool round,
             const Material& m) {
    const float s = 0.5f * size_m;
    for (int i = 0; i < 4; ++i) {
        const float x = (i & 1) != 0 ? hx - s : -hx + s;
        const float y = (i & 2) != 0 ? hy - s : -hy + s;
        if (round) {
            b.Cylinder(Vector3f(x, y, z0), Vector3f(x, y, z1), s, m);
        } else {
            b.Box(BoxAt(x, y, s, s, z0, z1), m);
        }
    }
}

Material BodyMaterial(Rng& rng, double wood_share) {
    const double u = rng.Uniform();
    if (u < wood_share) return WoodMaterial(rng);
    if (u < wood_share + 0.5 * (1.0 - wood_share)) return WhiteMaterial(rng);
    return DarkMaterial(rng);
}

// ---------------------------------------------------------------------------------------------
// Tables and desks

namespace {

struct TableSize {
    float w, d, h;
    bool round;
};

TableSize DrawTableSize(TableKind kind, Rng& rng) {
    struct Range {
        float w0, w1, d0, d1, h0, h1, round_p, diam0, diam1;
    };
    static constexpr Range kRanges[4] = {
        {0.8f, 1.8f, 0.7f, 1.0f, 0.72f, 0.78f, 0.3f, 0.8f, 1.2f},   // dining
        {0.8f, 1.3f, 0.45f, 0.7f, 0.38f, 0.48f, 0.2f, 0.6f, 0.9f},  // coffee
        {0.4f, 0.6f, 0.4f, 0.6f, 0.5f, 0.65f, 0.4f, 0.4f, 0.6f},    // side
        {1.6f, 2.6f, 0.9f, 1.2f, 0.72f, 0.76f, 0.1f, 1.1f, 1.4f},   // meeting
    };
    const Range& r = kRanges[static_cast<int>(kind)];
    TableSize s{};
    s.round = rng.Bernoulli(r.round_p);
    s.h = rng.UniformF(r.h0, r.h1);
    if (s.round) {
        s.w = rng.UniformF(r.diam0, r.diam1);
        s.d = s.w;
    } else {
        s.w = rng.UniformF(r.w0, r.w1);
        s.d = rng.UniformF(r.d0, std::min(r.d1, s.w));
    }
    return s;
}

void RoundTable(const TableSize& s, float top_t, const Material& top_m, const Material& leg_m,
                Rng& rng, Draft& d, MeshBuilder& top, MeshBuilder& legs) {
    const float r = 0.5f * s.w;
    top.Frustum(Vector3f(0, 0, s.h - top_t), Vector3f(0, 0, s.h), Vector2f(r, r), Vector2f(r, r),
                top_m);
    if (rng.Bernoulli(0.5)) {
        const float column_r = rng.UniformF(0.03f, 0.055f);
        const float base_r = std::min(0.7f * r, rng.UniformF(0.18f, 0.3f));
        legs.Frustum(Vector3f(0, 0, 0), Vector3f(0, 0, 0.03f), Vector2f(base_r, base_r),
                     Vector2f(0.9f * base_r, 0.9f * base_r), leg_m);
        legs.Cylinder(Vector3f(0, 0, 0.03f), Vector3f(0, 0, s.h - top_t), column_r, leg_m);
    } else {
        const float leg = rng.UniformF(0.03f, 0.05f);
        AddLegs(legs, 0.5f * r, 0.5f * r, leg, 0.0f, s.h - top_t, true, leg_m);
    }
    const float q = 0.65f * r;
    d.surfaces.push_back({Eigen::AlignedBox2f(Vector2f(-q, -q), Vector2f(q, q)), s.h, 0.6f});
}

}  // namespace

Draft BuildTable(TableKind kind, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kTable;
    const TableSize s = DrawTableSize(kind, rng);
    const Material top_m = BodyMaterial(rng, 0.7);
    const bool metal_legs = rng.Bernoulli(0.3);
    const Material leg_m = metal_legs ? MetalMaterial(rng) : top_m;
    const float top_t = rng.UniformF(0.025f, 0.05f);
    MeshBuilder top(cell_m), legs(cell_m), extra(cell_m);
    if (s.round) {
        RoundTable(s, top_t, top_m, leg_m, rng, d, top, legs);
    } else {
        const float hx = 0.5f * s.w, hy = 0.5f * s.d;
        top.Box(BoxAt(0, 0, hx, hy, s.h - top_t, s.h), top_m);
        const float leg = rng.UniformF(0.035f, 0.07f);
        const float inset = rng.UniformF(0.015f, 0.06f);
        const bool round_legs = rng.Bernoulli(0.35);
        AddLegs(legs, hx - inset, hy - inset, leg, 0.0f, s.h - top_t, round_legs, leg_m);
        if (rng.Bernoulli(0.4)) {  // apron under the top
            const float ax = hx - inset - 0.5f * leg, ay = hy - inset - 0.5f * leg;
            const float z0 = s.h - top_t - 0.08f, z1 = s.h - top_t;
            extra.Box(BoxOf(-ax, -ay - 0.01f, z0, ax, -ay + 0.01f, z1), top_m);
            extra.Box(BoxOf(-ax, ay - 0.01f, z0, ax, ay + 0.01f, z1), top_m);
            extra.Box(BoxOf(-ax - 0.01f, -ay, z0, -ax + 0.01f, ay, z1), top_m);
            extra.Box(BoxOf(ax - 0.01f, -ay, z0, ax + 0.01f, ay, z1), top_m);
        }
        if (kind == TableKind::kCoffee && rng.Bernoulli(0.4)) {
            const float sx = hx - inset - leg, sy = hy - inset - leg;
            extra.Box(BoxAt(0, 0, sx, sy, 0.1f, 0.12f), top_m);
        }
        d.surfaces.push_back({Eigen::AlignedBox2f(Vector2f(-hx + 0.05f, -hy + 0.05f),
                                                  Vector2f(hx - 0.05f, hy - 0.05f)),
                              s.h, 0.6f});
    }
    d.Add("top", top);
    d.Add("legs", legs);
    d.Add("frame", extra);
    return d;
}

Draft BuildDesk(Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kDesk;
    const float w = rng.UniformF(1.0f, 1.8f);
    const float dp = rng.UniformF(0.55f, 0.8f);
    const float h = rng.UniformF(0.72f, 0.77f);
    const float top_t = rng.UniformF(0.025f, 0.04f);
    const Material body = FurnitureMaterial(rng);
    const bool metal = rng.Bernoulli(0.5);
    const Material frame_m = metal ? MetalMaterial(rng) : body;
    const Material handle_m = MetalMaterial(rng);
    const float hx = 0.5f * w, hy = 0.5f * dp, zt = h - top_t;
    MeshBuilder top(cell_m), support(cell_m), drawers(cell_m), handles(cell_m), panel(cell_m);
    top.Box(BoxAt(0, 0, hx, hy, zt, h), body);
    const double style = rng.Uniform();
    float inner = hx - 0.05f;  // x of the modesty panel's ends
    if (style < 0.4) {
        AddLegs(support, hx - 0.03f, hy - 0.03f, 0.045f, 0.0f, zt, !metal, frame_m);
    } else {
        const float t = rng.UniformF(0.02f, 0.03f);
        support.Box(BoxOf(-hx + 0.01f, -hy + 0.01f, 0, -hx + 0.01f + t, hy - 0.02f, zt), body);
        if (style < 0.7) {
            support.Box(BoxOf(hx - 0.01f - t, -hy + 0.01f, 0, hx - 0.01f, hy - 0.02f, zt), body);
        } else {  // drawer pedestal on the right
            const float pw = std::min(0.45f, 0.35f * w);
            const float x0 = hx - 0.01f - pw, x1 = hx - 0.01f;
            support.Box(BoxOf(x0, -hy + 0.01f, 0.0f, x1, hy - 0.04f, zt), body);
            const int n = rng.UniformInt(2, 4);
            const float fh = (zt - 0.04f) / static_cast<float>(n);
            for (int i = 0; i < n; ++i) {
                const float z0 = 0.03f + fh * static_cast<float>(i);
                drawers.Box(BoxOf(x0 + 0.005f, hy - 0.04f, z0 + 0.003f, x1 - 0.005f, hy - 0.02f,
                                  z0 + fh - 0.003f),
                            body);
                const float xc = 0.5f * (x0 + x1), zc = z0 + 0.7f * fh;
                handles.Box(BoxOf(xc - 0.05f, hy - 0.02f, zc - 0.008f, xc + 0.05f, hy, zc + 0.008f),
                            handle_m);
            }
            inner = x0 - 0.01f;
        }
        inner = std::min(inner, hx - 0.01f - t);
    }
    if (rng.Bernoulli(0.5)) {
        panel.Box(BoxOf(-hx + 0.04f, -hy + 0.03f, zt - 0.35f, inner, -hy + 0.05f, zt), body);
    }
    d.Add("top", top);
    d.Add("support", support);
    d.Add("drawers", drawers);
    d.Add("handles", handles);
    d.Add("panel", panel);
    d.surfaces.push_back(
        {Eigen::AlignedBox2f(Vector2f(-hx + 0.05f, -hy + 0.05f), Vector2f(hx - 0.05f, hy - 0.05f)),
         h, 0.7f});
    return d;
}

// ---------------------------------------------------------------------------------------------
// Chairs

namespace {

Draft DiningChair(Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kChair;
    const float hw = 0.5f * rng.UniformF(0.4f, 0.5f);
    const float hd = 0.5f * rng.UniformF(0.4f, 0.5f);
    const float seat_h = rng.UniformF(0.43f, 0.48f);
    const float seat_t = rng.UniformF(0.03f, 0.06f);
    const float back_h = rng.UniformF(0.35f, 0.5f);
    const Material frame = BodyMaterial(rng, 0.65);
    const bool padded = rng.Bernoulli(0.4);
    const Material seat_m = padded ? FabricMaterial(rng) : frame;
    const bool round_legs = rng.Bernoulli(0.4);
    const float leg = round_legs ? rng.UniformF(0.028f, 0.04f) : rng.UniformF(0.03f, 0.045f);
    MeshBuilder seat(cell_m), legs(cell_m), back(cell_m), arms(cell_m);
    const float z0 = seat_h - seat_t;
    seat.Box(BoxAt(0, 0, hw, hd, z0, seat_h), seat_m);
    AddLegs(legs, hw - 0.01f, hd - 0.01f, leg, 0.0f, z0, round_legs, frame);
    // Back posts continue the rear legs; a panel or slats between them.
    const float px = hw - 0.01f - 0.5f * leg, py = -hd + 0.01f + 0.5f * leg, s = 0.5f * leg;
    back.Box(BoxAt(-px, py, s, s, seat_h, seat_h + back_h), frame);
    back.Box(BoxAt(px, py, s, s, seat_h, seat_h + back_h), frame);
    const float bx = px - s, by0 = py - 0.012f, by1 = py + 0.012f;
    if (rng.Bernoulli(0.6)) {
        const float bottom = seat_h + rng.UniformF(0.08f, 0.18f);
        back.Box(BoxOf(-bx, by0, bottom, bx, by1, seat_h + back_h - 0.01f), seat_m);
    } else {
        const int slats = rng.UniformInt(2, 4);
        for (int i = 0; i < slats; ++i) {
            const float zc = seat_h + back_h - 0.04f - 0.09f * static_cast<float>(i);
            back.Box(BoxOf(-bx, by0, zc - 0.025f, bx, by1, zc + 0.025f), frame);
        }
    }
    if (rng.Bernoulli(0.2)) {
        const float za = seat_h + 0.21f;
        for (float sx : {-1.0f, 1.0f}) {
            arms.Box(BoxOf(sx * hw - 0.02f, py, za, sx * hw + 0.02f, hd, za + 0.03f), frame);
            arms.Box(BoxAt(sx * px, hd - 0.03f, 0.015f, 0.015f, seat_h, za), frame);
        }
    }
    d.Add("seat", seat);
    d.Add("legs", legs);
    d.Add("back", back);
    d.Add("arms", arms);
    return d;
}

Draft OfficeChair(Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kChair;
    const float hw = 0.5f * rng.UniformF(0.46f, 0.52f);
    const float hd = 0.5f * rng.UniformF(0.44f, 0.5f);
    const float seat_h = rng.UniformF(0.44f, 0.52f);
    const float back_h = rng.UniformF(0.45f, 0.65f);
    const float star_r = rng.UniformF(0.27f, 0.32f);
    const Material fabric = rng.Bernoulli(0.5) ? FabricMaterial(rng) : DarkMaterial(rng);
    const Material metal = rng.Bernoulli(0.5) ? MetalMaterial(rng) : DarkMaterial(rng);
    MeshBuilder base(cell_m), seat(cell_m), back(cell_m), arms(cell_m);
    for (int i = 0; i < 5; ++i) {
        const float t = 6.2831853f * (0.05f + 0.2f * static_cast<float>(i));
        const Vector3f tip(star_r * std::cos(t), star_r * std::sin(t), 0.05f);
        base.Cylinder(Vector3f(0, 0, 0.07f), tip, 0.016f, metal);
        base.Box(BoxAt(tip.x(), tip.y(), 0.022f, 0.022f, 0.0f, 0.045f), metal);
    }
    base.Cylinder(Vector3f(0, 0, 0.05f), Vector3f(0, 0, seat_h - 0.08f), 0.028f, metal);
    seat.Box(BoxAt(0, 0, hw, hd, seat_h - 0.08f, seat_h), fabric);
    const float bw = hw - 0.02f;
    back.Box(BoxOf(-bw, -hd - 0.04f, seat_h + 0.06f, bw, -hd + 0.02f, seat_h + back_h), fabric);
    back.Box(BoxOf(-0.03f, -hd - 0.03f, seat_h - 0.06f, 0.03f, -hd + 0.01f, seat_h + 0.08f), metal);
    if (rng.Bernoulli(0.6)) {
        for (float sx : {-1.0f, 1.0f}) {
            const float x = sx * (hw + 0.02f);
            arms.Box(BoxAt(x, -0.05f, 0.015f, 0.015f, seat_h - 0.05f, seat_h + 0.2f), metal);
            arms.Box(BoxAt(x, -0.02f, 0.03f, 0.13f, seat_h + 0.2f, seat_h + 0.23f), fabric);
        }
    }
    d.Add("base", base);
    d.Add("seat", seat);
    d.Add("back", back);
    d.Add("arms", arms);
    return d;
}

}  // namespace

void Upholstered(const UpholsteredSize& s, Rng& rng, float cell_m, Draft& d) {
    const Material fabric = FabricMaterial(rng);
    const Material feet_m = BodyMaterial(rng, 0.6);
    const float hx = 0.5f * s.w, hy = 0.5f * s.d;
    MeshBuilder feet(cell_m), base(cell_m), seat(cell_m), back(cell_m), arms(cell_m);
    AddLegs(feet, hx - 0.05f, hy - 0.05f, 0.05f, 0.0f, s.feet_h, rng.Bernoulli(0.5), feet_m);
    const float base_top = s.seat_h - 0.12f;
    base.Box(BoxOf(-hx, -hy, s.feet_h, hx, hy, base_top), fabric);
    const float ix = hx - s.arm_w, y0 = -hy + s.back_t;
    const float cw = 2.0f * ix / static_cast<float>(s.seats);
    for (int i = 0; i < s.seats; ++i) {
        const float x0 = -ix + cw * static_cast<float>(i);
        seat.Box(BoxOf(x0 + 0.005f, y0, base_top, x0 + cw - 0.005f, hy - 0.01f, s.seat_h), fabric);
    }
    back.Box(BoxOf(-hx, -hy, base_top, hx, y0, s.h), fabric);
    if (s.arm_w > 0.0f) {
        arms.Box(BoxOf(-hx, y0, base_top, -ix, hy, s.arm_h), fabric);
        arms.Box(BoxOf(ix, y0, base_top, hx, hy, s.arm_h), fabric);
    }
    d.Add("feet", feet);
    d.Add("base", base);
    d.Add("seat", seat);
    d.Add("back", back);
    d.Add("arms", arms);
    // Throw cushions lean on the back, one per 0.55 m of seat.
    const int n = std::min(3, static_cast<int>(2.0f * ix / 0.55f));
    const float slot = 2.0f * ix / static_cast<float>(std::max(n, 1));
    const float ch = std::min(0.4f, s.h - s.seat_h - 0.02f);
    for (int i = 0; i < n; ++i) {
        const float xc = -ix + slot * (static_cast<float>(i) + 0.5f);
        const float half = std::min(0.21f, 0.5f * slot - 0.03f);
        d.anchors.push_back({"cushion", BoxOf(xc - half, y0 + 0.005f, s.seat_h, xc + half,
                                              y0 + 0.14f, s.seat_h + ch)});
    }
}

Draft BuildChair(ChairKind kind, Rng& rng, float cell_m) {
    if (kind == ChairKind::kDining) return DiningChair(rng, cell_m);
    if (kind == ChairKind::kOffice) return OfficeChair(rng, cell_m);
    Draft d;
    d.class_id = cls::kChair;
    UpholsteredSize s;
    s.w = rng.UniformF(0.7f, 0.95f);
    s.d = rng.UniformF(0.75f, 0.9f);
    s.h = rng.UniformF(0.75f, 0.95f);
    s.seat_h = rng.UniformF(0.4f, 0.45f);
    s.arm_w = rng.UniformF(0.1f, 0.18f);
    s.arm_h = rng.UniformF(0.55f, 0.66f);
    s.back_t = rng.UniformF(0.15f, 0.2f);
    s.feet_h = rng.UniformF(0.04f, 0.1f);
    s.seats = 1;
    Upholstered(s, rng, cell_m, d);
    d.anchors.clear();
    return d;
}

Draft BuildSofa(float width_m, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kSofa;
    UpholsteredSize s;
    const float w = rng.UniformF(1.4f, 2.4f);
    s.w = width_m > 0.0f ? width_m : w;
    s.d = rng.UniformF(0.8f, 1.0f);
    s.h = rng.UniformF(0.75f, 0.95f);
    s.seat_h = rng.UniformF(0.4f, 0.46f);
    const bool arms = rng.Bernoulli(0.9);
    const float arm_w = rng.UniformF(0.1f, 0.25f);
    s.arm_w = arms ? arm_w : 0.0f;
    s.arm_h = rng.UniformF(0.55f, 0.7f);
    s.back_t = rng.UniformF(0.15f, 0.25f);
    s.feet_h = rng.UniformF(0.04f, 0.12f);
    s.seats = s.w > 1.7f ? 3 : 2;
    Upholstered(s, rng, cell_m, d);
    return d;
}

// ---------------------------------------------------------------------------------------------
// Beds and pillows

Draft BuildBed(bool single, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kBed;
    const float w = single ? rng.UniformF(0.9f, 1.05f) : rng.UniformF(1.35f, 1.85f);
    const float len = rng.UniformF(1.95f, 2.15f);
    const float frame_h = rng.UniformF(0.22f, 0.35f);
    const float mattress_h = rng.UniformF(0.16f, 0.26f);
    const float head_t = rng.UniformF(0.04f, 0.1f);
    const float head_h = rng.UniformF(0.8f, 1.3f);
    const bool footboard = rng.Bernoulli(0.3);
    const bool legs = rng.Bernoulli(0.4);
    const bool fabric_frame = rng.Bernoulli(0.3);
    const Material frame_m = fabric_frame ? FabricMaterial(rng) : BodyMaterial(rng, 0.65);
    const Material mattress_m = WhiteMaterial(rng);
    const Material duvet_m = FabricMaterial(rng);
    const float hx = 0.5f * w, hy = 0.5f * len;
    MeshBuilder frame(cell_m), mattress(cell_m), duvet(cell_m), head(cell_m);
    const float leg_h = legs ? rng.UniformF(0.08f, 0.15f) : 0.0f;
    if (legs) AddLegs(frame, hx - 0.02f, hy - 0.02f, 0.06f, 0.0f, leg_h, false, frame_m);
    const float y_head = -hy + head_t;
    const float foot_t = footboard ? head_t : 0.0f;
    frame.Box(BoxOf(-hx, y_head, leg_h, hx, hy - foot_t, frame_h), frame_m);
    const float top = frame_h + mattress_h;
    mattress.Box(BoxOf(-hx + 0.02f, y_head + 0.01f, frame_h, hx - 0.02f, hy - foot_t - 0.02f, top),
                 mattress_m);
    const float duvet_y0 = y_head + rng.UniformF(0.45f, 0.6f);
    duvet.Box(BoxOf(-hx - 0.01f, duvet_y0, top - 0.12f, hx + 0.01f, hy - foot_t, top + 0.035f),
              duvet_m);
    head.Box(BoxOf(-hx - 0.02f, -hy, 0.0f, hx + 0.02f, y_head, head_h), frame_m);
    if (footboard) {
        const float foot_h = top + rng.UniformF(0.05f, 0.25f);
        head.Box(BoxOf(-hx - 0.02f, hy - foot_t, 0.0f, hx + 0.02f, hy, foot_h), frame_m);
    }
    d.Add("frame", frame);
    d.Add("mattress", mattress);
    d.Add("duvet", duvet);
    d.Add("headboard", head);
    const int n = single ? 1 : 2;
    const float slot = (w - 0.1f) / static_cast<float>(n);
    const float pw = std::min(0.65f, slot - 0.06f);
    const float pd = rng.UniformF(0.33f, 0.42f);
    const float ph = rng.UniformF(0.1f, 0.15f);
    for (int i = 0; i < n; ++i) {
        const float xc = -hx + 0.05f + slot * (static_cast<float>(i) + 0.5f);
        d.anchors.push_back({"pillow", BoxOf(xc - 0.5f * pw, y_head + 0.03f, top, xc + 0.5f * pw,
                                             y_head + 0.03f + pd, top + ph)});
    }
    return d;
}

Draft BuildPillow(const Vector3f& size_m, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kOtherFurniture;
    const bool white = rng.Bernoulli(0.4);
    const Material m = white ? WhiteMaterial(rng) : FabricMaterial(rng);
    MeshBuilder b(cell_m);
    const float hx = 0.5f * size_m.x(), hy = 0.5f * size_m.y();
    b.Box(BoxAt(0, 0, hx, hy, 0.0f, size_m.z()), m);
    b.Box(BoxAt(0, 0, hx - 0.02f, hy + 0.008f, 0.02f, size_m.z() - 0.02f), m);  // puffed middle
    d.Add("pillow", b);
    return d;
}

}  // namespace sgf::synth
