#include "engine/render/renderer.h"

#include <glad/gl.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/error.h"
#include "engine/render/shader_sources.h"

namespace sgf::render {
namespace {

// =============================================================================================
// Shaders
// =============================================================================================

GLuint CompileStage(GLenum stage, std::string_view file) {
    const std::string source = std::string("#version 330 core\n") +
                               std::string(ShaderText("common.glsl")) + "\n#line 1\n" +
                               std::string(ShaderText(file));
    const GLuint shader = glCreateShader(stage);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
        glDeleteShader(shader);
        throw std::runtime_error("shader " + std::string(file) + " failed to compile: " + log);
    }
    return shader;
}

struct Program {
    GLuint id = 0;
    GLint camera_from_world = -1, clip_from_camera = -1, ambient = -1, shaded = -1, cull_back = -1;
    GLint viewport_px = -1, line_width_px = -1, point_size_px = -1;
};

Program LinkProgram(std::string_view vert, std::string_view geom, std::string_view frag) {
    std::vector<GLuint> stages = {CompileStage(GL_VERTEX_SHADER, vert),
                                  CompileStage(GL_FRAGMENT_SHADER, frag)};
    if (!geom.empty()) stages.push_back(CompileStage(GL_GEOMETRY_SHADER, geom));
    Program p;
    p.id = glCreateProgram();
    for (GLuint s : stages) glAttachShader(p.id, s);
    glBindFragDataLocation(p.id, 0, "o_color");
    glBindFragDataLocation(p.id, 1, "o_id");
    glBindFragDataLocation(p.id, 2, "o_depth_m");
    glLinkProgram(p.id);
    for (GLuint s : stages) glDeleteShader(s);
    GLint ok = GL_FALSE;
    glGetProgramiv(p.id, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetProgramInfoLog(p.id, sizeof(log), nullptr, log);
        throw std::runtime_error("program " + std::string(vert) + " failed to link: " + log);
    }
    p.camera_from_world = glGetUniformLocation(p.id, "u_camera_from_world");
    p.clip_from_camera = glGetUniformLocation(p.id, "u_clip_from_camera");
    p.ambient = glGetUniformLocation(p.id, "u_ambient");
    p.shaded = glGetUniformLocation(p.id, "u_shaded");
    p.cull_back = glGetUniformLocation(p.id, "u_cull_back");
    p.viewport_px = glGetUniformLocation(p.id, "u_viewport_px");
    p.line_width_px = glGetUniformLocation(p.id, "u_line_width_px");
    p.point_size_px = glGetUniformLocation(p.id, "u_point_size_px");
    return p;
}

// =============================================================================================
// Vertex streams: every draw uploads into reused buffers (geometry changes every frame).
// =============================================================================================

enum Attribute : GLuint { kPosition = 0, kNormal = 1, kColor = 2, kId = 3, kRadius = 4 };

std::vector<float> ColorsAsFloat(const std::vector<Rgb8>& colors, std::size_t n, Rgb8 fallback) {
    std::vector<float> out(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
        const Rgb8 c = colors.empty() ? fallback : colors[i];
        out[3 * i + 0] = c.r / 255.0f;
        out[3 * i + 1] = c.g / 255.0f;
        out[3 * i + 2] = c.b / 255.0f;
    }
    return out;
}

}  // namespace

// =============================================================================================
// Renderer
// =============================================================================================

struct Renderer::Impl {
    GlContext* context = nullptr;
    Program mesh, surfel, line, point;
    GLuint vao = 0;
    GLuint buffers[5] = {};
    GLuint index_buffer = 0;
    GLuint fbo = 0, color_tex = 0, id_tex = 0, depth_m_tex = 0, depth_rb = 0;
    int width = 0, height = 0;
    RenderView view;

