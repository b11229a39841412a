#include "engine/io/text_parse.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "engine/core/error.h"
#include "engine/io/image_io.h"

namespace sgf::io {
namespace {

std::string Ordinal(std::size_t i) { return "number " + std::to_string(i + 1); }

}  // namespace

std::string Trim(const std::string& s) {
    const char* ws = " \t\r\n\f\v";
    const auto begin = s.find_first_not_of(ws);
    if (begin == std::string::npos) return {};
    const auto end = s.find_last_not_of(ws);
    return s.substr(begin, end - begin + 1);
}

std::vector<double> ParseNumbers(const std::string& text, const std::string& file,
                                 std::optional<long long> frame, NonFinite non_finite) {
    std::vector<double> values;
    std::istringstream in(text);
    std::string token;
    while (in >> token) {
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0') {
            throw InputError(
                file, frame,
                "non-numeric token '" + token.substr(0, 32) + "' at " + Ordinal(values.size()));
        }
        // ERANGE on underflow (denormals, e.g. 1e-320) is harmless; overflow gives inf below.
        if (!std::isfinite(v) && non_finite == NonFinite::kReject) {
            throw InputError(file, frame,
                             "non-finite value '" + token + "' at " + Ordinal(values.size()));
        }
        values.push_back(v);
    }
    return values;
}

std::vector<double> ParseNumbersExactly(const std::string& text, std::size_t count,
                                        const std::string& file, std::optional<long long> frame,
                                        NonFinite non_finite) {
    std::vector<double> values = ParseNumbers(text, file, frame, non_finite);
    if (values.size() < count) {
        throw InputError(file, frame,
                         "too few numbers: expected " + std::to_string(count) + ", found " +
                             std::to_string(values.size()));
    }
    if (values.size() > count) {
        throw InputError(file, frame,
                         "too many numbers: expected " + std::to_string(count) + ", found " +
                             std::to_string(values.size()));
    }
    return values;
}

std::vector<double> ReadNumbers(const std::string& path, std::size_t count,
                                std::optional<long long> frame, NonFinite non_finite) {
    return ParseNumbersExactly(ReadTextFile(path, frame), count, path, frame, non_finite);
}

std::array<std::array<double, 4>, 4> RowsOf4(const Eigen::Matrix4d& m) {
    std::array<std::array<double, 4>, 4> rows{};
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = m(r, c);
        }
    }
    return rows;
}

Eigen::Matrix4d MatrixFromRowMajor4(const std::vector<double>& v) {
    SGF_ASSERT(v.size() >= 16);
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) m(r, c) = v[static_cast<std::size_t>(r * 4 + c)];
    }
    return m;
}

Eigen::Matrix4d ReadMatrix4(const std::string& path, std::optional<long long> frame) {
    return MatrixFromRowMajor4(ReadNumbers(path, 16, frame, NonFinite::kAllow));
}

Eigen::Matrix3d ReadMatrix3(const std::string& path) {
    const std::vector<double> v = ReadNumbers(path, 9);
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) m(r, c) = v[static_cast<std::size_t>(r * 3 + c)];
    }
    return m;
}

Eigen::Matrix3d ReadCameraMatrix(const std::string& path) {
    return ParseCameraMatrix(ReadTextFile(path), path);
}

Eigen::Matrix3d ParseCameraMatrix(const std::string& text, const std::string& path) {
    const std::vector<double> v = ParseNumbers(text, path);
    if (v.size() == 16) return MatrixFromRowMajor4(v).topLeftCorner<3, 3>();
    if (v.size() != 9) {
        throw InputError(path, std::nullopt,
                         "expected a 3x3 or 4x4 camera matrix (9 or 16 numbers), found " +
                             std::to_string(v.size()) + " numbers");
    }
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) m(r, c) = v[static_cast<std::size_t>(r * 3 + c)];
    }
    return m;
}

CameraIntrinsics IntrinsicsFromK(const Eigen::Matrix3d& K, int width, int height,
                                 const std::string& file) {
    CameraIntrinsics intr;
    intr.width = width;
    intr.height = height;
    intr.fx = K(0, 0);
    intr.fy = K(1, 1);
    intr.cx = K(0, 2);
    intr.cy = K(1, 2);
    if (!(std::isfinite(intr.fx) && std::isfinite(intr.fy) && intr.fx > 0.0 && intr.fy > 0.0)) {
        std::ostringstream s;
        s << "malformed intrinsics: focal lengths must be finite and positive, got fx=" << intr.fx
          << " fy=" << intr.fy;
        throw InputError(file, std::nullopt, s.str());
    }
    if (!std::isfinite(intr.cx) || !std::isfinite(intr.cy)) {
        throw InputError(file, std::nullopt, "malformed intrinsics: principal point is not finite");
    }
    if (width <= 0 || height <= 0) {
        throw InputError(file, std::nullopt,
                         "malformed intrinsics: image size " + std::to_string(width) + "x" +
                             std::to_string(height) + " is not positive");
    }
    return intr;
}

std::map<std::string, std::string> ParseKeyValues(const std::string& text,
                                                  const std::string& file) {
    std::map<std::string, std::string> out;
    std::istringstream in(text);
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        const std::string t = Trim(line);
        if (t.empty() || t[0] == '#') continue;
        const auto eq = t.find('=');
        if (eq == std::string::npos) {
            throw InputError(file, std::nullopt,
                             "line " + std::to_string(line_no) + ": expected 'key = value'");
        }
        out[Trim(t.substr(0, eq))] = Trim(t.substr(eq + 1));
    }
    return out;
}

}  // namespace sgf::io
