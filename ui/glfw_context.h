#pragma once
/// The GLFW window implementation of render::GlContext, and the backend factory.

#include <memory>
#include <string>

#include "engine/render/gl_context.h"

struct GLFWwindow;

namespace sgf::ui {

/// Options of a window context.
struct WindowOptions {
    int width = 1280;  ///< window size, screen coordinates
    int height = 800;  ///< screen coordinates
    std::string title = "SceneGraphFusion";
    bool visible = true;  ///< false: hidden window (tests)
    bool vsync = true;    ///< swap interval 1
};

/// A GLFW window with a GL 3.3 core context, current on the thread that created it.
class GlfwContext final : public render::GlContext {
public:
    /// Opens a window; nullptr with a reason in `error` when there is no display or no GL 3.3.
    static std::unique_ptr<GlfwContext> Create(const WindowOptions& options, std::string* error);
    ~GlfwContext() override;

    void MakeCurrent() override;
    render::GlProc GetProcAddress(const char* name) override;
    int FramebufferWidth() const override;
    int FramebufferHeight() const override;
    void SwapBuffers() override;
    std::string BackendName() const override { return "glfw"; }

    /// The underlying window, for input handling and the ImGui platform backend.
    GLFWwindow* window() const { return window_; }
    /// True once the user asked to close the window.
    bool ShouldClose() const;

private:
    explicit GlfwContext(GLFWwindow* window) : window_(window) {}
    GLFWwindow* window_ = nullptr;
};

/// Creates a context by backend name: "glfw" (a window), "osmesa" (offscreen) or "auto" (a
/// window when a display is available, else offscreen). nullptr with a reason in `error`.
std::unique_ptr<render::GlContext> CreateGlContext(const std::string& backend,
                                                   const WindowOptions& options,
                                                   std::string* error);

}  // namespace sgf::ui
