#pragma once
/// Helpers shared by the furniture builders (internal to engine/synth).

#include "engine/synth/furniture.h"

namespace sgf::synth {

/// Four legs of square (or round) section `size_m` with outer faces at +-hx, +-hy, z0..z1.
void AddLegs(MeshBuilder& b, float hx, float hy, float size_m, float z0, float z1, bool round,
             const Material& m);
/// A body colour: wood with probability `wood_share`, else white or dark evenly.
Material BodyMaterial(Rng& rng, double wood_share);

/// Sizes of an upholstered seat (sofa or armchair), metres.
struct UpholsteredSize {
    float w = 2.0f, d = 0.9f, h = 0.85f;  ///< overall
    float seat_h = 0.43f;                 ///< top of the seat cushions
    float arm_w = 0.15f, arm_h = 0.62f;   ///< arm width (0: no arms) and height
    float back_t = 0.2f;                  ///< back thickness
    float feet_h = 0.08f;
    int seats = 3;  ///< seat cushions
};
/// Feet + base + seat cushions + back + arms, and "cushion" anchors against the back.
void Upholstered(const UpholsteredSize& s, Rng& rng, float cell_m, Draft& d);

/// A slab [x0,x1] x [y0,y1] x [z0,z1] with the rectangular hole `hole` (xy) cut out, as boxes.
void SlabWithHole(MeshBuilder& b, const Eigen::AlignedBox3f& slab, const Eigen::AlignedBox2f& hole,
                  const Material& m);

}  // namespace sgf::synth
