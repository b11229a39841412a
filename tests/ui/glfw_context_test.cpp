#include "ui/glfw_context.h"

#include <algorithm>
#include <cstdlib>

#include <gtest/gtest.h>

#include "engine/render/orbit_camera.h"
#include "engine/render/renderer.h"
#include "tests/support/gl_fixture.h"

namespace sgf::ui {
namespace {

render::RenderView BoxView() {
    render::OrbitCamera camera;
    camera.yaw_rad = 0.6;
    camera.pitch_rad = 0.45;
    camera.distance_m = 4.0;
    return camera.View(160, 120);
}

ColorImage DrawBoxes(render::GlContext& context) {
    render::Renderer renderer(context);
    renderer.BeginFrame(BoxView(), {30, 30, 40});
    renderer.Draw(sgf::testing::MakeBox({-0.6f, -0.4f, -0.5f}, {0.6f, 0.4f, 0.5f}, 1));
    return renderer.ReadColor();
}

bool HaveDisplay() {
    const char* display = std::getenv("DISPLAY");
    return display && *display;
}

TEST(GlfwContextTest, WindowAndOffscreenDrawTheSamePicture) {
    if (!HaveDisplay()) GTEST_SKIP() << "no DISPLAY (run under xvfb-run)";
    std::string error;
    auto window = GlfwContext::Create({.width = 320, .height = 240, .visible = false}, &error);
    if (!window) GTEST_SKIP() << error;
    EXPECT_EQ(window->BackendName(), "glfw");
    const ColorImage from_window = DrawBoxes(*window);
    window.reset();

    auto offscreen = render::CreateOsMesaContext({}, &error);
    ASSERT_TRUE(offscreen) << error;
    const ColorImage from_osmesa = DrawBoxes(*offscreen);

    ASSERT_EQ(from_window.width(), from_osmesa.width());
    int max_diff = 0, box_pixels = 0;
    for (std::size_t i = 0; i < from_window.size(); ++i) {
        const Rgb8 a = from_window.pixels()[i], b = from_osmesa.pixels()[i];
        max_diff =
            std::max({max_diff, std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
        box_pixels += (b.r + b.g + b.b > 200) ? 1 : 0;
    }
    EXPECT_GT(box_pixels, 1000);  // the picture is not empty
    EXPECT_LE(max_diff, 8);       // same drawing code, same llvmpipe rasteriser
}

TEST(GlfwContextTest, FactoryPicksBackendsByName) {
    std::string error;
    auto offscreen = CreateGlContext("osmesa", {}, &error);
    ASSERT_TRUE(offscreen) << error;
    EXPECT_EQ(offscreen->BackendName(), "osmesa");
    EXPECT_EQ(CreateGlContext("vulkan", {}, &error), nullptr);
    EXPECT_NE(error.find("unknown GL backend 'vulkan'"), std::string::npos) << error;
    auto automatic = CreateGlContext("auto", {.visible = false}, &error);
    ASSERT_TRUE(automatic) << error;
    EXPECT_EQ(automatic->BackendName(), HaveDisplay() ? "glfw" : "osmesa");
}

}  // namespace
}  // namespace sgf::ui
