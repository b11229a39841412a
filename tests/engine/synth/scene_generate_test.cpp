// Determinism and room-type contents of the scene generator.
#include <gtest/gtest.h>

#include <cstring>

#include "engine/io/label_set.h"
#include "engine/synth/generate.h"
#include "engine/synth/scene.h"

namespace sgf::synth {
namespace {

template <typename T>
bool SameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// Bitwise equality of everything a scene carries.
void ExpectIdentical(const Scene& a, const Scene& b) {
    ASSERT_EQ(a.objects.size(), b.objects.size());
    EXPECT_EQ(a.room_type, b.room_type);
    EXPECT_EQ(a.l_shaped, b.l_shaped);
    EXPECT_TRUE(SameBytes(a.floor_polygon, b.floor_polygon));
    EXPECT_EQ(std::memcmp(&a.wall_height_m, &b.wall_height_m, sizeof(float)), 0);
    for (std::size_t i = 0; i < a.objects.size(); ++i) {
        const SceneObject& oa = a.objects[i];
        const SceneObject& ob = b.objects[i];
        ASSERT_EQ(oa.class_id, ob.class_id);
        ASSERT_EQ(oa.parts.size(), ob.parts.size());
        for (std::size_t k = 0; k < oa.parts.size(); ++k) {
            const render::Mesh& ma = oa.parts[k].mesh;
            const render::Mesh& mb = ob.parts[k].mesh;
            EXPECT_EQ(oa.parts[k].name, ob.parts[k].name);
            EXPECT_TRUE(SameBytes(ma.positions, mb.positions)) << "object " << oa.id;
            EXPECT_TRUE(SameBytes(ma.normals, mb.normals));
            EXPECT_TRUE(SameBytes(ma.colors, mb.colors));
            EXPECT_TRUE(SameBytes(ma.ids, mb.ids));
            EXPECT_TRUE(SameBytes(ma.indices, mb.indices));
        }
    }
    ASSERT_EQ(a.relationships.size(), b.relationships.size());
    for (std::size_t i = 0; i < a.relationships.size(); ++i) {
        EXPECT_EQ(a.relationships[i].subject, b.relationships[i].subject);
        EXPECT_EQ(a.relationships[i].object, b.relationships[i].object);
        EXPECT_EQ(a.relationships[i].predicate_id, b.relationships[i].predicate_id);
    }
    ASSERT_EQ(a.lights.size(), b.lights.size());
    for (std::size_t i = 0; i < a.lights.size(); ++i) {
        EXPECT_EQ(std::memcmp(&a.lights[i], &b.lights[i], sizeof(PointLight)), 0);
    }
    EXPECT_EQ(std::memcmp(&a.ambient, &b.ambient, sizeof(float)), 0);
}

TEST(SceneGenerateTest, SameSeedGivesBitIdenticalScenes) {
    const SceneParams params;
    for (std::uint64_t seed : {0ull, 5ull, 123456789ull}) {
        ExpectIdentical(GenerateScene(params, seed), GenerateScene(params, seed));
    }
    SceneParams kitchen;
    kitchen.room_type = static_cast<int>(RoomType::kKitchen);
    ExpectIdentical(GenerateScene(kitchen, 42), GenerateScene(kitchen, 42));
}

TEST(SceneGenerateTest, DifferentSeedsGiveDifferentScenes) {
    const SceneParams params;
    // Seeds 1 and 7 are both bathrooms (the room-type cycle has length 6).
    const Scene a = GenerateScene(params, 1);
    const Scene b = GenerateScene(params, 7);
    ASSERT_EQ(a.room_type, b.room_type);
    EXPECT_FALSE(SameBytes(a.floor_polygon, b.floor_polygon));
    EXPECT_FALSE(SameBytes(a.objects[0].parts[0].mesh.colors, b.objects[0].parts[0].mesh.colors));
}

TEST(SceneGenerateTest, RoomTypeCycleIsBalanced) {
    int counts[kNumRoomTypes] = {};
    for (std::uint64_t seed = 17; seed < 17 + 60; ++seed) {
        ++counts[static_cast<int>(RoomTypeForSeed(seed))];
    }
    EXPECT_EQ(counts[static_cast<int>(RoomType::kBathroom)], 20);
    EXPECT_EQ(counts[static_cast<int>(RoomType::kBedroom)], 10);
    EXPECT_EQ(counts[static_cast<int>(RoomType::kOffice)], 10);
    EXPECT_EQ(GenerateScene(SceneParams{}, 2).room_type, RoomTypeForSeed(2));
}

// ---------------------------------------------------------------------------------------------
// Contents per room type

int Count(const Scene& s, int class_id) {
    int n = 0;
    for (const SceneObject& o : s.objects) n += o.class_id == class_id ? 1 : 0;
    return n;
}

/// Relationships `subject_class predicate object_class`.
int CountRelations(const Scene& s, int subject_class, int predicate, int object_class) {
    int n = 0;
    for (const Relationship& r : s.relationships) {
        if (r.predicate_id == predicate && s.Find(r.subject)->class_id == subject_class &&
            s.Find(r.object)->class_id == object_class) {
            ++n;
        }
    }
    return n;
}

constexpr int kWall = 0, kFloor = 1, kCabinet = 2, kBed = 3, kChair = 4, kSofa = 5, kDoor = 7;
constexpr int kCounter = 11, kDesk = 12, kFridge = 14, kShowerCurtain = 15, kToilet = 16;
constexpr int kSink = 17, kBathtub = 18, kOther = 19;

Scene Make(RoomType type, std::uint64_t seed) {
    SceneParams params;
    params.room_type = static_cast<int>(type);
    return GenerateScene(params, seed);
}

TEST(SceneGenerateTest, EveryRoomHasShellDoorAndLights) {
    for (int t = 0; t < kNumRoomTypes; ++t) {
        for (std::uint64_t seed = 0; seed < 8; ++seed) {
            const Scene s = Make(static_cast<RoomType>(t), seed);
            SCOPED_TRACE(std::string(RoomTypeName(s.room_type)) + " seed " + std::to_string(seed));
            const int walls = Count(s, kWall);
            EXPECT_EQ(Count(s, kFloor), 1);
            EXPECT_EQ(walls, static_cast<int>(s.floor_polygon.size()));
            EXPECT_EQ(CountRelations(s, kWall, io::kConnectedTo, kWall), walls);
            EXPECT_GE(CountRelations(s, kDoor, io::kBuildIn, kWall), 1);
            EXPECT_GE(s.lights.size(), 1u);
            EXPECT_LE(s.lights.size(), 3u);
            EXPECT_GE(s.wall_height_m, 2.4f);
            EXPECT_LE(s.wall_height_m, 3.2f);
            float area2 = 0.0f;  // counter-clockwise outline
            Eigen::AlignedBox2f box;
            for (std::size_t i = 0; i < s.floor_polygon.size(); ++i) {
                const Eigen::Vector2f& p = s.floor_polygon[i];
                const Eigen::Vector2f& q = s.floor_polygon[(i + 1) % s.floor_polygon.size()];
                area2 += p.x() * q.y() - q.x() * p.y();
                box.extend(p);
            }
            EXPECT_GT(area2, 0.0f);
            EXPECT_GE(box.sizes().minCoeff(), 3.0f - 1e-3f);
            EXPECT_LE(box.sizes().maxCoeff(), 9.0f + 1e-3f);
        }
    }
}

TEST(SceneGenerateTest, RoomTypesHaveTheirTypicalContents) {
    for (std::uint64_t seed = 0; seed < 12; ++seed) {
        SCOPED_TRACE("seed " + std::to_string(seed));
        const Scene bath = Make(RoomType::kBathroom, seed);
        EXPECT_EQ(Count(bath, kToilet), 1);
        EXPECT_EQ(Count(bath, kBathtub), 1);
        EXPECT_GE(CountRelations(bath, kShowerCurtain, io::kAttachedTo, kWall), 1);
        EXPECT_EQ(CountRelations(bath, kToilet, io::kConnectedTo, kWall), 1);
        EXPECT_GE(CountRelations(bath, kSink, io::kBuildIn, kCounter) +
                      CountRelations(bath, kSink, io::kBuildIn, kCabinet),
                  1);

        const Scene kitchen = Make(RoomType::kKitchen, seed);
        EXPECT_GE(CountRelations(kitchen, kSink, io::kBuildIn, kCounter), 1);
        EXPECT_GE(CountRelations(kitchen, kCabinet, io::kPartOf, kCounter), 1);
        EXPECT_GE(Count(kitchen, kFridge), 1);

        const Scene bedroom = Make(RoomType::kBedroom, seed);
        EXPECT_GE(Count(bedroom, kBed), 1);
        EXPECT_GE(CountRelations(bedroom, kOther, io::kPartOf, kBed), 1);  // pillows

        EXPECT_GE(Count(Make(RoomType::kLivingRoom, seed), kSofa), 1);

        const Scene office = Make(RoomType::kOffice, seed);
        EXPECT_GE(Count(office, kDesk), 1);
        EXPECT_GE(Count(office, kChair), 1);
        EXPECT_GE(CountRelations(office, kOther, io::kSupportedBy, kDesk), 1);
    }
}

TEST(SceneGenerateTest, InsideRoomHonoursMargin) {
    SceneParams params;
    params.l_shape_probability = 0.0f;
    const Scene s = GenerateScene(params, 0);
    Eigen::AlignedBox2f box;
    for (const Eigen::Vector2f& p : s.floor_polygon) box.extend(p);
    const Eigen::Vector2f corner = box.min();
    EXPECT_TRUE(InsideRoom(s, corner + Eigen::Vector2f(0.3f, 0.3f), 0.2f));
    EXPECT_FALSE(InsideRoom(s, corner + Eigen::Vector2f(0.1f, 0.3f), 0.2f));
    EXPECT_FALSE(InsideRoom(s, corner - Eigen::Vector2f(0.1f, 0.1f), 0.0f));
}

}  // namespace
}  // namespace sgf::synth
