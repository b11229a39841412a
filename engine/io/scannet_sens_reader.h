#pragma once
/// Reader of ScanNet `.sens` file, version 4: JPEG/PNG/raw colour, raw or deflate-compressed uint16
/// depth.

#include <memory>
#include <string>

#include "engine/io/frame_source.h"

namespace sgf::io {

/// Opens the sequence at `path`; throws InputError when it cannot be read.
std::unique_ptr<FrameSource> OpenScanNetSens(const std::string& path,
                                             const SourceOptions& options = {});

}  // namespace sgf::io
