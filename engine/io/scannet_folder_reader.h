#pragma once
/// Reader of ScanNet export folders (color/N.jpg|png, depth/N.png in mm, pose/N.txt,
/// intrinsic/intrinsic_depth.txt and intrinsic_color.txt) and of our synthetic sequences, which
/// use the same layout plus gt/ and scene.json (ignored here).

#include <memory>
#include <string>

#include "engine/io/frame_source.h"

namespace sgf::io {

/// Opens the folder at `path`, reporting `format` (kScanNetFolder or kSynthetic) in its info.
/// Frames are the depth files present, in number order; RgbdFrame::index is the file number.
std::unique_ptr<FrameSource> OpenScanNetFolder(
    const std::string& path, const SourceOptions& options = {},
    SequenceFormat format = SequenceFormat::kScanNetFolder);

}  // namespace sgf::io
