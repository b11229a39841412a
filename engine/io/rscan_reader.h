#pragma once
/// Reader of 3RScan sequences: a `sequence/` folder (or the scan folder holding it) with
/// `_info.txt` and frame-%06d.{color.jpg,depth.pgm,pose.txt}. Raw 3RScan frames are stored
/// sideways; with SourceOptions::rotate_3rscan they are rotated 90 degrees clockwise, with
/// intrinsics and poses changed to match, so back-projection gives the same world points.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "engine/core/camera.h"
#include "engine/io/frame_source.h"

namespace sgf::io {

/// Opens the 3RScan sequence at `path`; throws InputError when it cannot be read.
std::unique_ptr<FrameSource> OpenRScan(const std::string& path, const SourceOptions& options = {});

/// Intrinsics of an image rotated 90 degrees clockwise (raw pixel (u, v) -> (H - 1 - v, u)):
/// size (H, W), fx' = fy, fy' = fx, cx' = H - 1 - cy, cy' = cx.
CameraIntrinsics RotateIntrinsics90Clockwise(const CameraIntrinsics& raw);

/// Camera-to-world pose of the rotated camera: T * R, where R takes rotated-camera coordinates
/// (x', y', z) = (-y, x, z) back to raw-camera coordinates.
Eigen::Matrix4d RotatePose90Clockwise(const Eigen::Matrix4d& T_camera_to_world);

}  // namespace sgf::io
