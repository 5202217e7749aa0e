#include "render/gl_renderer.hpp"

// libOSMesa exports the whole GL API; take the prototypes straight from the headers.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/shaders_embedded.hpp"

namespace af::render {
namespace {

const char* shader_source(std::string_view name) {
  for (const auto& s : embedded::k_shaders)
    if (s.name == name) return s.source;
  throw std::runtime_error("renderer: shader " + std::string(name) + " was not embedded");
}

GLuint compile(GLenum type, std::string_view name) {
  const char* src = shader_source(name);
  GLuint sh = glCreateShader(type);
  glShaderSource(sh, 1, &src, nullptr);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = "";
    glGetShaderInfoLog(sh, sizeof log, nullptr, log);
    glDeleteShader(sh);
    throw std::runtime_error("renderer: shaders/" + std::string(name) + " does not compile:\n" +
                             log);
  }
  return sh;
}

GLuint link(std::string_view vert, std::string_view frag) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vert);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, frag);
  GLuint prog = glCreateProgram();
  glAttachShader(prog, vs);
  glAttachShader(prog, fs);
  glLinkProgram(prog);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = "";
    glGetProgramInfoLog(prog, sizeof log, nullptr, log);
    glDeleteProgram(prog);
    throw std::runtime_error("renderer: " + std::string(vert) + " + " + std::string(frag) +
                             " do not link:\n" + log);
  }
  return prog;
}

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "renderer: OpenGL error 0x%04x in %s", e, where);
    throw std::runtime_error(buf);
  }
}

}  // namespace

struct GlRenderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buffer;  // OSMesa's colour buffer, w x h RGBA
  int w = 0, h = 0;
  GLuint grain_prog = 0, field_prog = 0;
  GLuint grain_vao = 0, grain_vbo = 0, empty_vao = 0;
  GLuint cover_tex = 0, cover_fbo = 0, field_tex = 0;
  GLuint lut_tex[2] = {0, 0};
  std::vector<float> staging;
  std::vector<std::uint8_t> readback;

  // Binds the context to a buffer of the plot's size, and sizes the coverage target with it.
  void target(int width, int height) {
    if (width < 1 || height < 1) throw std::invalid_argument("renderer: empty plot area");
    const bool resize = width != w || height != h;
    if (resize) buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
    if (resize || OSMesaGetCurrentContext() != ctx) {
      if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, width, height))
        throw std::runtime_error("renderer: OSMesaMakeCurrent failed for " + std::to_string(width) +
                                 " x " + std::to_string(height) + " px");
    }
    if (resize && cover_tex) {
      glBindTexture(GL_TEXTURE_2D, cover_tex);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, width, height, 0, GL_RED, GL_FLOAT, nullptr);
      glBindFramebuffer(GL_FRAMEBUFFER, cover_fbo);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("renderer: the R32F coverage framebuffer is incomplete");
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    w = width;
    h = height;
  }

  void make_texture(GLuint* tex, GLint filter) {
    glGenTextures(1, tex);
    glBindTexture(GL_TEXTURE_2D, *tex);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }

  void create_objects() {
    grain_prog = link("grain_splat.vert", "grain_splat.frag");
    field_prog = link("field.vert", "field.frag");

    // Grains: one vec3 per instance, nothing per vertex (corners come from gl_VertexID).
    glGenVertexArrays(1, &grain_vao);
    glGenBuffers(1, &grain_vbo);
    glBindVertexArray(grain_vao);
    glBindBuffer(GL_ARRAY_BUFFER, grain_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glVertexAttribDivisor(0, 1);
    glBindVertexArray(0);
    // A core profile draws nothing, or errors, without a bound VAO, even with no attributes.
    glGenVertexArrays(1, &empty_vao);

    make_texture(&cover_tex, GL_LINEAR);
    glGenFramebuffers(1, &cover_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, cover_fbo);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, w, h, 0, GL_RED, GL_FLOAT, nullptr);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, cover_tex, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("renderer: the R32F coverage framebuffer is incomplete");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    make_texture(&field_tex, GL_LINEAR);

    for (int k = 0; k < 2; ++k) {
      const ColourTable& t = colour_table(k == 0 ? Scale::pressure : Scale::density);
      std::vector<std::uint8_t> rgba(256 * 4);
      for (int i = 0; i < 256; ++i) {
        rgba[4 * i] = t[i].r, rgba[4 * i + 1] = t[i].g, rgba[4 * i + 2] = t[i].b;
        rgba[4 * i + 3] = 255;
      }
      make_texture(&lut_tex[k], GL_LINEAR);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glDisable(GL_DEPTH_TEST);
    check_gl("setup");
  }

  // The display pass: a texture through a colour table into the OSMesa buffer.
  void map_to_screen(GLuint tex, Scale s, double factor, bool inlet_row0) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, w, h);
    glDisable(GL_BLEND);
    glUseProgram(field_prog);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, tex);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, lut_tex[s == Scale::pressure ? 0 : 1]);
    glUniform1i(glGetUniformLocation(field_prog, "field"), 0);
    glUniform1i(glGetUniformLocation(field_prog, "lut"), 1);
    glUniform1f(glGetUniformLocation(field_prog, "scale"), static_cast<float>(factor));
    glUniform1i(glGetUniformLocation(field_prog, "inlet_row0"), inlet_row0 ? 1 : 0);
    glBindVertexArray(empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glActiveTexture(GL_TEXTURE0);
    glFinish();
  }
};