    void Resize(int w, int h) {
        if (w == width && h == height && fbo != 0) return;
        DestroyTarget();
        width = w;
        height = h;
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        auto make_tex = [&](GLuint& tex, GLint internal, GLenum format, GLenum type,
                            GLenum attachment) {
            glGenTextures(1, &tex);
            glBindTexture(GL_TEXTURE_2D, tex);
            glTexImage2D(GL_TEXTURE_2D, 0, internal, w, h, 0, format, type, nullptr);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
            glFramebufferTexture2D(GL_FRAMEBUFFER, attachment, GL_TEXTURE_2D, tex, 0);
        };
        make_tex(color_tex, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, GL_COLOR_ATTACHMENT0);
        make_tex(id_tex, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, GL_COLOR_ATTACHMENT1);
        make_tex(depth_m_tex, GL_R32F, GL_RED, GL_FLOAT, GL_COLOR_ATTACHMENT2);
        glGenRenderbuffers(1, &depth_rb);
        glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
        const GLenum draw_buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                       GL_COLOR_ATTACHMENT2};
        glDrawBuffers(3, draw_buffers);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            throw std::runtime_error("render target " + std::to_string(w) + "x" +
                                     std::to_string(h) + " is incomplete");
        }
    }

    void DestroyTarget() {
        if (fbo == 0) return;
        glDeleteFramebuffers(1, &fbo);
        const GLuint textures[] = {color_tex, id_tex, depth_m_tex};
        glDeleteTextures(3, textures);
        glDeleteRenderbuffers(1, &depth_rb);
        fbo = 0;
    }

    void Upload(Attribute attribute, const void* data, std::size_t bytes, GLint components,
                GLenum type) {
        glBindBuffer(GL_ARRAY_BUFFER, buffers[attribute]);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), data, GL_STREAM_DRAW);
        glEnableVertexAttribArray(attribute);
        if (type == GL_UNSIGNED_INT) {
            glVertexAttribIPointer(attribute, components, type, 0, nullptr);
        } else {
            glVertexAttribPointer(attribute, components, type, GL_FALSE, 0, nullptr);
        }
    }

    // Unused attributes take a constant value instead of an array.
    void Constant(Attribute attribute, float x, float y, float z) {
        glDisableVertexAttribArray(attribute);
        glVertexAttrib3f(attribute, x, y, z);
    }

    void UploadCommon(const std::vector<Eigen::Vector3f>& positions,
                      const std::vector<Rgb8>& colors, const std::vector<std::uint32_t>& ids,
                      Rgb8 fallback_color) {
        const std::size_t n = positions.size();
        SGF_ASSERT(colors.empty() || colors.size() == n);
        SGF_ASSERT(ids.empty() || ids.size() == n);
        glBindVertexArray(vao);
        Upload(kPosition, positions.data(), n * sizeof(Eigen::Vector3f), 3, GL_FLOAT);
        const std::vector<float> rgb = ColorsAsFloat(colors, n, fallback_color);
        Upload(kColor, rgb.data(), rgb.size() * sizeof(float), 3, GL_FLOAT);
        if (ids.empty()) {
            glDisableVertexAttribArray(kId);
            glVertexAttribI4ui(kId, 0, 0, 0, 0);
        } else {
            Upload(kId, ids.data(), n * sizeof(std::uint32_t), 1, GL_UNSIGNED_INT);
        }
    }

    void Use(const Program& p, const DrawStyle& style) {
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glViewport(0, 0, width, height);
        glUseProgram(p.id);
        const Eigen::Matrix4f camera_from_world =
            view.T_camera_to_world.inverse().matrix().cast<float>();
        const Eigen::Matrix4f clip = ClipFromCamera(view.intrinsics, view.near_m, view.far_m);
        glUniformMatrix4fv(p.camera_from_world, 1, GL_FALSE, camera_from_world.data());
        glUniformMatrix4fv(p.clip_from_camera, 1, GL_FALSE, clip.data());
        glUniform1f(p.ambient, style.ambient);
        glUniform1i(p.shaded, style.shaded ? 1 : 0);
        if (p.cull_back >= 0) glUniform1i(p.cull_back, style.cull_back_faces ? 1 : 0);
        if (p.viewport_px >= 0) {
            glUniform2f(p.viewport_px, static_cast<float>(width), static_cast<float>(height));
        }
        if (p.line_width_px >= 0) glUniform1f(p.line_width_px, style.line_width_px);
        if (p.point_size_px >= 0) glUniform1f(p.point_size_px, style.point_size_px);
        if (style.depth_test) {
            glEnable(GL_DEPTH_TEST);
        } else {
            glDisable(GL_DEPTH_TEST);
        }
    }
};

