#pragma once
/// Shared pieces of the readers whose frames are separate files (7-Scenes, ScanNet export,
/// 3RScan): listing numbered files and reading one frame's depth, colour and pose.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/camera.h"
#include "engine/core/rgbd_frame.h"

namespace sgf::io {

/// A file of `dir` whose name is `prefix` + digits + `suffix`, with the number those digits spell.
struct NumberedFile {
    long long number = 0;  ///< the frame number in the name
    std::string path;      ///< full path
};

/// The numbered files of `dir`, sorted by number. Throws InputError when two names spell the
/// same number (e.g. "7.png" and "007.png") or `dir` cannot be listed.
std::vector<NumberedFile> ListNumberedFiles(const std::string& dir, const std::string& prefix,
                                            const std::string& suffix);

/// The first of `candidates` that exists, else the first candidate (so that reading it reports
/// "cannot open").
std::string FirstExisting(const std::vector<std::string>& candidates);

/// What ReadFrameFiles needs to know about one frame of a file-per-frame sequence.
struct FrameFilesSpec {
    std::string depth_path;                 ///< 16-bit PNG or PGM
    std::vector<std::string> color_paths;   ///< candidates, first existing is read
    std::string pose_path;                  ///< 4x4 camera-to-world text
    CameraIntrinsics depth_intrinsics;      ///< of the stored depth image (size checked)
    CameraIntrinsics color_intrinsics;      ///< of the stored colour image (size checked)
    double depth_scale = 1000.0;            ///< stored units per metre
    std::uint16_t extra_invalid_depth = 0;  ///< besides 0, e.g. 65535 (7-Scenes); 0 = none
};

/// Reads depth (metres), colour (registered to depth) and the unchecked 4x4 pose of frame
/// `frame_number`. Throws InputError naming the failing file and the frame.
RgbdFrame ReadFrameFiles(const FrameFilesSpec& spec, long long frame_number);

/// "WxH".
std::string SizeText(int width, int height);

}  // namespace sgf::io
