#pragma once
/// A shared OSMesa context and renderer for the GL tests; tests skip cleanly without one.

#include <memory>

#include <gtest/gtest.h>

#include "engine/render/gl_context.h"
#include "engine/render/render_types.h"
#include "engine/render/renderer.h"

namespace sgf::testing {

/// Owns one offscreen context and renderer for the whole test program.
class GlTest : public ::testing::Test {
protected:
    static void SetUpTestSuite();
    static void TearDownTestSuite();
    void SetUp() override;

    static render::Renderer& renderer() { return *renderer_; }
    /// A 160x120 view at the origin looking along +z (OpenCV axes), fx = fy = 120.
    static render::RenderView SmallView();

    static std::unique_ptr<render::GlContext> context_;
    static std::unique_ptr<render::Renderer> renderer_;
    static std::string context_error_;
};

/// A box [lo, hi] as 12 triangles with per-face normals and colours, all with id `id`.
render::Mesh MakeBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, std::uint32_t id);

}  // namespace sgf::testing
