// Our result folders as `sgfusion export` reads them: graph.json and segments.ply (the input,
// split at the first NUL byte), with every cross-check between the two.
#include "engine/core/error.h"
#include "engine/export/result_scene.h"
#include "engine/io/ply.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::string> parts = sgf::fuzz::SplitParts(sgf::fuzz::Text(data, size), 2);
    try {
        const sgf::io::PlyFile ply =
            sgf::io::PlyFile::Parse({parts[1].begin(), parts[1].end()}, "segments.ply");
        const sgf::exporter::ResultScene scene =
            sgf::exporter::ParseResult(parts[0], "graph.json", ply, "segments.ply");
        scene.Relationships();
        scene.GroupSurfels();
    } catch (const sgf::InputError&) {
    }
    return 0;
}
