#include "engine/synth/material.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "engine/synth/random.h"

namespace sgf::synth {
namespace {

using Eigen::Vector3f;

// ---------------------------------------------------------------------------------------------
// Noise: integer hashing only, so colours are identical with every compiler and library.

std::uint32_t Hash(int x, int y, int z, std::uint32_t seed) {
    std::uint64_t h = 0x9E3779B97F4A7C15ull ^ (static_cast<std::uint64_t>(seed) << 32);
    h ^= static_cast<std::uint32_t>(x) * 0xBF58476D1CE4E5B9ull;
    h = (h ^ (h >> 29)) * 0x94D049BB133111EBull;
    h ^= static_cast<std::uint32_t>(y) * 0xD6E8FEB86659FD93ull;
    h = (h ^ (h >> 31)) * 0xBF58476D1CE4E5B9ull;
    h ^= static_cast<std::uint32_t>(z) * 0x9E3779B97F4A7C15ull;
    h = (h ^ (h >> 30)) * 0x94D049BB133111EBull;
    return static_cast<std::uint32_t>(h >> 32);
}

float Hash01(int x, int y, int z, std::uint32_t seed) {
    return static_cast<float>(Hash(x, y, z, seed) >> 8) * (1.0f / 16777216.0f);
}

int Floor(float v) { return static_cast<int>(std::floor(v)); }

/// White-ish noise on cells of `cell_m`.
float CellNoise(const Vector3f& p, float cell_m, std::uint32_t seed) {
    return Hash01(Floor(p.x() / cell_m), Floor(p.y() / cell_m), Floor(p.z() / cell_m), seed);
}

float Smooth(float t) { return t * t * (3.0f - 2.0f * t); }

/// Smooth value noise in [0,1); `q` in lattice units.
float ValueNoise(const Vector3f& q, std::uint32_t seed) {
    const int ix = Floor(q.x()), iy = Floor(q.y()), iz = Floor(q.z());
    const float fx = Smooth(q.x() - static_cast<float>(ix));
    const float fy = Smooth(q.y() - static_cast<float>(iy));
    const float fz = Smooth(q.z() - static_cast<float>(iz));
    float c[2][2];
    for (int dz = 0; dz < 2; ++dz) {
        for (int dy = 0; dy < 2; ++dy) {
            const float a = Hash01(ix, iy + dy, iz + dz, seed);
            const float b = Hash01(ix + 1, iy + dy, iz + dz, seed);
            c[dz][dy] = a + (b - a) * fx;
        }
    }
    const float lo = c[0][0] + (c[0][1] - c[0][0]) * fy;
    const float hi = c[1][0] + (c[1][1] - c[1][0]) * fy;
    return lo + (hi - lo) * fz;
}

std::uint8_t ToByte(float v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

/// Wood grain: stripes across local y/z, warped by low-frequency noise, in [0,1].
float Grain(const Vector3f& p, float period_m, std::uint32_t seed) {
    const Vector3f q(p.x() / 0.6f, p.y() / 0.15f, p.z() / 0.15f);
    const float g = (p.y() + 0.6f * p.z()) / period_m + 1.8f * ValueNoise(q, seed);
    return std::fabs(2.0f * (g - std::floor(g)) - 1.0f);
}

float Brightness(const Material& m, const Vector3f& p, Vector3f* colour) {
    const float k = m.contrast;
    const std::uint32_t s = m.seed;
    switch (m.texture) {
        case Texture::kPlain:
            return 1.0f + k * (CellNoise(p, 0.05f, s) - 0.5f);
        case Texture::kPaint:
            return 1.0f + k * (ValueNoise(p / 0.7f, s) - 0.5f) +
                   0.3f * k * (CellNoise(p, 0.04f, s + 1) - 0.5f);
        case Texture::kWood:
            return 1.0f - k * Grain(p, m.scale_m, s) + 0.3f * k * (CellNoise(p, 0.03f, s) - 0.5f);
        case Texture::kPlanks: {
            const int row = Floor(p.y() / m.scale_m);
            const float length_m = 7.0f * m.scale_m;
            const float shift = Hash01(row, 0, 0, s) * length_m;
            const int col = Floor((p.x() + shift) / length_m);
            return 1.0f + 1.6f * k * (Hash01(row, col, 1, s) - 0.5f) -
                   0.35f * k * Grain(p, 0.05f, s + row);
        }
        case Texture::kTiles: {
            const int i = Floor(p.x() / m.scale_m), j = Floor(p.y() / m.scale_m);
            const int l = Floor(p.z() / m.scale_m);
            if (((i + j + l) & 1) != 0) *colour = m.albedo2;
            return 1.0f + k * (Hash01(i, j, l, s) - 0.5f);
        }
        case Texture::kFabric:
            return 1.0f + k * (CellNoise(p, 0.015f, s) - 0.5f) +
                   0.6f * k * (ValueNoise(p / 0.25f, s + 7) - 0.5f);
        case Texture::kCanvas: {
            const float t = Smooth(ValueNoise(p / m.scale_m, s));
            *colour = m.albedo + (m.albedo2 - m.albedo) * t;
            return 1.0f + k * (ValueNoise(p / (0.3f * m.scale_m), s + 3) - 0.5f);
        }
        case Texture::kGlass:
        case Texture::kMetal:
            return 1.0f + k * (ValueNoise(p / 0.35f, s) - 0.5f);
    }
    return 1.0f;
}

Vector3f Pick(Rng& rng, const Vector3f* colours, int count) {
    const Vector3f base = colours[rng.UniformInt(0, count - 1)];
    // A small per-object tint keeps equal palettes from being exactly equal.
    const float tint = rng.UniformF(0.94f, 1.06f);
    return (base * tint).cwiseMin(Vector3f::Ones());
}

template <std::size_t N>
Material Make(Rng& rng, const std::array<Vector3f, N>& colours, Texture texture, float contrast,
              float scale_m) {
    Material m;
    m.albedo = Pick(rng, colours.data(), static_cast<int>(N));
    m.albedo2 = m.albedo;
    m.texture = texture;
    m.contrast = contrast;
    m.scale_m = scale_m;
    m.seed = static_cast<std::uint32_t>(rng.NextU64());
    return m;
}

const std::array<Vector3f, 6> kWoods = {
    Vector3f(0.78f, 0.62f, 0.44f), Vector3f(0.62f, 0.44f, 0.30f), Vector3f(0.45f, 0.30f, 0.20f),
    Vector3f(0.86f, 0.74f, 0.56f), Vector3f(0.34f, 0.24f, 0.17f), Vector3f(0.70f, 0.52f, 0.36f)};
const std::array<Vector3f, 4> kWhites = {
    Vector3f(0.93f, 0.93f, 0.91f), Vector3f(0.90f, 0.88f, 0.83f), Vector3f(0.85f, 0.86f, 0.87f),
    Vector3f(0.95f, 0.94f, 0.90f)};
const std::array<Vector3f, 9> kFabrics = {
    Vector3f(0.28f, 0.36f, 0.55f), Vector3f(0.55f, 0.22f, 0.22f), Vector3f(0.33f, 0.47f, 0.33f),
    Vector3f(0.78f, 0.72f, 0.60f), Vector3f(0.50f, 0.50f, 0.52f), Vector3f(0.28f, 0.28f, 0.30f),
    Vector3f(0.75f, 0.60f, 0.25f), Vector3f(0.20f, 0.45f, 0.48f), Vector3f(0.40f, 0.27f, 0.18f)};
const std::array<Vector3f, 3> kDarks = {
    Vector3f(0.12f, 0.12f, 0.13f), Vector3f(0.25f, 0.25f, 0.27f), Vector3f(0.38f, 0.38f, 0.40f)};
const std::array<Vector3f, 3> kMetals = {
    Vector3f(0.72f, 0.73f, 0.75f), Vector3f(0.55f, 0.56f, 0.58f), Vector3f(0.80f, 0.70f, 0.45f)};
const std::array<Vector3f, 9> kPaints = {
    Vector3f(0.93f, 0.93f, 0.91f), Vector3f(0.90f, 0.88f, 0.83f), Vector3f(0.95f, 0.94f, 0.90f),
    Vector3f(0.88f, 0.84f, 0.74f), Vector3f(0.78f, 0.84f, 0.88f), Vector3f(0.80f, 0.86f, 0.78f),
    Vector3f(0.80f, 0.80f, 0.80f), Vector3f(0.90f, 0.80f, 0.75f), Vector3f(0.85f, 0.86f, 0.87f)};
const std::array<Vector3f, 10> kAccents = {
    Vector3f(0.80f, 0.20f, 0.15f), Vector3f(0.15f, 0.35f, 0.70f), Vector3f(0.90f, 0.75f, 0.20f),
    Vector3f(0.20f, 0.55f, 0.30f), Vector3f(0.55f, 0.25f, 0.55f), Vector3f(0.95f, 0.55f, 0.20f),
    Vector3f(0.60f, 0.45f, 0.30f), Vector3f(0.15f, 0.15f, 0.18f), Vector3f(0.85f, 0.85f, 0.80f),
    Vector3f(0.30f, 0.60f, 0.65f)};
const std::array<Vector3f, 3> kGreens = {
    Vector3f(0.20f, 0.42f, 0.18f), Vector3f(0.30f, 0.52f, 0.22f), Vector3f(0.16f, 0.33f, 0.20f)};
const std::array<Vector3f, 4> kStones = {
    Vector3f(0.55f, 0.55f, 0.55f), Vector3f(0.20f, 0.20f, 0.22f), Vector3f(0.88f, 0.87f, 0.84f),
    Vector3f(0.70f, 0.64f, 0.55f)};

}  // namespace

Rgb8 AlbedoAt(const Material& material, const Vector3f& p_m) {
    Vector3f colour = material.albedo;
    const float v = Brightness(material, p_m, &colour);
    return Rgb8{ToByte(colour.x() * v), ToByte(colour.y() * v), ToByte(colour.z() * v)};
}

// Draws happen one per statement: the order of evaluating function arguments is unspecified.
Material WoodMaterial(Rng& rng) {
    const float contrast = rng.UniformF(0.12f, 0.25f);
    const float period_m = rng.UniformF(0.02f, 0.05f);
    return Make(rng, kWoods, Texture::kWood, contrast, period_m);
}
Material WhiteMaterial(Rng& rng) { return Make(rng, kWhites, Texture::kPlain, 0.03f, 0.1f); }
Material FabricMaterial(Rng& rng) { return Make(rng, kFabrics, Texture::kFabric, 0.14f, 0.1f); }
Material DarkMaterial(Rng& rng) { return Make(rng, kDarks, Texture::kPlain, 0.06f, 0.1f); }
Material MetalMaterial(Rng& rng) { return Make(rng, kMetals, Texture::kMetal, 0.12f, 0.1f); }
Material AccentMaterial(Rng& rng) { return Make(rng, kAccents, Texture::kPlain, 0.05f, 0.1f); }
Material PlantMaterial(Rng& rng) { return Make(rng, kGreens, Texture::kFabric, 0.35f, 0.1f); }
Material GlassMaterial(Rng& rng) {
    const std::array<Vector3f, 2> glass = {Vector3f(0.55f, 0.65f, 0.70f),
                                           Vector3f(0.45f, 0.55f, 0.58f)};
    return Make(rng, glass, Texture::kGlass, 0.15f, 0.1f);
}

Material FurnitureMaterial(Rng& rng) {
    const double u = rng.Uniform();
    if (u < 0.6) return WoodMaterial(rng);
    if (u < 0.85) return WhiteMaterial(rng);
    return DarkMaterial(rng);
}

Material WallPaint(Rng& rng) { return Make(rng, kPaints, Texture::kPaint, 0.05f, 0.1f); }

Material FloorMaterial(Rng& rng, bool wet) {
    const double u = rng.Uniform();
    if (u < (wet ? 0.8 : 0.15)) {
        const float tile_m = rng.UniformF(0.25f, 0.6f);
        Material m = Make(rng, kStones, Texture::kTiles, 0.08f, tile_m);
        const std::array<Vector3f, 3> second = {m.albedo, m.albedo * 0.85f,
                                                Vector3f(0.92f, 0.92f, 0.9f)};
        m.albedo2 = second[static_cast<std::size_t>(rng.UniformInt(0, 2))];
        return m;
    }
    if (u < (wet ? 0.95 : 0.75)) {
        const float plank_m = rng.UniformF(0.12f, 0.22f);
        return Make(rng, kWoods, Texture::kPlanks, 0.16f, plank_m);
    }
    return Make(rng, kFabrics, Texture::kFabric, 0.1f, 0.1f);  // carpet
}

Material WorktopMaterial(Rng& rng) {
    if (rng.Bernoulli(0.25)) return WoodMaterial(rng);
    return Make(rng, kStones, Texture::kPlain, 0.18f, 0.1f);
}

Material CanvasMaterial(Rng& rng) {
    const float blob_m = rng.UniformF(0.08f, 0.3f);
    Material m = Make(rng, kAccents, Texture::kCanvas, 0.2f, blob_m);
    m.albedo2 = Pick(rng, kAccents.data(), static_cast<int>(kAccents.size()));
    return m;
}

}  // namespace sgf::synth
