#pragma once
/// A Kinect-v1-like RGB-D sensor model applied to rendered frames: axial depth noise growing
/// with the square of distance (Nguyen et al. 2012), disparity quantisation, missing depth at
/// grazing angles, object edges, out of range and in random blobs; colour noise and a slowly
/// drifting exposure and white balance.

#include <array>
#include <cstdint>
#include <vector>

#include "engine/core/camera.h"
#include "engine/core/image.h"
#include "engine/synth/random.h"

namespace sgf::synth {

/// Every parameter of the sensor model, with its unit. `clean` switches all of it off.
struct SensorParams {
    bool clean = false;  ///< true: depth = rendered depth (rounded to mm), colour = rendered

    // Depth: range and noise.
    float min_range_m = 0.4f;               ///< closer depth is missing, metres
    float max_range_m = 4.5f;               ///< farther depth is missing, metres
    float noise_base_m = 0.0012f;           ///< sigma(z) = base + quadratic (z - offset)^2, metres
    float noise_quadratic_per_m = 0.0019f;  ///< 1/metre
    float noise_offset_m = 0.4f;            ///< metres
    float disparity_step_per_m = 0.00285f;  ///< 1/z is quantised to this step, 1/metre
                                            ///< (depth step = z^2 * step: 2.9 mm at 1 m)
    // Depth: missing pixels.
    float grazing_start_deg = 70.0f;  ///< ray-to-normal angle where depth starts to drop, degrees
    float grazing_max_deg = 78.0f;    ///< beyond this angle depth is always missing, degrees
    float edge_jump_m = 0.04f;        ///< a neighbour farther than edge_jump_m + edge_jump_rel * z
    float edge_jump_rel = 0.03f;      ///< ... marks a depth discontinuity (metres, fraction of z)
    float edge_drop_probability = 0.6f;    ///< chance an edge pixel is missing, [0,1]
    int edge_width_px = 2;                 ///< edge band width; the chance falls off across it, px
    float dropout_blobs_per_frame = 3.0f;  ///< mean number of random missing blobs per frame
    float dropout_radius_min_px = 2.0f;    ///< blob radius range at 640 px width, pixels
    float dropout_radius_max_px = 7.0f;
    bool glass_no_depth = false;  ///< no depth where glass (window panes, mirrors) is the nearest
                                  ///< surface: infrared passes through or reflects away

    // Colour.
    float color_noise_sigma = 2.0f;      ///< Gaussian noise per channel, 8-bit levels
    float exposure_sigma_stops = 0.12f;  ///< spread of the exposure drift, stops (log2 gain)
    float white_balance_sigma = 0.03f;   ///< spread of the per-channel gain drift, fraction
    float drift_time_s = 3.0f;           ///< exposure/white balance drift: a smooth curve through
                                         ///< random values this many seconds apart
    bool blur = false;                   ///< 3x3 binomial blur of colour before noise
};

/// Axial noise standard deviation at depth `z_m`, metres.
float DepthNoiseSigma(const SensorParams& params, float z_m);
/// Depth `z_m` (> 0) with 1/z rounded to the disparity step, metres.
float QuantiseDepth(const SensorParams& params, float z_m);

/// Sets `depth_m` to 0 (nothing measured) where `glass_m`, the depth of the glass drawn alone,
/// is the nearest surface (within 1 mm + 0.01 % of depth). Both images have one size.
void RemoveGlassDepth(const DepthImage& glass_m, DepthImage* depth_m);

/// Applies the model frame by frame. Deterministic in (params, intrinsics, seed) and the
/// sequence of calls.
class KinectSensor {
public:
    KinectSensor(const SensorParams& params, const CameraIntrinsics& intrinsics,
                 std::uint64_t seed);

    /// Measured depth in millimetres (0 = missing) of a rendered depth image (metres along +z,
    /// 0 = nothing drawn), same size as the intrinsics.
    Image<std::uint16_t> MeasureDepth(const DepthImage& depth_m);
    /// Measured colour of a rendered colour image under the current exposure/white balance.
    ColorImage MeasureColor(const ColorImage& color);
    /// Advances the exposure/white-balance drift by `dt_s` seconds (one frame).
    void Advance(double dt_s);
    /// Current exposure gain (1 = nominal) and per-channel white-balance gains.
    float ExposureGain() const;
    const std::array<float, 3>& WhiteBalance() const { return white_balance_; }

private:
    void DropGrazingAndEdges(const DepthImage& depth_m, Image<std::uint8_t>* keep);
    void DropBlobs(Image<std::uint8_t>* keep);

    SensorParams params_;
    CameraIntrinsics intrinsics_;
    Image<std::uint8_t> edge_;   // scratch: distance to the nearest depth edge, pixels
    std::vector<float> ray_sq_;  // |r|^2 per pixel, r = back-projected ray at depth 1
    Rng pixel_rng_;
    Rng drift_rng_;
    void UpdateDrift();

    double time_s_ = 0.0;
    std::vector<std::array<float, 4>> knots_;  // exposure (stops) and white-balance offsets
    float exposure_stops_ = 0.0f;
    std::array<float, 3> white_balance_ = {1.0f, 1.0f, 1.0f};
};

}  // namespace sgf::synth
