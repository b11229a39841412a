#pragma once
/// A GL texture holding an RGB image, for showing images in ImGui panels. No GL headers here.

#include <cstdint>

#include "engine/core/image.h"

namespace sgf::ui {

/// An RGB8 texture in the current context; create, upload and destroy on the GL thread.
class GlTexture {
public:
    GlTexture() = default;
    ~GlTexture();
    GlTexture(const GlTexture&) = delete;
    GlTexture& operator=(const GlTexture&) = delete;

    /// Replaces the texture's contents (and size) with `image`.
    void Upload(const ColorImage& image);
    /// The texture as ImGui's ImTextureID (a GL texture name), 0 before the first upload.
    void* ImGuiId() const { return reinterpret_cast<void*>(static_cast<std::uintptr_t>(id_)); }
    int width() const { return width_; }
    int height() const { return height_; }

private:
    unsigned int id_ = 0;
    int width_ = 0, height_ = 0;
};

/// Reads the default framebuffer (a window, or the OSMesa buffer), row 0 at the top.
ColorImage ReadDefaultFramebuffer(int width, int height);

}  // namespace sgf::ui
