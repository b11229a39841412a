#pragma once
/// Reader of TUM RGB-D folder: rgb.txt, depth.txt, groundtruth.txt; depth PNG at 5000 units per
/// metre. Each depth frame takes the nearest rgb image and the ground-truth pose (interpolated)
/// within SourceOptions::tum_max_dt_s; depth frames without both are dropped.

#include <memory>
#include <string>

#include "engine/io/frame_source.h"

namespace sgf::io {

/// Opens the sequence at `path`; throws InputError when it cannot be read.
std::unique_ptr<FrameSource> OpenTum(const std::string& path, const SourceOptions& options = {});

}  // namespace sgf::io
