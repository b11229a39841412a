#pragma once
/// Golden-image comparisons for the GL tests.
/// SGF_UPDATE_GOLDEN=1 in the environment rewrites the golden files instead of comparing.

#include <string>

#include "engine/core/image.h"

namespace sgf::testing {

/// Allowed difference between a rendered picture and its golden, per 8-bit channel.
struct GoldenThresholds {
    int max_abs_diff = 8;        ///< largest channel difference anywhere, [0,255]
    double mean_abs_diff = 0.5;  ///< mean channel difference over the image, [0,255]
    std::string reason;          ///< why these thresholds (shown on failure)
};

/// Result of a comparison; `message` explains a failure and names the actual/diff images.
struct GoldenResult {
    bool ok = false;
    int max_abs_diff = 0;
    double mean_abs_diff = 0.0;
    std::string message;
};

/// Compares `actual` with tests/golden/`name`.png. On failure writes `name`.actual.png and
/// `name`.diff.png (difference magnified 8x) beside the golden. With SGF_UPDATE_GOLDEN=1 writes
/// the golden and passes.
GoldenResult CompareWithGolden(const std::string& name, const ColorImage& actual,
                               const GoldenThresholds& thresholds);

}  // namespace sgf::testing
