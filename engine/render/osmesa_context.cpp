// OSMesa offscreen context. This file must not call gl* directly: with libGL and libOSMesa in
// one binary those symbols may bind to the wrong library; GL calls go through glad instead.
#include <GL/osmesa.h>

#include <vector>

#include "engine/render/gl_context.h"

namespace sgf::render {
namespace {

class OsMesaContext final : public GlContext {
public:
    OsMesaContext(OSMesaContext ctx, int width, int height)
        : ctx_(ctx),
          width_(width),
          height_(height),
          buffer_(static_cast<std::size_t>(width) * height * 4) {}
    ~OsMesaContext() override { OSMesaDestroyContext(ctx_); }

    bool MakeCurrentChecked() {
        return OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_) != 0;
    }
    void MakeCurrent() override { MakeCurrentChecked(); }
    GlProc GetProcAddress(const char* name) override {
        return reinterpret_cast<GlProc>(OSMesaGetProcAddress(name));
    }
    int FramebufferWidth() const override { return width_; }
    int FramebufferHeight() const override { return height_; }
    void SwapBuffers() override {}
    std::string BackendName() const override { return "osmesa"; }

private:
    OSMesaContext ctx_;
    int width_, height_;
    std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> CreateOsMesaContext(const OffscreenOptions& options,
                                               std::string* error) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx) {
        if (error) *error = "OSMesa could not create a GL 3.3 core context";
        return nullptr;
    }
    auto context = std::make_unique<OsMesaContext>(ctx, options.width, options.height);
    if (!context->MakeCurrentChecked()) {
        if (error) *error = "OSMesaMakeCurrent failed";
        return nullptr;
    }
    LoadGlFunctions(*context);
    return context;
}

}  // namespace sgf::render
