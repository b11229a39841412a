#include "engine/synth/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/io/image_io.h"
#include "engine/synth/stats.h"

namespace sgf::synth {
namespace {

namespace fs = std::filesystem;

std::uint8_t Unit(double v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v * 255.0), 0L, 255L));
}

int SceneFrames(const fs::path& scene) {
    const std::string text = io::ReadTextFile((scene / "scene.json").string());
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded()) {
        throw InputError((scene / "scene.json").string(), std::nullopt, "malformed JSON");
    }
    return j.value("frames", 0);
}

// Area-average downscale of colour; nearest-neighbour of the other images keeps their values.
ColorImage ShrinkColor(const ColorImage& in, int w, int h) {
    ColorImage out(w, h);
    for (int y = 0; y < h; ++y) {
        const int y0 = y * in.height() / h, y1 = std::max(y0 + 1, (y + 1) * in.height() / h);
        for (int x = 0; x < w; ++x) {
            const int x0 = x * in.width() / w, x1 = std::max(x0 + 1, (x + 1) * in.width() / w);
            int acc[3] = {0, 0, 0}, n = 0;
            for (int sy = y0; sy < y1; ++sy) {
                for (int sx = x0; sx < x1; ++sx, ++n) {
                    const Rgb8 p = in.at(sx, sy);
                    acc[0] += p.r;
                    acc[1] += p.g;
                    acc[2] += p.b;
                }
            }
            out.at(x, y) = {static_cast<std::uint8_t>(acc[0] / n),
                            static_cast<std::uint8_t>(acc[1] / n),
                            static_cast<std::uint8_t>(acc[2] / n)};
        }
    }
    return out;
}

template <typename F>
ColorImage MapNearest(const Image<std::uint16_t>& in, int w, int h, F color_of) {
    ColorImage out(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            out.at(x, y) = color_of(
                in.at((2 * x + 1) * in.width() / (2 * w), (2 * y + 1) * in.height() / (2 * h)));
        }
    }
    return out;
}

void Paste(const ColorImage& src, int x0, int y0, ColorImage* dst) {
    for (int y = 0; y < src.height(); ++y) {
        for (int x = 0; x < src.width(); ++x) dst->at(x0 + x, y0 + y) = src.at(x, y);
    }
}

}  // namespace

Rgb8 Turbo(float t) {
    const double x = std::clamp(static_cast<double>(t), 0.0, 1.0);
    const double r =
        0.13572138 +
        x * (4.61539260 +
             x * (-42.66032258 + x * (132.13108234 + x * (-152.94239396 + x * 59.28637943))));
    const double g =
        0.09140261 + x * (2.19418839 + x * (4.84296658 + x * (-14.18503333 +
                                                              x * (4.27729857 + x * 2.82956604))));
    const double b =
        0.10667330 +
        x * (12.64194608 +
             x * (-60.58204836 + x * (110.36276771 + x * (-89.90310912 + x * 27.34824973))));
    return {Unit(r), Unit(g), Unit(b)};
}

Rgb8 InstanceColor(std::uint32_t id) {
    if (id == 0) return {0, 0, 0};
    std::uint32_t h = id * 2654435761u;
    h ^= h >> 15;
    h *= 2246822519u;
    h ^= h >> 13;
    // Keep every channel away from black so small objects stay visible.
    return {static_cast<std::uint8_t>(64 + (h & 0xbf)),
            static_cast<std::uint8_t>(64 + ((h >> 8) & 0xbf)),
            static_cast<std::uint8_t>(64 + ((h >> 16) & 0xbf))};
}

ColorImage MakeContactSheet(const std::string& dir, const ContactSheetParams& params) {
    SGF_ASSERT(params.max_scenes > 0 && params.per_scene > 0 && params.thumb_width > 0);
    std::vector<std::pair<fs::path, int>> scenes;
    for (const std::string& s : ListSceneFolders(dir)) {
        const int frames = SceneFrames(s);
        if (frames > 0) scenes.emplace_back(s, frames);
        if (static_cast<int>(scenes.size()) == params.max_scenes) break;
    }
    if (scenes.empty()) throw InputError(dir, std::nullopt, "no scene with frames");
    const fs::path first = scenes.front().first;
    const ColorImage probe = io::ReadColorImage((first / "color" / "0.jpg").string(), 0);
    const int tw = params.thumb_width;
    const int th = std::max(1, tw * probe.height() / probe.width());
    const int g = params.gap_px;
    const int cell_w = 3 * tw;
    ColorImage sheet(g + params.per_scene * (cell_w + g),
                     g + static_cast<int>(scenes.size()) * (th + g), Rgb8{24, 26, 32});
    const float range = std::max(1e-3f, params.depth_max_m - params.depth_min_m);
    for (std::size_t row = 0; row < scenes.size(); ++row) {
        const auto& [path, frames] = scenes[row];
        for (int k = 0; k < params.per_scene; ++k) {
            const int f = params.per_scene == 1 ? 0 : k * (frames - 1) / (params.per_scene - 1);
            const std::string n = std::to_string(f);
            const ColorImage color =
                io::ReadColorImage((path / "color" / (n + ".jpg")).string(), f);
            const auto depth = io::ReadDepthImage16((path / "depth" / (n + ".png")).string(), f);
            const auto ids =
                io::ReadDepthImage16((path / "gt" / "instance" / (n + ".png")).string(), f);
            const int x0 = g + k * (cell_w + g), y0 = g + static_cast<int>(row) * (th + g);
            Paste(ShrinkColor(color, tw, th), x0, y0, &sheet);
            Paste(MapNearest(depth, tw, th,
                             [&](std::uint16_t mm) {
                                 return mm == 0 ? Rgb8{0, 0, 0}
                                                : Turbo((mm * 0.001f - params.depth_min_m) / range);
                             }),
                  x0 + tw, y0, &sheet);
            Paste(MapNearest(ids, tw, th, [](std::uint16_t id) { return InstanceColor(id); }),
                  x0 + 2 * tw, y0, &sheet);
        }
    }
    return sheet;
}

}  // namespace sgf::synth
