#pragma once
/// Oriented, coloured points back-projected from depth images.

#include <vector>

#include <Eigen/Core>

#include "engine/core/image.h"
#include "engine/core/rgbd_frame.h"

namespace sgf {

/// Points with normals, colours and a footprint radius (a naive surfel cloud).
struct OrientedPointCloud {
    std::vector<Eigen::Vector3f> positions;  ///< metres, in the frame given by the producer
    std::vector<Eigen::Vector3f> normals;    ///< unit length, facing the camera that saw them
    std::vector<Rgb8> colors;
    std::vector<float> radii_m;  ///< half the pixel footprint diagonal at the point's depth
    std::size_t size() const { return positions.size(); }
    /// Appends all points of `other`.
    void Append(const OrientedPointCloud& other);
    /// Axis-aligned bounds; false when empty.
    bool Bounds(Eigen::Vector3f* lo, Eigen::Vector3f* hi) const;
};

/// Options of BackprojectFrame.
struct BackprojectParams {
    int pixel_step = 2;              ///< use every n-th pixel in x and y, >= 1
    float max_depth_jump_m = 0.05f;  ///< no normal across a depth step larger than this (x depth)
};

/// Back-projects every `pixel_step`-th valid depth pixel of `frame` into world coordinates with
/// the frame's pose. Normals come from central differences of neighbouring points; pixels whose
/// neighbours are invalid or across a depth discontinuity are dropped.
OrientedPointCloud BackprojectFrame(const RgbdFrame& frame, const BackprojectParams& params = {});

}  // namespace sgf