Renderer::Renderer(GlContext& context) : impl_(std::make_unique<Impl>()) {
    impl_->context = &context;
    LoadGlFunctions(context);
    impl_->mesh = LinkProgram("mesh.vert", "", "mesh.frag");
    impl_->surfel = LinkProgram("surfel.vert", "surfel.geom", "surfel.frag");
    impl_->line = LinkProgram("line.vert", "line.geom", "line.frag");
    impl_->point = LinkProgram("line.vert", "", "point.frag");
    glGenVertexArrays(1, &impl_->vao);
    glGenBuffers(5, impl_->buffers);
    glGenBuffers(1, &impl_->index_buffer);
    glEnable(GL_PROGRAM_POINT_SIZE);
    glDepthFunc(GL_LESS);
}

Renderer::~Renderer() {
    impl_->DestroyTarget();
    glDeleteBuffers(5, impl_->buffers);
    glDeleteBuffers(1, &impl_->index_buffer);
    glDeleteVertexArrays(1, &impl_->vao);
    for (const Program* p : {&impl_->mesh, &impl_->surfel, &impl_->line, &impl_->point}) {
        glDeleteProgram(p->id);
    }
}

void Renderer::BeginFrame(const RenderView& view, Rgb8 background) {
    SGF_ASSERT(view.intrinsics.IsValid());
    impl_->view = view;
    impl_->Resize(view.intrinsics.width, view.intrinsics.height);
    glBindFramebuffer(GL_FRAMEBUFFER, impl_->fbo);
    glViewport(0, 0, impl_->width, impl_->height);
    const float bg[4] = {background.r / 255.0f, background.g / 255.0f, background.b / 255.0f, 1};
    const GLuint zero_id[4] = {0, 0, 0, 0};
    const float zero_depth[4] = {0, 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, bg);
    glClearBufferuiv(GL_COLOR, 1, zero_id);
    glClearBufferfv(GL_COLOR, 2, zero_depth);
    glClearDepth(1.0);
    glClear(GL_DEPTH_BUFFER_BIT);
}

void Renderer::Draw(const Mesh& mesh, const DrawStyle& style) {
    if (mesh.indices.empty()) return;
    SGF_ASSERT(mesh.indices.size() % 3 == 0);
    SGF_ASSERT(mesh.normals.empty() || mesh.normals.size() == mesh.positions.size());
    Impl& r = *impl_;
    DrawStyle s = style;
    if (mesh.normals.empty()) s.shaded = false;
    r.Use(r.mesh, s);
    r.UploadCommon(mesh.positions, mesh.colors, mesh.ids, {180, 180, 180});
    if (mesh.normals.empty()) {
        r.Constant(kNormal, 0, 0, 1);
    } else {
        r.Upload(kNormal, mesh.normals.data(), mesh.normals.size() * sizeof(Eigen::Vector3f), 3,
                 GL_FLOAT);
    }
    glDisableVertexAttribArray(kRadius);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, r.index_buffer);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                 mesh.indices.data(), GL_STREAM_DRAW);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.indices.size()), GL_UNSIGNED_INT,
                   nullptr);
}

void Renderer::Draw(const SurfelCloud& surfels, const DrawStyle& style) {
    if (surfels.positions.empty()) return;
    SGF_ASSERT(surfels.normals.size() == surfels.size());
    SGF_ASSERT(surfels.radii_m.size() == surfels.size());
    Impl& r = *impl_;
    r.Use(r.surfel, style);
    r.UploadCommon(surfels.positions, surfels.colors, surfels.ids, {180, 180, 180});
    r.Upload(kNormal, surfels.normals.data(), surfels.size() * sizeof(Eigen::Vector3f), 3,
             GL_FLOAT);
    r.Upload(kRadius, surfels.radii_m.data(), surfels.size() * sizeof(float), 1, GL_FLOAT);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(surfels.size()));
}

