#pragma once
/// Projective association of frame pixels with map surfels through an index map, weighted
/// fusion, and new surfels for unexplained pixels.

#include <cstdint>
#include <vector>

#include "engine/core/image.h"
#include "engine/recon/frame_geometry.h"
#include "engine/recon/recon_params.h"
#include "engine/recon/surfel_map.h"

namespace sgf::recon {

/// What one frame did to the map.
struct FusionStats {
    int associated_px = 0;     ///< pixels fused into an existing surfel
    int covered_px = 0;        ///< pixels on a neighbouring surfel's disk (no fusion, no new)
    int new_surfels = 0;       ///< surfels created for unexplained pixels
    int removed_surfels = 0;   ///< unstable surfels removed after the timeout
    int splatted_surfels = 0;  ///< surfels that landed in the index map (in view, facing)
};

/// Per working-level pixel: the surfel it was fused into or created, and how.
struct PixelSurfels {
    Image<std::int32_t> surfel;   ///< surfel index, -1 = none (no depth or normal); a covered
                                  ///< pixel (FusionParams::cover_radius_ratio) has the surfel
                                  ///< whose disk it lies on
    Image<std::uint8_t> is_new;   ///< 1 = surfel created by this frame
    Image<std::uint8_t> covered;  ///< 1 = covered: `surfel` was neither fused nor created
};

/// Associates and fuses one frame at a time. Owns the index map (no per-frame allocation).
class SurfelFusion {
public:
    explicit SurfelFusion(const FusionParams& params) : params_(params) {}
    /// Removes stale surfels, associates every usable pixel of `g` with `map`, fuses or creates
    /// surfels, and records per pixel which surfel it touched. `frame` is the frame counter.
    FusionStats Process(const FrameGeometry& g, std::int32_t frame, SurfelMap* map,
                        PixelSurfels* pixels);

private:
    int Splat(const FrameGeometry& g, const SurfelMap& map);
    std::int32_t FindMatch(const FrameGeometry& g, const SurfelMap& map, int x, int y) const;
    /// A surfel landing in the cells of the 8 pixels around (x, y) whose disk holds the pixel's
    /// point (FusionParams::cover_radius_ratio), -1 when none.
    std::int32_t FindCover(const FrameGeometry& g, const SurfelMap& map, int x, int y,
                           float radius) const;

    FusionParams params_;
    int index_width_ = 0, index_height_ = 0;
    std::vector<std::uint64_t> index_;  ///< (float bits of camera z << 32) | surfel, min wins
    std::vector<std::uint8_t> chunk_visible_;  ///< per map chunk: may project into the index
};

}  // namespace sgf::recon
