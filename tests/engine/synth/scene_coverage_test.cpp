// Class and predicate coverage of the scene generator over the first 100 scenes of datasets, as
// `sgfusion synth --scenes 100 --seed S` makes them; and the balanced room order behind it.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <optional>

#include "engine/io/label_set.h"
#include "engine/synth/dataset_writer.h"
#include "engine/synth/generate.h"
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

Coverage Measure(std::uint64_t dataset_seed, int scenes) {
    Coverage c;
    const CaptureParams params;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < scenes; ++i) {
        const SceneIdentity id{SceneFolderName(i), dataset_seed, i, SceneSeed(dataset_seed, i)};
        const Scene scene = GenerateScene(DatasetSceneParams(params, id), id.scene_seed);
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

class SceneCoverageTest : public ::testing::TestWithParam<std::uint64_t> {};

// Seed 1 is the dataset docs/DATASET.md counts; under RoomOrder::kSeed it has 29 bathrooms, so
// 29 toilets and 29 bathtubs.
INSTANTIATE_TEST_SUITE_P(DatasetSeeds, SceneCoverageTest,
                         ::testing::Values(std::uint64_t{1}, std::uint64_t{3000}));

TEST_P(SceneCoverageTest, EveryClassAndPredicateOverHundredScenes) {
    constexpr int kScenes = 100;
    const Coverage c = Measure(GetParam(), kScenes);
    std::printf(
        "dataset seed %llu, scenes: %d, %.1f ms per scene, triangles per scene: mean %zu, max "
        "%zu\n",
        static_cast<unsigned long long>(GetParam()), kScenes, 1000.0 * c.seconds / kScenes,
        c.total_triangles / kScenes, c.max_triangles);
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

int Count(const std::array<int, kNumRoomTypes>& counts, RoomType type) {
    return counts[static_cast<std::size_t>(type)];
}

TEST(RoomOrderTest, EveryBlockOfSixHoldsTwoBathroomsAndOneOfEachOtherType) {
    for (std::uint64_t dataset_seed : {1ull, 21ull, 3000ull, 5000ull}) {
        int kept = 0;
        for (int block = 0; block < 30; ++block) {
            std::array<int, kNumRoomTypes> counts{};
            for (int i = 6 * block; i < 6 * block + 6; ++i) {
                const RoomType type = BalancedRoomType(dataset_seed, i);
                ++counts[static_cast<std::size_t>(type)];
                kept += type == RoomTypeForSeed(SceneSeed(dataset_seed, i));
            }
            SCOPED_TRACE("dataset seed " + std::to_string(dataset_seed) + " block " +
                         std::to_string(block));
            EXPECT_EQ(Count(counts, RoomType::kBathroom), 2);
            for (RoomType t : {RoomType::kBedroom, RoomType::kLivingRoom, RoomType::kOffice,
                               RoomType::kKitchen}) {
                EXPECT_EQ(Count(counts, t), 1) << RoomTypeName(t);
            }
            // A block's first scene always keeps the type its seed chooses.
            EXPECT_EQ(BalancedRoomType(dataset_seed, 6 * block),
                      RoomTypeForSeed(SceneSeed(dataset_seed, 6 * block)));
        }
        // Most of the 180 scenes keep their seed's type; some cannot.
        EXPECT_GT(kept, 180 / 3) << dataset_seed;
        EXPECT_LT(kept, 180) << dataset_seed;
    }
}

TEST(RoomOrderTest, DatasetSceneParamsFollowsTheOrderUnlessATypeIsForced) {
    CaptureParams params;
    // Under the seed order, dataset seed 1 has 29 bathrooms in its first 100 scenes (the
    // shortfall the balanced order fixes); balanced gives at least 32.
    int seeded = 0, balanced = 0;
    for (int i = 0; i < 100; ++i) {
        const SceneIdentity id{SceneFolderName(i), 1, i, SceneSeed(1, i)};
        params.room_order = RoomOrder::kSeed;
        const SceneParams s = DatasetSceneParams(params, id);
        EXPECT_EQ(s.room_type, -1);
        seeded += RoomTypeForSeed(id.scene_seed) == RoomType::kBathroom;
        params.room_order = RoomOrder::kBalanced;
        const SceneParams b = DatasetSceneParams(params, id);
        EXPECT_EQ(b.room_type, static_cast<int>(BalancedRoomType(1, i)));
        balanced += b.room_type == static_cast<int>(RoomType::kBathroom);
    }
    EXPECT_EQ(seeded, 29);
    EXPECT_GE(balanced, 32);
    params.scene.room_type = static_cast<int>(RoomType::kOffice);
    const SceneIdentity id{SceneFolderName(1), 1, 1, SceneSeed(1, 1)};
    EXPECT_EQ(DatasetSceneParams(params, id).room_type, static_cast<int>(RoomType::kOffice));
}

// Small bedrooms whose walls a door, windows and curtains take leave no wall for a bed (2 of
// these 100 under generator version 4); since version 5 the bed then stands in the open.
TEST(BedroomTest, EveryBedroomHasABedAndOnlyCrampedOnesStandItInTheOpen) {
    CaptureParams params;
    params.scene.room_type = static_cast<int>(RoomType::kBedroom);
    const std::optional<int> bed_class = io::ClassIdFromName("bed");
    ASSERT_TRUE(bed_class.has_value());
    int free_standing = 0;
    for (int i = 0; i < 100; ++i) {
        const SceneIdentity id{SceneFolderName(i), 1, i, SceneSeed(1, i)};
        const Scene scene = GenerateScene(DatasetSceneParams(params, id), id.scene_seed);
        int beds = 0;
        for (const SceneObject& o : scene.objects) {
            if (o.class_id != *bed_class) continue;
            ++beds;
            // A bed against a wall has a corner of its footprint within a few cm of it.
            const Eigen::Vector2f lo = o.bounds.min().head<2>(), hi = o.bounds.max().head<2>();
            bool near_wall = false;
            for (const Eigen::Vector2f& c :
                 {lo, hi, Eigen::Vector2f(lo.x(), hi.y()), Eigen::Vector2f(hi.x(), lo.y())}) {
                near_wall = near_wall || !InsideRoom(scene, c, 0.04f);
            }
            free_standing += !near_wall;
        }
        EXPECT_GE(beds, 1) << "bedroom " << i;
    }
    EXPECT_GE(free_standing, 1);
    EXPECT_LE(free_standing, 5);
}

}  // namespace
}  // namespace sgf::synth
