#include "engine/io/frame_files.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "engine/core/error.h"
#include "engine/io/image_io.h"
#include "engine/io/text_parse.h"

namespace sgf::io {
namespace fs = std::filesystem;

std::string SizeText(int width, int height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

std::vector<NumberedFile> ListNumberedFiles(const std::string& dir, const std::string& prefix,
                                            const std::string& suffix) {
    std::vector<NumberedFile> files;
    std::error_code ec;
    fs::directory_iterator it(dir, ec);
    if (ec) throw InputError(dir, std::nullopt, "cannot list folder: " + ec.message());
    for (const auto& entry : it) {
        const std::string name = entry.path().filename().string();
        if (name.size() <= prefix.size() + suffix.size()) continue;
        if (name.compare(0, prefix.size(), prefix) != 0) continue;
        if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
        const std::string digits =
            name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
        if (digits.size() > 12 || !std::all_of(digits.begin(), digits.end(), [](unsigned char c) {
                return std::isdigit(c) != 0;
            })) {
            continue;
        }
        files.push_back({std::stoll(digits), entry.path().string()});
    }
    std::sort(files.begin(), files.end(),
              [](const NumberedFile& a, const NumberedFile& b) { return a.number < b.number; });
    for (std::size_t i = 1; i < files.size(); ++i) {
        if (files[i].number == files[i - 1].number) {
            throw InputError(
                files[i].path, files[i].number,
                "two files have the same frame number (also " + files[i - 1].path + ")");
        }
    }
    return files;
}

std::string FirstExisting(const std::vector<std::string>& candidates) {
    SGF_ASSERT(!candidates.empty());
    for (const std::string& c : candidates) {
        std::error_code ec;
        if (fs::is_regular_file(c, ec)) return c;
    }
    return candidates.front();
}

RgbdFrame ReadFrameFiles(const FrameFilesSpec& spec, long long frame_number) {
    RgbdFrame frame;
    const Depth16Image raw = ReadDepthImage16(spec.depth_path, frame_number);
    const CameraIntrinsics& dk = spec.depth_intrinsics;
    if (raw.width() != dk.width || raw.height() != dk.height) {
        throw InputError(spec.depth_path, frame_number,
                         "wrong image size: " + SizeText(raw.width(), raw.height()) +
                             ", expected " + SizeText(dk.width, dk.height));
    }
    frame.depth_m = DepthToMetres(raw, spec.depth_scale, spec.extra_invalid_depth);
    CheckDepthUnits(frame.depth_m, spec.depth_scale, spec.depth_path, frame_number);

    const std::string color_path = FirstExisting(spec.color_paths);
    const ColorImage color = ReadColorImage(color_path, frame_number);
    const CameraIntrinsics& ck = spec.color_intrinsics;
    if (color.width() != ck.width || color.height() != ck.height) {
        throw InputError(color_path, frame_number,
                         "wrong image size: " + SizeText(color.width(), color.height()) +
                             ", expected " + SizeText(ck.width, ck.height));
    }
    frame.color = RegisterColorToDepth(color, ck, dk);

    frame.T_camera_to_world.matrix() = ReadMatrix4(spec.pose_path, frame_number);
    frame.intrinsics = dk;
    return frame;
}

}  // namespace sgf::io
