#include "render/gl_renderer.hpp"

// libOSMesa exports the whole GL API; take the prototypes straight from the headers.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/shaders_embedded.hpp"

namespace af::render {
namespace {

// Width of the 2D textures that hold 1D arrays (grains, bin starts): within every GL's
// minimum texture size, and a shift and a mask to index.
constexpr int k_row = 2048;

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

void make_texture(GLuint* tex, GLint filter) {
  glGenTextures(1, tex);
  glBindTexture(GL_TEXTURE_2D, *tex);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

// Uploads a 1D array of `n` texels as rows of k_row (the last one padded).
template <class T>
void upload_rows(GLuint tex, GLint internal, GLenum format, GLenum type, std::vector<T>& data,
                 std::size_t per_texel) {
  const std::size_t n = std::max<std::size_t>(1, data.size() / per_texel);
  const int rows = static_cast<int>((n + k_row - 1) / k_row);
  data.resize(static_cast<std::size_t>(rows) * k_row * per_texel, T{});
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexImage2D(GL_TEXTURE_2D, 0, internal, k_row, rows, 0, format, type, data.data());
}

}  // namespace

struct GlRenderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buffer;  // OSMesa's colour buffer, w x h RGBA
  int w = 0, h = 0;
  GLuint gather_prog = 0, field_prog = 0;
  GLuint empty_vao = 0;
  GLuint grain_tex = 0, span_tex = 0, field_tex = 0;
  GLuint lut_tex[2] = {0, 0};
  std::vector<float> staging, sorted;
  std::vector<GLint> bin_start, spans;
  std::vector<int> bin_of;
  std::vector<std::uint8_t> readback;

  // Binds the context to a colour buffer of the plot's size.
  void target(int width, int height) {
    if (width < 1 || height < 1) throw std::invalid_argument("renderer: empty plot area");
    const bool resize = width != w || height != h;
    if (resize) buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
    if (resize || OSMesaGetCurrentContext() != ctx) {
      if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, width, height))
        throw std::runtime_error("renderer: OSMesaMakeCurrent failed for " + std::to_string(width) +
                                 " x " + std::to_string(height) + " px");
    }
    w = width;
    h = height;
  }

  void create_objects() {
    gather_prog = link("field.vert", "grain_gather.frag");
    field_prog = link("field.vert", "field.frag");
    // A core profile draws nothing, or errors, without a bound VAO, even with no attributes.
    glGenVertexArrays(1, &empty_vao);
    make_texture(&grain_tex, GL_NEAREST);
    make_texture(&span_tex, GL_NEAREST);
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
    glDisable(GL_BLEND);
    check_gl("setup");
  }

  void bind(int unit, GLuint tex, GLuint prog, const char* name) {
    glActiveTexture(GL_TEXTURE0 + unit);
    glBindTexture(GL_TEXTURE_2D, tex);
    glUniform1i(glGetUniformLocation(prog, name), unit);
  }

  void draw_fullscreen() {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, w, h);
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
  glDeleteProgram(m.gather_prog);
  glDeleteProgram(m.field_prog);
  glDeleteVertexArrays(1, &m.empty_vao);
  glDeleteTextures(1, &m.grain_tex);
  glDeleteTextures(1, &m.span_tex);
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

  // Step 1: each grain in pixels (window coordinates, y up, so the inlet y = 0 is the top
  // row), with its rim radius r_e and gain; the reach r_e + 0.5 sets the bin size. The plot
  // keeps the cell's aspect ratio to within a pixel, so one scale serves for the radius.
  const double sx = w / width_m, sy = h / length_m, sr = 0.5 * (sx + sy);
  m.staging.resize(4 * n);
  double reach = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = grains.radius[i] * sr;
    const bool sub_pixel = r < 0.57735026918962576;  // sqrt(1/3): r_e = 0.5 at the switch
    const double edge = sub_pixel ? 0.5 : std::sqrt(r * r - 1.0 / 12.0);
    m.staging[4 * i] = static_cast<float>(grains.x[i] * sx);
    m.staging[4 * i + 1] = static_cast<float>(h - grains.y[i] * sy);
    m.staging[4 * i + 2] = static_cast<float>(edge);
    m.staging[4 * i + 3] = static_cast<float>(sub_pixel ? 3.0 * r * r : 1.0);
    reach = std::max(reach, edge + 0.5);
  }

  // Step 2: counting sort into bins as wide as the largest reach, row-major (the smallest
  // bins that let a pixel look at its 3 x 3 neighbourhood only).
  const float bin_px = static_cast<float>(reach);
  const int nbx = std::max(1, static_cast<int>(std::ceil(w / bin_px)));
  const int nby = std::max(1, static_cast<int>(std::ceil(h / bin_px)));
  const std::size_t n_bins = static_cast<std::size_t>(nbx) * nby;
  m.bin_start.assign(n_bins + 1, 0);
  m.bin_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Grains just outside the plot still reach in: clamp them to the edge bins.
    const int bx = std::clamp(static_cast<int>(std::floor(m.staging[4 * i] / bin_px)), 0, nbx - 1);
    const int by =
        std::clamp(static_cast<int>(std::floor(m.staging[4 * i + 1] / bin_px)), 0, nby - 1);
    m.bin_of[i] = by * nbx + bx;
    ++m.bin_start[m.bin_of[i] + 1];
  }
  for (std::size_t k = 0; k < n_bins; ++k) m.bin_start[k + 1] += m.bin_start[k];
  m.sorted.resize(4 * n);
  {
    std::vector<GLint>& next = m.bin_start;  // advanced while filling, restored below
    for (std::size_t i = 0; i < n; ++i) {
      const GLint slot = next[m.bin_of[i]]++;
      std::copy_n(&m.staging[4 * i], 4, &m.sorted[4 * static_cast<std::size_t>(slot)]);
    }
    for (std::size_t k = n_bins; k > 0; --k) next[k] = next[k - 1];
    next[0] = 0;
  }
  // Each bin's run of three (fewer at the edges) consecutive bins in its row.
  m.spans.resize(2 * n_bins);
  for (int by = 0; by < nby; ++by)
    for (int bx = 0; bx < nbx; ++bx) {
      const std::size_t k = static_cast<std::size_t>(by) * nbx + bx;
      m.spans[2 * k] = m.bin_start[k - (bx > 0)];
      m.spans[2 * k + 1] = m.bin_start[k + 1 + (bx + 1 < nbx)];
    }
  upload_rows(m.grain_tex, GL_RGBA32F, GL_RGBA, GL_FLOAT, m.sorted, 4);
  glBindTexture(GL_TEXTURE_2D, m.span_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RG32I, nbx, nby, 0, GL_RG_INTEGER, GL_INT, m.spans.data());

  // Step 3: one full-viewport pass, coverage straight into the grey scale.
  glUseProgram(m.gather_prog);
  m.bind(0, m.grain_tex, m.gather_prog, "grains");
  m.bind(1, m.span_tex, m.gather_prog, "spans");
  m.bind(2, m.lut_tex[1], m.gather_prog, "lut");
  glUniform2i(glGetUniformLocation(m.gather_prog, "bins"), nbx, nby);
  glUniform1f(glGetUniformLocation(m.gather_prog, "bin_px"), bin_px);
  m.draw_fullscreen();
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
  glUseProgram(m.field_prog);
  m.bind(0, m.field_tex, m.field_prog, "field");
  m.bind(1, m.lut_tex[s == Scale::pressure ? 0 : 1], m.field_prog, "lut");
  glUniform1f(glGetUniformLocation(m.field_prog, "scale"), static_cast<float>(factor));
  m.draw_fullscreen();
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
