#include "engine/render/renderer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/render/orbit_camera.h"
#include "tests/support/gl_fixture.h"
#include "tests/support/golden.h"

namespace sgf::render {
namespace {

using sgf::testing::CompareWithGolden;
using sgf::testing::GoldenThresholds;
using sgf::testing::MakeBox;

class RendererTest : public sgf::testing::GlTest {};

// llvmpipe is deterministic on one machine; small slack covers Mesa point releases.
const GoldenThresholds kRasterSlack{24, 0.5,
                                    "llvmpipe rasterisation may differ by a few edge "
                                    "pixels between Mesa releases"};

int CountId(const IdImage& ids, std::uint32_t id) {
    int n = 0;
    for (std::uint32_t v : ids.pixels()) n += v == id ? 1 : 0;
    return n;
}

RenderView ObliqueView(int width, int height) {
    OrbitCamera camera;
    camera.target = {0.0, 0.0, 0.0};
    camera.yaw_rad = 0.6;
    camera.pitch_rad = 0.45;
    camera.distance_m = 4.0;
    return camera.View(width, height);
}

TEST_F(RendererTest, PlaneDepthAndIdsAreMetric) {
    // A fronto-parallel quad 2.5 m in front of the camera fills the centre of the picture.
    Mesh quad;
    quad.positions = {{-1, -1, 2.5f}, {1, -1, 2.5f}, {1, 1, 2.5f}, {-1, 1, 2.5f}};
    quad.ids = {7, 7, 7, 7};
    quad.indices = {0, 1, 2, 0, 2, 3};
    renderer().BeginFrame(SmallView());
    renderer().Draw(quad);
    const DepthImage depth = renderer().ReadDepth();
    const IdImage ids = renderer().ReadIds();
    ASSERT_EQ(depth.width(), 160);
    ASSERT_EQ(depth.height(), 120);
    EXPECT_NEAR(depth.at(80, 60), 2.5f, 1e-5);
    EXPECT_EQ(ids.at(80, 60), 7u);
    // The quad's edge x = 1 m projects to u = 79.5 + 120 * 1 / 2.5 = 127.5.
    EXPECT_EQ(ids.at(127, 60), 7u);
    EXPECT_EQ(ids.at(128, 60), 0u);
    EXPECT_EQ(depth.at(128, 60), 0.0f);
    // Row 0 is the top of the image: y = -1 m (up in OpenCV axes) maps to v = 59.5 - 48 = 11.5.
    EXPECT_EQ(ids.at(80, 12), 7u);
    EXPECT_EQ(ids.at(80, 11), 0u);
}

TEST_F(RendererTest, NearerSurfaceWinsTheDepthTest) {
    Mesh far_quad, near_quad;
    far_quad.positions = {{-1, -1, 3}, {1, -1, 3}, {1, 1, 3}, {-1, 1, 3}};
    far_quad.ids = {1, 1, 1, 1};
    far_quad.indices = {0, 1, 2, 0, 2, 3};
    near_quad = far_quad;
    for (auto& p : near_quad.positions) p = {p.x() * 0.3f, p.y() * 0.3f, 1.5f};
    near_quad.ids = {2, 2, 2, 2};
    renderer().BeginFrame(SmallView());
    renderer().Draw(near_quad);  // drawn first, still in front
    renderer().Draw(far_quad);
    const IdImage ids = renderer().ReadIds();
    EXPECT_EQ(ids.at(80, 60), 2u);
    EXPECT_EQ(ids.at(80 + 30, 60), 1u);
    EXPECT_NEAR(renderer().ReadDepth().at(80, 60), 1.5f, 1e-5);
}

TEST_F(RendererTest, ProjectionMatchesIntrinsics) {
    // A point drawn through the GL pipeline lands on the pixel CameraIntrinsics::Project gives.
    RenderView view = SmallView();
    view.T_camera_to_world = LookAt({0.3, -0.2, -1.0}, {0.0, 0.0, 2.0}, {0.0, -1.0, 0.0});
    const Eigen::Vector3d world(0.4, 0.25, 2.0);
    const Eigen::Vector3d cam = view.T_camera_to_world.inverse() * world;
    const Eigen::Vector2d px = view.intrinsics.Project(cam);
    PointSet points;
    points.positions = {world.cast<float>()};
    points.ids = {42};
    renderer().BeginFrame(view);
    renderer().Draw(points, DrawStyle{.point_size_px = 1.0f});
    const IdImage ids = renderer().ReadIds();
    EXPECT_EQ(CountId(ids, 42), 1);
    EXPECT_EQ(ids.at(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))),
              42u);
    EXPECT_NEAR(renderer().ReadDepth().at(static_cast<int>(std::lround(px.x())),
                                          static_cast<int>(std::lround(px.y()))),
                cam.z(), 1e-4);
}

