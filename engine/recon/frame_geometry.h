#pragma once
/// Per-frame preprocessing of InSeg: depth pyramid, optional bilateral filter, vertex and normal
/// maps at the working level, in camera and world space.

#include <vector>

#include <Eigen/Core>

#include "engine/core/camera.h"
#include "engine/core/image.h"
#include "engine/core/rgbd_frame.h"
#include "engine/recon/recon_params.h"

namespace sgf::recon {

/// The working-level images of one frame. Invalid pixels have depth 0 and a zero normal.
struct FrameGeometry {
    int level = 0;                              ///< pyramid level of these images
    CameraIntrinsics intrinsics;                ///< of the working level
    Pose T_camera_to_world = Pose::Identity();  ///< metres
    DepthImage depth_m;                         ///< metres along +z, 0 = invalid
    ColorImage color;                           ///< mean colour of the depth samples used
    Image<Eigen::Vector3f> vertex_camera;       ///< metres, camera space
    Image<Eigen::Vector3f> normal_camera;       ///< unit, towards the camera; zero = no normal
    Image<Eigen::Vector3f> vertex_world;        ///< metres, world space
    Image<Eigen::Vector3f> normal_world;        ///< unit; zero = no normal

    int width() const { return depth_m.width(); }    ///< pixels
    int height() const { return depth_m.height(); }  ///< pixels
    /// True when pixel `i` (row-major) has a depth and a normal.
    bool Usable(std::size_t i) const {
        return depth_m.data()[i] > 0.0f && normal_camera.data()[i].squaredNorm() > 0.0f;
    }
};

/// Halves a depth image: each parent averages the children within `depth_rel` of the children's
/// median depth, and their colours; no valid child gives depth 0.
void DownsampleDepthColor(const DepthImage& depth, const ColorImage& color, float depth_rel,
                          DepthImage* out_depth, ColorImage* out_color);

/// Computes the pyramid up to the working level and the geometry maps there. Owns its buffers,
/// so repeated calls with equal frame sizes do not allocate.
class FramePreprocessor {
public:
    explicit FramePreprocessor(const PyramidParams& params) : params_(params) {}
    /// Fills `out` from `frame` (depth in metres, colour registered to depth).
    void Process(const RgbdFrame& frame, FrameGeometry* out);
    /// Depth of pyramid level `level` of the last frame (0 = input), levels <= working level.
    /// Level 0 is the last frame's own depth image: valid only while that frame lives.
    const DepthImage& LevelDepth(int level) const;

private:
    void ComputeNormals(FrameGeometry* out);
    void ToWorld(FrameGeometry* out) const;

    PyramidParams params_;
    std::vector<DepthImage> depth_levels_;  ///< levels 1..working (index 0 unused)
    std::vector<ColorImage> color_levels_;
    const DepthImage* input_depth_ = nullptr;
    /// Plane fit of the window centred on a pixel: 1/z = a x + b y + c (x, y relative to the
    /// image centre) with its mean squared residual (infinite: no fit).
    struct WindowFit {
        double a = 0.0, b = 0.0, c = 0.0;
        float mse = 0.0f;
    };
    std::vector<double> sat_;            ///< summed-area tables of the fit moments
    std::vector<WindowFit> window_fit_;  ///< per pixel, the fit of the window centred on it
};

}  // namespace sgf::recon
