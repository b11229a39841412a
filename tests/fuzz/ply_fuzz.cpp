// PLY files (our segments.ply and semantic.ply, 3RScan meshes): header and ASCII or binary body.
#include "engine/core/error.h"
#include "engine/io/ply.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        sgf::io::PlyFile::Parse(std::vector<std::uint8_t>(data, data + size), "segments.ply");
    } catch (const sgf::InputError&) {
    }
    return 0;
}
