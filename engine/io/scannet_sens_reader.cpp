#include "engine/io/scannet_sens_reader.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include <zlib.h>

#include "engine/core/error.h"
#include "engine/io/frame_files.h"
#include "engine/io/image_io.h"
#include "engine/io/text_parse.h"

namespace sgf::io {
namespace {

// Compression codes of ScanNet's SensorData (sensorData.h).
enum ColorCompression : std::int32_t {
    kColorUnknown = -1,
    kColorRaw = 0,
    kColorPng = 1,
    kColorJpeg = 2
};
enum DepthCompression : std::int32_t {
    kDepthUnknown = -1,
    kDepthRaw = 0,
    kDepthZlib = 1,
    kDepthOcci = 2
};

struct SensFrame {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    std::uint64_t timestamp_color_us = 0;
    std::uint64_t timestamp_depth_us = 0;
    std::uint64_t color_bytes = 0;
    std::uint64_t depth_bytes = 0;
    std::uint64_t data_offset = 0;  // first colour byte
};

struct Parsed {
    SequenceInfo info;
    std::int32_t color_compression = kColorUnknown;
    std::int32_t depth_compression = kDepthUnknown;
    std::vector<SensFrame> frames;
};

// Little-endian reads from the stream with truncation reported as an InputError.
class SensStream {
public:
    explicit SensStream(const std::string& path) : path_(path), in_(path, std::ios::binary) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec) || !in_) {
            throw InputError(path, std::nullopt, "cannot open: no such file");
        }
        size_ = std::filesystem::file_size(path, ec);
    }
    template <typename T>
    T Read(std::optional<long long> frame, const char* what) {
        T v{};
        ReadBytes(&v, sizeof(T), frame, what);
        return v;
    }
    void ReadBytes(void* dst, std::size_t n, std::optional<long long> frame, const char* what) {
        in_.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
        if (static_cast<std::size_t>(in_.gcount()) != n) {
            throw InputError(path_, frame, std::string("truncated .sens file: ") + what);
        }
    }
    Eigen::Matrix4d ReadMatrix(std::optional<long long> frame, const char* what) {
        float m[16];
        ReadBytes(m, sizeof(m), frame, what);
        Eigen::Matrix4d out;
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) out(r, c) = m[r * 4 + c];
        }
        return out;
    }
    std::uint64_t Tell() { return static_cast<std::uint64_t>(in_.tellg()); }
    void Seek(std::uint64_t pos) { in_.seekg(static_cast<std::streamoff>(pos)); }
    std::uint64_t FileSize() const { return size_; }

private:
    std::string path_;
    std::ifstream in_;
    std::uint64_t size_ = 0;
};

static_assert(sizeof(float) == 4, "the .sens format stores 32-bit floats");

