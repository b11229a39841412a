#pragma once
/// Geometry the renderer draws and the view it draws it from. Plain data, no GL.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/core/camera.h"
#include "engine/core/image.h"

namespace sgf::render {

/// A pinhole view: output size and projection from `intrinsics`, placed at `T_camera_to_world`.
struct RenderView {
    CameraIntrinsics intrinsics;                ///< defines the output image size
    Pose T_camera_to_world = Pose::Identity();  ///< metres, OpenCV camera axes
    float near_m = 0.05f;                       ///< near clip distance, metres
    float far_m = 100.0f;                       ///< far clip distance, metres
};

/// An indexed triangle mesh. `normals`, `colors` and `ids` are per vertex and may be empty
/// (normals: shading off; colors: grey; ids: 0).
struct Mesh {
    std::vector<Eigen::Vector3f> positions;  ///< world, metres
    std::vector<Eigen::Vector3f> normals;    ///< unit length
    std::vector<Rgb8> colors;
    std::vector<std::uint32_t> ids;      ///< written to the id buffer
    std::vector<std::uint32_t> indices;  ///< three per triangle
};

/// Surfels drawn as oriented discs.
struct SurfelCloud {
    std::vector<Eigen::Vector3f> positions;  ///< world, metres
    std::vector<Eigen::Vector3f> normals;    ///< unit length
    std::vector<float> radii_m;              ///< disc radius, metres
    std::vector<Rgb8> colors;                ///< may be empty: grey
    std::vector<std::uint32_t> ids;          ///< may be empty: 0
    std::size_t size() const { return positions.size(); }
};

/// Line segments: positions[2k], positions[2k+1] are the ends of segment k.
struct LineSet {
    std::vector<Eigen::Vector3f> positions;  ///< world, metres
    std::vector<Rgb8> colors;                ///< per end point; may be empty: white
    std::vector<std::uint32_t> ids;          ///< per end point; may be empty: 0
};

/// Screen-sized round points.
struct PointSet {
    std::vector<Eigen::Vector3f> positions;  ///< world, metres
    std::vector<Rgb8> colors;                ///< may be empty: white
    std::vector<std::uint32_t> ids;          ///< may be empty: 0
};

/// How a draw call looks.
struct DrawStyle {
    bool shaded = true;          ///< head-light Lambert shading (meshes and surfels)
    float ambient = 0.35f;       ///< ambient share of the shading, [0,1]
    float line_width_px = 2.0f;  ///< line width, pixels
    float point_size_px = 4.0f;  ///< point diameter, pixels
    bool depth_test = true;      ///< false: draw on top (overlays)
    /// Surfels: leave out those whose normal faces away from the camera, so that the walls of a
    /// room seen from outside (their normals point in) do not hide what is inside.
    bool cull_back_faces = false;
};

}  // namespace sgf::render