TEST_F(RendererTest, MeshGolden) {
    renderer().BeginFrame(ObliqueView(200, 150), {30, 30, 40});
    renderer().Draw(MakeBox({-0.6f, -0.4f, -0.5f}, {0.6f, 0.4f, 0.5f}, 1));
    renderer().Draw(MakeBox({-1.5f, -1.5f, -0.7f}, {1.5f, 1.5f, -0.5f}, 2));
    const auto result = CompareWithGolden("mesh_boxes", renderer().ReadColor(), kRasterSlack);
    EXPECT_TRUE(result.ok) << result.message;
    // Both boxes must be visible in the id buffer.
    const IdImage ids = renderer().ReadIds();
    int counts[3] = {0, 0, 0};
    for (std::uint32_t id : ids.pixels()) counts[std::min<std::uint32_t>(id, 2)]++;
    EXPECT_GT(counts[1], 2000);
    EXPECT_GT(counts[2], 2000);
}

SurfelCloud MakeSurfelHemisphere() {
    SurfelCloud cloud;
    const int rings = 14, per_ring = 40;
    for (int i = 1; i <= rings; ++i) {
        const double theta = 0.5 * M_PI * i / rings;
        for (int j = 0; j < per_ring; ++j) {
            const double phi = 2.0 * M_PI * j / per_ring;
            const Eigen::Vector3f n(static_cast<float>(std::sin(theta) * std::cos(phi)),
                                    static_cast<float>(std::sin(theta) * std::sin(phi)),
                                    static_cast<float>(std::cos(theta)));
            cloud.positions.push_back(n);
            cloud.normals.push_back(n);
            cloud.radii_m.push_back(0.11f);
            cloud.colors.push_back({static_cast<std::uint8_t>(90 + 10 * i),
                                    static_cast<std::uint8_t>(60 + 4 * j), 180});
            cloud.ids.push_back(static_cast<std::uint32_t>(1 + i));
        }
    }
    return cloud;
}

TEST_F(RendererTest, SurfelSplatsGolden) {
    renderer().BeginFrame(ObliqueView(200, 150), {30, 30, 40});
    renderer().Draw(MakeSurfelHemisphere());
    const auto result =
        CompareWithGolden("surfel_hemisphere", renderer().ReadColor(), kRasterSlack);
    EXPECT_TRUE(result.ok) << result.message;
}

TEST_F(RendererTest, SurfelDiscHasTheProjectedRadius) {
    // A surfel of radius r at distance d facing the camera covers pi (f r / d)^2 pixels.
    SurfelCloud one;
    one.positions = {{0, 0, 2}};
    one.normals = {{0, 0, -1}};
    one.radii_m = {0.25f};
    one.ids = {5};
    renderer().BeginFrame(SmallView());
    renderer().Draw(one);
    const int covered = CountId(renderer().ReadIds(), 5);
    const double expected = M_PI * std::pow(120.0 * 0.25 / 2.0, 2);
    EXPECT_NEAR(covered, expected, 0.05 * expected);
}

