#pragma once
/// Surface materials for the scene generator: a base albedo with a simple procedural texture
/// (wood grain, planks, tiles, fabric, paint), evaluated per vertex. Colours are albedo (unlit).
/// Shared palettes make several classes carry the same colours (wood for tables, desks,
/// cabinets, shelves and doors; white for walls, cabinets, toilets, sinks, tubs and fridges).

#include <cstdint>

#include <Eigen/Core>

#include "engine/core/image.h"

namespace sgf::synth {

class Rng;

/// Procedural texture kinds.
enum class Texture { kPlain, kPaint, kWood, kPlanks, kTiles, kFabric, kCanvas, kGlass, kMetal };

/// An albedo with a texture. Evaluated in the local frame of the object being built.
struct Material {
    Eigen::Vector3f albedo = Eigen::Vector3f(0.7f, 0.7f, 0.7f);   ///< base colour, [0,1] RGB
    Eigen::Vector3f albedo2 = Eigen::Vector3f(0.7f, 0.7f, 0.7f);  ///< tiles checker, canvas
    Texture texture = Texture::kPlain;
    float scale_m = 0.2f;    ///< grain period, plank width or tile size, metres
    float contrast = 0.06f;  ///< relative brightness variation, [0,1]
    std::uint32_t seed = 0;  ///< noise seed, so two objects of one material differ
};

/// The albedo of `material` at `p_m` (local frame, metres), as 8-bit RGB.
Rgb8 AlbedoAt(const Material& material, const Eigen::Vector3f& p_m);

/// Wood tones shared by tables, desks, chairs, cabinets, shelves, doors and floors.
Material WoodMaterial(Rng& rng);
/// Whites and off-whites shared by walls, cabinets, fridges and sanitary ware.
Material WhiteMaterial(Rng& rng);
/// Upholstery colours (sofas, beds, chairs, curtains, pillows).
Material FabricMaterial(Rng& rng);
/// Black and dark-grey plastics and lacquers.
Material DarkMaterial(Rng& rng);
/// Steel, aluminium and brass.
Material MetalMaterial(Rng& rng);
/// A furniture body: wood (60 %), white (25 %) or dark (15 %).
Material FurnitureMaterial(Rng& rng);
/// Wall paint: whites, beige, pale blue, green, grey, peach.
Material WallPaint(Rng& rng);
/// Floor: planks, tiles or carpet; `wet` rooms (kitchen, bathroom) prefer tiles.
Material FloorMaterial(Rng& rng, bool wet);
/// Worktop: stone-like speckle or wood.
Material WorktopMaterial(Rng& rng);
/// Window glass, bluish grey.
Material GlassMaterial(Rng& rng);
/// A picture canvas: two random colours in soft blobs.
Material CanvasMaterial(Rng& rng);
/// Any of a set of bright object colours (books, boxes, vases).
Material AccentMaterial(Rng& rng);
/// Foliage green.
Material PlantMaterial(Rng& rng);

}  // namespace sgf::synth
