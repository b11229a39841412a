#pragma once
/// A small baseline JPEG encoder (JFIF, 4:2:0, standard Huffman tables). io::image_io has no
/// JPEG writer and OpenCV stays out of this module; owning the encoder also keeps the
/// generator's colour files byte-identical whatever libjpeg the machine has.

#include <cstdint>
#include <vector>

#include "engine/core/image.h"

namespace sgf::synth {

/// Encodes `image` (non-empty) as a baseline JPEG with IJG quality `quality` in [1, 100].
std::vector<std::uint8_t> EncodeJpeg(const ColorImage& image, int quality = 90);

}  // namespace sgf::synth
