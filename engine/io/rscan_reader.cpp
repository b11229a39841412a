#include "engine/io/rscan_reader.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <utility>

#include "engine/core/error.h"
#include "engine/io/frame_files.h"
#include "engine/io/image_io.h"
#include "engine/io/text_parse.h"

namespace sgf::io {
namespace {
namespace fs = std::filesystem;

struct Parsed {
    SequenceInfo info;
    std::string dir;                  // the folder holding _info.txt and the frames
    CameraIntrinsics raw_depth_intr;  // before rotation
};

const std::string& Require(const std::map<std::string, std::string>& kv, const std::string& key,
                           const std::string& file) {
    auto it = kv.find(key);
    if (it == kv.end()) throw InputError(file, std::nullopt, "missing key '" + key + "'");
    return it->second;
}

long long PositiveInt(const std::map<std::string, std::string>& kv, const std::string& key,
                      const std::string& file) {
    const std::vector<double> v = ParseNumbersExactly(Require(kv, key, file), 1, file);
    if (v[0] <= 0 || v[0] != std::floor(v[0]) || v[0] > 1e9) {
        throw InputError(file, std::nullopt, "'" + key + "' must be a positive integer");
    }
    return static_cast<long long>(v[0]);
}

CameraIntrinsics Intrinsics(const std::map<std::string, std::string>& kv, const std::string& key,
                            int width, int height, const std::string& file) {
    const std::vector<double> v = ParseNumbers(Require(kv, key, file), file);
    if (v.size() != 16 && v.size() != 9) {
        throw InputError(file, std::nullopt,
                         "'" + key + "' must have 16 numbers (4x4) or 9 (3x3), found " +
                             std::to_string(v.size()));
    }
    Eigen::Matrix3d K;
    const int stride = v.size() == 16 ? 4 : 3;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) K(r, c) = v[static_cast<std::size_t>(r * stride + c)];
    }
    try {
        return IntrinsicsFromK(K, width, height, file);
    } catch (const InputError& e) {
        throw InputError(file, std::nullopt, key + ": " + e.reason());
    }
}

std::string FramePath(const std::string& dir, long long n, const char* suffix) {
    char name[64];
    std::snprintf(name, sizeof(name), "frame-%06lld.%s", n, suffix);
    return (fs::path(dir) / name).string();
}

Parsed Parse(const std::string& path, bool rotate) {
    Parsed p;
    std::error_code ec;
    p.dir = fs::exists(fs::path(path) / "_info.txt", ec) ? path
                                                         : (fs::path(path) / "sequence").string();
    const std::string info_path = (fs::path(p.dir) / "_info.txt").string();
    const auto kv = ParseKeyValues(ReadTextFile(info_path), info_path);
    const int cw = static_cast<int>(PositiveInt(kv, "m_colorWidth", info_path));
    const int ch = static_cast<int>(PositiveInt(kv, "m_colorHeight", info_path));
    const int dw = static_cast<int>(PositiveInt(kv, "m_depthWidth", info_path));
    const int dh = static_cast<int>(PositiveInt(kv, "m_depthHeight", info_path));
    double depth_shift = 1000.0;
    if (kv.count("m_depthShift")) {
        depth_shift = ParseNumbersExactly(kv.at("m_depthShift"), 1, info_path)[0];
        if (!(depth_shift > 0.0)) {
            throw InputError(info_path, std::nullopt, "'m_depthShift' must be positive");
        }
    }
    SequenceInfo& info = p.info;
    info.format = SequenceFormat::kRScan;
    info.path = path;
    info.raw_frame_count = static_cast<std::size_t>(PositiveInt(kv, "m_frames.size", info_path));
    info.color_width = cw;
    info.color_height = ch;
    info.depth_width = dw;
    info.depth_height = dh;
    info.color_intrinsics = Intrinsics(kv, "m_calibrationColorIntrinsic", cw, ch, info_path);
    p.raw_depth_intr = Intrinsics(kv, "m_calibrationDepthIntrinsic", dw, dh, info_path);
    info.depth_intrinsics =
        rotate ? RotateIntrinsics90Clockwise(p.raw_depth_intr) : p.raw_depth_intr;
    info.depth_scale = depth_shift;
    return p;
}

class RScanReader final : public FrameSource {
public:
    RScanReader(const std::string& path, const SourceOptions& options)
        : RScanReader(Parse(path, options.rotate_3rscan), options) {}

protected:
    RgbdFrame ReadRaw(long long raw_index) override {
        FrameFilesSpec spec;
        spec.depth_path = FramePath(dir_, raw_index, "depth.pgm");
        spec.color_paths = {FramePath(dir_, raw_index, "color.jpg"),
                            FramePath(dir_, raw_index, "color.png")};
        spec.pose_path = FramePath(dir_, raw_index, "pose.txt");
        spec.depth_intrinsics = raw_depth_intr_;
        spec.color_intrinsics = info_.color_intrinsics;
        spec.depth_scale = info_.depth_scale;
        RgbdFrame frame = ReadFrameFiles(spec, raw_index);
        if (options_.rotate_3rscan) {
            frame.depth_m = Rotate90Clockwise(frame.depth_m);
            frame.color = Rotate90Clockwise(frame.color);
            const Eigen::Matrix4d T = frame.T_camera_to_world.matrix();
            frame.T_camera_to_world.matrix() = RotatePose90Clockwise(T);
        }
        return frame;
    }
    std::string FrameFile(long long raw_index) const override {
        return FramePath(dir_, raw_index, "pose.txt");
    }
    // Raw frames are sideways: the upright image's -y is the raw camera's -x
    // (RotatePose90Clockwise).
    Eigen::Vector3d ImageUpInCamera() const override {
        return options_.rotate_3rscan ? Eigen::Vector3d(0.0, -1.0, 0.0)
                                      : Eigen::Vector3d(-1.0, 0.0, 0.0);
    }

private:
    RScanReader(Parsed p, const SourceOptions& options)
        : FrameSource(std::move(p.info), options),
          dir_(std::move(p.dir)),
          raw_depth_intr_(p.raw_depth_intr) {}

    std::string dir_;
    CameraIntrinsics raw_depth_intr_;
};

}  // namespace

CameraIntrinsics RotateIntrinsics90Clockwise(const CameraIntrinsics& raw) {
    CameraIntrinsics out;
    out.width = raw.height;
    out.height = raw.width;
    out.fx = raw.fy;
    out.fy = raw.fx;
    out.cx = raw.height - 1 - raw.cy;
    out.cy = raw.cx;
    return out;
}

Eigen::Matrix4d RotatePose90Clockwise(const Eigen::Matrix4d& T) {
    // A rotated pixel (u', v') = (H-1-v, u) back-projects to x' = -y, y' = x: the raw-camera
    // point is (x, y, z) = (y', -x', z).
    Eigen::Matrix4d R = Eigen::Matrix4d::Identity();
    R.topLeftCorner<3, 3>() << 0, 1, 0, -1, 0, 0, 0, 0, 1;
    return T * R;
}

std::unique_ptr<FrameSource> OpenRScan(const std::string& path, const SourceOptions& options) {
    return std::make_unique<RScanReader>(path, options);
}

}  // namespace sgf::io