Parsed Parse(const std::string& path) {
    Parsed p;
    SensStream s(path);
    const auto nf = std::nullopt;
    const std::uint32_t version = s.Read<std::uint32_t>(nf, "header (version)");
    if (version != 4) {
        throw InputError(path, nf,
                         "unsupported .sens version " + std::to_string(version) + " (expected 4)");
    }
    const std::uint64_t name_len = s.Read<std::uint64_t>(nf, "header (sensor name length)");
    if (name_len > 4096)
        throw InputError(path, nf,
                         "corrupt .sens header: sensor name length " + std::to_string(name_len));
    std::string sensor(static_cast<std::size_t>(name_len), '\0');
    s.ReadBytes(sensor.data(), sensor.size(), nf, "header (sensor name)");
    const Eigen::Matrix4d color_k = s.ReadMatrix(nf, "header (colour intrinsics)");
    s.ReadMatrix(nf, "header (colour extrinsics)");
    const Eigen::Matrix4d depth_k = s.ReadMatrix(nf, "header (depth intrinsics)");
    s.ReadMatrix(nf, "header (depth extrinsics)");
    p.color_compression = s.Read<std::int32_t>(nf, "header (colour compression)");
    p.depth_compression = s.Read<std::int32_t>(nf, "header (depth compression)");
    const std::uint32_t cw = s.Read<std::uint32_t>(nf, "header (colour width)");
    const std::uint32_t ch = s.Read<std::uint32_t>(nf, "header (colour height)");
    const std::uint32_t dw = s.Read<std::uint32_t>(nf, "header (depth width)");
    const std::uint32_t dh = s.Read<std::uint32_t>(nf, "header (depth height)");
    const float depth_shift = s.Read<float>(nf, "header (depth shift)");
    const std::uint64_t num_frames = s.Read<std::uint64_t>(nf, "header (frame count)");

    if (p.color_compression < kColorUnknown || p.color_compression > kColorJpeg) {
        throw InputError(path, nf,
                         "unknown colour compression type " + std::to_string(p.color_compression));
    }
    if (p.depth_compression == kDepthOcci) {
        throw InputError(path, nf, "unsupported depth compression 'occi'");
    }
    if (p.depth_compression != kDepthRaw && p.depth_compression != kDepthZlib) {
        throw InputError(path, nf,
                         "unknown depth compression type " + std::to_string(p.depth_compression));
    }
    if (cw == 0 || ch == 0 || dw == 0 || dh == 0 || cw > 20000 || ch > 20000 || dw > 20000 ||
        dh > 20000) {
        throw InputError(path, nf,
                         "corrupt .sens header: image sizes " + SizeText(int(cw), int(ch)) +
                             " (colour), " + SizeText(int(dw), int(dh)) + " (depth)");
    }
    if (!(std::isfinite(depth_shift) && depth_shift > 0.0f)) {
        throw InputError(path, nf, "corrupt .sens header: depth shift must be positive");
    }
    // Each frame needs at least its 96-byte header: this bounds a corrupt count.
    constexpr std::uint64_t kFrameHeaderBytes = 64 + 4 * 8;
    if (num_frames > s.FileSize() / kFrameHeaderBytes + 1) {
        throw InputError(
            path, nf,
            "truncated .sens file: header says " + std::to_string(num_frames) + " frames");
    }

    SequenceInfo& info = p.info;
    info.format = SequenceFormat::kScanNetSens;
    info.path = path;
    info.raw_frame_count = static_cast<std::size_t>(num_frames);
    info.color_width = static_cast<int>(cw);
    info.color_height = static_cast<int>(ch);
    info.depth_width = static_cast<int>(dw);
    info.depth_height = static_cast<int>(dh);
    info.color_intrinsics = IntrinsicsFromK(color_k.topLeftCorner<3, 3>(), info.color_width,
                                            info.color_height, path + " (colour intrinsics)");
    info.depth_intrinsics = IntrinsicsFromK(depth_k.topLeftCorner<3, 3>(), info.depth_width,
                                            info.depth_height, path + " (depth intrinsics)");
    info.depth_scale = depth_shift;

    // Index every frame once: read its header, seek over its data.
    p.frames.reserve(static_cast<std::size_t>(num_frames));
    for (std::uint64_t i = 0; i < num_frames; ++i) {
        const long long fi = static_cast<long long>(i);
        SensFrame f;
        f.T = s.ReadMatrix(fi, "frame header (pose)");
        f.timestamp_color_us = s.Read<std::uint64_t>(fi, "frame header (colour timestamp)");
        f.timestamp_depth_us = s.Read<std::uint64_t>(fi, "frame header (depth timestamp)");
        f.color_bytes = s.Read<std::uint64_t>(fi, "frame header (colour size)");
        f.depth_bytes = s.Read<std::uint64_t>(fi, "frame header (depth size)");
        f.data_offset = s.Tell();
        const std::uint64_t size = s.FileSize();
        if (f.color_bytes > size || f.depth_bytes > size ||
            f.data_offset + f.color_bytes + f.depth_bytes > size) {
            throw InputError(path, fi,
                             "truncated .sens file: frame data (" + std::to_string(f.color_bytes) +
                                 " colour + " + std::to_string(f.depth_bytes) +
                                 " depth bytes) ends past the end of the file");
        }
        s.Seek(f.data_offset + f.color_bytes + f.depth_bytes);
        p.frames.push_back(f);
    }
    return p;
}

