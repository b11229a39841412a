#include "engine/io/scannet_folder_reader.h"

#include <filesystem>
#include <utility>
#include <vector>

#include "engine/core/error.h"
#include "engine/io/frame_files.h"
#include "engine/io/image_io.h"
#include "engine/io/text_parse.h"

namespace sgf::io {
namespace {
namespace fs = std::filesystem;

constexpr double kDepthScale = 1000.0;  // millimetres

struct Parsed {
    SequenceInfo info;
    std::vector<NumberedFile> depth_files;
};

std::vector<std::string> ColorCandidates(const std::string& root, long long n) {
    const std::string base = (fs::path(root) / "color" / std::to_string(n)).string();
    return {base + ".jpg", base + ".png"};
}

std::string PosePath(const std::string& root, long long n) {
    return (fs::path(root) / "pose" / (std::to_string(n) + ".txt")).string();
}

Parsed Parse(const std::string& path, SequenceFormat format) {
    Parsed p;
    p.depth_files = ListNumberedFiles((fs::path(path) / "depth").string(), "", ".png");
    if (p.depth_files.empty()) {
        throw InputError((fs::path(path) / "depth").string(), std::nullopt,
                         "no depth images (expected depth/N.png)");
    }
    const NumberedFile& first = p.depth_files.front();
    const Depth16Image depth = ReadDepthImage16(first.path, first.number);
    const ColorImage color =
        ReadColorImage(FirstExisting(ColorCandidates(path, first.number)), first.number);

    const fs::path intr_dir = fs::path(path) / "intrinsic";
    const std::string depth_k_path = (intr_dir / "intrinsic_depth.txt").string();
    const std::string color_k_path = (intr_dir / "intrinsic_color.txt").string();
    SequenceInfo& info = p.info;
    info.format = format;
    info.path = path;
    info.raw_frame_count = p.depth_files.size();
    info.depth_width = depth.width();
    info.depth_height = depth.height();
    info.color_width = color.width();
    info.color_height = color.height();
    info.depth_intrinsics = IntrinsicsFromK(ReadCameraMatrix(depth_k_path), depth.width(),
                                            depth.height(), depth_k_path);
    std::error_code ec;
    if (fs::exists(color_k_path, ec)) {
        info.color_intrinsics = IntrinsicsFromK(ReadCameraMatrix(color_k_path), color.width(),
                                                color.height(), color_k_path);
    } else if (color.width() == depth.width() && color.height() == depth.height()) {
        info.color_intrinsics = info.depth_intrinsics;
    } else {
        info.color_intrinsics = info.depth_intrinsics.Resized(color.width(), color.height());
    }
    info.depth_scale = kDepthScale;
    return p;
}

class ScanNetFolderReader final : public FrameSource {
public:
    ScanNetFolderReader(const std::string& path, const SourceOptions& options,
                        SequenceFormat format)
        : ScanNetFolderReader(Parse(path, format), options) {}

protected:
    RgbdFrame ReadRaw(long long raw_index) override {
        const NumberedFile& f = depth_files_[static_cast<std::size_t>(raw_index)];
        FrameFilesSpec spec;
        spec.depth_path = f.path;
        spec.color_paths = ColorCandidates(info_.path, f.number);
        spec.pose_path = PosePath(info_.path, f.number);
        spec.depth_intrinsics = info_.depth_intrinsics;
        spec.color_intrinsics = info_.color_intrinsics;
        spec.depth_scale = kDepthScale;
        return ReadFrameFiles(spec, f.number);
    }
    std::string FrameFile(long long raw_index) const override {
        return PosePath(info_.path, FrameNumber(raw_index));
    }
    long long FrameNumber(long long raw_index) const override {
        return depth_files_[static_cast<std::size_t>(raw_index)].number;
    }
    // The generator builds its rooms on the z = 0 floor with +z up.
    bool WorldIsZUp() const override { return info_.format == SequenceFormat::kSynthetic; }

private:
    ScanNetFolderReader(Parsed p, const SourceOptions& options)
        : FrameSource(std::move(p.info), options), depth_files_(std::move(p.depth_files)) {}

    std::vector<NumberedFile> depth_files_;
};

}  // namespace

std::unique_ptr<FrameSource> OpenScanNetFolder(const std::string& path,
                                               const SourceOptions& options,
                                               SequenceFormat format) {
    SGF_ASSERT(format == SequenceFormat::kScanNetFolder || format == SequenceFormat::kSynthetic);
    return std::make_unique<ScanNetFolderReader>(path, options, format);
}

}  // namespace sgf::io
