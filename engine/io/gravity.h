#pragma once
/// Which way is up: estimating gravity from a few posed depth frames and turning a sequence's
/// world so that +z is up, as in ScanNet, 3RScan and the generated scenes (the network's sizes
/// per axis and its rotation about the vertical assume it). docs/PIPELINE.md, "Gravity".

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/camera.h"
#include "engine/core/rgbd_frame.h"

namespace sgf::io {

/// What a reader does about the direction of gravity (`--gravity`).
enum class GravityMode {
    kAuto,      ///< keep a world known to be z-up (generated scenes); otherwise estimate and
                ///< turn the world when the estimate is more than `GravityParams::keep_deg` off +z
    kEstimate,  ///< always estimate and turn the world, whatever the format
    kKeep,      ///< use the poses as they are
};

/// "auto", "estimate" or "keep".
const char* GravityModeName(GravityMode mode);
/// Inverse of GravityModeName; false on an unknown name.
bool ParseGravityMode(const std::string& name, GravityMode* mode);

/// Parameters of EstimateUp.
struct GravityParams {
    int pixel_step = 4;         ///< back-project every n-th pixel in x and y
    double keep_deg = 10.0;     ///< kAuto: an estimate this close to +z keeps the input world
    double min_support = 0.02;  ///< share of the sampled surface that must face up
    /// The image's "up" in the camera frame of the frames given: -y for upright images; raw
    /// sideways 3RScan frames have it along -x.
    Eigen::Vector3d image_up_in_camera{0.0, -1.0, 0.0};
};

/// The result of EstimateUp, and what a source did with it.
struct GravityEstimate {
    Eigen::Vector3d up_in_input{0.0, 0.0, 1.0};  ///< unit vector, the input world's frame
    double tilt_deg = 0.0;                       ///< angle between up_in_input and the input's +z
    double support = 0.0;        ///< share of the sampled surface area used by the last refinement
    int frames = 0;              ///< frames the estimate looked at
    bool from_surfaces = false;  ///< false: only the cameras' image "up" was usable
};

/// What a sequence's poses went through: world = world_from_input * input pose.
struct GravityAlignment {
    GravityMode mode = GravityMode::kAuto;
    bool turned = false;                       ///< world_from_input is not the identity
    Pose world_from_input = Pose::Identity();  ///< a rotation only (origin kept)
    GravityEstimate estimate;                  ///< frames == 0 when nothing was estimated
    std::string how;                           ///< one line for logs and `sgfusion info`
};

/// Up from posed frames in their input world: starts from the mean of the cameras' image "up"
/// (`image_up_in_camera`; hand-held cameras are held roughly level) and refines it by the
/// area-weighted mean of the surface normals within 35, 20 and then 10 degrees of it (floors,
/// table and counter tops face up). Without enough upward surface the camera prior is returned.
GravityEstimate EstimateUp(const std::vector<RgbdFrame>& frames, const GravityParams& params = {});

/// The smallest rotation that takes `up` to +z.
Pose RotationUpToZ(const Eigen::Vector3d& up);

}  // namespace sgf::io
