sgf_add_module(ui
    SOURCES
        engine_worker.cpp
        glfw_context.cpp
        gl_texture.cpp
        imgui_impl_opengl3_glad.cpp
        panels.cpp
        panel_graph.cpp
        panel_inspector.cpp
        scene_view.cpp
        script.cpp
        viewer.cpp
        viewer_frame.cpp
    PUBLIC_DEPS sgf_render sgf_pipeline
    PRIVATE_DEPS sgf_export sgf_glad glfw PkgConfig::IMGUI nlohmann_json::nlohmann_json fmt::fmt)
# The backend source is third-party code: its own warnings are not ours to fix.
set_source_files_properties(imgui_impl_opengl3_glad.cpp PROPERTIES
    COMPILE_DEFINITIONS "SGF_IMGUI_OPENGL3_SOURCE=\"${SGF_IMGUI_OPENGL3_SOURCE}\""
    COMPILE_OPTIONS "-w")
# The backends' headers (and the OpenGL 3 backend source's own include) live in imgui/backends.
foreach(dir ${IMGUI_INCLUDE_DIRS})
    target_include_directories(sgf_ui SYSTEM PRIVATE ${dir}/backends)
endforeach()
