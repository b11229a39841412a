#pragma once
/// GLSL sources from shaders/, embedded into the binary at build time.

#include <span>
#include <string>
#include <string_view>

namespace sgf::render {

/// One embedded shader file.
struct ShaderSource {
    const char* name;  ///< file name in shaders/, e.g. "mesh.vert"
    const char* text;  ///< GLSL without the #version line
};

/// All embedded shader files, sorted by name.
std::span<const ShaderSource> EmbeddedShaders();

/// The text of shader file `name`; throws std::runtime_error if it is not embedded.
std::string_view ShaderText(std::string_view name);

}  // namespace sgf::render
