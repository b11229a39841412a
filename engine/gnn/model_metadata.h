#pragma once
/// The metadata file of a model (`X.json` beside the weights `X.pt`): format, label sets, the
/// network configuration and the weights' size and checksum. Parsed and written here, without
/// LibTorch, so the checks can be tested and fuzzed on text.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/gnn/gnn_config.h"

namespace sgf::gnn {

/// What a valid metadata file says.
struct ModelMetadata {
    NetworkConfig network;           ///< the architecture the weights must fit
    std::int64_t weights_bytes = 0;  ///< size of the weights file, bytes
    std::string weights_fnv1a64;     ///< FNV-1a 64 of the weights file, lower-case hex
    std::string id;                  ///< the model's id ("" when absent)
    std::string json;                ///< the whole metadata object, compact JSON
};

/// Parses metadata `text` read from `meta_path` (named in errors). Throws InputError naming the
/// file on malformed JSON, another format or version, other label sets, a bad network section
/// or a missing or mistyped weights section.
ModelMetadata ParseModelMetadata(const std::string& text, const std::string& meta_path);

/// The checksum ParseModelMetadata compares with: FNV-1a 64 of `weights`, lower-case hex.
std::string WeightsChecksum(const std::vector<std::uint8_t>& weights);

/// Metadata text for weights `weights` saved as `weights_file` (a file name): the object
/// `extra_json` ("" or "{}" for none) plus the format, label, network and weights fields.
std::string ModelMetadataJson(const std::string& extra_json, const NetworkConfig& network,
                              std::int64_t parameters, const std::string& weights_file,
                              const std::vector<std::uint8_t>& weights);

}  // namespace sgf::gnn
