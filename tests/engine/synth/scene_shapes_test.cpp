// Mesh primitives and quarter-turn placements of the scene generator.
#include <gtest/gtest.h>

#include "engine/synth/shapes.h"

namespace sgf::synth {
namespace {

using Eigen::Vector2f;
using Eigen::Vector3f;

/// Every vertex normal points away from `centre` and every triangle winds counter-clockwise
/// seen from outside.
void ExpectOutward(const render::Mesh& m, const Vector3f& centre) {
    ASSERT_FALSE(m.indices.empty());
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        EXPECT_GT((m.positions[v] - centre).dot(m.normals[v]), 0.0f);
        EXPECT_NEAR(m.normals[v].norm(), 1.0f, 1e-5f);
    }
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
        const Vector3f& a = m.positions[m.indices[t]];
        const Vector3f face =
            (m.positions[m.indices[t + 1]] - a).cross(m.positions[m.indices[t + 2]] - a);
        EXPECT_GT(face.dot(a - centre), 0.0f);
    }
}

TEST(SceneShapesTest, BoxIsSubdividedWithOutwardNormals) {
    MeshBuilder b(0.1f);
    b.Box(BoxOf(0, 0, 0, 1.0f, 0.5f, 0.2f), Material{}, 0u);
    const render::Mesh m = b.Take();
    ExpectOutward(m, Vector3f(0.5f, 0.25f, 0.1f));
    // 10x5 cells on top and bottom, 10x2 front and back, 5x2 on the ends; two triangles each.
    EXPECT_EQ(m.indices.size() / 3, 2u * (2 * 50 + 2 * 20 + 2 * 10));
    EXPECT_TRUE(b.empty());
}

TEST(SceneShapesTest, CoarseAndSkippedFaces) {
    MeshBuilder b(0.1f);
    b.Box(BoxOf(0, 0, 0, 1.0f, 1.0f, 1.0f), Material{}, kFaceZNeg, kFaceZPos);
    const render::Mesh m = b.Take();
    EXPECT_EQ(m.indices.size() / 3, 2u * (4 * 100 + 1));
}

TEST(SceneShapesTest, FrustumAndBasinNormals) {
    MeshBuilder b(0.05f);
    b.Frustum(Vector3f(0, 0, 0), Vector3f(0, 0, 1), Vector2f(0.3f, 0.2f), Vector2f(0.1f, 0.1f),
              Material{});
    ExpectOutward(b.Take(), Vector3f(0, 0, 0.4f));
    b.Cylinder(Vector3f(0, 0, 0.5f), Vector3f(1, 0, 0.5f), 0.1f, Material{});
    ExpectOutward(b.Take(), Vector3f(0.5f, 0, 0.5f));
    // A basin's inner wall faces the axis.
    b.Basin(Vector3f(0, 0, 0), Vector2f(0.2f, 0.2f), 0.1f, 0.02f, Material{}, Material{});
    const render::Mesh basin = b.Take();
    int inward = 0;
    for (std::size_t v = 0; v < basin.positions.size(); ++v) {
        const Vector3f radial(basin.positions[v].x(), basin.positions[v].y(), 0.0f);
        if (radial.norm() > 0.05f && radial.dot(basin.normals[v]) < -0.01f) ++inward;
    }
    EXPECT_GT(inward, 20);
}

TEST(SceneShapesTest, ZigZagFacesFront) {
    MeshBuilder b(0.1f);
    b.ZigZag(0.0f, 1.0f, 0.0f, 2.0f, 0.0f, 0.05f, 0.1f, Material{}, false);
    const render::Mesh m = b.Take();
    for (const Vector3f& n : m.normals) EXPECT_GT(n.y(), 0.0f);
    Eigen::AlignedBox3f box;
    for (const Vector3f& p : m.positions) box.extend(p);
    EXPECT_NEAR(box.sizes().y(), 0.05f, 1e-6f);
}

TEST(SceneShapesTest, QuarterTurnsAreExactAndCompose) {
    const Vector3f p(1.25f, -0.5f, 0.75f);
    EXPECT_EQ(RotateQuarter(p, 1), Vector3f(0.5f, 1.25f, 0.75f));
    EXPECT_EQ(RotateQuarter(RotateQuarter(p, 3), 1), p);
    const Placement outer{1, Vector3f(2.0f, 3.0f, 0.0f)};
    const Placement inner{3, Vector3f(0.5f, -1.0f, 0.25f)};
    EXPECT_TRUE(Apply(Compose(outer, inner), p).isApprox(Apply(outer, Apply(inner, p))));
    const Eigen::AlignedBox3f box = Apply(outer, BoxOf(0, 0, 0, 1, 2, 3));
    EXPECT_EQ(box.min(), Vector3f(0.0f, 3.0f, 0.0f));
    EXPECT_EQ(box.max(), Vector3f(2.0f, 4.0f, 3.0f));
    EXPECT_EQ(QuarterTurnsOf(Vector2f(0, -1)), 3);
}

}  // namespace
}  // namespace sgf::synth
