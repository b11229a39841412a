#pragma once
/// The one GL 3.3 renderer: draws meshes, surfel splats, lines and points into an offscreen
/// target with colour, per-pixel id and metric depth, for windows and headless use alike.

#include <memory>
#include <string>

#include "engine/render/gl_context.h"
#include "engine/render/render_types.h"

namespace sgf::render {

/// Draws into its own framebuffer object sized by the view's intrinsics. All calls on the thread
/// where `context` is current.
class Renderer {
public:
    /// Compiles the embedded shaders in `context` (current on this thread). Throws
    /// std::runtime_error with the GL log when a shader fails.
    explicit Renderer(GlContext& context);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// Starts a picture: (re)sizes the target to the view and clears it to `background`.
    void BeginFrame(const RenderView& view, Rgb8 background = {0, 0, 0});
    void Draw(const Mesh& mesh, const DrawStyle& style = {});
    void Draw(const SurfelCloud& surfels, const DrawStyle& style = {});
    void Draw(const LineSet& lines, const DrawStyle& style = {});
    void Draw(const PointSet& points, const DrawStyle& style = {});

    /// The colour of the last picture, row 0 at the top.
    ColorImage ReadColor() const;
    /// Camera-z depth of the last picture in metres, 0 where nothing was drawn.
    DepthImage ReadDepth() const;
    /// The per-pixel id of the last picture, 0 where nothing was drawn.
    IdImage ReadIds() const;
    /// Copies the picture into the context's default framebuffer (for windows), scaled to fit.
    void Present(int framebuffer_width, int framebuffer_height) const;
    /// Copies the picture into the rectangle at (`x`, `y_top`) (pixels, row 0 at
    /// the top) of a default framebuffer `framebuffer_height` pixels high.
    void PresentAt(int x, int y_top, int width, int height, int framebuffer_height) const;
    /// "GL_RENDERER, GL_VERSION" of the context.
    std::string GlInfo() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// The clip-from-camera matrix of a pinhole view (OpenCV axes, image row 0 at the top).
Eigen::Matrix4f ClipFromCamera(const CameraIntrinsics& intrinsics, float near_m, float far_m);

}  // namespace sgf::render