class ScanNetSensReader final : public FrameSource {
public:
    ScanNetSensReader(const std::string& path, const SourceOptions& options)
        : ScanNetSensReader(Parse(path), options) {}

protected:
    RgbdFrame ReadRaw(long long raw_index) override {
        const SensFrame& f = frames_[static_cast<std::size_t>(raw_index)];
        std::vector<std::uint8_t> color_bytes(static_cast<std::size_t>(f.color_bytes));
        std::vector<std::uint8_t> depth_bytes(static_cast<std::size_t>(f.depth_bytes));
        in_.clear();
        in_.seekg(static_cast<std::streamoff>(f.data_offset));
        in_.read(reinterpret_cast<char*>(color_bytes.data()),
                 static_cast<std::streamsize>(color_bytes.size()));
        in_.read(reinterpret_cast<char*>(depth_bytes.data()),
                 static_cast<std::streamsize>(depth_bytes.size()));
        if (!in_)
            throw InputError(info_.path, raw_index, "truncated .sens file: cannot read frame data");

        RgbdFrame frame;
        frame.depth_m = DecodeDepth(depth_bytes, raw_index);
        frame.color = RegisterColorToDepth(DecodeColor(color_bytes, raw_index),
                                           info_.color_intrinsics, info_.depth_intrinsics);
        frame.T_camera_to_world.matrix() = f.T;
        frame.timestamp_s = static_cast<double>(f.timestamp_depth_us) * 1e-6;
        return frame;
    }
    std::string FrameFile(long long /*raw_index*/) const override { return info_.path; }

private:
    ScanNetSensReader(Parsed p, const SourceOptions& options)
        : FrameSource(std::move(p.info), options),
          color_compression_(p.color_compression),
          depth_compression_(p.depth_compression),
          frames_(std::move(p.frames)),
          in_(info_.path, std::ios::binary) {
        if (!in_) throw InputError(info_.path, std::nullopt, "cannot open");
    }

    ColorImage DecodeColor(const std::vector<std::uint8_t>& bytes, long long frame) const {
        const int w = info_.color_width, h = info_.color_height;
        ColorImage color;
        if (color_compression_ == kColorRaw) {
            const std::size_t expected = static_cast<std::size_t>(w) * h * 3;
            if (bytes.size() != expected) {
                throw InputError(info_.path, frame,
                                 "raw colour has " + std::to_string(bytes.size()) +
                                     " bytes, expected " + std::to_string(expected));
            }
            color = ColorImage(w, h);
            std::memcpy(color.data(), bytes.data(), expected);
        } else {
            color = DecodeColorImage(bytes, info_.path, frame);
        }
        if (color.width() != w || color.height() != h) {
            throw InputError(info_.path, frame,
                             "wrong colour image size: " + SizeText(color.width(), color.height()) +
                                 ", expected " + SizeText(w, h));
        }
        return color;
    }

    DepthImage DecodeDepth(const std::vector<std::uint8_t>& bytes, long long frame) const {
        const int w = info_.depth_width, h = info_.depth_height;
        const std::size_t expected = static_cast<std::size_t>(w) * h * 2;
        std::vector<std::uint8_t> raw;
        if (depth_compression_ == kDepthZlib) {
            raw.resize(expected);
            uLongf out_len = static_cast<uLongf>(expected);
            const int rc =
                ::uncompress(raw.data(), &out_len, bytes.data(), static_cast<uLong>(bytes.size()));
            if (rc == Z_BUF_ERROR) {
                throw InputError(info_.path, frame,
                                 "zlib depth is larger than " + std::to_string(expected) +
                                     " bytes (" + SizeText(w, h) + " x 2), or truncated");
            }
            if (rc != Z_OK) {
                throw InputError(info_.path, frame,
                                 "corrupt zlib depth data (zlib error " + std::to_string(rc) + ")");
            }
            if (out_len != expected) {
                throw InputError(info_.path, frame,
                                 "zlib depth has " + std::to_string(out_len) + " bytes, expected " +
                                     std::to_string(expected));
            }
        } else {
            if (bytes.size() != expected) {
                throw InputError(info_.path, frame,
                                 "raw depth has " + std::to_string(bytes.size()) +
                                     " bytes, expected " + std::to_string(expected));
            }
            raw = bytes;
        }
        Depth16Image d(w, h);
        for (std::size_t i = 0; i < d.size(); ++i) {
            d.data()[i] = static_cast<std::uint16_t>(raw[2 * i] | (raw[2 * i + 1] << 8));
        }
        DepthImage depth_m = DepthToMetres(d, info_.depth_scale);
        CheckDepthUnits(depth_m, info_.depth_scale, info_.path, frame);
        return depth_m;
    }

    std::int32_t color_compression_;
    std::int32_t depth_compression_;
    std::vector<SensFrame> frames_;
    std::ifstream in_;
};

}  // namespace

std::unique_ptr<FrameSource> OpenScanNetSens(const std::string& path,
                                             const SourceOptions& options) {
    return std::make_unique<ScanNetSensReader>(path, options);
}

}  // namespace sgf::io
