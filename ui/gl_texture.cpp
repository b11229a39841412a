#include "ui/gl_texture.h"

#include <glad/gl.h>

#include <vector>

namespace sgf::ui {

GlTexture::~GlTexture() {
    if (id_ != 0) glDeleteTextures(1, &id_);
}

void GlTexture::Upload(const ColorImage& image) {
    if (id_ == 0) glGenTextures(1, &id_);
    glBindTexture(GL_TEXTURE_2D, id_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    static_assert(sizeof(Rgb8) == 3);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width(), image.height(), 0, GL_RGB,
                 GL_UNSIGNED_BYTE, &image.at(0, 0));
    width_ = image.width();
    height_ = image.height();
}

ColorImage ReadDefaultFramebuffer(int width, int height) {
    std::vector<std::uint8_t> raw(static_cast<std::size_t>(width) * height * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
    ColorImage out(width, height);
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* src = raw.data() + static_cast<std::size_t>(height - 1 - y) * width * 4;
        for (int x = 0; x < width; ++x) out.at(x, y) = {src[4 * x], src[4 * x + 1], src[4 * x + 2]};
    }
    return out;
}

}  // namespace sgf::ui
