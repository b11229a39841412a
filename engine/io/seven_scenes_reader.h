#pragma once
/// Reader of 7-Scenes / tsdf-fusion folder: frame-%06d.{color.png|color.jpg,depth.png,pose.txt} and
/// camera-intrinsics.txt (3x3; 7-Scenes defaults fx = fy = 585, cx = 320, cy = 240 when absent).
/// Frames are the depth files present, in number order; RgbdFrame::index is the number in the file
/// name.

#include <memory>
#include <string>

#include "engine/io/frame_source.h"

namespace sgf::io {

/// Opens the sequence at `path`; throws InputError when it cannot be read.
std::unique_ptr<FrameSource> OpenSevenScenes(const std::string& path,
                                             const SourceOptions& options = {});

}  // namespace sgf::io
