#include "tests/support/fixtures.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>
#include <zlib.h>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace sgf::test {
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Folders and files
// ---------------------------------------------------------------------------------------------

TempDir::TempDir() {
    std::string pattern = (fs::path(testing::TempDir()) / "sgf-test-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
}

TempDir::~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
}

std::string TempDir::operator/(const std::string& name) const {
    return (fs::path(path_) / name).string();
}

std::string SharedDataDir() { return (fs::path(SGF_SHARED_DIR) / "data").string(); }

namespace {

void MakeParent(const std::string& path) {
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty()) fs::create_directories(parent);
}

void WriteBytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    MakeParent(path);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write fixture " + path);
}

std::string FrameName(long long n, const char* suffix) {
    char name[64];
    std::snprintf(name, sizeof(name), "frame-%06lld.%s", n, suffix);
    return name;
}

std::string K4Text(const CameraIntrinsics& k) {
    char text[256];
    std::snprintf(text, sizeof(text), "%.17g 0 %.17g 0 0 %.17g %.17g 0 0 0 1 0 0 0 0 1", k.fx, k.cx,
                  k.fy, k.cy);
    return text;
}

Eigen::Matrix4d K4(const CameraIntrinsics& k) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = k.K();
    return m;
}

}  // namespace

void WriteText(const std::string& path, const std::string& text) {
    WriteBytes(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

void WriteMatrixFile(const std::string& path, const Eigen::MatrixXd& m) {
    std::string text;
    char num[40];
    for (int r = 0; r < m.rows(); ++r) {
        for (int c = 0; c < m.cols(); ++c) {
            std::snprintf(num, sizeof(num), "%.17g", m(r, c));
            text += num;
            text += c + 1 < m.cols() ? " " : "\n";
        }
    }
    WriteText(path, text);
}

void WriteDepthPng(const std::string& path, const Image<std::uint16_t>& depth) {
    const cv::Mat m(depth.height(), depth.width(), CV_16UC1,
                    const_cast<std::uint16_t*>(depth.data()));
    std::vector<std::uint8_t> bytes;
    if (!cv::imencode(".png", m, bytes)) throw std::runtime_error("png encode failed");
    WriteBytes(path, bytes);
}

void WritePgm16(const std::string& path, const Image<std::uint16_t>& depth, bool binary) {
    std::string header = std::string(binary ? "P5" : "P2") + "\n# fixture\n" +
                         std::to_string(depth.width()) + " " + std::to_string(depth.height()) +
                         "\n65535\n";
    std::vector<std::uint8_t> bytes(header.begin(), header.end());
    for (std::size_t i = 0; i < depth.size(); ++i) {
        const std::uint16_t v = depth.data()[i];
        if (binary) {
            bytes.push_back(static_cast<std::uint8_t>(v >> 8));
            bytes.push_back(static_cast<std::uint8_t>(v & 0xFF));
        } else {
            const std::string t = std::to_string(v) + ((i + 1) % depth.width() == 0 ? "\n" : " ");
            bytes.insert(bytes.end(), t.begin(), t.end());
        }
    }
    WriteBytes(path, bytes);
}

std::vector<std::uint8_t> EncodeColor(const ColorImage& color, const std::string& ext) {
    cv::Mat bgr(color.height(), color.width(), CV_8UC3);
    for (int y = 0; y < color.height(); ++y) {
        for (int x = 0; x < color.width(); ++x) {
            const Rgb8 c = color.at(x, y);
            bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(c.b, c.g, c.r);
        }
    }
    std::vector<std::uint8_t> bytes;
    std::vector<int> params;
    if (ext == ".jpg") params = {cv::IMWRITE_JPEG_QUALITY, 98};
    if (!cv::imencode(ext, bgr, bytes, params)) throw std::runtime_error("encode failed");
    return bytes;
}

void WriteColor(const std::string& path, const ColorImage& color) {
    WriteBytes(path, EncodeColor(color, fs::path(path).extension().string()));
}

int TestPngValue(int x, int y, int c) { return (x * 7 + y * 3 + c * 50) % 256; }

std::vector<std::uint8_t> EncodeTestPng(int w, int h, int channels, int bits) {
    cv::Mat m(h, w, CV_MAKETYPE(bits == 16 ? CV_16U : CV_8U, channels));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < channels; ++c) {
                const int v = TestPngValue(x, y, c);
                if (bits == 16) {
                    m.ptr<std::uint16_t>(y)[x * channels + c] = static_cast<std::uint16_t>(v * 257);
                } else {
                    m.ptr<std::uint8_t>(y)[x * channels + c] = static_cast<std::uint8_t>(v);
                }
            }
        }
    }
    std::vector<std::uint8_t> bytes;
    if (!cv::imencode(".png", m, bytes)) throw std::runtime_error("png encode failed");
    return bytes;
}

void WriteFileBytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    WriteBytes(path, bytes);
}

void TruncateFile(const std::string& path, std::size_t size) { fs::resize_file(path, size); }

std::size_t FileSize(const std::string& path) {
    return static_cast<std::size_t>(fs::file_size(path));
}

// ---------------------------------------------------------------------------------------------
// Content
// ---------------------------------------------------------------------------------------------

CameraIntrinsics FixtureColorIntrinsics(const FixtureSpec& spec) {
    const CameraIntrinsics& d = spec.depth_intrinsics;
    if (spec.color_scale == 1) return d;
    return d.Resized(d.width * spec.color_scale, d.height * spec.color_scale);
}

std::uint16_t FixtureDepthMm(int u, int v, int f) {
    if (u % 16 == 5 && v % 12 == 7) return 0;
    return static_cast<std::uint16_t>(1000 + 8 * u + 4 * v + 50 * f);
}

bool FixtureIs65535(int u, int v) { return u == 1 && v == 2; }

namespace {
double ColorR(double u, int w) { return u * 180.0 / (w - 1); }
double ColorG(double v, int h) { return v * 180.0 / (h - 1); }
double ColorB(int f) { return 20.0 + 40.0 * f; }
}  // namespace

Rgb8 FixtureColor(int u, int v, int f, int w, int h) {
    return {static_cast<std::uint8_t>(std::lround(ColorR(u, w))),
            static_cast<std::uint8_t>(std::lround(ColorG(v, h))),
            static_cast<std::uint8_t>(std::lround(ColorB(f)))};
}

Eigen::Vector3d ExpectedRegisteredColor(const FixtureSpec& spec, int u, int v, int f) {
    const CameraIntrinsics& d = spec.depth_intrinsics;
    const CameraIntrinsics c = FixtureColorIntrinsics(spec);
    const double uc = c.fx * (u - d.cx) / d.fx + c.cx;
    const double vc = c.fy * (v - d.cy) / d.fy + c.cy;
    return {ColorR(uc, c.width), ColorG(vc, c.height), ColorB(f)};
}

Eigen::Matrix4d FixturePoseAt(double s) {
    const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 1.0, 0.1).normalized();
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.3 + 0.1 * s, axis).toRotationMatrix();
    T.topRightCorner<3, 1>() = Eigen::Vector3d(0.5 + 0.1 * s, -0.2, 1.0 + 0.05 * s);
    return T;
}

Eigen::Matrix4d FixturePose(int f) { return FixturePoseAt(f); }

Image<std::uint16_t> FixtureDepthImage(const FixtureSpec& spec, int f, bool mark_65535) {
    const int w = spec.depth_intrinsics.width, h = spec.depth_intrinsics.height;
    Image<std::uint16_t> img(w, h);
    for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
            const double mm = FixtureDepthMm(u, v, f);
            img.at(u, v) = static_cast<std::uint16_t>(std::lround(mm * spec.depth_scale / 1000.0));
            if (mark_65535 && FixtureIs65535(u, v)) img.at(u, v) = 65535;
        }
    }
    return img;
}

ColorImage FixtureColorImage(const FixtureSpec& spec, int f) {
    const CameraIntrinsics c = FixtureColorIntrinsics(spec);
    ColorImage img(c.width, c.height);
    for (int v = 0; v < c.height; ++v) {
        for (int u = 0; u < c.width; ++u) img.at(u, v) = FixtureColor(u, v, f, c.width, c.height);
    }
    return img;
}

// ---------------------------------------------------------------------------------------------
// Formats
// ---------------------------------------------------------------------------------------------

void WriteSevenScenes(const std::string& dir, const FixtureSpec& spec) {
    fs::create_directories(dir);
    const fs::path d(dir);
    const char* color_suffix = spec.jpeg_color ? "color.jpg" : "color.png";
    for (int f = 0; f < spec.frames; ++f) {
        const long long n = spec.first_number + f;
        WriteDepthPng((d / FrameName(n, "depth.png")).string(), FixtureDepthImage(spec, f, true));
        WriteColor((d / FrameName(n, color_suffix)).string(), FixtureColorImage(spec, f));
        WriteMatrixFile((d / FrameName(n, "pose.txt")).string(), FixturePose(f));
    }
    if (spec.write_intrinsics) {
        WriteMatrixFile((d / "camera-intrinsics.txt").string(), spec.depth_intrinsics.K());
    }
}

