// 3RScan `sequence/_info.txt` (key = value lines: sizes, intrinsics, frame count), through the
// real reader: the input becomes the file, the reader opens the scan and reads its first frame
// (whose images do not exist: that must be an InputError too).
#include "engine/core/error.h"
#include "engine/io/frame_source.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path& dir = sgf::fuzz::ScratchDir("rscan");
    sgf::fuzz::WriteBytes(dir / "sequence" / "_info.txt", sgf::fuzz::Text(data, size));
    try {
        auto source = sgf::io::OpenFrameSource(dir.string(), sgf::io::SequenceFormat::kRScan);
        if (source->Size() > 0) source->Read(0);
    } catch (const sgf::InputError&) {
    }
    return 0;
}
