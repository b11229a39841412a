#pragma once
/// A contact sheet of a written dataset: one row per scene, each a few frames shown as
/// colour | depth (turbo colour map) | instances (a random colour per id).

#include <cstdint>
#include <string>

#include "engine/core/image.h"

namespace sgf::synth {

/// Layout of the sheet.
struct ContactSheetParams {
    int max_scenes = 4;        ///< rows: the first scenes with frames, count
    int per_scene = 3;         ///< frames per row, evenly spread over the sequence, count
    int thumb_width = 256;     ///< width of one picture, pixels (height keeps the aspect ratio)
    int gap_px = 6;            ///< space between frames and rows, pixels
    float depth_min_m = 0.4f;  ///< depth colour map range, metres
    float depth_max_m = 5.0f;
};

/// Turbo colour map (Mikhailov 2019, polynomial fit) of `t` in [0, 1].
Rgb8 Turbo(float t);
/// A bright colour for instance `id` (black for 0), the same in every frame.
Rgb8 InstanceColor(std::uint32_t id);

/// Builds the sheet from the scenes under `dir` (as written by WriteSceneFolder). Throws
/// InputError when no scene there has frames or a frame cannot be read.
ColorImage MakeContactSheet(const std::string& dir, const ContactSheetParams& params = {});

}  // namespace sgf::synth
