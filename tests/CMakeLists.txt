include(GoogleTest)

# Suites mirror the source tree: tests/engine/<module>/<class>_test.cpp.
# CPU tests: everything but GL. GL tests are their own executable (they need a context).
file(GLOB_RECURSE SGF_CPU_TEST_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/core/*_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/io/*_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/synth/*_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/recon/*_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/graph/*_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/gnn/*_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/pipeline/*_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/eval/*_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/export/*_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/app/*_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/*_test.cpp)
list(FILTER SGF_CPU_TEST_SOURCES EXCLUDE REGEX "_gl_test\\.cpp$")
file(GLOB SGF_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
list(FILTER SGF_TEST_SUPPORT_SOURCES EXCLUDE REGEX "/gl_[^/]*\\.cpp$")

add_library(sgf_test_support STATIC ${SGF_TEST_SUPPORT_SOURCES})
target_include_directories(sgf_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgf_test_support PUBLIC sgf_core sgf_io GTest::gtest
    PRIVATE opencv_core opencv_imgcodecs ZLIB::ZLIB nlohmann_json::nlohmann_json)
target_compile_definitions(sgf_test_support PUBLIC
    SGF_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    SGF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SGF_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
    SGF_SGFUSION_EXE="$<TARGET_FILE:sgfusion>"
    SGF_NODE_EXE="${SGF_NODE}")
sgf_warnings(sgf_test_support)

if(SGF_CPU_TEST_SOURCES)
    add_executable(sgf_tests ${SGF_CPU_TEST_SOURCES})
    target_link_libraries(sgf_tests PRIVATE sgf_test_support sgf_core sgf_io sgf_synth sgf_recon sgf_eval
        sgf_graph sgf_gnn sgf_export sgf_pipeline nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF
        opencv_core opencv_imgcodecs GTest::gtest_main)
    sgf_warnings(sgf_tests)
    add_dependencies(sgf_tests sgfusion)
    gtest_discover_tests(sgf_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS cpu)
endif()

# `make sanitize` (SGF_SANITIZE set, scripts/sanitize.sh): the unit tests of the modules below
# LibTorch (core, io, recon, graph, export) in one executable, so the ASan + UBSan build compiles
# only those modules. gnn, eval and pipeline link LibTorch and are left out, and with them the
# command-line tests (they need the whole sgfusion); the fuzzers run the parsers under ASan.
if(SGF_SANITIZE)
    file(GLOB SGF_SANITIZE_TEST_SOURCES CONFIGURE_DEPENDS
        ${CMAKE_CURRENT_SOURCE_DIR}/engine/core/*_test.cpp
        ${CMAKE_CURRENT_SOURCE_DIR}/engine/io/*_test.cpp
        ${CMAKE_CURRENT_SOURCE_DIR}/engine/recon/*_test.cpp
        ${CMAKE_CURRENT_SOURCE_DIR}/engine/graph/*_test.cpp
        ${CMAKE_CURRENT_SOURCE_DIR}/engine/export/*_test.cpp)
    list(FILTER SGF_SANITIZE_TEST_SOURCES EXCLUDE REGEX "graph_sample_test\\.cpp$")
    add_executable(sgf_sanitize_tests ${SGF_SANITIZE_TEST_SOURCES})
    target_link_libraries(sgf_sanitize_tests PRIVATE sgf_test_support sgf_core sgf_io sgf_recon
        sgf_graph sgf_export nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF GTest::gtest_main)
    sgf_warnings(sgf_sanitize_tests)
endif()

file(GLOB_RECURSE SGF_GL_TEST_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/render/*_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/synth/*_gl_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/ui/*_test.cpp)
if(SGF_GL_TEST_SOURCES)
    add_executable(sgf_gl_tests ${SGF_GL_TEST_SOURCES}
        ${CMAKE_CURRENT_SOURCE_DIR}/support/gl_fixture.cpp
        ${CMAKE_CURRENT_SOURCE_DIR}/ui/viewer_scene.cpp)
    target_link_libraries(sgf_gl_tests PRIVATE sgf_test_support sgf_render sgf_synth sgf_ui sgf_io
        sgf_pipeline sgf_gnn nlohmann_json::nlohmann_json GTest::gtest_main)
    sgf_warnings(sgf_gl_tests)
    gtest_discover_tests(sgf_gl_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS gl)
endif()

# The module layering of ARCHITECTURE.md, checked on the source tree.
add_test(NAME layering COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh)
set_tests_properties(layering PROPERTIES LABELS lint)

# House formatting (.clang-format), checked on every tracked C++ file.
add_test(NAME clang_format
    COMMAND sh -c "git ls-files '*.cpp' '*.h' | xargs clang-format --dry-run --Werror"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(clang_format PROPERTIES LABELS lint)