void Renderer::Draw(const LineSet& lines, const DrawStyle& style) {
    if (lines.positions.size() < 2) return;
    SGF_ASSERT(lines.positions.size() % 2 == 0);
    Impl& r = *impl_;
    r.Use(r.line, style);
    r.UploadCommon(lines.positions, lines.colors, lines.ids, {255, 255, 255});
    r.Constant(kNormal, 0, 0, 1);
    glDisableVertexAttribArray(kRadius);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(lines.positions.size()));
}

void Renderer::Draw(const PointSet& points, const DrawStyle& style) {
    if (points.positions.empty()) return;
    Impl& r = *impl_;
    r.Use(r.point, style);
    r.UploadCommon(points.positions, points.colors, points.ids, {255, 255, 255});
    r.Constant(kNormal, 0, 0, 1);
    glDisableVertexAttribArray(kRadius);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(points.positions.size()));
}

namespace {

// GL reads rows bottom-up; images here are top-down.
template <typename T>
Image<T> ReadAttachment(GLuint fbo, int w, int h, GLenum attachment, GLenum format, GLenum type,
                        int components) {
    std::vector<T> raw(static_cast<std::size_t>(w) * h * components);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    glReadBuffer(attachment);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, format, type, raw.data());
    Image<T> out(w, h);
    for (int y = 0; y < h; ++y) {
        const T* src = raw.data() + static_cast<std::size_t>(h - 1 - y) * w * components;
        for (int x = 0; x < w; ++x) out.at(x, y) = src[x * components];
    }
    return out;
}

}  // namespace

ColorImage Renderer::ReadColor() const {
    const Impl& r = *impl_;
    std::vector<std::uint8_t> raw(static_cast<std::size_t>(r.width) * r.height * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r.fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, r.width, r.height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
    ColorImage out(r.width, r.height);
    for (int y = 0; y < r.height; ++y) {
        const std::uint8_t* src =
            raw.data() + static_cast<std::size_t>(r.height - 1 - y) * r.width * 4;
        for (int x = 0; x < r.width; ++x)
            out.at(x, y) = {src[4 * x], src[4 * x + 1], src[4 * x + 2]};
    }
    return out;
}

DepthImage Renderer::ReadDepth() const {
    return ReadAttachment<float>(impl_->fbo, impl_->width, impl_->height, GL_COLOR_ATTACHMENT2,
                                 GL_RED, GL_FLOAT, 1);
}

IdImage Renderer::ReadIds() const {
    return ReadAttachment<std::uint32_t>(impl_->fbo, impl_->width, impl_->height,
                                         GL_COLOR_ATTACHMENT1, GL_RED_INTEGER, GL_UNSIGNED_INT, 1);
}

void Renderer::Present(int framebuffer_width, int framebuffer_height) const {
    const Impl& r = *impl_;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r.fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, r.width, r.height, 0, 0, framebuffer_width, framebuffer_height,
                      GL_COLOR_BUFFER_BIT, GL_LINEAR);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Renderer::PresentAt(int x, int y_top, int width, int height, int framebuffer_height) const {
    const Impl& r = *impl_;
    const int y0 = framebuffer_height - y_top - height;  // GL rows go up
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r.fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, r.width, r.height, x, y0, x + width, y0 + height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

std::string Renderer::GlInfo() const {
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return std::string(renderer ? renderer : "?") + ", " + (version ? version : "?");
}

Eigen::Matrix4f ClipFromCamera(const CameraIntrinsics& k, float near_m, float far_m) {
    // Pixel u covers [u-0.5, u+0.5]: x_ndc = 2 (u + 0.5) / W - 1, and row 0 is the top.
    const float w = static_cast<float>(k.width), h = static_cast<float>(k.height);
    Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
    m(0, 0) = static_cast<float>(2.0 * k.fx / w);
    m(0, 2) = static_cast<float>(2.0 * (k.cx + 0.5) / w - 1.0);
    m(1, 1) = static_cast<float>(-2.0 * k.fy / h);
    m(1, 2) = static_cast<float>(1.0 - 2.0 * (k.cy + 0.5) / h);
    m(2, 2) = (far_m + near_m) / (far_m - near_m);
    m(2, 3) = -2.0f * far_m * near_m / (far_m - near_m);
    m(3, 2) = 1.0f;
    return m;
}

}  // namespace sgf::render
