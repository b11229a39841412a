#include "engine/io/seven_scenes_reader.h"

#include <filesystem>
#include <utility>
#include <vector>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/io/frame_files.h"
#include "engine/io/image_io.h"
#include "engine/io/text_parse.h"

namespace sgf::io {
namespace {
namespace fs = std::filesystem;

constexpr double kDepthScale = 1000.0;          // millimetres
constexpr std::uint16_t kInvalidDepth = 65535;  // Kinect "no reading", besides 0

struct Parsed {
    SequenceInfo info;
    std::vector<NumberedFile> depth_files;
};

// The stem "frame-000150" of ".../frame-000150.depth.png".
std::string Stem(const std::string& depth_path) {
    static const std::string kSuffix = ".depth.png";
    return depth_path.substr(0, depth_path.size() - kSuffix.size());
}

std::vector<std::string> ColorCandidates(const std::string& stem) {
    return {stem + ".color.png", stem + ".color.jpg"};
}

Parsed Parse(const std::string& path) {
    Parsed p;
    p.depth_files = ListNumberedFiles(path, "frame-", ".depth.png");
    if (p.depth_files.empty()) {
        throw InputError(path, std::nullopt, "no frame-XXXXXX.depth.png files (7-Scenes layout)");
    }
    for (std::size_t i = 1; i < p.depth_files.size(); ++i) {
        if (p.depth_files[i].number != p.depth_files[i - 1].number + 1) {
            LogWarning(path + ": frame numbers have gaps (first after frame " +
                       std::to_string(p.depth_files[i - 1].number) +
                       "); frames are read in number order");
            break;
        }
    }
    const NumberedFile& first = p.depth_files.front();
    const Depth16Image depth = ReadDepthImage16(first.path, first.number);
    const std::string color_path = FirstExisting(ColorCandidates(Stem(first.path)));
    const ColorImage color = ReadColorImage(color_path, first.number);

    const std::string intr_path = (fs::path(path) / "camera-intrinsics.txt").string();
    std::error_code ec;
    Eigen::Matrix3d K;
    if (fs::exists(intr_path, ec)) {
        K = ReadCameraMatrix(intr_path);
    } else {
        LogWarning(path +
                   ": no camera-intrinsics.txt, using the 7-Scenes defaults "
                   "fx = fy = 585, cx = 320, cy = 240");
        K << 585.0, 0.0, 320.0, 0.0, 585.0, 240.0, 0.0, 0.0, 1.0;
    }
    SequenceInfo& info = p.info;
    info.format = SequenceFormat::kSevenScenes;
    info.path = path;
    info.raw_frame_count = p.depth_files.size();
    info.depth_width = depth.width();
    info.depth_height = depth.height();
    info.color_width = color.width();
    info.color_height = color.height();
    info.depth_intrinsics = IntrinsicsFromK(K, depth.width(), depth.height(), intr_path);
    // One calibration for both cameras: colour is taken as the depth camera at its own size.
    info.color_intrinsics = (color.width() == depth.width() && color.height() == depth.height())
                                ? info.depth_intrinsics
                                : info.depth_intrinsics.Resized(color.width(), color.height());
    info.depth_scale = kDepthScale;
    return p;
}

class SevenScenesReader final : public FrameSource {
public:
    SevenScenesReader(const std::string& path, const SourceOptions& options)
        : SevenScenesReader(Parse(path), options) {}

protected:
    RgbdFrame ReadRaw(long long raw_index) override {
        const NumberedFile& f = depth_files_[static_cast<std::size_t>(raw_index)];
        FrameFilesSpec spec;
        spec.depth_path = f.path;
        spec.color_paths = ColorCandidates(Stem(f.path));
        spec.pose_path = Stem(f.path) + ".pose.txt";
        spec.depth_intrinsics = info_.depth_intrinsics;
        spec.color_intrinsics = info_.color_intrinsics;
        spec.depth_scale = kDepthScale;
        spec.extra_invalid_depth = kInvalidDepth;
        return ReadFrameFiles(spec, f.number);
    }
    std::string FrameFile(long long raw_index) const override {
        return Stem(depth_files_[static_cast<std::size_t>(raw_index)].path) + ".pose.txt";
    }
    long long FrameNumber(long long raw_index) const override {
        return depth_files_[static_cast<std::size_t>(raw_index)].number;
    }

private:
    SevenScenesReader(Parsed p, const SourceOptions& options)
        : FrameSource(std::move(p.info), options), depth_files_(std::move(p.depth_files)) {}

    std::vector<NumberedFile> depth_files_;
};

}  // namespace

std::unique_ptr<FrameSource> OpenSevenScenes(const std::string& path,
                                             const SourceOptions& options) {
    return std::make_unique<SevenScenesReader>(path, options);
}

}  // namespace sgf::io