GlRenderer::GlRenderer(int threads) : impl_(std::make_unique<Impl>()) {
  // Step 1: llvmpipe's thread count, before the first context creates its screen.
  if (threads >= 1) setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);

  // Step 2: a 3.3 core profile, 8-bit RGBA, no depth, stencil or accumulation buffer.
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->ctx) {
    std::fprintf(stderr,
                 "aerofrac: OSMesa gave no OpenGL 3.3 core profile; trying its default "
                 "context\n");
    impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  }
  if (!impl_->ctx)
    throw std::runtime_error(
        "renderer: cannot create an OSMesa context (is libosmesa6 installed, and is "
        "libGL kept out of the link?)");

  // Step 3: bind a small buffer and check what we got before building anything.
  impl_->target(16, 16);
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) {
    const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    OSMesaDestroyContext(impl_->ctx);
    throw std::runtime_error(std::string("renderer: OpenGL 3.3 is needed, OSMesa offers ") +
                             (v ? v : "no version string"));
  }
  try {
    impl_->create_objects();
  } catch (...) {
    OSMesaDestroyContext(impl_->ctx);
    throw;
  }
}

GlRenderer::~GlRenderer() {
  if (!impl_->ctx) return;
  Impl& m = *impl_;
  if (OSMesaGetCurrentContext() != m.ctx)
    OSMesaMakeCurrent(m.ctx, m.buffer.data(), GL_UNSIGNED_BYTE, m.w, m.h);
  glDeleteProgram(m.grain_prog);
  glDeleteProgram(m.field_prog);
  glDeleteBuffers(1, &m.grain_vbo);
  glDeleteVertexArrays(1, &m.grain_vao);
  glDeleteVertexArrays(1, &m.empty_vao);
  glDeleteFramebuffers(1, &m.cover_fbo);
  glDeleteTextures(1, &m.cover_tex);
  glDeleteTextures(1, &m.field_tex);
  glDeleteTextures(2, m.lut_tex);
  OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  OSMesaDestroyContext(m.ctx);
}

