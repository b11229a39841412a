// Pose files (7-Scenes, ScanNet, 3RScan): 16 numbers, row-major, then the rigidity check every
// reader applies.
#include "engine/core/camera.h"
#include "engine/core/error.h"
#include "engine/io/text_parse.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const std::vector<double> v = sgf::io::ParseNumbersExactly(
            sgf::fuzz::Text(data, size), 16, "pose.txt", 0, sgf::io::NonFinite::kAllow);
        const Eigen::Matrix4d T = sgf::io::MatrixFromRowMajor4(v);
        if (!sgf::CheckRigid(T)) sgf::ToPose(T);
    } catch (const sgf::InputError&) {
    }
    return 0;
}
