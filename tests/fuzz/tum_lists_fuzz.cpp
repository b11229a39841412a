// TUM RGB-D lists: rgb.txt, depth.txt and groundtruth.txt (the input, split at NUL bytes), with
// the association of depth frames to images and poses; then the first frame is read (its images
// do not exist: an InputError).
#include "engine/core/error.h"
#include "engine/io/frame_source.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path& dir = sgf::fuzz::ScratchDir("tum");
    const std::vector<std::string> parts = sgf::fuzz::SplitParts(sgf::fuzz::Text(data, size), 3);
    sgf::fuzz::WriteBytes(dir / "rgb.txt", parts[0]);
    sgf::fuzz::WriteBytes(dir / "depth.txt", parts[1]);
    sgf::fuzz::WriteBytes(dir / "groundtruth.txt", parts[2]);
    try {
        auto source = sgf::io::OpenFrameSource(dir.string(), sgf::io::SequenceFormat::kTum);
        if (source->Size() > 0) source->Read(0);
    } catch (const sgf::InputError&) {
    }
    return 0;
}
