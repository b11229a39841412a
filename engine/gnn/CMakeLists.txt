# The scene graph network (LibTorch, CPU). Torch headers stay in this folder's .cpp files.
sgf_add_module(gnn
    SOURCES
        gnn_config.cpp
        model_metadata.cpp
        network.cpp
    PUBLIC_DEPS sgf_core sgf_graph
    PRIVATE_DEPS sgf_io sgf_torch nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
