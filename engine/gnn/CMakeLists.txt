# The scene graph network (LibTorch, CPU). Torch headers stay in this folder's .cpp files.
sgf_add_module(gnn
    SOURCES
        blas_kernels.cpp
        gnn_config.cpp
        incremental.cpp
        model_metadata.cpp
        network.cpp
    PUBLIC_DEPS sgf_core sgf_graph
    PRIVATE_DEPS sgf_io sgf_torch nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# LibTorch 1.13's headers do not compile as C++20 with clang 14 (std::vector of the incomplete
# c10::IValue in constexpr contexts): the clang builds of `make sanitize` compile this one file
# as C++17, which it is written in. The project headers it includes use C++20's defaulted
# comparisons, which clang accepts in C++17 as an extension (without the flag, a warning per
# operator in every clang build).
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set_source_files_properties(network.cpp PROPERTIES COMPILE_OPTIONS
        "-std=c++17;-Wno-c++20-extensions")
endif()
