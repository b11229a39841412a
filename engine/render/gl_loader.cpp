// GL entry points come from glad, fed by the current context's GetProcAddress, so the same
// binary can draw through OSMesa or a GLFW window.
#include <glad/gl.h>

#include <stdexcept>

#include "engine/render/gl_context.h"

namespace sgf::render {
namespace {

GLADapiproc LoadProc(void* user, const char* name) {
    return reinterpret_cast<GLADapiproc>(static_cast<GlContext*>(user)->GetProcAddress(name));
}

}  // namespace

void LoadGlFunctions(GlContext& context) {
    const int version = gladLoadGLUserPtr(LoadProc, &context);
    if (version == 0) {
        throw std::runtime_error(context.BackendName() + ": could not load GL functions");
    }
    if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 33) {
        throw std::runtime_error(context.BackendName() + ": GL 3.3 core is required, got " +
                                 std::to_string(GLAD_VERSION_MAJOR(version)) + "." +
                                 std::to_string(GLAD_VERSION_MINOR(version)));
    }
}

}  // namespace sgf::render
