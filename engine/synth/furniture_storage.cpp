// Cabinets, bookshelves, counters and refrigerators.
#include <algorithm>
#include <cmath>

#include "engine/synth/furniture.h"
#include "engine/synth/furniture_parts.h"
#include "engine/synth/random.h"

namespace sgf::synth {

using Eigen::Vector2f;
using Eigen::Vector3f;

void SlabWithHole(MeshBuilder& b, const Eigen::AlignedBox3f& slab, const Eigen::AlignedBox2f& hole,
                  const Material& m) {
    const Vector3f lo = slab.min(), hi = slab.max();
    const Vector2f h0 = hole.min(), h1 = hole.max();
    auto add = [&](float x0, float y0, float x1, float y1) {
        if (x1 - x0 > 1e-4f && y1 - y0 > 1e-4f) b.Box(BoxOf(x0, y0, lo.z(), x1, y1, hi.z()), m);
    };
    add(lo.x(), lo.y(), hi.x(), h0.y());  // back strip
    add(lo.x(), h1.y(), hi.x(), hi.y());  // front strip
    add(lo.x(), h0.y(), h0.x(), h1.y());  // left
    add(h1.x(), h0.y(), hi.x(), h1.y());  // right
}

// ---------------------------------------------------------------------------------------------
// Cabinets

namespace {

struct CabinetLayout {
    float w, d, h;
    int cols, rows;
    float plinth_h;       // 0: none
    float legs_h;         // 0: none
    float surface_clear;  // 0: no top surface
};

CabinetLayout DrawCabinetLayout(const CabinetSpec& spec, Rng& rng) {
    struct Range {
        float w0, w1, d0, d1, h0, h1;
        int cols, rows;
        bool plinth;
        float surface_clear;
    };
    // Per CabinetKind: size ranges (metres), fronts, plinth, free height on top (0: none).
    static constexpr Range kRanges[7] = {
        {0.8f, 2.0f, 0.55f, 0.65f, 1.8f, 2.2f, 0, 1, true, 0.0f},    // wardrobe
        {0.8f, 2.0f, 0.4f, 0.5f, 0.45f, 0.9f, 0, 1, true, 0.6f},     // sideboard
        {0.4f, 0.5f, 0.5f, 0.6f, 0.7f, 1.3f, 1, 0, true, 0.4f},      // file
        {0.6f, 0.6f, 0.58f, 0.58f, 0.8f, 0.8f, 1, 1, false, 0.0f},   // base (sized by spec)
        {0.6f, 0.6f, 0.3f, 0.35f, 0.6f, 0.8f, 1, 1, false, 0.0f},    // wall
        {0.6f, 1.2f, 0.45f, 0.55f, 0.8f, 0.86f, 2, 1, true, 0.35f},  // vanity
        {0.4f, 0.6f, 0.4f, 0.6f, 1.6f, 2.0f, 1, 2, true, 0.0f},      // tall
    };
    const Range& r = kRanges[static_cast<int>(spec.kind)];
    const float fw = rng.UniformF(0.0f, 1.0f);
    const float fd = rng.UniformF(0.0f, 1.0f);
    const float fh = rng.UniformF(0.0f, 1.0f);
    const float plinth = rng.UniformF(0.05f, 0.1f);
    const bool drawers = rng.Bernoulli(0.4);
    const int drawer_rows = rng.UniformInt(2, 3);
    const bool legs = rng.Bernoulli(0.4);
    const float legs_h = rng.UniformF(0.08f, 0.18f);
    CabinetLayout c{};
    c.w = spec.width_m > 0.0f ? spec.width_m : r.w0 + (r.w1 - r.w0) * fw;
    c.d = spec.depth_m > 0.0f ? spec.depth_m : r.d0 + (r.d1 - r.d0) * fd;
    c.h = spec.height_m > 0.0f ? spec.height_m : r.h0 + (r.h1 - r.h0) * fh;
    c.cols = r.cols;
    c.rows = r.rows;
    c.plinth_h = r.plinth ? plinth : 0.0f;
    c.surface_clear = r.surface_clear;
    switch (spec.kind) {
        case CabinetKind::kWardrobe:
            c.cols = std::max(2, static_cast<int>(std::lround(c.w / 0.5f)));
            break;
        case CabinetKind::kSideboard:
            c.cols = std::max(2, static_cast<int>(std::lround(c.w / 0.45f)));
            if (drawers) c.rows = drawer_rows;
            if (legs) {
                c.plinth_h = 0.0f;
                c.legs_h = legs_h;
            }
            break;
        case CabinetKind::kFile:
            c.rows = std::clamp(static_cast<int>(c.h / 0.3f), 2, 4);
            break;
        case CabinetKind::kBase:
        case CabinetKind::kWall:
            c.cols = c.w > 0.62f ? 2 : 1;
            break;
        default:
            break;
    }
    return c;
}

/// Door or drawer fronts on the +y face between z0 and z1, with handles.
void Fronts(const CabinetLayout& c, float z0, float z1, bool handle_low, const Material& body,
            const Material& handle_m, bool knobs, MeshBuilder& fronts, MeshBuilder& handles) {
    const float hx = 0.5f * c.w, hd = 0.5f * c.d, t = 0.02f, g = 0.003f;
    const float fw = c.w / static_cast<float>(c.cols), fh = (z1 - z0) / static_cast<float>(c.rows);
    const bool drawers = c.rows > 1;
    for (int i = 0; i < c.cols; ++i) {
        for (int j = 0; j < c.rows; ++j) {
            const float x0 = -hx + fw * static_cast<float>(i), za = z0 + fh * static_cast<float>(j);
            fronts.Box(BoxOf(x0 + g, hd - t, za + g, x0 + fw - g, hd, za + fh - g), body);
            float hxc = x0 + 0.5f * fw, hzc = za + 0.5f * fh;
            if (!drawers) {
                hxc =
                    (i % 2 == 0 && i + 1 < c.cols) || (c.cols == 1) ? x0 + fw - 0.05f : x0 + 0.05f;
                hzc = handle_low ? za + 0.12f : za + fh - std::min(0.15f, 0.3f * fh);
                if (c.h > 1.4f) hzc = za + 0.5f * fh;
            } else {
                hzc = za + 0.65f * fh;
            }
            if (knobs) {
                handles.Cylinder(Vector3f(hxc, hd, hzc), Vector3f(hxc, hd + 0.025f, hzc), 0.012f,
                                 handle_m);
            } else if (drawers) {
                const float l = std::min(0.08f, 0.3f * fw);
                handles.Box(BoxOf(hxc - l, hd, hzc - 0.007f, hxc + l, hd + 0.025f, hzc + 0.007f),
                            handle_m);
            } else {
                const float l = std::min(0.15f, 0.2f * fh);
                handles.Box(BoxOf(hxc - 0.007f, hd, hzc - l, hxc + 0.007f, hd + 0.025f, hzc + l),
                            handle_m);
            }
        }
    }
}

}  // namespace

Draft BuildCabinet(const CabinetSpec& spec, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kCabinet;
    const CabinetLayout c = DrawCabinetLayout(spec, rng);
    const bool fitted = spec.kind == CabinetKind::kBase || spec.kind == CabinetKind::kWall;
    const Material drawn = fitted ? BodyMaterial(rng, 0.35) : BodyMaterial(rng, 0.55);
    const Material body = spec.material ? *spec.material : drawn;
    const Material handle_m = rng.Bernoulli(0.7) ? MetalMaterial(rng) : DarkMaterial(rng);
    const bool knobs = rng.Bernoulli(0.3);
    const float hx = 0.5f * c.w, hd = 0.5f * c.d, t = 0.02f;
    MeshBuilder carcass(cell_m), top(cell_m), fronts(cell_m), handles(cell_m), base(cell_m);
    const float z0 = std::max(c.plinth_h, c.legs_h);
    if (c.plinth_h > 0.0f) {
        base.Box(BoxOf(-hx + 0.02f, -hd, 0.0f, hx - 0.02f, hd - t - 0.04f, c.plinth_h), body);
    }
    if (c.legs_h > 0.0f) AddLegs(base, hx - 0.02f, hd - 0.02f, 0.04f, 0.0f, c.legs_h, true, body);
    float z_top = c.h;
    if (spec.sink_hole) {
        const float top_t = 0.03f;
        z_top = c.h - top_t;
        const Material top_m = rng.Bernoulli(0.5) ? WorktopMaterial(rng) : body;
        const Vector2f hole = SinkHoleSize(false, Vector2f(c.w - 0.16f, c.d - 0.16f), rng);
        const float cy = std::min(0.03f, hd - 0.5f * hole.y() - 0.03f);
        const Eigen::AlignedBox2f hole_box(Vector2f(-0.5f * hole.x(), cy - 0.5f * hole.y()),
                                           Vector2f(0.5f * hole.x(), cy + 0.5f * hole.y()));
        SlabWithHole(top, BoxOf(-hx, -hd, z_top, hx, hd, c.h), hole_box, top_m);
        d.anchors.push_back({"sink", BoxOf(hole_box.min().x(), hole_box.min().y(), c.h,
                                           hole_box.max().x(), hole_box.max().y(), c.h)});
    }
    const unsigned skip = (spec.open_top || spec.sink_hole) ? kFaceZPos : 0u;
    const unsigned coarse = fitted ? (kFaceYNeg | kFaceZNeg) : kFaceZNeg;
    carcass.Box(BoxOf(-hx, -hd, z0, hx, hd - t, z_top), body, coarse, skip);
    Fronts(c, z0, z_top, spec.kind == CabinetKind::kWall, body, handle_m, knobs, fronts, handles);
    d.Add("body", carcass);
    d.Add("top", top);
    d.Add("fronts", fronts);
    d.Add("handles", handles);
    d.Add("base", base);
    if (c.surface_clear > 0.0f) {
        d.surfaces.push_back({Eigen::AlignedBox2f(Vector2f(-hx + 0.03f, -hd + 0.03f),
                                                  Vector2f(hx - 0.03f, hd - 0.04f)),
                              c.h, c.surface_clear});
    }
    return d;
}

Draft BuildBookshelf(Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kBookshelf;
    const float w = rng.UniformF(0.6f, 1.2f);
    const float dp = rng.UniformF(0.25f, 0.4f);
    const float h = rng.UniformF(0.8f, 2.2f);
    const float t = rng.UniformF(0.018f, 0.03f);
    const float plinth = rng.UniformF(0.03f, 0.08f);
    const bool back_panel = rng.Bernoulli(0.65);
    const Material body = BodyMaterial(rng, 0.65);
    const float hx = 0.5f * w, hd = 0.5f * dp;
    const int levels = std::clamp(static_cast<int>(std::lround((h - plinth - t) / 0.36f)), 2, 6);
    const float spacing = (h - plinth - t) / static_cast<float>(levels);
    MeshBuilder sides(cell_m), boards(cell_m), back(cell_m);
    sides.Box(BoxOf(-hx, -hd, 0.0f, -hx + t, hd, h), body);
    sides.Box(BoxOf(hx - t, -hd, 0.0f, hx, hd, h), body);
    sides.Box(BoxOf(-hx + t, hd - 0.03f, 0.0f, hx - t, hd - 0.01f, plinth), body);
    for (int i = 0; i <= levels; ++i) {
        const float z = plinth + spacing * static_cast<float>(i);
        boards.Box(BoxOf(-hx + t, -hd, z, hx - t, hd - 0.005f, z + t), body);
        if (i < levels) {
            d.surfaces.push_back({Eigen::AlignedBox2f(Vector2f(-hx + t + 0.01f, -hd + 0.02f),
                                                      Vector2f(hx - t - 0.01f, hd - 0.02f)),
                                  z + t, spacing - t - 0.01f});
        }
    }
    if (back_panel) back.Box(BoxOf(-hx + t, -hd, plinth, hx - t, -hd + 0.008f, h), body);
    if (h < 1.3f) {
        d.surfaces.push_back({Eigen::AlignedBox2f(Vector2f(-hx + 0.03f, -hd + 0.03f),
                                                  Vector2f(hx - 0.03f, hd - 0.03f)),
                              h, 0.5f});
    }
    d.Add("sides", sides);
    d.Add("boards", boards);
    d.Add("back", back);
    return d;
}

// ---------------------------------------------------------------------------------------------
// Counters and refrigerators

Draft BuildCounter(const CounterSpec& spec, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kCounter;
    const float hx = 0.5f * spec.length_m, hd = 0.5f * spec.depth_m, h = spec.height_m;
    const float top_t = rng.UniformF(0.03f, 0.04f);
    const float kick = rng.UniformF(0.08f, 0.12f);
    const float slot_target = rng.UniformF(0.5f, 0.65f);
    const Material top_m = WorktopMaterial(rng);
    const Material kick_m = DarkMaterial(rng);
    const int slots = std::max(1, static_cast<int>(std::lround(spec.length_m / slot_target)));
    const float slot_w = spec.length_m / static_cast<float>(slots);
    const int sink_slot = rng.UniformInt(0, slots - 1);
    MeshBuilder top(cell_m), plinth(cell_m), body(cell_m);
    plinth.Box(BoxOf(-hx + 0.01f, -hd, 0.0f, hx - 0.01f, hd - 0.08f, kick), kick_m);
    const Eigen::AlignedBox3f slab = BoxOf(-hx, -hd, h - top_t, hx, hd, h);
    if (spec.sink) {
        const float xc = -hx + slot_w * (static_cast<float>(sink_slot) + 0.5f);
        const Vector2f hole =
            SinkHoleSize(true, Vector2f(slot_w - 0.1f, spec.depth_m - 0.22f), rng);
        const float cy = std::min(0.03f, hd - 0.5f * hole.y() - 0.04f);
        const Eigen::AlignedBox2f hole_box(Vector2f(xc - 0.5f * hole.x(), cy - 0.5f * hole.y()),
                                           Vector2f(xc + 0.5f * hole.x(), cy + 0.5f * hole.y()));
        SlabWithHole(top, slab, hole_box, top_m);
        d.anchors.push_back({"sink", BoxOf(hole_box.min().x(), hole_box.min().y(), h,
                                           hole_box.max().x(), hole_box.max().y(), h)});
    } else {
        top.Box(slab, top_m);
    }
    for (int i = 0; i < slots; ++i) {
        const float x0 = -hx + slot_w * static_cast<float>(i);
        const Eigen::AlignedBox3f box =
            BoxOf(x0 + 0.002f, -hd + 0.01f, kick, x0 + slot_w - 0.002f, hd - 0.02f, h - top_t);
        if (spec.base_cabinets) {
            d.anchors.push_back(
                {spec.sink && i == sink_slot ? "sink_cabinet" : "base_cabinet", box});
        }
    }
    if (!spec.base_cabinets) {
        body.Box(BoxOf(-hx + 0.002f, -hd + 0.01f, kick, hx - 0.002f, hd - 0.02f, h - top_t), top_m);
    }
    d.Add("worktop", top);
    d.Add("plinth", plinth);
    d.Add("body", body);
    d.surfaces.push_back(
        {Eigen::AlignedBox2f(Vector2f(-hx + 0.04f, -hd + 0.04f), Vector2f(hx - 0.04f, hd - 0.04f)),
         h, 0.45f});
    return d;
}

Draft BuildRefrigerator(bool mini, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kRefrigerator;
    const float w = mini ? rng.UniformF(0.45f, 0.55f) : rng.UniformF(0.6f, 0.9f);
    const float dp = mini ? rng.UniformF(0.5f, 0.55f) : rng.UniformF(0.6f, 0.75f);
    const float h = mini ? rng.UniformF(0.5f, 0.9f) : rng.UniformF(1.6f, 1.95f);
    const double colour = rng.Uniform();
    const Material body = colour < 0.5    ? WhiteMaterial(rng)
                          : colour < 0.85 ? MetalMaterial(rng)
                                          : DarkMaterial(rng);
    const Material handle_m = rng.Bernoulli(0.5) ? MetalMaterial(rng) : DarkMaterial(rng);
    const double style = rng.Uniform();
    const float hx = 0.5f * w, hd = 0.5f * dp, t = 0.05f, g = 0.004f, base_h = 0.08f;
    MeshBuilder carcass(cell_m), doors(cell_m), handles(cell_m), grille(cell_m);
    carcass.Box(BoxOf(-hx, -hd, base_h, hx, hd - t, h), body, kFaceZNeg | kFaceYNeg);
    grille.Box(BoxOf(-hx + 0.01f, -hd, 0.0f, hx - 0.01f, hd - 0.06f, base_h), DarkMaterial(rng));
    auto door = [&](float x0, float x1, float z0, float z1, float handle_x, float handle_z,
                    float handle_l) {
        doors.Box(BoxOf(x0 + g, hd - t, z0 + g, x1 - g, hd, z1 - g), body);
        handles.Box(BoxOf(handle_x - 0.01f, hd, handle_z - handle_l, handle_x + 0.01f, hd + 0.035f,
                          handle_z + handle_l),
                    handle_m);
    };
    if (mini || style < 0.15) {
        door(-hx, hx, base_h, h, -hx + 0.05f, 0.5f * (base_h + h) + 0.2f * (h - base_h), 0.12f);
    } else if (w >= 0.8f && style < 0.45) {  // side by side
        door(-hx, -0.1f * hx, base_h, h, -0.1f * hx - 0.04f, 0.55f * h, 0.3f);
        door(-0.1f * hx, hx, base_h, h, -0.1f * hx + 0.04f, 0.55f * h, 0.3f);
    } else {
        const bool freezer_top = style < 0.7;
        const float split =
            freezer_top ? base_h + 0.7f * (h - base_h) : base_h + 0.3f * (h - base_h);
        const float top_l = 0.35f * std::min(0.3f, 0.5f * (h - split));
        door(-hx, hx, base_h, split, -hx + 0.05f, freezer_top ? split - 0.3f : split - 0.1f,
             freezer_top ? 0.25f : 0.08f);
        door(-hx, hx, split, h, -hx + 0.05f, freezer_top ? split + 0.12f : split + 0.35f,
             freezer_top ? top_l + 0.02f : 0.25f);
    }
    d.Add("body", carcass);
    d.Add("doors", doors);
    d.Add("handles", handles);
    d.Add("grille", grille);
    return d;
}

}  // namespace sgf::synth
