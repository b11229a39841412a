#pragma once
/// Checks of delivered frames against the known fixture content (tests/support/fixtures.h).

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/rgbd_frame.h"
#include "engine/io/frame_source.h"
#include "tests/support/fixtures.h"

namespace sgf::test {

/// `options` with the poses delivered as the files store them (no gravity alignment), for tests
/// that compare poses with the fixture's.
inline io::SourceOptions PosesAsStored(io::SourceOptions options = {}) {
    options.gravity = io::GravityMode::kKeep;
    return options;
}

/// Depth of every pixel equals `expected_mm(u, v) / 1000` (0 stays 0); counts mismatches.
inline ::testing::AssertionResult DepthMatches(const DepthImage& depth,
                                               const std::function<double(int, int)>& expected_mm) {
    int bad = 0;
    std::string first;
    for (int v = 0; v < depth.height(); ++v) {
        for (int u = 0; u < depth.width(); ++u) {
            const float want = static_cast<float>(expected_mm(u, v) / 1000.0);
            const float got = depth.at(u, v);
            if (std::abs(got - want) > 1e-6f * std::max(1.0f, want)) {
                if (bad++ == 0) {
                    std::ostringstream s;
                    s << "(" << u << "," << v << "): got " << got << " want " << want;
                    first = s.str();
                }
            }
        }
    }
    if (bad) return ::testing::AssertionFailure() << bad << " depth mismatches, first " << first;
    return ::testing::AssertionSuccess();
}

/// Colour of every pixel within `tolerance` of `expected(u, v)` (RGB as doubles).
inline ::testing::AssertionResult ColorMatches(
    const ColorImage& color, const std::function<Eigen::Vector3d(int, int)>& expected,
    double tolerance) {
    int bad = 0;
    std::string first;
    for (int v = 0; v < color.height(); ++v) {
        for (int u = 0; u < color.width(); ++u) {
            const Rgb8 c = color.at(u, v);
            const Eigen::Vector3d got(c.r, c.g, c.b);
            const Eigen::Vector3d want = expected(u, v);
            if ((got - want).cwiseAbs().maxCoeff() > tolerance) {
                if (bad++ == 0) {
                    std::ostringstream s;
                    s << "(" << u << "," << v << "): got " << got.transpose() << " want "
                      << want.transpose();
                    first = s.str();
                }
            }
        }
    }
    if (bad) return ::testing::AssertionFailure() << bad << " colour mismatches, first " << first;
    return ::testing::AssertionSuccess();
}

/// Max absolute difference of two 4x4 matrices.
inline double MaxDiff(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
    return (a - b).cwiseAbs().maxCoeff();
}

/// The standard fixture depth of frame `f` in stored-camera pixels (65535 markers invalid when
/// `with_65535`).
inline std::function<double(int, int)> FixtureDepthFn(int f, bool with_65535 = false) {
    return [f, with_65535](int u, int v) {
        if (with_65535 && FixtureIs65535(u, v)) return 0.0;
        return static_cast<double>(FixtureDepthMm(u, v, f));
    };
}

/// The registered fixture colour of frame `f`.
inline std::function<Eigen::Vector3d(int, int)> FixtureColorFn(const FixtureSpec& spec, int f) {
    return [spec, f](int u, int v) { return ExpectedRegisteredColor(spec, u, v, f); };
}

}  // namespace sgf::test
