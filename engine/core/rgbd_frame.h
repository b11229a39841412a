#pragma once
/// One posed RGB-D frame, as every reader delivers it.

#include "engine/core/camera.h"
#include "engine/core/ids.h"
#include "engine/core/image.h"

namespace sgf {

/// A posed RGB-D frame. Colour is registered to depth: same size, same intrinsics.
struct RgbdFrame {
    FrameIndex index{0};          ///< index of the frame in its source sequence (before stride)
    double timestamp_s = 0.0;     ///< seconds; 0 where the format has no timestamps
    CameraIntrinsics intrinsics;  ///< of the depth image (and of colour, registered to it)
    Pose T_camera_to_world = Pose::Identity();  ///< metres
    DepthImage depth_m;                         ///< metres along +z, 0 = invalid
    ColorImage color;                           ///< RGB8, same size as depth
};

}  // namespace sgf
