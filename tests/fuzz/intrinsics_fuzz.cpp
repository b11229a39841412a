// Intrinsics files (7-Scenes camera-intrinsics.txt, ScanNet intrinsic_depth.txt): a 3x3 or 4x4
// camera matrix, then the checks of IntrinsicsFromK.
#include "engine/core/error.h"
#include "engine/io/text_parse.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const Eigen::Matrix3d K =
            sgf::io::ParseCameraMatrix(sgf::fuzz::Text(data, size), "intrinsic_depth.txt");
        sgf::io::IntrinsicsFromK(K, 640, 480, "intrinsic_depth.txt");
    } catch (const sgf::InputError&) {
    }
    return 0;
}
