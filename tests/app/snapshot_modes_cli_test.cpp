// `sgfusion snapshot` in the viewer's colour modes, headless with --ui, and in the batch form.
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/io/image_io.h"
#include "tests/support/cli.h"

namespace {

namespace fs = std::filesystem;
using sgf::testing::CountLines;
using sgf::testing::FreshTempDir;
using sgf::testing::RunSgfusion;

double MeanDiff(const sgf::ColorImage& a, const sgf::ColorImage& b) {
    long long sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const sgf::Rgb8 x = a.pixels()[i], y = b.pixels()[i];
        sum += std::abs(x.r - y.r) + std::abs(x.g - y.g) + std::abs(x.b - y.b);
    }
    return static_cast<double>(sum) / (3.0 * static_cast<double>(a.size()));
}

TEST(SnapshotModesCliTest, ModesUiAndBatchForm) {
    const fs::path dir = FreshTempDir("snapshot", "modes");
    const std::string data = (dir / "data").string();
    ASSERT_EQ(RunSgfusion("synth --out " + data +
                          " --scenes 1 --seed 3 --frames 30 --width 320 --height 240")
                  .status,
              0);
    const std::string scene = data + "/scene_0000 ";
    // Two modes at one frame: same size, different pictures.
    for (const char* mode : {"instance", "entropy"}) {
        const auto r = RunSgfusion("snapshot " + scene + "--mode " + mode +
                                   " --frame 20 --size 200x150 --out " +
                                   (dir / (std::string(mode) + ".png")).string());
        ASSERT_EQ(r.status, 0) << r.out;
        EXPECT_NE(r.out.find("after 21 frames"), std::string::npos) << r.out;
    }
    const auto instance = sgf::io::ReadColorImage((dir / "instance.png").string());
    const auto entropy = sgf::io::ReadColorImage((dir / "entropy.png").string());
    ASSERT_EQ(instance.width(), 200);
    ASSERT_EQ(instance.height(), 150);
    EXPECT_GT(MeanDiff(instance, entropy), 3.0);

    // The whole window, headless.
    const auto ui = RunSgfusion("snapshot " + scene + "--mode semantic --ui --size 800x500 --out " +
                                (dir / "ui.png").string());
    ASSERT_EQ(ui.status, 0) << ui.out;
    EXPECT_EQ(sgf::io::ReadColorImage((dir / "ui.png").string()).width(), 800);

    // Batch: every 10th frame of 30 into a folder.
    const auto batch =
        RunSgfusion("snapshot " + scene + "--mode segment --every 10 --size 160x120 --out " +
                    (dir / "batch").string());
    ASSERT_EQ(batch.status, 0) << batch.out;
    for (const char* name : {"frame_000000.png", "frame_000010.png", "frame_000020.png"}) {
        EXPECT_TRUE(fs::exists(dir / "batch" / name)) << name;
    }
    EXPECT_EQ(std::distance(fs::directory_iterator(dir / "batch"), fs::directory_iterator()), 3);

    // Bad combinations are one-line usage errors.
    const auto bad = RunSgfusion("snapshot " + scene + "--ui --out " + (dir / "x.png").string());
    EXPECT_EQ(bad.status, 2) << bad.out;
    EXPECT_EQ(CountLines(bad.out), 1) << bad.out;
    const auto size =
        RunSgfusion("snapshot " + scene + "--mode rgb --size 12 --out " + (dir / "x.png").string());
    EXPECT_EQ(size.status, 2) << size.out;
    EXPECT_NE(size.out.find("--size must be WxH"), std::string::npos) << size.out;
}

}  // namespace
