#include "engine/io/image_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/interrupt.h"

namespace sgf::io {
namespace {

static_assert(sizeof(Rgb8) == 3, "Rgb8 must be tightly packed to share memory with cv::Mat");

bool IsPng(const std::vector<std::uint8_t>& b) {
    static const std::uint8_t kSig[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    return b.size() >= 8 && std::equal(kSig, kSig + 8, b.begin());
}

bool IsJpeg(const std::vector<std::uint8_t>& b) {
    return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

bool IsPgm(const std::vector<std::uint8_t>& b) {
    return b.size() >= 2 && b[0] == 'P' && (b[1] == '5' || b[1] == '2');
}

// libpng stops at a missing IEND without always failing, so a file cut short is caught here.
bool PngHasEnd(const std::vector<std::uint8_t>& b) {
    static const char kEnd[4] = {'I', 'E', 'N', 'D'};
    const std::size_t from = b.size() > 64 ? b.size() - 64 : 0;
    return std::search(b.begin() + static_cast<std::ptrdiff_t>(from), b.end(), kEnd, kEnd + 4) !=
           b.end();
}

// libjpeg pads a truncated stream with grey and only warns, so we require the end-of-image
// marker after the last start-of-scan marker (entropy-coded data never contains 0xFF 0xD9/0xDA:
// 0xFF bytes are stuffed).
bool JpegHasEnd(const std::vector<std::uint8_t>& b) {
    long long last_sos = -1, last_eoi = -1;
    for (std::size_t i = 0; i + 1 < b.size(); ++i) {
        if (b[i] != 0xFF) continue;
        if (b[i + 1] == 0xDA) last_sos = static_cast<long long>(i);
        if (b[i + 1] == 0xD9) last_eoi = static_cast<long long>(i);
    }
    return last_sos >= 0 && last_eoi > last_sos;
}

cv::Mat Decode(const std::vector<std::uint8_t>& bytes, int flags) {
    try {
        return cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1,
                                    const_cast<std::uint8_t*>(bytes.data())),
                            flags);
    } catch (const cv::Exception&) {
        return {};
    }
}

// ---------------------------------------------------------------------------------------------
// PGM (16-bit, big-endian for P5 as the Netpbm spec says)
// ---------------------------------------------------------------------------------------------

class PgmParser {
public:
    PgmParser(const std::vector<std::uint8_t>& b, const std::string& name,
              std::optional<long long> frame)
        : b_(b), name_(name), frame_(frame) {}

    Depth16Image Parse() {
        const bool binary = b_[1] == '5';
        pos_ = 2;
        const long long w = HeaderNumber();
        const long long h = HeaderNumber();
        const long long maxval = HeaderNumber();
        if (w <= 0 || h <= 0 || w > 100000 || h > 100000) Fail("invalid PGM size");
        if (maxval <= 0 || maxval > 65535) Fail("invalid PGM maxval " + std::to_string(maxval));
        if (maxval < 256) Fail("expected 16-bit depth, got 8-bit");
        Depth16Image img(static_cast<int>(w), static_cast<int>(h));
        const std::size_t n = img.size();
        if (binary) {
            ++pos_;  // exactly one whitespace byte ends the header
            if (b_.size() < pos_ + 2 * n) Fail("truncated PGM");
            std::uint16_t* out = img.data();
            for (std::size_t i = 0; i < n; ++i) {
                out[i] = static_cast<std::uint16_t>((b_[pos_ + 2 * i] << 8) | b_[pos_ + 2 * i + 1]);
            }
        } else {
            for (std::size_t i = 0; i < n; ++i) {
                const long long v = HeaderNumber("truncated PGM");
                if (v > maxval) Fail("PGM value " + std::to_string(v) + " exceeds maxval");
                img.data()[i] = static_cast<std::uint16_t>(v);
            }
        }
        return img;
    }

private:
    [[noreturn]] void Fail(const std::string& reason) { throw InputError(name_, frame_, reason); }

    long long HeaderNumber(const char* eof_reason = "truncated PGM header") {
        for (;;) {
            while (pos_ < b_.size() && std::isspace(b_[pos_])) ++pos_;
            if (pos_ < b_.size() && b_[pos_] == '#') {
                while (pos_ < b_.size() && b_[pos_] != '\n') ++pos_;
                continue;
            }
            break;
        }
        if (pos_ >= b_.size()) Fail(eof_reason);
        if (!std::isdigit(b_[pos_])) Fail("corrupt PGM: expected a number");
        long long v = 0;
        while (pos_ < b_.size() && std::isdigit(b_[pos_])) {
            v = v * 10 + (b_[pos_] - '0');
            if (v > 1000000000LL) Fail("corrupt PGM: number too large");
            ++pos_;
        }
        return v;
    }