TEST_F(RendererTest, SurfelSeenEdgeOnIsThin) {
    // An oriented splat seen edge-on almost vanishes: it is a disc, not a screen-facing sprite.
    SurfelCloud one;
    one.positions = {{0, 0, 2}};
    one.normals = {{1, 0, 0}};
    one.radii_m = {0.25f};
    one.ids = {5};
    renderer().BeginFrame(SmallView());
    renderer().Draw(one);
    const int covered = CountId(renderer().ReadIds(), 5);
    EXPECT_LT(covered, 40);
}

TEST_F(RendererTest, CullingLeavesOutSurfelsFacingAway) {
    // Two surfels in front of the camera: one facing it, one facing away (a wall seen from
    // outside the room). With cull_back_faces only the first is drawn; without, both are.
    SurfelCloud two;
    two.positions = {{-0.5, 0, 2}, {0.5, 0, 2}};
    two.normals = {{0, 0, -1}, {0, 0, 1}};
    two.radii_m = {0.2f, 0.2f};
    two.ids = {5, 6};
    renderer().BeginFrame(SmallView());
    renderer().Draw(two);
    const IdImage all = renderer().ReadIds();
    EXPECT_GT(CountId(all, 5), 100);
    EXPECT_GT(CountId(all, 6), 100);
    renderer().BeginFrame(SmallView());
    renderer().Draw(two, {.cull_back_faces = true});
    const IdImage culled = renderer().ReadIds();
    EXPECT_EQ(CountId(culled, 5), CountId(all, 5));
    EXPECT_EQ(CountId(culled, 6), 0);
}

TEST_F(RendererTest, LinesGolden) {
    LineSet lines;
    const Rgb8 axis_colors[3] = {{255, 60, 60}, {60, 255, 60}, {80, 120, 255}};
    for (int a = 0; a < 3; ++a) {
        Eigen::Vector3f end = Eigen::Vector3f::Zero();
        end[a] = 1.2f;
        lines.positions.push_back(Eigen::Vector3f::Zero());
        lines.positions.push_back(end);
        lines.colors.push_back(axis_colors[a]);
        lines.colors.push_back(axis_colors[a]);
    }
    // A wire square in the z = 0 plane.
    const Eigen::Vector3f corners[4] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    for (int i = 0; i < 4; ++i) {
        lines.positions.push_back(corners[i]);
        lines.positions.push_back(corners[(i + 1) % 4]);
        lines.colors.push_back({230, 230, 230});
        lines.colors.push_back({230, 230, 230});
    }
    lines.ids.assign(lines.positions.size(), 3);
    // Wide lines really are wide (core profile drivers need not draw wide GL_LINES).
    renderer().BeginFrame(ObliqueView(200, 150), {30, 30, 40});
    renderer().Draw(lines, DrawStyle{.line_width_px = 1.0f});
    const int thin = CountId(renderer().ReadIds(), 3);
    renderer().BeginFrame(ObliqueView(200, 150), {30, 30, 40});
    renderer().Draw(lines, DrawStyle{.line_width_px = 3.0f});
    const int wide = CountId(renderer().ReadIds(), 3);
    EXPECT_GT(thin, 300);
    EXPECT_GT(wide, 2.5 * thin);
    const auto result = CompareWithGolden("lines_axes", renderer().ReadColor(), kRasterSlack);
    EXPECT_TRUE(result.ok) << result.message;
}

TEST_F(RendererTest, PointsGolden) {
    PointSet points;
    for (int i = 0; i < 12; ++i) {
        for (int j = 0; j < 12; ++j) {
            points.positions.push_back(
                {-1.0f + i / 5.5f, -1.0f + j / 5.5f, 0.3f * std::sin(i * 0.7f)});
            points.colors.push_back(
                {static_cast<std::uint8_t>(20 * i), static_cast<std::uint8_t>(20 * j), 200});
        }
    }
    renderer().BeginFrame(ObliqueView(200, 150), {30, 30, 40});
    renderer().Draw(points, DrawStyle{.point_size_px = 5.0f});
    const auto result = CompareWithGolden("points_grid", renderer().ReadColor(), kRasterSlack);
    EXPECT_TRUE(result.ok) << result.message;
}

}  // namespace
}  // namespace sgf::render
