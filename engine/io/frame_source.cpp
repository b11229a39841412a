#include "engine/io/frame_source.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "engine/core/error.h"
#include "engine/io/rscan_reader.h"
#include "engine/io/scannet_folder_reader.h"
#include "engine/io/scannet_sens_reader.h"
#include "engine/io/seven_scenes_reader.h"
#include "engine/io/tum_reader.h"

namespace sgf::io {
namespace fs = std::filesystem;

const char* FormatName(SequenceFormat format) {
    switch (format) {
        case SequenceFormat::kScanNetSens:
            return "scannet-sens";
        case SequenceFormat::kScanNetFolder:
            return "scannet";
        case SequenceFormat::kRScan:
            return "3rscan";
        case SequenceFormat::kSevenScenes:
            return "7scenes";
        case SequenceFormat::kTum:
            return "tum";
        case SequenceFormat::kSynthetic:
            return "synthetic";
    }
    return "unknown";
}

// ---------------------------------------------------------------------------------------------
// FrameSource
// ---------------------------------------------------------------------------------------------

FrameSource::FrameSource(SequenceInfo info, SourceOptions options)
    : info_(std::move(info)), options_(options) {
    const std::string& path = info_.path;
    auto bad = [&](const std::string& reason) {
        throw InputError(path, std::nullopt, "invalid options: " + reason);
    };
    if (info_.raw_frame_count == 0) throw InputError(path, std::nullopt, "sequence has no frames");
    const long long count = static_cast<long long>(info_.raw_frame_count);
    if (options_.stride < 1) bad("stride must be >= 1, got " + std::to_string(options_.stride));
    if (options_.first < 0) bad("first must be >= 0, got " + std::to_string(options_.first));
    if (options_.last != -1 && options_.last < options_.first) {
        bad("last (" + std::to_string(options_.last) + ") must be >= first (" +
            std::to_string(options_.first) + ") or -1");
    }
    if (options_.first >= count) {
        bad("first (" + std::to_string(options_.first) + ") is beyond the last frame (" +
            std::to_string(count - 1) + ")");
    }
    if (!(std::isfinite(options_.depth_min_m) && options_.depth_min_m >= 0.0f)) {
        bad("depth_min_m must be finite and >= 0");
    }
    if (!(std::isfinite(options_.depth_max_m) && options_.depth_max_m >= 0.0f)) {
        bad("depth_max_m must be finite and >= 0 (0 = no limit)");
    }
    if (options_.depth_max_m > 0.0f && options_.depth_max_m <= options_.depth_min_m) {
        bad("depth_max_m must be greater than depth_min_m");
    }
    if (!(std::isfinite(options_.tum_max_dt_s) && options_.tum_max_dt_s >= 0.0)) {
        bad("tum_max_dt_s must be finite and >= 0");
    }
    // A `last` past the end means "to the end".
    last_raw_ = options_.last == -1 ? count - 1 : std::min(options_.last, count - 1);
}

std::size_t FrameSource::Size() const {
    return static_cast<std::size_t>((last_raw_ - options_.first) / options_.stride + 1);
}

long long FrameSource::RawIndex(std::size_t i) const {
    SGF_ASSERT(i < Size());
    return options_.first + static_cast<long long>(i) * options_.stride;
}

RgbdFrame FrameSource::Read(std::size_t i) {
    SGF_ASSERT_MSG(i < Size(), "frame index out of range");
    const long long raw = RawIndex(i);
    const long long number = FrameNumber(raw);
    RgbdFrame frame = ReadRaw(raw);

    const Eigen::Matrix4d T = frame.T_camera_to_world.matrix();
    if (auto why = CheckRigid(T)) throw InputError(FrameFile(raw), number, *why);
    frame.T_camera_to_world = ToPose(T);
    if (gravity_.turned)
        frame.T_camera_to_world = gravity_.world_from_input * frame.T_camera_to_world;

    const CameraIntrinsics& K = info_.depth_intrinsics;
    auto size_text = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
    if (frame.depth_m.width() != K.width || frame.depth_m.height() != K.height) {
        throw InputError(FrameFile(raw), number,
                         "depth image is " +
                             size_text(frame.depth_m.width(), frame.depth_m.height()) +
                             ", expected " + size_text(K.width, K.height));
    }
    if (frame.color.width() != K.width || frame.color.height() != K.height) {
        throw InputError(FrameFile(raw), number,
                         "registered colour image is " +
                             size_text(frame.color.width(), frame.color.height()) + ", expected " +
                             size_text(K.width, K.height));
    }
    frame.intrinsics = K;
    frame.index = FrameIndex(number);

    const float lo = options_.depth_min_m;
    const float hi = options_.depth_max_m > 0.0f ? options_.depth_max_m : INFINITY;
    if (lo > 0.0f || options_.depth_max_m > 0.0f) {
        for (float& d : frame.depth_m.pixels()) {
            if (d < lo || d > hi) d = 0.0f;
        }
    }
    return frame;
}

void FrameSource::AlignGravity() {
    gravity_ = GravityAlignment{};
    gravity_.mode = options_.gravity;
    if (options_.gravity == GravityMode::kKeep) {
        gravity_.how = "kept the input world (--gravity keep)";
        return;
    }
    if (options_.gravity == GravityMode::kAuto && WorldIsZUp()) {
        gravity_.how =
            std::string("kept the input world (") + FormatName(info_.format) + " worlds are z-up)";
        return;
    }
    // `m` frames evenly spaced over the delivered ones, the first and the last included.
    const std::size_t n = Size();
    const std::size_t m =
        std::min(n, static_cast<std::size_t>(std::max(1, options_.gravity_frames)));
    std::vector<RgbdFrame> frames;
    for (std::size_t k = 0; k < m; ++k) {
        const std::size_t i = m == 1 ? 0 : k * (n - 1) / (m - 1);
        try {
            frames.push_back(Read(i));
        } catch (const InputError&) {
            // Left out of the estimate; Read reports it when the frame is used.
        }
    }
    if (frames.empty()) {
        gravity_.how = "kept the input world: none of the sampled frames could be read";
        return;
    }
    GravityParams params;
    params.image_up_in_camera = ImageUpInCamera();
    gravity_.estimate = EstimateUp(frames, params);
    const GravityEstimate& e = gravity_.estimate;
    char line[200];
    std::snprintf(line, sizeof line,
                  "up in the input world (%.3f, %.3f, %.3f), %.1f deg from +z, %s",
                  e.up_in_input.x(), e.up_in_input.y(), e.up_in_input.z(), e.tilt_deg,
                  e.from_surfaces ? "from upward surfaces" : "from the cameras only");
    const bool turn = options_.gravity == GravityMode::kEstimate || e.tilt_deg > params.keep_deg;
    if (turn) {
        gravity_.turned = true;
        gravity_.world_from_input = RotationUpToZ(e.up_in_input);
        gravity_.how = std::string("turned the world: ") + line;
    } else {
        gravity_.how = std::string("kept the input world: ") + line;
    }
}

std::optional<RgbdFrame> FrameSource::TryRead(std::size_t i) {
    if (!options_.skip_bad_frames) return Read(i);
    try {
        return Read(i);
    } catch (const InputError& e) {
        ++skipped_frames_;
        warnings_.Warn("skipped bad frame", std::string("skipping bad frame: ") + e.what());
        return std::nullopt;
    }
}

// ---------------------------------------------------------------------------------------------
// Detection and factory
// ---------------------------------------------------------------------------------------------

namespace {

bool IsDir(const fs::path& p) {
    std::error_code ec;
    return fs::is_directory(p, ec);
}

bool IsFile(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

bool HasSevenScenesFrames(const fs::path& dir) {
    static const std::regex kDepth(R"(frame-\d{6}\.depth\.png)");
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        if (std::regex_match(entry.path().filename().string(), kDepth)) return true;
    }
    return false;
}

std::string Lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::unique_ptr<FrameSource> OpenReader(const std::string& path, SequenceFormat format,
                                        const SourceOptions& options) {
    switch (format) {
        case SequenceFormat::kScanNetSens:
            return OpenScanNetSens(path, options);
        case SequenceFormat::kScanNetFolder:
            return OpenScanNetFolder(path, options, SequenceFormat::kScanNetFolder);
        case SequenceFormat::kSynthetic:
            return OpenScanNetFolder(path, options, SequenceFormat::kSynthetic);
        case SequenceFormat::kRScan:
            return OpenRScan(path, options);
        case SequenceFormat::kSevenScenes:
            return OpenSevenScenes(path, options);
        case SequenceFormat::kTum:
            return OpenTum(path, options);
    }
    SGF_ASSERT_MSG(false, "unknown sequence format");
    return nullptr;
}

}  // namespace

SequenceFormat DetectFormat(const std::string& path) {
    const fs::path p(path);
    std::error_code ec;
    if (!fs::exists(p, ec)) throw InputError(path, std::nullopt, "does not exist");
    if (!IsDir(p)) {
        if (Lower(p.extension().string()) == ".sens") return SequenceFormat::kScanNetSens;
        throw InputError(path, std::nullopt,
                         "is a file but not a ScanNet .sens file (expected a .sens file or a "
                         "sequence folder)");
    }
    if (IsFile(p / "_info.txt") || IsFile(p / "sequence" / "_info.txt")) {
        return SequenceFormat::kRScan;
    }
    if (IsFile(p / "rgb.txt") && IsFile(p / "depth.txt")) return SequenceFormat::kTum;
    if (IsDir(p / "color") && IsDir(p / "depth") && IsDir(p / "pose")) {
        if (IsDir(p / "gt") || IsFile(p / "scene.json")) return SequenceFormat::kSynthetic;
        return SequenceFormat::kScanNetFolder;
    }
    if (HasSevenScenesFrames(p)) return SequenceFormat::kSevenScenes;
    const bool empty = fs::is_empty(p, ec);
    throw InputError(path, std::nullopt,
                     std::string(empty ? "folder is empty: " : "") +
                         "no known RGB-D sequence layout (expected a ScanNet .sens file, or a "
                         "folder with _info.txt (3RScan), rgb.txt + depth.txt (TUM), "
                         "color/ depth/ pose/ (ScanNet export or synthetic), or "
                         "frame-XXXXXX.depth.png files (7-Scenes))");
}

std::unique_ptr<FrameSource> OpenFrameSource(const std::string& path,
                                             const SourceOptions& options) {
    return OpenFrameSource(path, DetectFormat(path), options);
}

std::unique_ptr<FrameSource> OpenFrameSource(const std::string& path, SequenceFormat format,
                                             const SourceOptions& options) {
    std::unique_ptr<FrameSource> source = OpenReader(path, format, options);
    source->AlignGravity();
    return source;
}

}  // namespace sgf::io
