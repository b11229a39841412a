// ScanNet `.sens` files: header, frame table, compressed colour and depth, through the real
// reader (the input becomes the file); the first frames are decoded.
#include "engine/core/error.h"
#include "engine/io/frame_source.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path path = sgf::fuzz::ScratchDir("sens") / "scan.sens";
    sgf::fuzz::WriteBytes(path, sgf::fuzz::Text(data, size));
    try {
        auto source =
            sgf::io::OpenFrameSource(path.string(), sgf::io::SequenceFormat::kScanNetSens);
        for (std::size_t i = 0; i < std::min<std::size_t>(source->Size(), 3); ++i) {
            source->TryRead(i);
        }
    } catch (const sgf::InputError&) {
    }
    return 0;
}
