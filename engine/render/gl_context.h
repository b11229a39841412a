#pragma once
/// The narrow interface between the renderer and whatever provides a GL 3.3 core context: an
/// OSMesa offscreen buffer (engine/render) or a GLFW window (ui/). No GL headers here.

#include <memory>
#include <string>

namespace sgf::render {

/// A GL function pointer, as returned by a platform's GetProcAddress.
using GlProc = void (*)();

/// A GL 3.3+ core context. The renderer draws into its own framebuffer object, so the
/// context's default framebuffer matters only for showing a window.
class GlContext {
public:
    virtual ~GlContext() = default;
    /// Makes this context current on the calling thread.
    virtual void MakeCurrent() = 0;
    /// The address of GL function `name` in this context's GL library, or nullptr.
    virtual GlProc GetProcAddress(const char* name) = 0;
    /// Size of the default framebuffer, pixels.
    virtual int FramebufferWidth() const = 0;
    virtual int FramebufferHeight() const = 0;
    /// Shows the default framebuffer (no-op offscreen).
    virtual void SwapBuffers() = 0;
    /// Backend name: "osmesa" or "glfw".
    virtual std::string BackendName() const = 0;
};

/// Options of an offscreen context.
struct OffscreenOptions {
    int width = 64;   ///< default framebuffer size, pixels; render targets are separate
    int height = 64;  ///< pixels
};

/// Creates an OSMesa GL 3.3 core context (llvmpipe), current on return; nullptr with a reason in
/// `error` when OSMesa cannot provide one.
std::unique_ptr<GlContext> CreateOsMesaContext(const OffscreenOptions& options, std::string* error);

/// Loads GL entry points for `context` (which must be current). Call after switching between
/// contexts of different backends. Throws std::runtime_error when GL 3.3 is unavailable.
void LoadGlFunctions(GlContext& context);

}  // namespace sgf::render
