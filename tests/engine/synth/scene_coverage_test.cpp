// Class and predicate coverage of the scene generator over 100 consecutive seeds.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>

#include "engine/io/label_set.h"
#include "engine/synth/scene.h"

namespace sgf::synth {
namespace {

struct Coverage {
    std::array<int, io::kNumClasses> classes{};
    std::array<int, io::kNumPredicates> predicates{};
    std::size_t max_triangles = 0;
    std::size_t total_triangles = 0;
    double seconds = 0.0;
};

Coverage Measure(int scenes) {
    Coverage c;
    const SceneParams params;
    const auto t0 = std::chrono::steady_clock::now();
    for (int seed = 0; seed < scenes; ++seed) {
        const Scene scene = GenerateScene(params, static_cast<std::uint64_t>(seed));
        std::size_t triangles = 0;
        for (const SceneObject& o : scene.objects) {
            ++c.classes[static_cast<std::size_t>(o.class_id)];
            for (const ObjectPart& p : o.parts) triangles += p.mesh.indices.size() / 3;
        }
        for (const Relationship& r : scene.relationships) {
            ++c.predicates[static_cast<std::size_t>(r.predicate_id)];
        }
        c.max_triangles = std::max(c.max_triangles, triangles);
        c.total_triangles += triangles;
    }
    c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return c;
}

TEST(SceneCoverageTest, EveryClassAndPredicateOverHundredSeeds) {
    constexpr int kScenes = 100;
    const Coverage c = Measure(kScenes);
    std::printf("scenes: %d, %.1f ms per scene, triangles per scene: mean %zu, max %zu\n", kScenes,
                1000.0 * c.seconds / kScenes, c.total_triangles / kScenes, c.max_triangles);
    for (int i = 0; i < io::kNumClasses; ++i) {
        std::printf("  class %-16s %6d\n",
                    std::string(io::kClassNames[static_cast<std::size_t>(i)]).c_str(),
                    c.classes[static_cast<std::size_t>(i)]);
    }
    for (int i = 0; i < io::kNumPredicates; ++i) {
        std::printf("  predicate %-12s %6d\n",
                    std::string(io::kPredicateNames[static_cast<std::size_t>(i)]).c_str(),
                    c.predicates[static_cast<std::size_t>(i)]);
    }
    for (int i = 0; i < io::kNumClasses; ++i) {
        EXPECT_GE(c.classes[static_cast<std::size_t>(i)], 30)
            << io::kClassNames[static_cast<std::size_t>(i)];
    }
    for (int i = 0; i < io::kNumPredicates; ++i) {
        if (i == io::kSamePart) {
            EXPECT_EQ(c.predicates[static_cast<std::size_t>(i)], 0);
        } else {
            EXPECT_GE(c.predicates[static_cast<std::size_t>(i)], 50)
                << io::kPredicateNames[static_cast<std::size_t>(i)];
        }
    }
    EXPECT_LT(c.max_triangles, 300000u);
}

}  // namespace
}  // namespace sgf::synth
