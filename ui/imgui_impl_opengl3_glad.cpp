// Dear ImGui's OpenGL 3 renderer backend, compiled here against glad: the copy inside Debian's
// libimgui.a binds its own GLX loader and fails under OSMesa. The source is the one libimgui-dev
// ships (SGF_IMGUI_OPENGL3_SOURCE); with IMGUI_IMPL_OPENGL_LOADER_CUSTOM it uses the GL entry
// points glad loaded for the current context, window or offscreen.
#include <glad/gl.h>

#define IMGUI_IMPL_OPENGL_LOADER_CUSTOM
#include SGF_IMGUI_OPENGL3_SOURCE
