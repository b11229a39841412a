// Geometry sanity of generated scenes: meshes, containment, no interpenetration, and
// relationships that match the geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "engine/io/label_set.h"
#include "engine/synth/generate.h"
#include "engine/synth/scene.h"

namespace sgf::synth {
namespace {

constexpr int kWall = 0, kFloor = 1, kDoor = 7, kWindow = 8, kShowerCurtain = 15;
constexpr int kSeeds = 24;  // four of each room type (bathrooms: eight)

class SceneGeometryTest : public ::testing::TestWithParam<int> {};

void CheckMeshes(const Scene& s) {
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const SceneObject& o = s.objects[i];
        ASSERT_EQ(o.id, i + 1);
        ASSERT_FALSE(o.parts.empty()) << "object " << o.id;
        for (const ObjectPart& part : o.parts) {
            const render::Mesh& m = part.mesh;
            ASSERT_EQ(m.normals.size(), m.positions.size());
            ASSERT_EQ(m.colors.size(), m.positions.size());
            ASSERT_EQ(m.ids.size(), m.positions.size());
            ASSERT_EQ(m.indices.size() % 3, 0u);
            ASSERT_FALSE(m.indices.empty());
            for (std::size_t v = 0; v < m.positions.size(); ++v) {
                ASSERT_TRUE(m.positions[v].allFinite());
                ASSERT_NEAR(m.normals[v].norm(), 1.0f, 1e-4f) << part.name;
                ASSERT_EQ(m.ids[v], o.id);
                ASSERT_TRUE(o.bounds.contains(m.positions[v]));
            }
            for (std::size_t t = 0; t < m.indices.size(); t += 3) {
                const std::uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
                ASSERT_LT(std::max({a, b, c}), m.positions.size());
                // Counter-clockwise seen from the side the normals point to.
                const Eigen::Vector3f face =
                    (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
                ASSERT_GT(face.dot(m.normals[a] + m.normals[b] + m.normals[c]), 0.0f)
                    << "object " << o.id << " part " << part.name;
            }
        }
    }
}

/// Objects that may touch or overlap by design: related pairs, and siblings that are parts of
/// or built into the same object (a sink and the cabinet under it, both in a counter).
std::set<std::pair<std::uint32_t, std::uint32_t>> AllowedOverlaps(const Scene& s) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> allowed;
    std::map<std::uint32_t, std::vector<std::uint32_t>> children;
    for (const Relationship& r : s.relationships) {
        allowed.insert({std::min(r.subject, r.object), std::max(r.subject, r.object)});
        const bool fitted = r.predicate_id == io::kPartOf || r.predicate_id == io::kBuildIn;
        if (fitted && s.Find(r.object)->class_id != kWall) children[r.object].push_back(r.subject);
    }
    for (const auto& [parent, kids] : children) {
        for (std::uint32_t a : kids) {
            for (std::uint32_t b : kids) allowed.insert({std::min(a, b), std::max(a, b)});
        }
    }
    return allowed;
}

TEST_P(SceneGeometryTest, MeshesAreWellFormed) {
    CheckMeshes(GenerateScene(SceneParams{}, GetParam()));
}

TEST_P(SceneGeometryTest, ObjectsStayInsideTheRoomAndApart) {
    const Scene s = GenerateScene(SceneParams{}, static_cast<std::uint64_t>(GetParam()));
    const auto allowed = AllowedOverlaps(s);
    for (const SceneObject& o : s.objects) {
        if (o.class_id == kWall || o.class_id == kFloor) continue;
        if (o.class_id != kDoor && o.class_id != kWindow) {
            const Eigen::Vector3f lo = o.bounds.min(), hi = o.bounds.max();
            for (const Eigen::Vector2f& c :
                 {Eigen::Vector2f(lo.x(), lo.y()), Eigen::Vector2f(hi.x(), hi.y()),
                  Eigen::Vector2f(lo.x(), hi.y()), Eigen::Vector2f(hi.x(), lo.y())}) {
                EXPECT_TRUE(InsideRoom(s, c, 0.001f))
                    << "object " << o.id << " class " << o.class_id;
            }
            EXPECT_GE(lo.z(), -1e-4f);
            EXPECT_LE(hi.z(), s.wall_height_m);
        }
        for (const SceneObject& p : s.objects) {
            if (p.id <= o.id || p.class_id == kWall || p.class_id == kFloor) continue;
            if (allowed.count({o.id, p.id}) != 0) continue;
            const Eigen::AlignedBox3f both = o.bounds.intersection(p.bounds);
            const bool overlap = !both.isEmpty() && (both.sizes().array() > 0.01f).all();
            EXPECT_FALSE(overlap) << "objects " << o.id << " (class " << o.class_id << ") and "
                                  << p.id << " (class " << p.class_id << ") interpenetrate";
        }
    }
}

/// True when `supporter` has an upward face at `z` under `xy`.
bool HasTopAt(const SceneObject& supporter, const Eigen::Vector2f& xy, float z) {
    for (const ObjectPart& part : supporter.parts) {
        const render::Mesh& m = part.mesh;
        Eigen::AlignedBox2f top;
        for (std::size_t v = 0; v < m.positions.size(); ++v) {
            if (m.normals[v].z() > 0.99f && std::fabs(m.positions[v].z() - z) < 0.02f) {
                top.extend(m.positions[v].head<2>());
            }
        }
        if (!top.isEmpty() && top.contains(xy)) return true;
    }
    return false;
}

float BoxGap(const Eigen::AlignedBox3f& a, const Eigen::AlignedBox3f& b) {
    const Eigen::Vector3f d =
        (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(Eigen::Vector3f::Zero());
    return d.norm();
}

TEST_P(SceneGeometryTest, RelationshipsMatchTheGeometry) {
    const Scene s = GenerateScene(SceneParams{}, static_cast<std::uint64_t>(GetParam()));
    for (const Relationship& r : s.relationships) {
        const SceneObject* sub = s.Find(r.subject);
        const SceneObject* obj = s.Find(r.object);
        ASSERT_NE(sub, nullptr);
        ASSERT_NE(obj, nullptr);
        ASSERT_NE(r.predicate_id, io::kSamePart);
        SCOPED_TRACE("relation " + std::to_string(r.subject) + " " +
                     std::string(io::kPredicateNames[static_cast<std::size_t>(r.predicate_id)]) +
                     " " + std::to_string(r.object));
        switch (r.predicate_id) {
            case io::kStandingOn:
                EXPECT_EQ(obj->class_id, kFloor);
                EXPECT_NEAR(sub->bounds.min().z(), 0.0f, 0.01f);
                break;
            case io::kSupportedBy:
                EXPECT_TRUE(HasTopAt(*obj, sub->bounds.center().head<2>(), sub->bounds.min().z()));
                break;
            case io::kHangingOn:
            case io::kAttachedTo:
                // Off the floor and near the wall; a shower curtain's rod runs along the tub's
                // front edge, up to 0.8 m from the wall it is fixed to.
                EXPECT_EQ(obj->class_id, kWall);
                EXPECT_GT(sub->bounds.min().z(), 0.0f);
                EXPECT_LT(BoxGap(sub->bounds, obj->bounds),
                          sub->class_id == kShowerCurtain ? 0.8f : 0.2f);
                break;
            case io::kBuildIn:
            case io::kPartOf:
                EXPECT_LT(BoxGap(sub->bounds, obj->bounds), 1e-3f);
                break;
            case io::kConnectedTo:
                EXPECT_LT(BoxGap(sub->bounds, obj->bounds), 0.02f);
                break;
            default:
                break;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(SceneSeeds, SceneGeometryTest, ::testing::Range(0, kSeeds));

}  // namespace
}  // namespace sgf::synth
