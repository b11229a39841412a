// The training-graph cache file names: one file per scene, parameters and extraction settings.
#include "engine/pipeline/training_data.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/support/fixtures.h"

namespace sgf::pipeline {
namespace {

namespace fs = std::filesystem;

// A folder that looks like a generated scene to the cache: only scene.json matters here.
std::string FakeScene(const std::string& root, const std::string& name, const std::string& json) {
    const fs::path dir = fs::path(root) / name;
    fs::create_directories(dir / "gt");
    std::ofstream(dir / "scene.json") << json;
    return dir.string();
}

// Two datasets both have a scene_0000; with one --cache folder for training and validation they
// once shared a cache file, so the validation scenes were scored on training graphs.
TEST(TrainingGraphCacheTest, SameNamedScenesOfTwoDatasetsGetTheirOwnFile) {
    const test::TempDir tmp;
    const std::string a = FakeScene(tmp / "train", "scene_0000", R"({"scene_seed": 11})");
    const std::string b = FakeScene(tmp / "val", "scene_0000", R"({"scene_seed": 12})");
    const std::string again = FakeScene(tmp / "copy", "scene_0000", R"({"scene_seed": 11})");
    const std::string cache = tmp / "cache";
    const PipelineParams params;
    const ExtractParams extract;
    const std::string fa = TrainingGraphCacheFile(a, cache, params, extract);
    EXPECT_NE(fa, TrainingGraphCacheFile(b, cache, params, extract));
    EXPECT_EQ(fa, TrainingGraphCacheFile(again, cache, params, extract));  // same scene: shared
    EXPECT_EQ(fs::path(fa).parent_path(), fs::path(cache));
    EXPECT_EQ(fs::path(fa).filename().string().rfind("scene_0000-", 0), 0u) << fa;
    // Other parameters or extraction settings: another file.
    PipelineParams other = params;
    other.recon.propagation.split_region_px_min += 1;
    EXPECT_NE(fa, TrainingGraphCacheFile(a, cache, other, extract));
    ExtractParams more = extract;
    more.points_per_node *= 2;
    EXPECT_NE(fa, TrainingGraphCacheFile(a, cache, params, more));
}

TEST(TrainingGraphCacheTest, SceneWithoutSceneJsonIsNamed) {
    const test::TempDir tmp;
    const std::string dir = tmp / "scene_0003";
    fs::create_directories(dir);
    try {
        TrainingGraphCacheFile(dir, tmp / "cache", PipelineParams{}, ExtractParams{});
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("scene.json"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace sgf::pipeline
