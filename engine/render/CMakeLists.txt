# glad: the GL loader, generated offline at build time by Debian's python3-glad.
set(SGF_GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
add_custom_command(
    OUTPUT ${SGF_GLAD_DIR}/src/gl.c ${SGF_GLAD_DIR}/include/glad/gl.h
    COMMAND ${SGF_GLAD} --api gl:core=3.3 --reproducible --quiet --out-path ${SGF_GLAD_DIR} c --loader
    COMMENT "Generating the glad GL 3.3 core loader"
    VERBATIM)
add_library(sgf_glad STATIC ${SGF_GLAD_DIR}/src/gl.c)
target_include_directories(sgf_glad PUBLIC ${SGF_GLAD_DIR}/include)
target_link_libraries(sgf_glad PRIVATE ${CMAKE_DL_LIBS})

# Shaders: every file in shaders/ is embedded into the binary.
file(GLOB SGF_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*)
set(SGF_SHADERS_CPP ${CMAKE_CURRENT_BINARY_DIR}/shaders_embedded.cpp)
add_custom_command(
    OUTPUT ${SGF_SHADERS_CPP}
    COMMAND ${CMAKE_COMMAND} -DOUT=${SGF_SHADERS_CPP} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders
            -P ${PROJECT_SOURCE_DIR}/scripts/embed_shaders.cmake
    DEPENDS ${SGF_SHADER_FILES} ${PROJECT_SOURCE_DIR}/scripts/embed_shaders.cmake
    COMMENT "Embedding shaders"
    VERBATIM)

sgf_add_module(render
    SOURCES
        gl_loader.cpp
        orbit_camera.cpp
        osmesa_context.cpp
        renderer.cpp
        shader_sources.cpp
        ${SGF_SHADERS_CPP}
    PUBLIC_DEPS sgf_core
    PRIVATE_DEPS sgf_glad PkgConfig::OSMESA)
