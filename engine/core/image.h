#pragma once
/// A minimal owning image container, so headers need no OpenCV.

#include <cstdint>
#include <vector>

#include "engine/core/error.h"

namespace sgf {

/// 8-bit RGB colour.
struct Rgb8 {
    std::uint8_t r = 0, g = 0, b = 0;
    friend bool operator==(Rgb8 a, Rgb8 b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
    friend bool operator!=(Rgb8 a, Rgb8 b) { return !(a == b); }
};

/// Row-major image of `T`, row 0 at the top.
template <typename T>
class Image {
public:
    Image() = default;
    Image(int width, int height, T fill = T{})
        : width_(width), height_(height), data_(static_cast<std::size_t>(width) * height, fill) {
        SGF_ASSERT(width >= 0 && height >= 0);
    }
    int width() const { return width_; }    ///< pixels
    int height() const { return height_; }  ///< pixels
    bool empty() const { return data_.empty(); }
    std::size_t size() const { return data_.size(); }  ///< pixel count
    T& at(int x, int y) { return data_[Index(x, y)]; }
    const T& at(int x, int y) const { return data_[Index(x, y)]; }
    T* data() { return data_.data(); }
    const T* data() const { return data_.data(); }
    T* row(int y) { return data_.data() + static_cast<std::size_t>(y) * width_; }
    const T* row(int y) const { return data_.data() + static_cast<std::size_t>(y) * width_; }
    std::vector<T>& pixels() { return data_; }
    const std::vector<T>& pixels() const { return data_; }

private:
    std::size_t Index(int x, int y) const {
        SGF_ASSERT(x >= 0 && y >= 0 && x < width_ && y < height_);
        return static_cast<std::size_t>(y) * width_ + x;
    }
    int width_ = 0;
    int height_ = 0;
    std::vector<T> data_;
};

using DepthImage = Image<float>;       ///< metres along the camera z axis, 0 = invalid
using ColorImage = Image<Rgb8>;        ///< 8-bit RGB
using IdImage = Image<std::uint32_t>;  ///< per-pixel ids, 0 = background

}  // namespace sgf
