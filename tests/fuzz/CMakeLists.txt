# libFuzzer harnesses (clang, SGF_FUZZ=ON; `make fuzz`): one per parser of our inputs, each run
# for a bounded time on its seed corpus in corpus/<harness>/ (scripts/fuzz.sh). The engine is
# built with -fsanitize=fuzzer-no-link,address,undefined by the root CMakeLists.txt.
set(SGF_FUZZERS pose intrinsics rscan_info tum_lists sens model_metadata ply graph_json)

function(sgf_add_fuzzer name)
    cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
    add_executable(${name}_fuzz ${name}_fuzz.cpp ${ARG_SOURCES})
    target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name}_fuzz PRIVATE ${ARG_DEPS})
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    sgf_warnings(${name}_fuzz)
endfunction()

sgf_add_fuzzer(pose DEPS sgf_core sgf_io)
sgf_add_fuzzer(intrinsics DEPS sgf_core sgf_io)
sgf_add_fuzzer(rscan_info DEPS sgf_core sgf_io)
sgf_add_fuzzer(tum_lists DEPS sgf_core sgf_io)
sgf_add_fuzzer(sens DEPS sgf_core sgf_io)
sgf_add_fuzzer(ply DEPS sgf_core sgf_io)
sgf_add_fuzzer(graph_json DEPS sgf_core sgf_io sgf_export)
# The metadata parser without the rest of sgf_gnn (LibTorch is not instrumented and slow to
# build): its two source files only.
sgf_add_fuzzer(model_metadata
    SOURCES ${PROJECT_SOURCE_DIR}/engine/gnn/model_metadata.cpp
            ${PROJECT_SOURCE_DIR}/engine/gnn/gnn_config.cpp
    DEPS sgf_core sgf_io nlohmann_json::nlohmann_json)

set(SGF_FUZZ_TARGETS)
foreach(f ${SGF_FUZZERS})
    list(APPEND SGF_FUZZ_TARGETS ${f}_fuzz)
endforeach()
add_custom_target(sgf_fuzzers DEPENDS ${SGF_FUZZ_TARGETS})
