#pragma once
/// The label sets of the paper: 20 object classes (ScanNet / NYUv2 order) and 8 support
/// predicates, with display colours. assets/labels/*.txt list the same (checked by a test).

#include <array>
#include <optional>
#include <string_view>

#include "engine/core/image.h"

namespace sgf::io {

inline constexpr int kNumClasses = 20;
inline constexpr int kNumPredicates = 8;

/// Class names in ScanNet / NYUv2 order; the index is the class id.
inline constexpr std::array<std::string_view, kNumClasses> kClassNames = {
    "wall",         "floor",          "cabinet",   "bed",     "chair",   "sofa",          "table",
    "door",         "window",         "bookshelf", "picture", "counter", "desk",          "curtain",
    "refrigerator", "shower curtain", "toilet",    "sink",    "bathtub", "otherfurniture"};

/// Predicate names in the public code's order; the index is the predicate id.
inline constexpr std::array<std::string_view, kNumPredicates> kPredicateNames = {
    "supported by", "attached to", "standing on", "hanging on",
    "connected to", "part of",     "build in",    "same part"};

/// Class ids that are "stuff" in panoptic metrics.
inline constexpr int kWallClass = 0;
inline constexpr int kFloorClass = 1;

/// Predicate ids by name, for readable code.
enum Predicate : int {
    kSupportedBy = 0,
    kAttachedTo = 1,
    kStandingOn = 2,
    kHangingOn = 3,
    kConnectedTo = 4,
    kPartOf = 5,
    kBuildIn = 6,
    kSamePart = 7,
};

/// The class id of `name` (also accepts the original code's "refridgerator"), or nullopt.
std::optional<int> ClassIdFromName(std::string_view name);
/// The predicate id of `name`, or nullopt.
std::optional<int> PredicateIdFromName(std::string_view name);
/// Display colour of class `class_id` (the ScanNet benchmark palette).
Rgb8 ClassColor(int class_id);

}  // namespace sgf::io