void WriteScanNetFolder(const std::string& dir, const FixtureSpec& spec, bool synthetic) {
    const fs::path d(dir);
    const std::string ext = spec.jpeg_color ? ".jpg" : ".png";
    for (int f = 0; f < spec.frames; ++f) {
        const std::string n = std::to_string(f);
        WriteDepthPng((d / "depth" / (n + ".png")).string(), FixtureDepthImage(spec, f));
        WriteColor((d / "color" / (n + ext)).string(), FixtureColorImage(spec, f));
        WriteMatrixFile((d / "pose" / (n + ".txt")).string(), FixturePose(f));
    }
    WriteText((d / "intrinsic" / "intrinsic_depth.txt").string(),
              K4Text(spec.depth_intrinsics) + "\n");
    WriteText((d / "intrinsic" / "intrinsic_color.txt").string(),
              K4Text(FixtureColorIntrinsics(spec)) + "\n");
    if (synthetic) {
        fs::create_directories(d / "gt");
        WriteText((d / "scene.json").string(), "{\"objects\": []}\n");
    }
}

void WriteRScan(const std::string& dir, const FixtureSpec& spec) {
    const fs::path seq = fs::path(dir) / "sequence";
    const CameraIntrinsics& dk = spec.depth_intrinsics;
    const CameraIntrinsics ck = FixtureColorIntrinsics(spec);
    std::string info;
    info += "m_versionNumber = 4\nm_sensorName = StructureSensor (fixture)\n";
    info += "m_colorWidth = " + std::to_string(ck.width) + "\n";
    info += "m_colorHeight = " + std::to_string(ck.height) + "\n";
    info += "m_depthWidth = " + std::to_string(dk.width) + "\n";
    info += "m_depthHeight = " + std::to_string(dk.height) + "\n";
    info += "m_depthShift = 1000\n";
    info += "m_calibrationColorIntrinsic = " + K4Text(ck) + "\n";
    info += "m_calibrationColorExtrinsic = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n";
    info += "m_calibrationDepthIntrinsic = " + K4Text(dk) + "\n";
    info += "m_calibrationDepthExtrinsic = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n";
    info += "m_frames.size = " + std::to_string(spec.frames) + "\n";
    WriteText((seq / "_info.txt").string(), info);
    for (int f = 0; f < spec.frames; ++f) {
        WritePgm16((seq / FrameName(f, "depth.pgm")).string(), FixtureDepthImage(spec, f));
        WriteColor((seq / FrameName(f, "color.jpg")).string(), FixtureColorImage(spec, f));
        WriteMatrixFile((seq / FrameName(f, "pose.txt")).string(), FixturePose(f));
    }
}

double TumDepthTime(int f) { return 1305031102.0 + 0.04 * f; }
double TumFrameTime(double t) { return (t - 1305031102.0) / 0.04; }

void WriteTum(const std::string& dir, const FixtureSpec& spec) {
    const fs::path d(dir);
    std::string rgb = "# color images\n# file: 'fixture'\n# timestamp filename\n";
    std::string depth = "# depth maps\n# file: 'fixture'\n# timestamp filename\n";
    char line[128];
    for (int f = 0; f < spec.frames; ++f) {
        const double td = TumDepthTime(f);
        const double tc = td + 0.004;
        std::snprintf(line, sizeof(line), "%.6f", td);
        const std::string depth_name = std::string("depth/") + line + ".png";
        depth += std::string(line) + " " + depth_name + "\n";
        std::snprintf(line, sizeof(line), "%.6f", tc);
        const std::string rgb_name = std::string("rgb/") + line + ".png";
        rgb += std::string(line) + " " + rgb_name + "\n";
        WriteDepthPng((d / depth_name).string(), FixtureDepthImage(spec, f));
        WriteColor((d / rgb_name).string(), FixtureColorImage(spec, f));
    }
    std::string gt = "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n";
    const int samples =
        static_cast<int>((TumDepthTime(spec.frames - 1) - TumDepthTime(0)) / 0.01) + 7;
    for (int k = 0; k < samples; ++k) {
        // The pose is computed at the timestamp as printed, so interpolation is exact.
        char stamp[64];
        std::snprintf(stamp, sizeof(stamp), "%.6f", TumDepthTime(0) - 0.033 + 0.01 * k);
        const double t = std::strtod(stamp, nullptr);
        const Eigen::Matrix4d T = FixturePoseAt(TumFrameTime(t));
        const Eigen::Quaterniond q(Eigen::Matrix3d(T.topLeftCorner<3, 3>()));
        char row[256];
        std::snprintf(row, sizeof(row), "%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", stamp,
                      T(0, 3), T(1, 3), T(2, 3), q.x(), q.y(), q.z(), q.w());
        gt += row;
    }
    WriteText((d / "groundtruth.txt").string(), gt);
    WriteText((d / "rgb.txt").string(), rgb);
    WriteText((d / "depth.txt").string(), depth);
}

