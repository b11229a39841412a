#pragma once
/// The one interface every RGB-D sequence reader implements, and the factory that picks a reader
/// from a path.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "engine/core/log.h"
#include "engine/core/rgbd_frame.h"
#include "engine/io/gravity.h"

namespace sgf::io {

/// Formats the readers understand. Names (FormatName) are printed by `sgfusion info`.
enum class SequenceFormat {
    kScanNetSens,    ///< ScanNet `.sens` file, version 4
    kScanNetFolder,  ///< ScanNet export: color/N.jpg, depth/N.png, pose/N.txt, intrinsic/
    kRScan,          ///< 3RScan `sequence/` folder with `_info.txt`
    kSevenScenes,    ///< 7-Scenes / tsdf-fusion: frame-%06d.{color,depth,pose}
    kTum,            ///< TUM RGB-D: rgb.txt, depth.txt, groundtruth.txt
    kSynthetic,      ///< our generator's output: ScanNet-export layout plus gt/
};

/// Stable lower-case name of a format ("scannet-sens", "scannet", "3rscan", "7scenes", "tum",
/// "synthetic").
const char* FormatName(SequenceFormat format);

/// Options shared by all readers.
struct SourceOptions {
    int stride = 1;              ///< use every stride-th frame, >= 1
    long long first = 0;         ///< first raw frame index used, >= 0
    long long last = -1;         ///< last raw frame index used (inclusive), -1 = to the end
    float depth_min_m = 0.0f;    ///< depth below this becomes invalid (0), metres
    float depth_max_m = 0.0f;    ///< depth beyond this becomes invalid (0), metres; 0 = no limit
    bool rotate_3rscan = true;   ///< 3RScan: rotate raw (sideways) frames upright, 90 deg clockwise
    double tum_max_dt_s = 0.02;  ///< TUM: association tolerance between rgb, depth and pose, s
    bool skip_bad_frames = false;  ///< count and skip unreadable frames instead of failing
    GravityMode gravity = GravityMode::kAuto;  ///< turn the world so that +z is up (gravity.h)
    int gravity_frames = 5;  ///< frames, evenly spaced over the delivered ones, the estimate uses
};

/// What `sgfusion info` prints about a sequence.
struct SequenceInfo {
    SequenceFormat format = SequenceFormat::kSevenScenes;
    std::string path;                       ///< the path the source was opened from
    std::size_t raw_frame_count = 0;        ///< frames in the sequence, before options
    int color_width = 0, color_height = 0;  ///< as stored in the files, pixels
    int depth_width = 0, depth_height = 0;  ///< as stored in the files, pixels
    CameraIntrinsics depth_intrinsics;      ///< of delivered frames (after any rotation)
    CameraIntrinsics color_intrinsics;      ///< as stored (before registration to depth)
    double depth_scale = 1000.0;            ///< stored depth units per metre
};

/// A random-access sequence of posed RGB-D frames. Options (stride, range, depth limits) are
/// applied here so every reader behaves alike. Not thread-safe: one reader per thread.
class FrameSource {
public:
    virtual ~FrameSource() = default;
    /// Static facts about the sequence.
    const SequenceInfo& Info() const { return info_; }
    /// Number of frames after stride and range.
    std::size_t Size() const;
    /// Frame `i` in [0, Size()). Throws InputError naming file, frame and reason on bad data.
    RgbdFrame Read(std::size_t i);
    /// The raw index of delivered frame `i`.
    long long RawIndex(std::size_t i) const;
    const SourceOptions& Options() const { return options_; }
    /// Like Read, but with `skip_bad_frames` set a frame with bad data is counted, logged
    /// (de-duplicated) and returned as nullopt instead of throwing. Without it, same as Read.
    std::optional<RgbdFrame> TryRead(std::size_t i);
    /// Frames TryRead skipped so far.
    int SkippedFrames() const { return skipped_frames_; }
    /// What every delivered pose went through (world = world_from_input * input pose).
    const GravityAlignment& Gravity() const { return gravity_; }
    /// Applies `options.gravity`: estimates up from a few frames and turns every pose delivered
    /// from now on. OpenFrameSource calls it; frames that cannot be read are left out of the
    /// estimate (Read reports them when they are used).
    void AlignGravity();

protected:
    FrameSource(SequenceInfo info, SourceOptions options);
    /// Reads raw frame `raw_index` with depth in metres (0 invalid) and colour registered to depth.
    /// Pose is checked by the base class.
    virtual RgbdFrame ReadRaw(long long raw_index) = 0;
    /// A file name that identifies raw frame `raw_index` in error messages.
    virtual std::string FrameFile(long long raw_index) const = 0;
    /// The frame number of raw frame `raw_index` as the dataset names it (e.g. 150 for
    /// `frame-000150.*`); it becomes RgbdFrame::index and the frame in error messages.
    virtual long long FrameNumber(long long raw_index) const { return raw_index; }
    /// True when the format's world is z-up by construction (kAuto then keeps it unestimated).
    virtual bool WorldIsZUp() const { return false; }
    /// The delivered images' "up" in their camera frame (gravity estimate's prior).
    virtual Eigen::Vector3d ImageUpInCamera() const { return {0.0, -1.0, 0.0}; }

    SequenceInfo info_;
    SourceOptions options_;

private:
    long long last_raw_ = -1;  ///< last raw index used, after clamping to the sequence
    int skipped_frames_ = 0;
    GravityAlignment gravity_;
    WarningCounter warnings_{3};
};

/// Detects the format of `path` (file or folder); throws InputError when none fits.
SequenceFormat DetectFormat(const std::string& path);

/// Opens `path` with the reader its format needs. Throws InputError on unreadable sequences.
std::unique_ptr<FrameSource> OpenFrameSource(const std::string& path,
                                             const SourceOptions& options = {});

/// Opens `path` with the reader of `format`, skipping detection.
std::unique_ptr<FrameSource> OpenFrameSource(const std::string& path, SequenceFormat format,
                                             const SourceOptions& options = {});

}  // namespace sgf::io
