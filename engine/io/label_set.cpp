#include "engine/io/label_set.h"

#include "engine/core/error.h"

namespace sgf::io {
namespace {

constexpr std::array<Rgb8, kNumClasses> kClassColors = {{
    {174, 199, 232}, {152, 223, 138}, {31, 119, 180},  {255, 187, 120}, {188, 189, 34},
    {140, 86, 75},   {255, 152, 150}, {214, 39, 40},   {197, 176, 213}, {148, 103, 189},
    {196, 156, 148}, {23, 190, 207},  {247, 182, 210}, {219, 219, 141}, {255, 127, 14},
    {158, 218, 229}, {44, 160, 44},   {112, 128, 144}, {227, 119, 194}, {82, 84, 163},
}};

}  // namespace

std::optional<int> ClassIdFromName(std::string_view name) {
    if (name == "refridgerator") name = "refrigerator";
    for (int i = 0; i < kNumClasses; ++i) {
        if (kClassNames[i] == name) return i;
    }
    return std::nullopt;
}

std::optional<int> PredicateIdFromName(std::string_view name) {
    for (int i = 0; i < kNumPredicates; ++i) {
        if (kPredicateNames[i] == name) return i;
    }
    return std::nullopt;
}

Rgb8 ClassColor(int class_id) {
    SGF_ASSERT(class_id >= 0 && class_id < kNumClasses);
    return kClassColors[class_id];
}

}  // namespace sgf::io
