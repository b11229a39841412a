// Model metadata files (`X.json` beside the weights): format, labels, network section, weights
// size and checksum.
#include "engine/core/error.h"
#include "engine/gnn/model_metadata.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        sgf::gnn::ParseModelMetadata(sgf::fuzz::Text(data, size), "model.json");
    } catch (const sgf::InputError&) {
    }
    return 0;
}
