#pragma once
/// Writers of tiny RGB-D sequences in every format engine/io reads, with known content, for the
/// reader tests. Content: a tilted-plane depth with a few invalid pixels, a linear colour
/// gradient (so bilinear registration is exact up to rounding), and smooth known poses.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/camera.h"
#include "engine/core/image.h"

namespace sgf::test {

/// A fresh folder under testing::TempDir(), removed with everything in it on destruction.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    /// The folder.
    const std::string& path() const { return path_; }
    /// `path()/name`.
    std::string operator/(const std::string& name) const;

private:
    std::string path_;
};

/// The shared data folder (/work/shared/data), read-only.
std::string SharedDataDir();

/// What a fixture sequence looks like.
struct FixtureSpec {
    int frames = 4;              ///< frame count
    long long first_number = 0;  ///< number of the first frame's files (7-Scenes)
    CameraIntrinsics depth_intrinsics{64, 48, 60.0, 62.0, 31.5, 23.5};  ///< stored depth camera
    int color_scale = 1;           ///< colour image is color_scale times the depth size
    bool jpeg_color = false;       ///< JPEG instead of PNG colour (where the format allows)
    bool write_intrinsics = true;  ///< 7-Scenes: write camera-intrinsics.txt
    double depth_scale = 1000.0;   ///< stored units per metre
};

/// Colour intrinsics of the fixture: the depth camera resized to the colour size.
CameraIntrinsics FixtureColorIntrinsics(const FixtureSpec& spec);
/// Stored depth of pixel (u, v) of frame `f`, millimetres; 0 (invalid) where u % 16 == 5 and
/// v % 12 == 7. Raw (unrotated) pixel coordinates.
std::uint16_t FixtureDepthMm(int u, int v, int f);
/// Pixels of frame `f` the 7-Scenes writer stores as 65535 ("no reading").
bool FixtureIs65535(int u, int v);
/// Stored colour at colour-image pixel (u, v) of frame `f` for a colour image of `w` x `h`.
Rgb8 FixtureColor(int u, int v, int f, int w, int h);
/// The colour the reader should deliver at depth pixel (u, v): FixtureColor sampled at the
/// registered position (real-valued, before rounding).
Eigen::Vector3d ExpectedRegisteredColor(const FixtureSpec& spec, int u, int v, int f);
/// Camera-to-world pose at continuous frame time `s` (rotation about a fixed axis, angle and
/// translation linear in s, so slerp between two samples is exact).
Eigen::Matrix4d FixturePoseAt(double s);
/// FixturePoseAt(f).
Eigen::Matrix4d FixturePose(int f);

/// Writes `text` to `path`, creating folders.
void WriteText(const std::string& path, const std::string& text);
/// Writes a matrix as text, one row per line, full precision.
void WriteMatrixFile(const std::string& path, const Eigen::MatrixXd& m);
/// Writes a 16-bit PNG.
void WriteDepthPng(const std::string& path, const Image<std::uint16_t>& depth);
/// Writes a 16-bit PGM, P5 (big-endian) or P2 (ASCII).
void WritePgm16(const std::string& path, const Image<std::uint16_t>& depth, bool binary = true);
/// Writes colour as PNG or JPEG (by extension), RGB order in, file as the codec wants.
void WriteColor(const std::string& path, const ColorImage& color);
/// Encodes colour as PNG or JPEG (`ext` ".png" / ".jpg").
std::vector<std::uint8_t> EncodeColor(const ColorImage& color, const std::string& ext);
/// A PNG of `w` x `h` with `channels` (1, 3 or 4, in the file's BGR(A) order) of `bits` (8 or
/// 16) bits; channel c of pixel (x, y) holds TestPngValue(x, y, c) (times 257 for 16 bits).
std::vector<std::uint8_t> EncodeTestPng(int w, int h, int channels, int bits);
/// The 8-bit value EncodeTestPng stores.
int TestPngValue(int x, int y, int c);
/// Writes raw bytes to `path`, creating folders.
void WriteFileBytes(const std::string& path, const std::vector<std::uint8_t>& bytes);
/// Keeps the first `size` bytes of `path`.
void TruncateFile(const std::string& path, std::size_t size);
/// Size of a file in bytes.
std::size_t FileSize(const std::string& path);

/// The stored depth (units of spec.depth_scale) and colour of fixture frame `f`.
Image<std::uint16_t> FixtureDepthImage(const FixtureSpec& spec, int f, bool mark_65535 = false);
ColorImage FixtureColorImage(const FixtureSpec& spec, int f);

/// 7-Scenes folder `dir` (frame-%06d.{color.png|jpg,depth.png,pose.txt}, camera-intrinsics.txt).
void WriteSevenScenes(const std::string& dir, const FixtureSpec& spec);
/// ScanNet export folder (color/ depth/ pose/ intrinsic/); with `synthetic` also gt/ and
/// scene.json.
void WriteScanNetFolder(const std::string& dir, const FixtureSpec& spec, bool synthetic = false);
/// 3RScan scan folder: `dir/sequence/_info.txt` and frame-%06d.{color.jpg,depth.pgm,pose.txt}.
/// The stored (sideways) frames use spec.depth_intrinsics.
void WriteRScan(const std::string& dir, const FixtureSpec& spec);
/// TUM folder: rgb.txt, depth.txt, groundtruth.txt, rgb/ and depth/ (depth at 5000 per metre:
/// set spec.depth_scale = 5000). Depth frame f is at TumDepthTime(f), its rgb 4 ms later,
/// ground truth every 10 ms offset by 3 ms; FixturePoseAt(TumFrameTime(t)) is the true pose.
void WriteTum(const std::string& dir, const FixtureSpec& spec);
/// Timestamp of TUM fixture depth frame f, seconds.
double TumDepthTime(int f);
/// Continuous fixture frame time of TUM timestamp t.
double TumFrameTime(double t);

/// Colour and depth compression of a fixture .sens file.
struct SensOptions {
    int color_compression = 2;  ///< 0 raw, 1 png, 2 jpeg
    int depth_compression = 1;  ///< 0 raw ushort, 1 zlib ushort
    std::uint32_t version = 4;
    std::vector<Eigen::Matrix4d> pose_override;  ///< if non-empty, poses of frames 0..n-1
};
/// ScanNet .sens v4 file with spec.frames frames; returns the byte offset of each frame header.
std::vector<std::size_t> WriteSens(const std::string& path, const FixtureSpec& spec,
                                   const SensOptions& options = {});

}  // namespace sgf::test
