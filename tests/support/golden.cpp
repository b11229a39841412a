#include "tests/support/golden.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "engine/io/image_io.h"

namespace sgf::testing {

GoldenResult CompareWithGolden(const std::string& name, const ColorImage& actual,
                               const GoldenThresholds& thresholds) {
    namespace fs = std::filesystem;
    const fs::path dir = SGF_GOLDEN_DIR;
    const fs::path golden_path = dir / (name + ".png");
    const fs::path actual_path = dir / (name + ".actual.png");
    const fs::path diff_path = dir / (name + ".diff.png");
    GoldenResult result;

    const char* update = std::getenv("SGF_UPDATE_GOLDEN");
    if (update && std::string(update) == "1") {
        io::WritePng(golden_path.string(), actual);
        result.ok = true;
        result.message = "golden updated: " + golden_path.string();
        return result;
    }
    if (!fs::exists(golden_path)) {
        io::WritePng(actual_path.string(), actual);
        result.message = "no golden " + golden_path.string() + " (actual written to " +
                         actual_path.string() + "; run with SGF_UPDATE_GOLDEN=1 to create it)";
        return result;
    }
    const ColorImage golden = io::ReadColorImage(golden_path.string());
    if (golden.width() != actual.width() || golden.height() != actual.height()) {
        io::WritePng(actual_path.string(), actual);
        result.message = "size differs from golden " + golden_path.string();
        return result;
    }
    ColorImage diff(actual.width(), actual.height());
    long long sum = 0;
    for (int y = 0; y < actual.height(); ++y) {
        for (int x = 0; x < actual.width(); ++x) {
            const Rgb8 a = actual.at(x, y), g = golden.at(x, y);
            const int dr = std::abs(a.r - g.r), dg = std::abs(a.g - g.g), db = std::abs(a.b - g.b);
            result.max_abs_diff = std::max({result.max_abs_diff, dr, dg, db});
            sum += dr + dg + db;
            auto magnify = [](int d) { return static_cast<std::uint8_t>(std::min(255, d * 8)); };
            diff.at(x, y) = {magnify(dr), magnify(dg), magnify(db)};
        }
    }
    result.mean_abs_diff =
        static_cast<double>(sum) / (3.0 * std::max<std::size_t>(1, actual.size()));
    result.ok = result.max_abs_diff <= thresholds.max_abs_diff &&
                result.mean_abs_diff <= thresholds.mean_abs_diff;
    if (!result.ok) {
        io::WritePng(actual_path.string(), actual);
        io::WritePng(diff_path.string(), diff);
        result.message = "'" + name + "' differs from its golden: max " +
                         std::to_string(result.max_abs_diff) + " (allowed " +
                         std::to_string(thresholds.max_abs_diff) + "), mean " +
                         std::to_string(result.mean_abs_diff) + " (allowed " +
                         std::to_string(thresholds.mean_abs_diff) + "; " + thresholds.reason +
                         "); see " + actual_path.string() + " and " + diff_path.string();
    } else {
        std::error_code ec;
        fs::remove(actual_path, ec);
        fs::remove(diff_path, ec);
    }
    return result;
}

}  // namespace sgf::testing