void GlRenderer::draw_grains(const GrainsView& grains, double width_m, double length_m, int w,
                             int h) {
  Impl& m = *impl_;
  m.target(w, h);
  const std::size_t n = grains.x.size();
  if (grains.y.size() != n || grains.radius.size() != n)
    throw std::invalid_argument("renderer: GrainsView x, y and radius differ in length");

  // Step 1: positions and radii to floats (micrometre precision is ample at any frame size).
  m.staging.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    m.staging[3 * i] = static_cast<float>(grains.x[i]);
    m.staging[3 * i + 1] = static_cast<float>(grains.y[i]);
    m.staging[3 * i + 2] = static_cast<float>(grains.radius[i]);
  }
  glBindBuffer(GL_ARRAY_BUFFER, m.grain_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.staging.size() * sizeof(float)),
               m.staging.data(), GL_STREAM_DRAW);

  // Step 2: coverage, summed by additive blending into the R32F target.
  glBindFramebuffer(GL_FRAMEBUFFER, m.cover_fbo);
  glViewport(0, 0, w, h);
  glClearColor(0.f, 0.f, 0.f, 0.f);
  glClear(GL_COLOR_BUFFER_BIT);
  if (n > 0) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    glUseProgram(m.grain_prog);
    glUniform2f(glGetUniformLocation(m.grain_prog, "cell_m"), static_cast<float>(width_m),
                static_cast<float>(length_m));
    glUniform2f(glGetUniformLocation(m.grain_prog, "viewport_px"), static_cast<float>(w),
                static_cast<float>(h));
    glBindVertexArray(m.grain_vao);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(n));
    glBindVertexArray(0);
  }

  // Step 3: coverage is already the grey scale's coordinate (full cover = black, see
  // density_top); rho_s0 only labels the scale.
  m.map_to_screen(m.cover_tex, Scale::density, 1.0, false);
  check_gl("draw_grains");
}

void GlRenderer::draw_field(const Field2D& field, Scale s, double factor, int w, int h) {
  Impl& m = *impl_;
  m.target(w, h);
  if (field.nx < 1 || field.ny < 1 || field.size() != static_cast<std::size_t>(field.nx) * field.ny)
    throw std::invalid_argument("renderer: the field is empty or its size is not nx x ny");
  // NaN would make the colour undefined; show it as zero rather than garbage.
  m.staging.resize(field.size());
  for (std::size_t i = 0; i < field.size(); ++i)
    m.staging[i] = std::isfinite(field.data[i]) ? static_cast<float>(field.data[i]) : 0.f;
  glBindTexture(GL_TEXTURE_2D, m.field_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, field.nx, field.ny, 0, GL_RED, GL_FLOAT,
               m.staging.data());
  m.map_to_screen(m.field_tex, s, factor, true);
  check_gl("draw_field");
}

void GlRenderer::read_into(Image& dst, int x, int y) {
  Impl& m = *impl_;
  m.readback.resize(static_cast<std::size_t>(m.w) * m.h * 4);
  glReadPixels(0, 0, m.w, m.h, GL_RGBA, GL_UNSIGNED_BYTE, m.readback.data());
  check_gl("read_into");
  // GL's row 0 is the bottom one.
  for (int r = 0; r < m.h; ++r) {
    const int dy = y + (m.h - 1 - r);
    if (dy < 0 || dy >= dst.height) continue;
    const std::uint8_t* src = m.readback.data() + static_cast<std::size_t>(r) * m.w * 4;
    for (int c = 0; c < m.w; ++c) {
      const int dx = x + c;
      if (dx < 0 || dx >= dst.width) continue;
      std::uint8_t* p = dst.at(dx, dy);
      p[0] = src[4 * c], p[1] = src[4 * c + 1], p[2] = src[4 * c + 2];
    }
  }
}

std::string GlRenderer::renderer() const {
  auto str = [](GLenum e) {
    const char* s = reinterpret_cast<const char*>(glGetString(e));
    return std::string(s ? s : "?");
  };
  return str(GL_RENDERER) + ", OpenGL " + str(GL_VERSION);
}

}  // namespace af::render
