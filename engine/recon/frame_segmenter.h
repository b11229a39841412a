#pragma once
/// Geometric segmentation of one frame at the working level (Tateno et al. 2015, Sec. III-A):
/// edges from normal discontinuity, concavity and depth discontinuity, region growing over the
/// non-edge pixels, small regions dropped.

#include <cstdint>
#include <vector>

#include "engine/core/image.h"
#include "engine/recon/frame_geometry.h"
#include "engine/recon/recon_params.h"

namespace sgf::recon {

/// Segments frames into regions 1..N (0 = unlabelled). Owns its buffers.
class FrameSegmenter {
public:
    explicit FrameSegmenter(const SegmentationParams& params) : params_(params) {}
    /// Labels every pixel of `geometry` with its region in `labels` (resized as needed) and
    /// returns the number of regions N; regions are numbered 1..N, largest first is not implied.
    int Segment(const FrameGeometry& geometry, Image<int>* labels);
    /// 1 where the last frame had a geometric edge, else 0.
    const Image<std::uint8_t>& edges() const { return edges_; }
    /// Pixels per region of the last frame after edge filling, index = region (index 0 unused).
    const std::vector<int>& region_sizes() const { return region_sizes_; }

private:
    void ComputeEdges(const FrameGeometry& g);
    int GrowRegions(const FrameGeometry& g, Image<int>* labels);
    int SplitByColor(const FrameGeometry& g, Image<int>* labels, int regions);
    void FillEdges(const FrameGeometry& g, Image<int>* labels);
    bool ColorParts() const {
        return params_.color_step_max > 0.0f && params_.color_part_px_min > 0;
    }

    SegmentationParams params_;
    Image<std::uint8_t> edges_;
    Image<int> scratch_;
    std::vector<int> stack_;
    std::vector<int> region_sizes_;
    std::vector<int> remap_;
    std::vector<int> piece_, group_of_, queue_;
};

}  // namespace sgf::recon
