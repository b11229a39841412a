cmake_minimum_required(VERSION 3.25)
project(SceneGraphFusion VERSION 0.1.0 LANGUAGES C CXX)

# ---------------------------------------------------------------------------------------------
# Options and toolchain
# ---------------------------------------------------------------------------------------------
option(SGF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SGF_WERROR "Treat warnings in project code as errors" ON)
# `make sanitize` and `make fuzz` (clang, their own build folders): SGF_SANITIZE is a
# -fsanitize= list ("address,undefined" or "thread"); SGF_FUZZ builds the libFuzzer harnesses of
# tests/fuzz with address and undefined-behaviour checks.
set(SGF_SANITIZE "" CACHE STRING "sanitizers for every target: address,undefined | thread")
option(SGF_FUZZ "Build the libFuzzer harnesses (tests/fuzz, clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
endif()

if(SGF_FUZZ)
    set(SGF_SANITIZE "address,undefined")
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SGF_SANITIZE)
    # Line tables and frame pointers for the reports (full -g only slows the build); O1 keeps the
    # runs fast. UB stops the program (no recovery), so a finding fails the test.
    add_compile_options(-fsanitize=${SGF_SANITIZE} -fno-omit-frame-pointer -gline-tables-only -O1)
    add_link_options(-fsanitize=${SGF_SANITIZE})
    if(SGF_SANITIZE MATCHES "undefined")
        add_compile_options(-fno-sanitize-recover=undefined)
    endif()
endif()

find_program(SGF_CCACHE ccache)
if(SGF_CCACHE)
    set(CMAKE_C_COMPILER_LAUNCHER ${SGF_CCACHE})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${SGF_CCACHE})
endif()

# ---------------------------------------------------------------------------------------------
# Dependencies: Debian 12 packages only (scripts/install-deps.sh), found here and nowhere else.
# ---------------------------------------------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(glm REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GRAPHVIZ REQUIRED IMPORTED_TARGET libgvc libcgraph)
find_package(TinyGLTF 2.7 REQUIRED)
find_program(SGF_GLAD glad REQUIRED)
# Dear ImGui's OpenGL 3 backend as source (built against glad in ui/; libimgui-dev ships it).
find_file(SGF_IMGUI_OPENGL3_SOURCE imgui_impl_opengl3.cpp
    PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# LibTorch 1.13 from Debian's libtorch-dev. Its CMake package drags in CUDA and Python probes,
# so the three libraries are found directly; the headers are SYSTEM (no warnings from them).
find_path(SGF_TORCH_INCLUDE torch/torch.h PATH_SUFFIXES torch/csrc/api/include REQUIRED)
find_path(SGF_ATEN_INCLUDE ATen/ATen.h REQUIRED)
find_library(SGF_TORCH_LIB torch REQUIRED)
find_library(SGF_TORCH_CPU_LIB torch_cpu REQUIRED)
find_library(SGF_C10_LIB c10 REQUIRED)
add_library(sgf_torch INTERFACE)
target_include_directories(sgf_torch SYSTEM INTERFACE ${SGF_TORCH_INCLUDE} ${SGF_ATEN_INCLUDE})
target_link_libraries(sgf_torch INTERFACE ${SGF_TORCH_LIB} ${SGF_TORCH_CPU_LIB} ${SGF_C10_LIB})
if(SGF_BUILD_TESTS)
    find_package(GTest REQUIRED)
    # Node runs the validators of the export tests (scripts/validators, installed by
    # scripts/install-deps.sh); those tests fail with a pointer to the script without it.
    find_program(SGF_NODE node)
    if(NOT SGF_NODE)
        set(SGF_NODE node)
    endif()
endif()

# ---------------------------------------------------------------------------------------------
# sgf_add_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One module = one folder = one static library sgf_NAME in namespace sgf::NAME.
# ---------------------------------------------------------------------------------------------
function(sgf_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
    if(SGF_WERROR)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
endfunction()

function(sgf_add_module name)
    cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
    add_library(sgf_${name} STATIC ${ARG_SOURCES})
    target_include_directories(sgf_${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(sgf_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    sgf_warnings(sgf_${name})
endfunction()

add_subdirectory(engine)
add_subdirectory(ui)
add_subdirectory(app)

if(SGF_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(SGF_FUZZ)
    add_subdirectory(tests/fuzz)
endif()