// ---------------------------------------------------------------------------------------------
// ScanNet .sens
// ---------------------------------------------------------------------------------------------

namespace {

template <typename T>
void Put(std::vector<std::uint8_t>& out, T v) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.insert(out.end(), b, b + sizeof(T));
}

void PutMatrix(std::vector<std::uint8_t>& out, const Eigen::Matrix4d& m) {
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) Put<float>(out, static_cast<float>(m(r, c)));
    }
}

}  // namespace

std::vector<std::size_t> WriteSens(const std::string& path, const FixtureSpec& spec,
                                   const SensOptions& options) {
    const CameraIntrinsics& dk = spec.depth_intrinsics;
    const CameraIntrinsics ck = FixtureColorIntrinsics(spec);
    std::vector<std::uint8_t> out;
    Put<std::uint32_t>(out, options.version);
    const std::string sensor = "fixture-sensor";
    Put<std::uint64_t>(out, sensor.size());
    out.insert(out.end(), sensor.begin(), sensor.end());
    PutMatrix(out, K4(ck));
    PutMatrix(out, Eigen::Matrix4d::Identity());
    PutMatrix(out, K4(dk));
    PutMatrix(out, Eigen::Matrix4d::Identity());
    Put<std::int32_t>(out, options.color_compression);
    Put<std::int32_t>(out, options.depth_compression);
    Put<std::uint32_t>(out, static_cast<std::uint32_t>(ck.width));
    Put<std::uint32_t>(out, static_cast<std::uint32_t>(ck.height));
    Put<std::uint32_t>(out, static_cast<std::uint32_t>(dk.width));
    Put<std::uint32_t>(out, static_cast<std::uint32_t>(dk.height));
    Put<float>(out, static_cast<float>(spec.depth_scale));
    Put<std::uint64_t>(out, static_cast<std::uint64_t>(spec.frames));
    std::vector<std::size_t> offsets;
    for (int f = 0; f < spec.frames; ++f) {
        offsets.push_back(out.size());
        const ColorImage color = FixtureColorImage(spec, f);
        std::vector<std::uint8_t> color_bytes;
        if (options.color_compression == 0) {
            const auto* p = reinterpret_cast<const std::uint8_t*>(color.data());
            color_bytes.assign(p, p + color.size() * 3);
        } else {
            color_bytes = EncodeColor(color, options.color_compression == 1 ? ".png" : ".jpg");
        }
        const Image<std::uint16_t> depth = FixtureDepthImage(spec, f);
        std::vector<std::uint8_t> depth_raw;
        for (std::size_t i = 0; i < depth.size(); ++i)
            Put<std::uint16_t>(depth_raw, depth.data()[i]);
        std::vector<std::uint8_t> depth_bytes;
        if (options.depth_compression == 1) {
            uLongf len = compressBound(static_cast<uLong>(depth_raw.size()));
            depth_bytes.resize(len);
            if (compress2(depth_bytes.data(), &len, depth_raw.data(),
                          static_cast<uLong>(depth_raw.size()), 6) != Z_OK) {
                throw std::runtime_error("zlib compress failed");
            }
            depth_bytes.resize(len);
        } else {
            depth_bytes = depth_raw;
        }
        const bool overridden = static_cast<std::size_t>(f) < options.pose_override.size();
        PutMatrix(out,
                  overridden ? options.pose_override[static_cast<std::size_t>(f)] : FixturePose(f));
        Put<std::uint64_t>(out, 1000000ull * static_cast<std::uint64_t>(f) + 33);      // colour, us
        Put<std::uint64_t>(out, 1000000ull * static_cast<std::uint64_t>(f) + 500000);  // depth, us
        Put<std::uint64_t>(out, color_bytes.size());
        Put<std::uint64_t>(out, depth_bytes.size());
        out.insert(out.end(), color_bytes.begin(), color_bytes.end());
        out.insert(out.end(), depth_bytes.begin(), depth_bytes.end());
    }
    WriteBytes(path, out);
    return offsets;
}

}  // namespace sgf::test
