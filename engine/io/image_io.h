#pragma once
/// Image codecs and file helpers. OpenCV stays inside image_io.cpp; callers see sgf::Image only.
/// Reading failures throw InputError naming the file (and frame, when given) and the reason;
/// writing failures throw OutputError.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/camera.h"
#include "engine/core/image.h"

namespace sgf::io {

/// Raw 16-bit depth as stored (units given by the format's depth scale).
using Depth16Image = Image<std::uint16_t>;

/// The whole file as bytes. Throws InputError "cannot open" / "read error".
std::vector<std::uint8_t> ReadBinaryFile(const std::string& path,
                                         std::optional<long long> frame = std::nullopt);

/// The whole file as text. Throws InputError "cannot open" / "read error".
std::string ReadTextFile(const std::string& path, std::optional<long long> frame = std::nullopt);

/// Decodes a PNG or JPEG buffer (any channel count, 8 or 16 bit) to RGB8. `name` and `frame`
/// only label errors ("truncated or corrupt PNG", "truncated JPEG", "not a PNG or JPEG image").
ColorImage DecodeColorImage(const std::vector<std::uint8_t>& bytes, const std::string& name,
                            std::optional<long long> frame = std::nullopt);

/// Reads a colour PNG/JPEG file as RGB8.
ColorImage ReadColorImage(const std::string& path, std::optional<long long> frame = std::nullopt);

/// Decodes a single-channel 16-bit PNG buffer, or a 16-bit PGM (P5 big-endian binary, or P2
/// ASCII). An 8-bit image is an error ("expected 16-bit depth, got 8-bit").
Depth16Image DecodeDepthImage16(const std::vector<std::uint8_t>& bytes, const std::string& name,
                                std::optional<long long> frame = std::nullopt);

/// Reads a 16-bit depth PNG or PGM file.
Depth16Image ReadDepthImage16(const std::string& path,
                              std::optional<long long> frame = std::nullopt);

/// Converts stored depth to metres: value / `units_per_metre`; 0 and `extra_invalid_value`
/// (when non-zero, e.g. 65535 for 7-Scenes) become 0.
DepthImage DepthToMetres(const Depth16Image& raw, double units_per_metre,
                         std::uint16_t extra_invalid_value = 0);

/// Below this, the farthest valid pixel of a frame means the depth unit is wrong (no RGB-D
/// sensor measures everything within 5 cm), metres.
inline constexpr float kMinPlausibleFarthestDepthM = 0.05f;

/// Throws InputError naming `file` and `frame` when `depth_m` has valid pixels but all of them
/// are nearer than kMinPlausibleFarthestDepthM: depth in metres stored as plain integers
/// (values 0..5) where `units_per_metre` units were expected. A frame without valid depth passes.
void CheckDepthUnits(const DepthImage& depth_m, double units_per_metre, const std::string& file,
                     std::optional<long long> frame);

/// Encodes an RGB8 image as PNG.
std::vector<std::uint8_t> EncodePng(const ColorImage& image);
/// Encodes a 16-bit single-channel image as PNG.
std::vector<std::uint8_t> EncodePng16(const Depth16Image& image);

/// Writes an RGB8 PNG atomically (see WriteFileAtomic).
void WritePng(const std::string& path, const ColorImage& image);
/// Writes a 16-bit single-channel PNG atomically (see WriteFileAtomic).
void WritePng16(const std::string& path, const Depth16Image& image);

/// Writes `bytes` to `path` atomically: to `path.tmp-XXXXXX` in the same folder, then renamed
/// over `path`. On failure the temporary file is removed and OutputError is thrown; on a stop
/// request (engine/core/interrupt.h) while writing, it is removed and Interrupted is thrown.
void WriteFileAtomic(const std::string& path, const std::vector<std::uint8_t>& bytes);
/// Text overload of WriteFileAtomic.
void WriteFileAtomic(const std::string& path, const std::string& text);

/// Registers a colour image to the depth camera: the result has the depth image size, and pixel
/// (u, v) samples colour at u_c = fx_c (u - cx_d) / fx_d + cx_c (same for v), bilinearly; pixels
/// outside the colour image are black. When both intrinsics are identical the image is returned
/// unchanged. Assumes no rotation/translation between the two cameras (datasets store them so).
ColorImage RegisterColorToDepth(const ColorImage& color, const CameraIntrinsics& color_intrinsics,
                                const CameraIntrinsics& depth_intrinsics);

/// The image rotated by 90 degrees clockwise: raw pixel (u, v) moves to (H - 1 - v, u).
template <typename T>
Image<T> Rotate90Clockwise(const Image<T>& in) {
    const int w = in.width();
    const int h = in.height();
    Image<T> out(h, w);
    for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) out.at(h - 1 - v, u) = in.at(u, v);
    }
    return out;
}

}  // namespace sgf::io
