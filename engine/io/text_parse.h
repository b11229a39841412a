#pragma once
/// Parsing of the small text files RGB-D datasets use: poses, intrinsics, key = value lists.
/// Every failure is an InputError naming the file (and the frame, where one is given).

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/camera.h"

namespace sgf::io {

/// Whether NaN / Inf tokens are accepted. Poses accept them (so the frame is reported as a bad
/// pose by the reader, and can be skipped); intrinsics and headers reject them.
enum class NonFinite { kReject, kAllow };

/// All whitespace-separated numbers of `text`. `file` and `frame` only name the source in errors.
/// Throws InputError on a non-numeric token, or on NaN/Inf when `non_finite` is kReject.
std::vector<double> ParseNumbers(const std::string& text, const std::string& file,
                                 std::optional<long long> frame = std::nullopt,
                                 NonFinite non_finite = NonFinite::kReject);

/// Exactly `count` numbers from `text`; throws InputError on too few or too many.
std::vector<double> ParseNumbersExactly(const std::string& text, std::size_t count,
                                        const std::string& file,
                                        std::optional<long long> frame = std::nullopt,
                                        NonFinite non_finite = NonFinite::kReject);

/// Reads `path` and returns exactly `count` numbers from it.
std::vector<double> ReadNumbers(const std::string& path, std::size_t count,
                                std::optional<long long> frame = std::nullopt,
                                NonFinite non_finite = NonFinite::kReject);

/// A row-major 4x4 matrix from 16 numbers.
Eigen::Matrix4d MatrixFromRowMajor4(const std::vector<double>& v);

/// The rows of a 4x4 matrix, for writing it row-major (JSON nests them as [[...], ...]).
std::array<std::array<double, 4>, 4> RowsOf4(const Eigen::Matrix4d& m);

/// A 4x4 matrix file (16 numbers, row-major), e.g. a camera-to-world pose. Non-finite values are
/// allowed: CheckRigid rejects them with a clearer reason.
Eigen::Matrix4d ReadMatrix4(const std::string& path, std::optional<long long> frame = std::nullopt);

/// A 3x3 matrix file (9 numbers, row-major).
Eigen::Matrix3d ReadMatrix3(const std::string& path);

/// A camera matrix file: 9 numbers (3x3) or 16 numbers (4x4, K is the top-left 3x3).
Eigen::Matrix3d ReadCameraMatrix(const std::string& path);

/// ReadCameraMatrix on text already read from `file` (named in errors).
Eigen::Matrix3d ParseCameraMatrix(const std::string& text, const std::string& file);

/// Intrinsics of a `width` x `height` image from camera matrix `K`. Throws InputError naming
/// `file` when the focal lengths are not finite and positive or the principal point is not finite.
CameraIntrinsics IntrinsicsFromK(const Eigen::Matrix3d& K, int width, int height,
                                 const std::string& file);

/// "key = value" lines (3RScan `_info.txt`). Blank lines and lines starting with '#' are skipped;
/// keys and values are trimmed. Throws InputError on a line without '='.
std::map<std::string, std::string> ParseKeyValues(const std::string& text, const std::string& file);

/// Text with leading and trailing whitespace removed.
std::string Trim(const std::string& s);

}  // namespace sgf::io
