sgf_add_module(ui
    SOURCES
        glfw_context.cpp
    PUBLIC_DEPS sgf_render
    PRIVATE_DEPS glfw)
