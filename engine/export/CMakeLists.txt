sgf_add_module(export
    SOURCES
        export_set.cpp
        gltf_writer.cpp
        graph_picture.cpp
        result_scene.cpp
        scene_files.cpp
    PUBLIC_DEPS sgf_core sgf_io
    PRIVATE_DEPS TinyGLTF::TinyGLTF PkgConfig::GRAPHVIZ nlohmann_json::nlohmann_json fmt::fmt)
