# Source lists: scene content (scene.cpp, shapes, room, furniture, layout) and capture
# (trajectory, sensor, dataset writer, coverage, stats).
file(GLOB SGF_SYNTH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
sgf_add_module(synth
    SOURCES ${SGF_SYNTH_SOURCES}
    PUBLIC_DEPS sgf_core sgf_render
    PRIVATE_DEPS sgf_io nlohmann_json::nlohmann_json)
