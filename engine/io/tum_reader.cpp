#include "engine/io/tum_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/io/frame_files.h"
#include "engine/io/image_io.h"
#include "engine/io/text_parse.h"

namespace sgf::io {
namespace {
namespace fs = std::filesystem;

constexpr double kDepthScale = 5000.0;  // TUM: 5000 units per metre

struct Stamped {
    double t = 0.0;
    std::string path;
};

struct GroundTruth {
    double t = 0.0;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // raw (x y z w), may be non-unit
};

struct TumFrame {
    double t = 0.0;  // depth timestamp, s
    std::string depth_path;
    std::string color_path;
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
};

struct Parsed {
    SequenceInfo info;
    std::vector<TumFrame> frames;
};

// Non-comment, non-blank lines of a TUM list, with their 1-based line numbers.
std::vector<std::pair<int, std::string>> ListLines(const std::string& file) {
    std::vector<std::pair<int, std::string>> lines;
    std::istringstream in(ReadTextFile(file));
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        const std::string t = Trim(line);
        if (t.empty() || t[0] == '#') continue;
        lines.emplace_back(n, t);
    }
    return lines;
}

std::vector<Stamped> ReadImageList(const std::string& dir, const std::string& name) {
    const std::string file = (fs::path(dir) / name).string();
    std::vector<Stamped> out;
    for (const auto& [n, line] : ListLines(file)) {
        std::istringstream ls(line);
        std::string stamp, image;
        ls >> stamp >> image;
        const std::string where = "line " + std::to_string(n) + ": ";
        if (image.empty())
            throw InputError(file, std::nullopt, where + "expected 'timestamp filename'");
        char* end = nullptr;
        const double t = std::strtod(stamp.c_str(), &end);
        if (*end != '\0' || !std::isfinite(t)) {
            throw InputError(file, std::nullopt, where + "bad timestamp '" + stamp + "'");
        }
        out.push_back({t, (fs::path(dir) / image).string()});
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const Stamped& a, const Stamped& b) { return a.t < b.t; });
    return out;
}

std::vector<GroundTruth> ReadGroundTruth(const std::string& dir) {
    const std::string file = (fs::path(dir) / "groundtruth.txt").string();
    std::vector<GroundTruth> out;
    for (const auto& [n, line] : ListLines(file)) {
        std::vector<double> v;
        try {
            v = ParseNumbersExactly(line, 8, file, std::nullopt, NonFinite::kAllow);
        } catch (const InputError& e) {
            throw InputError(file, std::nullopt,
                             "line " + std::to_string(n) + ": " + e.reason() +
                                 " (expected 'timestamp tx ty tz qx qy qz qw')");
        }
        GroundTruth g;
        g.t = v[0];
        g.p = {v[1], v[2], v[3]};
        g.q = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);  // Eigen takes w first
        out.push_back(g);
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const GroundTruth& a, const GroundTruth& b) { return a.t < b.t; });
    return out;
}

// A bad quaternion (zero, NaN) yields a matrix that CheckRigid rejects when the frame is read.
Eigen::Matrix4d ToMatrix(const Eigen::Vector3d& p, Eigen::Quaterniond q) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    const double norm = q.norm();
    if (std::isfinite(norm) && norm > 1e-9) q.coeffs() /= norm;
    T.topLeftCorner<3, 3>() = q.toRotationMatrix();
    T.topRightCorner<3, 1>() = p;
    if (!(std::isfinite(norm) && norm > 1e-9)) T.topLeftCorner<3, 3>().setZero();
    if (!p.allFinite() || !std::isfinite(norm)) T(0, 0) = std::numeric_limits<double>::quiet_NaN();
    return T;
}

// Index of the list entry nearest to `t`, or -1 when none is within `max_dt`.
long long Nearest(const std::vector<Stamped>& list, double t, double max_dt) {
    auto it = std::lower_bound(list.begin(), list.end(), t,
                               [](const Stamped& s, double x) { return s.t < x; });
    long long best = -1;
    double best_dt = max_dt;
    for (auto c : {it, it == list.begin() ? list.end() : std::prev(it)}) {
        if (c == list.end()) continue;
        const double dt = std::abs(c->t - t);
        if (dt <= best_dt) {
            best_dt = dt;
            best = c - list.begin();
        }
    }
    return best;
}

// The ground-truth pose at `t`: interpolated (linear position, slerp rotation) between the two
// bracketing samples when both are within `max_dt`, else the nearest within `max_dt`.
std::optional<Eigen::Matrix4d> PoseAt(const std::vector<GroundTruth>& gt, double t, double max_dt) {
    auto hi = std::lower_bound(gt.begin(), gt.end(), t,
                               [](const GroundTruth& g, double x) { return g.t < x; });
    const GroundTruth* after = hi == gt.end() ? nullptr : &*hi;
    const GroundTruth* before = hi == gt.begin() ? nullptr : &*std::prev(hi);
    const bool after_ok = after && after->t - t <= max_dt;
    const bool before_ok = before && t - before->t <= max_dt;
    if (after_ok && before_ok && after->t > before->t) {
        const double a = (t - before->t) / (after->t - before->t);
        const Eigen::Vector3d p = (1.0 - a) * before->p + a * after->p;
        Eigen::Quaterniond q0 = before->q, q1 = after->q;
        const double n0 = q0.norm(), n1 = q1.norm();
        if (!(n0 > 1e-9 && n1 > 1e-9 && std::isfinite(n0) && std::isfinite(n1))) {
            return ToMatrix(p, Eigen::Quaterniond(0, 0, 0, 0));
        }
        q0.coeffs() /= n0;
        q1.coeffs() /= n1;
        return ToMatrix(p, q0.slerp(a, q1));
    }
    if (after_ok && (!before_ok || after->t - t <= t - before->t))
        return ToMatrix(after->p, after->q);
    if (before_ok) return ToMatrix(before->p, before->q);
    return std::nullopt;
}

