#include "engine/render/shader_sources.h"

#include <stdexcept>

namespace sgf::render {

std::string_view ShaderText(std::string_view name) {
    for (const ShaderSource& s : EmbeddedShaders()) {
        if (name == s.name) return s.text;
    }
    throw std::runtime_error("shader '" + std::string(name) + "' is not embedded");
}

}  // namespace sgf::render
