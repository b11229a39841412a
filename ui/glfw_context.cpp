#include "ui/glfw_context.h"

#include <GLFW/glfw3.h>

#include <cstdlib>

namespace sgf::ui {
namespace {

std::string g_last_glfw_error;

void OnGlfwError(int /*code*/, const char* description) { g_last_glfw_error = description; }

bool InitGlfw(std::string* error) {
    static bool initialised = false;
    if (initialised) return true;
    glfwSetErrorCallback(OnGlfwError);
    if (!glfwInit()) {
        if (error) *error = "GLFW could not initialise: " + g_last_glfw_error;
        return false;
    }
    initialised = true;
    std::atexit(glfwTerminate);
    return true;
}

}  // namespace

std::unique_ptr<GlfwContext> GlfwContext::Create(const WindowOptions& options, std::string* error) {
    if (!InitGlfw(error)) return nullptr;
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    GLFWwindow* window =
        glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
    if (!window) {
        if (error) *error = "GLFW could not open a GL 3.3 window: " + g_last_glfw_error;
        return nullptr;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(options.vsync ? 1 : 0);
    auto context = std::unique_ptr<GlfwContext>(new GlfwContext(window));
    render::LoadGlFunctions(*context);
    return context;
}

GlfwContext::~GlfwContext() {
    if (window_) glfwDestroyWindow(window_);
}

void GlfwContext::MakeCurrent() { glfwMakeContextCurrent(window_); }

render::GlProc GlfwContext::GetProcAddress(const char* name) {
    return reinterpret_cast<render::GlProc>(glfwGetProcAddress(name));
}

int GlfwContext::FramebufferWidth() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return w;
}

int GlfwContext::FramebufferHeight() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return h;
}

void GlfwContext::SwapBuffers() { glfwSwapBuffers(window_); }

bool GlfwContext::ShouldClose() const { return glfwWindowShouldClose(window_) != 0; }

std::unique_ptr<render::GlContext> CreateGlContext(const std::string& backend,
                                                   const WindowOptions& options,
                                                   std::string* error) {
    if (backend == "osmesa") {
        return render::CreateOsMesaContext({options.width, options.height}, error);
    }
    if (backend == "glfw") return GlfwContext::Create(options, error);
    if (backend == "auto") {
        const char* display = std::getenv("DISPLAY");
        const char* wayland = std::getenv("WAYLAND_DISPLAY");
        if ((display && *display) || (wayland && *wayland)) {
            std::string window_error;
            if (auto window = GlfwContext::Create(options, &window_error)) return window;
        }
        return render::CreateOsMesaContext({options.width, options.height}, error);
    }
    if (error) *error = "unknown GL backend '" + backend + "' (expected auto, glfw or osmesa)";
    return nullptr;
}

}  // namespace sgf::ui
