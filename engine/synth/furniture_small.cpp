// Small objects and floor items, all of class otherfurniture.
#include <algorithm>
#include <cmath>

#include "engine/synth/furniture.h"
#include "engine/synth/furniture_parts.h"
#include "engine/synth/random.h"

namespace sgf::synth {

using Eigen::Vector2f;
using Eigen::Vector3f;

namespace {

Vector2f Round(float r) { return Vector2f(r, r); }

Material Cardboard(Rng& rng) {
    Material m = WoodMaterial(rng);
    m.albedo = Vector3f(0.66f, 0.5f, 0.33f);
    m.texture = Texture::kPlain;
    return m;
}

void Lamp(const Vector3f& max, bool floor, Rng& rng, MeshBuilder& base, MeshBuilder& shade) {
    const float h =
        floor ? rng.UniformF(1.35f, 1.75f) : std::min(rng.UniformF(0.35f, 0.6f), max.z());
    const float shade_r =
        floor ? rng.UniformF(0.16f, 0.25f) : std::min(rng.UniformF(0.1f, 0.18f), 0.5f * max.x());
    const float base_r = floor ? rng.UniformF(0.12f, 0.17f) : std::min(0.08f, shade_r);
    const float shade_h =
        std::min(0.4f * h, floor ? rng.UniformF(0.2f, 0.3f) : 0.5f * shade_r + 0.08f);
    const double colour = rng.Uniform();
    const Material base_m = colour < 0.4   ? MetalMaterial(rng)
                            : colour < 0.7 ? DarkMaterial(rng)
                                           : AccentMaterial(rng);
    const Material shade_m = rng.Bernoulli(0.6) ? WhiteMaterial(rng) : FabricMaterial(rng);
    base.Frustum(Vector3f::Zero(), Vector3f(0, 0, 0.025f), Round(base_r), Round(0.9f * base_r),
                 base_m);
    base.Cylinder(Vector3f(0, 0, 0.025f), Vector3f(0, 0, h - 0.6f * shade_h),
                  floor ? 0.014f : 0.01f, base_m);
    shade.Frustum(Vector3f(0, 0, h - shade_h), Vector3f(0, 0, h), Round(shade_r),
                  Round(0.7f * shade_r), shade_m, false, true);
}

void Plant(const Vector3f& max, bool floor, Rng& rng, MeshBuilder& pot, MeshBuilder& leaves) {
    const float pot_r =
        floor ? rng.UniformF(0.12f, 0.22f) : std::min(rng.UniformF(0.06f, 0.11f), 0.45f * max.x());
    const float pot_h = floor ? rng.UniformF(0.25f, 0.45f) : rng.UniformF(0.09f, 0.16f);
    const float total =
        floor ? rng.UniformF(0.8f, 1.6f) : std::min(rng.UniformF(0.25f, 0.45f), max.z());
    const double c = rng.Uniform();
    const Material pot_m = c < 0.4   ? WhiteMaterial(rng)
                           : c < 0.7 ? DarkMaterial(rng)
                                     : Cardboard(rng);
    const Material green = PlantMaterial(rng);
    pot.Frustum(Vector3f::Zero(), Vector3f(0, 0, pot_h), Round(0.75f * pot_r), Round(pot_r), pot_m);
    const int n = rng.UniformInt(3, 6);
    for (int i = 0; i < n; ++i) {
        const float ox = rng.UniformF(-0.5f, 0.5f) * pot_r;
        const float oy = rng.UniformF(-0.5f, 0.5f) * pot_r;
        const float top = rng.UniformF(0.6f, 1.0f) * total;
        const float r = rng.UniformF(0.7f, 1.6f) * pot_r;
        const float z0 = pot_h + rng.UniformF(0.0f, 0.4f) * (top - pot_h);
        leaves.Frustum(Vector3f(ox, oy, pot_h - 0.01f), Vector3f(ox, oy, z0), Round(0.15f * r),
                       Round(r), green, false, false);
        leaves.Frustum(Vector3f(ox, oy, z0), Vector3f(ox, oy, top), Round(r), Round(0.05f * r),
                       green, false, false);
    }
}

void Books(const Vector3f& max, Rng& rng, MeshBuilder& b, float cell_m) {
    (void)cell_m;
    if (rng.Bernoulli(0.3)) {  // a stack lying flat
        const int n = rng.UniformInt(2, 5);
        float z = 0.0f;
        for (int i = 0; i < n; ++i) {
            const float w = std::min(rng.UniformF(0.15f, 0.25f), 0.5f * max.x());
            const float d = std::min(rng.UniformF(0.2f, 0.3f), 0.5f * max.y());
            const float t = rng.UniformF(0.02f, 0.05f);
            if (z + t > max.z()) break;
            const Material cover = AccentMaterial(rng);
            b.Box(BoxAt(0, 0, w, d, z, z + t), cover);
            z += t;
        }
        return;
    }
    const int n = rng.UniformInt(3, 10);
    const float depth = std::min(rng.UniformF(0.12f, 0.22f), max.y());
    float x = 0.0f;
    const float width = std::min(max.x(), 0.6f);
    for (int i = 0; i < n; ++i) {
        const float t = rng.UniformF(0.02f, 0.05f);
        const float h = std::min(rng.UniformF(0.15f, 0.3f), max.z());
        if (x + t > width) break;
        const Material cover = AccentMaterial(rng);
        b.Box(BoxOf(x, -0.5f * depth, 0.0f, x + t, 0.5f * depth, h), cover);
        x += t + 0.002f;
    }
}

void Screen(float w, float h, float z0, float depth, Rng& rng, MeshBuilder& body,
            MeshBuilder& face) {
    const Material dark = DarkMaterial(rng);
    Material glass = GlassMaterial(rng);
    glass.albedo = Vector3f(0.1f, 0.12f, 0.15f);
    body.Box(BoxOf(-0.5f * w, -0.5f * depth, z0, 0.5f * w, 0.5f * depth - 0.004f, z0 + h), dark);
    face.Box(BoxOf(-0.5f * w + 0.015f, 0.5f * depth - 0.004f, z0 + 0.015f, 0.5f * w - 0.015f,
                   0.5f * depth, z0 + h - 0.015f),
             glass, kFaceYNeg);
}

void Electronics(SmallKind kind, const Vector3f& max, Rng& rng, MeshBuilder& a, MeshBuilder& b) {
    switch (kind) {
        case SmallKind::kMonitor: {
            const float w = std::min(rng.UniformF(0.45f, 0.65f), max.x());
            const float h = rng.UniformF(0.28f, 0.38f);
            const float lift = rng.UniformF(0.08f, 0.14f);
            const Material dark = DarkMaterial(rng);
            a.Box(BoxAt(0, -0.03f, 0.1f, 0.08f, 0.0f, 0.015f), dark);
            a.Box(BoxAt(0, -0.03f, 0.025f, 0.015f, 0.015f, lift + 0.05f), dark);
            Screen(w, h, lift, 0.03f, rng, a, b);
            break;
        }
        case SmallKind::kLaptop: {
            const float w = rng.UniformF(0.3f, 0.38f);
            const float d = rng.UniformF(0.22f, 0.26f);
            const Material m = rng.Bernoulli(0.5) ? MetalMaterial(rng) : DarkMaterial(rng);
            a.Box(BoxAt(0, 0, 0.5f * w, 0.5f * d, 0.0f, 0.02f), m);
            a.Box(BoxOf(-0.5f * w, -0.5f * d, 0.02f, 0.5f * w, -0.5f * d + 0.012f, 0.02f + d), m);
            break;
        }
        case SmallKind::kTv:
        case SmallKind::kWallTv: {
            const float w = std::min(rng.UniformF(0.8f, 1.4f), max.x());
            const bool stand = kind == SmallKind::kTv;
            const Material dark = DarkMaterial(rng);
            if (stand) {
                a.Box(BoxAt(0, 0, 0.15f, 0.1f, 0.0f, 0.02f), dark);
                a.Box(BoxAt(0, -0.02f, 0.04f, 0.015f, 0.02f, 0.1f), dark);
            }
            Screen(w, 0.58f * w, stand ? 0.08f : 0.0f, stand ? 0.05f : 0.04f, rng, a, b);
            break;
        }
        case SmallKind::kMicrowave: {
            const float w = rng.UniformF(0.45f, 0.55f);
            const float d = rng.UniformF(0.33f, 0.4f);
            const float h = rng.UniformF(0.26f, 0.32f);
            const Material body = rng.Bernoulli(0.5) ? WhiteMaterial(rng) : MetalMaterial(rng);
            Material glass = GlassMaterial(rng);
            glass.albedo = Vector3f(0.12f, 0.13f, 0.15f);
            a.Box(BoxAt(0, -0.005f, 0.5f * w, 0.5f * d - 0.005f, 0.0f, h), body);
            b.Box(BoxOf(-0.5f * w + 0.03f, 0.5f * d - 0.01f, 0.03f, 0.2f * w, 0.5f * d, h - 0.03f),
                  glass, kFaceYNeg);
            break;
        }
        default:
            break;
    }
}

void OnTopSmall(SmallKind kind, const Vector3f& max, Rng& rng, MeshBuilder& a, MeshBuilder& b,
                float cell_m) {
    switch (kind) {
        case SmallKind::kVase: {
            const float h = std::min(rng.UniformF(0.15f, 0.4f), max.z());
            const float r = std::min(rng.UniformF(0.05f, 0.1f), 0.5f * max.x());
            const double c = rng.Uniform();
            const Material m = c < 0.5   ? AccentMaterial(rng)
                               : c < 0.8 ? WhiteMaterial(rng)
                                         : GlassMaterial(rng);
            a.Frustum(Vector3f::Zero(), Vector3f(0, 0, 0.6f * h), Round(0.7f * r), Round(r), m,
                      true, false);
            a.Frustum(Vector3f(0, 0, 0.6f * h), Vector3f(0, 0, h), Round(r), Round(0.5f * r), m,
                      false, true);
            break;
        }
        case SmallKind::kBox: {
            const float w = std::min(rng.UniformF(0.15f, 0.45f), max.x());
            const float d = std::min(rng.UniformF(0.15f, 0.4f), max.y());
            const float h = std::min(rng.UniformF(0.08f, 0.35f), max.z());
            const Material m = rng.Bernoulli(0.5) ? Cardboard(rng) : AccentMaterial(rng);
            a.Box(BoxAt(0, 0, 0.5f * w, 0.5f * d, 0.0f, h - 0.02f), m);
            a.Box(BoxAt(0, 0, 0.5f * w + 0.005f, 0.5f * d + 0.005f, h - 0.02f, h), m);
            break;
        }
        case SmallKind::kBooks:
            Books(max, rng, a, cell_m);
            break;
        case SmallKind::kBottle: {
            const float r = rng.UniformF(0.03f, 0.045f);
            const float h = std::min(rng.UniformF(0.18f, 0.3f), max.z());
            const Material m = rng.Bernoulli(0.5) ? GlassMaterial(rng) : AccentMaterial(rng);
            a.Cylinder(Vector3f::Zero(), Vector3f(0, 0, 0.65f * h), r, m);
            a.Frustum(Vector3f(0, 0, 0.65f * h), Vector3f(0, 0, 0.9f * h), Round(r),
                      Round(0.35f * r), m, false, false);
            b.Cylinder(Vector3f(0, 0, 0.9f * h), Vector3f(0, 0, h), 0.36f * r, DarkMaterial(rng));
            break;
        }
        case SmallKind::kMonitor:
        case SmallKind::kLaptop:
        case SmallKind::kTv:
        case SmallKind::kWallTv:
        case SmallKind::kMicrowave:
            Electronics(kind, max, rng, a, b);
            break;
        case SmallKind::kKettle: {
            const float r = rng.UniformF(0.07f, 0.09f);
            const float h = rng.UniformF(0.18f, 0.24f);
            const Material m = rng.Bernoulli(0.5) ? MetalMaterial(rng) : AccentMaterial(rng);
            a.Frustum(Vector3f::Zero(), Vector3f(0, 0, h), Round(r), Round(0.75f * r), m);
            b.Box(BoxOf(r - 0.01f, -0.012f, 0.3f * h, r + 0.035f, 0.012f, 0.95f * h), m);
            break;
        }
        case SmallKind::kBowl: {
            const float r = std::min(rng.UniformF(0.08f, 0.15f), 0.5f * max.x());
            const float depth = rng.UniformF(0.05f, 0.08f);
            const Material m = rng.Bernoulli(0.5) ? WhiteMaterial(rng) : AccentMaterial(rng);
            a.Basin(Vector3f(0, 0, depth + 0.008f), Round(r), depth, 0.008f, m, m);
            break;
        }
        default:
            break;
    }
}

void FloorSmall(SmallKind kind, Rng& rng, MeshBuilder& a, MeshBuilder& b, Draft& d) {
    switch (kind) {
        case SmallKind::kTrashCan: {
            const float r = rng.UniformF(0.12f, 0.18f);
            const float h = rng.UniformF(0.3f, 0.5f);
            const Material m = rng.Bernoulli(0.5) ? MetalMaterial(rng) : AccentMaterial(rng);
            a.Basin(Vector3f(0, 0, h), Round(r), h - 0.012f, 0.012f, m, m);
            break;
        }
        case SmallKind::kBasket: {
            const float hx = 0.5f * rng.UniformF(0.35f, 0.5f);
            const float hy = 0.5f * rng.UniformF(0.3f, 0.4f);
            const float h = rng.UniformF(0.3f, 0.55f);
            Material m = WoodMaterial(rng);
            m.contrast = 0.35f;
            const float t = 0.015f;
            a.Box(BoxAt(0, 0, hx, hy, 0.0f, t), m);
            a.Box(BoxOf(-hx, -hy, t, -hx + t, hy, h), m);
            a.Box(BoxOf(hx - t, -hy, t, hx, hy, h), m);
            a.Box(BoxOf(-hx + t, -hy, t, hx - t, -hy + t, h), m);
            a.Box(BoxOf(-hx + t, hy - t, t, hx - t, hy, h), m);
            break;
        }
        case SmallKind::kOttoman: {
            const float h = rng.UniformF(0.35f, 0.45f);
            const float r = rng.UniformF(0.2f, 0.3f);
            const Material m = FabricMaterial(rng);
            if (rng.Bernoulli(0.5)) {
                a.Cylinder(Vector3f::Zero(), Vector3f(0, 0, h), r, m);
            } else {
                a.Box(BoxAt(0, 0, r, r, 0.0f, h), m);
            }
            break;
        }
        case SmallKind::kNightstand: {
            const float hx = 0.5f * rng.UniformF(0.4f, 0.55f);
            const float hy = 0.5f * rng.UniformF(0.35f, 0.45f);
            const float h = rng.UniformF(0.45f, 0.62f);
            const int drawers = rng.UniformInt(1, 2);
            const Material m = BodyMaterial(rng, 0.65);
            const Material knob = rng.Bernoulli(0.5) ? MetalMaterial(rng) : DarkMaterial(rng);
            a.Box(BoxOf(-hx, -hy, 0.0f, hx, hy - 0.02f, h), m);
            const float fh = (h - 0.06f) / static_cast<float>(drawers);
            for (int i = 0; i < drawers; ++i) {
                const float z0 = h - 0.03f - fh * static_cast<float>(i + 1);
                a.Box(BoxOf(-hx + 0.02f, hy - 0.02f, z0 + 0.004f, hx - 0.02f, hy, z0 + fh - 0.004f),
                      m);
                b.Cylinder(Vector3f(0, hy, z0 + 0.5f * fh),
                           Vector3f(0, hy + 0.025f, z0 + 0.5f * fh), 0.013f, knob);
            }
            d.surfaces.push_back({Eigen::AlignedBox2f(Vector2f(-hx + 0.03f, -hy + 0.03f),
                                                      Vector2f(hx - 0.03f, hy - 0.03f)),
                                  h, 0.6f});
            break;
        }
        default:
            break;
    }
}

}  // namespace

bool FacesFront(SmallKind kind) {
    return kind == SmallKind::kMonitor || kind == SmallKind::kLaptop || kind == SmallKind::kTv ||
           kind == SmallKind::kBooks || kind == SmallKind::kMicrowave;
}

Draft BuildSmall(SmallKind kind, const Vector3f& max_m, Rng& rng, float cell_m) {
    Draft d;
    d.class_id = cls::kOtherFurniture;
    MeshBuilder a(cell_m), b(cell_m);
    switch (kind) {
        case SmallKind::kLamp:
        case SmallKind::kFloorLamp:
            Lamp(max_m, kind == SmallKind::kFloorLamp, rng, a, b);
            d.Add("base", a);
            d.Add("shade", b);
            return d;
        case SmallKind::kPlant:
        case SmallKind::kFloorPlant:
            Plant(max_m, kind == SmallKind::kFloorPlant, rng, a, b);
            d.Add("pot", a);
            d.Add("leaves", b);
            return d;
        case SmallKind::kClock: {
            const float r = rng.UniformF(0.12f, 0.2f);
            const Material rim = rng.Bernoulli(0.5) ? DarkMaterial(rng) : WoodMaterial(rng);
            const Material face = WhiteMaterial(rng);
            a.Cylinder(Vector3f(0, -0.02f, r), Vector3f(0, 0.02f, r), r, rim);
            b.Cylinder(Vector3f(0, 0.02f, r), Vector3f(0, 0.025f, r), 0.88f * r, face);
            d.Add("rim", a);
            d.Add("face", b);
            return d;
        }
        case SmallKind::kTrashCan:
        case SmallKind::kBasket:
        case SmallKind::kOttoman:
        case SmallKind::kNightstand:
            FloorSmall(kind, rng, a, b, d);
            break;
        default:
            OnTopSmall(kind, max_m, rng, a, b, cell_m);
            break;
    }
    d.Add("body", a);
    d.Add("detail", b);
    return d;
}

}  // namespace sgf::synth