CameraIntrinsics TumIntrinsics(const std::string& dir, int width, int height) {
    for (const char* name : {"camera-intrinsics.txt", "intrinsics.txt"}) {
        const std::string file = (fs::path(dir) / name).string();
        std::error_code ec;
        if (fs::exists(file, ec))
            return IntrinsicsFromK(ReadCameraMatrix(file), width, height, file);
    }
    std::string folder = fs::absolute(fs::path(dir)).lexically_normal().string();
    for (char& c : folder) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    CameraIntrinsics k;
    k.width = width;
    k.height = height;
    // Published calibrations of the three Kinects (TUM RGB-D "file formats" page).
    if (folder.find("freiburg1") != std::string::npos) {
        k.fx = 517.3, k.fy = 516.5, k.cx = 318.6, k.cy = 255.3;
    } else if (folder.find("freiburg2") != std::string::npos) {
        k.fx = 520.9, k.fy = 521.0, k.cx = 325.1, k.cy = 249.7;
    } else if (folder.find("freiburg3") != std::string::npos) {
        k.fx = 535.4, k.fy = 539.2, k.cx = 320.1, k.cy = 247.6;
    } else {
        k.fx = 525.0, k.fy = 525.0, k.cx = 319.5, k.cy = 239.5;
    }
    return k;
}

Parsed Parse(const std::string& path, double max_dt) {
    Parsed p;
    const std::vector<Stamped> rgb = ReadImageList(path, "rgb.txt");
    const std::vector<Stamped> depth = ReadImageList(path, "depth.txt");
    const std::vector<GroundTruth> gt = ReadGroundTruth(path);
    std::size_t dropped = 0;
    for (const Stamped& d : depth) {
        const long long c = Nearest(rgb, d.t, max_dt);
        const auto T = PoseAt(gt, d.t, max_dt);
        if (c < 0 || !T) {
            ++dropped;
            continue;
        }
        p.frames.push_back({d.t, d.path, rgb[static_cast<std::size_t>(c)].path, *T});
    }
    if (p.frames.empty()) {
        std::ostringstream s;
        s << "no depth frame has an rgb image and a ground-truth pose within " << max_dt << " s ("
          << depth.size() << " depth, " << rgb.size() << " rgb, " << gt.size()
          << " ground-truth entries)";
        throw InputError(path, std::nullopt, s.str());
    }
    if (dropped > 0) {
        LogWarning(path + ": dropped " + std::to_string(dropped) + " of " +
                   std::to_string(depth.size()) +
                   " depth frames without an rgb image and ground-truth pose within the "
                   "association tolerance");
    }
    const Depth16Image d0 = ReadDepthImage16(p.frames[0].depth_path, 0);
    const ColorImage c0 = ReadColorImage(p.frames[0].color_path, 0);
    SequenceInfo& info = p.info;
    info.format = SequenceFormat::kTum;
    info.path = path;
    info.raw_frame_count = p.frames.size();
    info.depth_width = d0.width();
    info.depth_height = d0.height();
    info.color_width = c0.width();
    info.color_height = c0.height();
    info.depth_intrinsics = TumIntrinsics(path, d0.width(), d0.height());
    // TUM's colour and depth are registered by the driver: one calibration.
    info.color_intrinsics = (c0.width() == d0.width() && c0.height() == d0.height())
                                ? info.depth_intrinsics
                                : info.depth_intrinsics.Resized(c0.width(), c0.height());
    info.depth_scale = kDepthScale;
    return p;
}

class TumReader final : public FrameSource {
public:
    TumReader(const std::string& path, const SourceOptions& options)
        : TumReader(Parse(path, options.tum_max_dt_s), options) {}

protected:
    RgbdFrame ReadRaw(long long raw_index) override {
        const TumFrame& f = frames_[static_cast<std::size_t>(raw_index)];
        RgbdFrame frame;
        const Depth16Image raw = ReadDepthImage16(f.depth_path, raw_index);
        const CameraIntrinsics& dk = info_.depth_intrinsics;
        if (raw.width() != dk.width || raw.height() != dk.height) {
            throw InputError(f.depth_path, raw_index,
                             "wrong image size: " + SizeText(raw.width(), raw.height()) +
                                 ", expected " + SizeText(dk.width, dk.height));
        }
        frame.depth_m = DepthToMetres(raw, kDepthScale);
        CheckDepthUnits(frame.depth_m, kDepthScale, f.depth_path, raw_index);
        const ColorImage color = ReadColorImage(f.color_path, raw_index);
        const CameraIntrinsics& ck = info_.color_intrinsics;
        if (color.width() != ck.width || color.height() != ck.height) {
            throw InputError(f.color_path, raw_index,
                             "wrong image size: " + SizeText(color.width(), color.height()) +
                                 ", expected " + SizeText(ck.width, ck.height));
        }
        frame.color = RegisterColorToDepth(color, ck, dk);
        frame.T_camera_to_world.matrix() = f.T;
        frame.timestamp_s = f.t;
        return frame;
    }
    std::string FrameFile(long long /*raw_index*/) const override {
        return (fs::path(info_.path) / "groundtruth.txt").string();
    }

private:
    TumReader(Parsed p, const SourceOptions& options)
        : FrameSource(std::move(p.info), options), frames_(std::move(p.frames)) {}

    std::vector<TumFrame> frames_;
};

}  // namespace

std::unique_ptr<FrameSource> OpenTum(const std::string& path, const SourceOptions& options) {
    return std::make_unique<TumReader>(path, options);
}

}  // namespace sgf::io