    const std::vector<std::uint8_t>& b_;
    const std::string& name_;
    std::optional<long long> frame_;
    std::size_t pos_ = 0;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------------------------

std::vector<std::uint8_t> ReadBinaryFile(const std::string& path, std::optional<long long> frame) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw InputError(path, frame, "cannot open: no such file");
    if (std::filesystem::is_directory(path, ec))
        throw InputError(path, frame, "cannot open: is a folder");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, frame, "cannot open: " + std::string(std::strerror(errno)));
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
    if (in.bad()) throw InputError(path, frame, "read error");
    return bytes;
}

std::string ReadTextFile(const std::string& path, std::optional<long long> frame) {
    const std::vector<std::uint8_t> bytes = ReadBinaryFile(path, frame);
    return std::string(bytes.begin(), bytes.end());
}

namespace {

// Tests only (see WriteFileAtomic); 0 when unset or malformed.
int TestWritePauseMs() {
    const char* value = std::getenv("SGF_TEST_WRITE_PAUSE_MS");
    return value ? std::max(0, std::atoi(value)) : 0;
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::string tmp = path + ".tmp-XXXXXX";
    const int fd = ::mkstemp(tmp.data());
    if (fd < 0)
        throw OutputError(path,
                          std::string("cannot create temporary file: ") + std::strerror(errno));
    auto fail = [&](const char* what) {
        const std::string reason = std::string(what) + ": " + std::strerror(errno);
        ::close(fd);
        ::unlink(tmp.c_str());
        throw OutputError(path, reason);
    };
    // A stop request (Ctrl-C) between chunks: the temporary file goes, the final path is untouched.
    auto stop_if_interrupted = [&] {
        if (!InterruptRequested()) return;
        ::close(fd);
        ::unlink(tmp.c_str());
        throw Interrupted("while writing " + path);
    };
    // The kill tests (tests/app/export_kill_test.cpp) need a write that is reliably in progress:
    // with SGF_TEST_WRITE_PAUSE_MS set, the first half is written, then the writer sleeps.
    const int pause_ms = TestWritePauseMs();
    const std::size_t pause_at = pause_ms > 0 ? bytes.size() / 2 : bytes.size() + 1;
    std::size_t done = 0;
    while (done < bytes.size()) {
        const std::size_t until = done < pause_at ? std::min(pause_at, bytes.size()) : bytes.size();
        const ssize_t n = ::write(fd, bytes.data() + done, until - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            fail("write failed");
        }
        done += static_cast<std::size_t>(n);
        if (done == pause_at) {
            // In short steps, so a stop request during the pause is seen within 10 ms.
            for (int slept = 0; slept < pause_ms && !InterruptRequested(); slept += 10) {
                std::this_thread::sleep_for(std::chrono::milliseconds(std::min(10, pause_ms)));
            }
        }
        stop_if_interrupted();
    }
    if (::fsync(fd) != 0) fail("fsync failed");
    // mkstemp creates 0600; outputs get the usual rw-r--r-- (reading the umask is not
    // thread-safe).
    ::fchmod(fd, 0644);
    if (::close(fd) != 0) {
        const std::string reason = std::string("close failed: ") + std::strerror(errno);
        ::unlink(tmp.c_str());
        throw OutputError(path, reason);
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string reason = std::string("rename failed: ") + std::strerror(errno);
        ::unlink(tmp.c_str());
        throw OutputError(path, reason);
    }
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
    WriteFileAtomic(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

// ---------------------------------------------------------------------------------------------
// Decoding
// ---------------------------------------------------------------------------------------------

ColorImage DecodeColorImage(const std::vector<std::uint8_t>& bytes, const std::string& name,
                            std::optional<long long> frame) {
    if (bytes.empty()) throw InputError(name, frame, "empty image file");
    if (IsPng(bytes)) {
        if (!PngHasEnd(bytes)) throw InputError(name, frame, "truncated or corrupt PNG");
    } else if (IsJpeg(bytes)) {
        if (!JpegHasEnd(bytes)) throw InputError(name, frame, "truncated or corrupt JPEG");
    } else {
        throw InputError(name, frame, "not a PNG or JPEG image");
    }
    // IMREAD_COLOR: any channel count / bit depth -> 8-bit BGR. Orientation tags are ignored:
    // depth and colour of a sequence must stay pixel-aligned.
    const cv::Mat bgr = Decode(bytes, cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION);
    if (bgr.empty() || bgr.type() != CV_8UC3) {
        throw InputError(name, frame,
                         IsPng(bytes) ? "truncated or corrupt PNG" : "truncated or corrupt JPEG");
    }
    ColorImage out(bgr.cols, bgr.rows);
    cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, out.data());
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return out;
}

ColorImage ReadColorImage(const std::string& path, std::optional<long long> frame) {
    return DecodeColorImage(ReadBinaryFile(path, frame), path, frame);
}

Depth16Image DecodeDepthImage16(const std::vector<std::uint8_t>& bytes, const std::string& name,
                                std::optional<long long> frame) {
    if (bytes.empty()) throw InputError(name, frame, "empty image file");
    if (IsPgm(bytes)) return PgmParser(bytes, name, frame).Parse();
    if (!IsPng(bytes)) throw InputError(name, frame, "not a PNG or PGM depth image");
    if (!PngHasEnd(bytes)) throw InputError(name, frame, "truncated or corrupt PNG");
    const cv::Mat m = Decode(bytes, cv::IMREAD_UNCHANGED);
    if (m.empty()) throw InputError(name, frame, "truncated or corrupt PNG");
    if (m.depth() != CV_16U) {
        const std::string bits = m.depth() == CV_8U ? "8" : "non-16";
        throw InputError(name, frame, "expected 16-bit depth, got " + bits + "-bit");
    }
    if (m.channels() != 1) {
        throw InputError(
            name, frame,
            "expected single-channel depth, got " + std::to_string(m.channels()) + " channels");
    }
    Depth16Image out(m.cols, m.rows);
    for (int y = 0; y < m.rows; ++y) {
        std::memcpy(out.row(y), m.ptr<std::uint16_t>(y), sizeof(std::uint16_t) * m.cols);
    }
    return out;
}

Depth16Image ReadDepthImage16(const std::string& path, std::optional<long long> frame) {
    return DecodeDepthImage16(ReadBinaryFile(path, frame), path, frame);
}

DepthImage DepthToMetres(const Depth16Image& raw, double units_per_metre,
                         std::uint16_t extra_invalid_value) {
    SGF_ASSERT(units_per_metre > 0.0);
    DepthImage out(raw.width(), raw.height());
    const std::uint16_t* in = raw.data();
    float* o = out.data();
    const double scale = 1.0 / units_per_metre;
    for (std::size_t i = 0; i < raw.size(); ++i) {
        const std::uint16_t v = in[i];
        o[i] = (v == 0 || (extra_invalid_value != 0 && v == extra_invalid_value))
                   ? 0.0f
                   : static_cast<float>(v * scale);
    }
    return out;
}

void CheckDepthUnits(const DepthImage& depth_m, double units_per_metre, const std::string& file,
                     std::optional<long long> frame) {
    float farthest = 0.0f;
    for (const float d : depth_m.pixels()) farthest = std::max(farthest, d);
    if (farthest == 0.0f || farthest >= kMinPlausibleFarthestDepthM) return;
    char text[200];
    std::snprintf(text, sizeof(text),
                  "depth values are all below %.0f cm (farthest %.3f m at %g units per metre): "
                  "depth in metres stored without scaling?",
                  kMinPlausibleFarthestDepthM * 100.0f, farthest, units_per_metre);
    throw InputError(file, frame, text);
}

// ---------------------------------------------------------------------------------------------
// Encoding
// ---------------------------------------------------------------------------------------------

std::vector<std::uint8_t> EncodePng(const ColorImage& image) {
    SGF_ASSERT(!image.empty());
    const cv::Mat rgb(image.height(), image.width(), CV_8UC3, const_cast<Rgb8*>(image.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    std::vector<std::uint8_t> out;
    const bool ok = cv::imencode(".png", bgr, out);
    SGF_ASSERT(ok);
    return out;
}

std::vector<std::uint8_t> EncodePng16(const Depth16Image& image) {
    SGF_ASSERT(!image.empty());
    const cv::Mat m(image.height(), image.width(), CV_16UC1,
                    const_cast<std::uint16_t*>(image.data()));
    std::vector<std::uint8_t> out;
    const bool ok = cv::imencode(".png", m, out);
    SGF_ASSERT(ok);
    return out;
}

void WritePng(const std::string& path, const ColorImage& image) {
    WriteFileAtomic(path, EncodePng(image));
}

void WritePng16(const std::string& path, const Depth16Image& image) {
    WriteFileAtomic(path, EncodePng16(image));
}

// ---------------------------------------------------------------------------------------------
// Registration
// ---------------------------------------------------------------------------------------------

ColorImage RegisterColorToDepth(const ColorImage& color, const CameraIntrinsics& ci,
                                const CameraIntrinsics& di) {
    if (ci == di && color.width() == di.width && color.height() == di.height) return color;
    SGF_ASSERT(!color.empty() && di.IsValid() && ci.IsValid());
    const double sx = ci.fx / di.fx;
    const double sy = ci.fy / di.fy;
    // Maps a depth pixel to the colour pixel it sees (WARP_INVERSE_MAP: dst -> src).
    const cv::Matx23d M(sx, 0.0, ci.cx - sx * di.cx, 0.0, sy, ci.cy - sy * di.cy);
    const cv::Mat src(color.height(), color.width(), CV_8UC3, const_cast<Rgb8*>(color.data()));
    ColorImage out(di.width, di.height);
    cv::Mat dst(di.height, di.width, CV_8UC3, out.data());
    cv::warpAffine(src, dst, M, dst.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                   cv::BORDER_CONSTANT, cv::Scalar::all(0));
    SGF_ASSERT(dst.data == reinterpret_cast<std::uint8_t*>(out.data()));
    return out;
}

}  // namespace sgf::io
