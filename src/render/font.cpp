#include "render/font.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace af::render {
namespace {

struct Glyph {
  int w = 0, h = 0;  // bitmap size
  int left = 0;      // bitmap's left edge from the pen
  int top = 0;       // bitmap's top row above the baseline
  int advance = 0;   // pen travel (px)
  std::vector<std::uint8_t> alpha;
};

// One laid-out string: a coverage canvas with the pen's start and the baseline inside it.
struct Canvas {
  int w = 0, h = 0;
  int origin_x = 0;      // canvas column of the pen's start
  int baseline_row = 0;  // canvas row of the baseline
  int advance = 0;
  std::vector<std::uint8_t> alpha;
};

// Subscripts: 70 % of the size, the baseline lowered by 22 % of the size.
constexpr double k_sub_scale = 0.70;
constexpr double k_sub_drop = 0.22;

char32_t next_codepoint(std::string_view s, std::size_t& i) {
  const auto b = static_cast<unsigned char>(s[i++]);
  if (b < 0x80) return b;
  int extra = b >= 0xF0 ? 3 : b >= 0xE0 ? 2 : 1;
  char32_t cp = b & (0x3F >> extra);
  while (extra-- > 0 && i < s.size()) cp = (cp << 6) | (static_cast<unsigned char>(s[i++]) & 0x3F);
  return cp;
}

}  // namespace

std::filesystem::path default_font_path() {
  if (const char* env = std::getenv("AEROFRAC_FONT"); env && *env) return env;
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

struct Font::Impl {
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  int face_px = 0;
  std::map<std::pair<int, char32_t>, Glyph> cache;

  void set_size(int px) {
    if (px == face_px) return;
    FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px));
    face_px = px;
  }

  const Glyph& glyph(int px, char32_t cp) {
    auto key = std::make_pair(px, cp);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
    set_size(px);
    Glyph g;
    // Light hinting: crisp horizontal stems and baselines at small sizes, true advances.
    if (FT_Load_Char(face, cp, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) == 0) {
      const FT_GlyphSlot s = face->glyph;
      g.w = static_cast<int>(s->bitmap.width);
      g.h = static_cast<int>(s->bitmap.rows);
      g.left = s->bitmap_left;
      g.top = s->bitmap_top;
      g.advance = static_cast<int>(std::lround(s->advance.x / 64.0));
      g.alpha.resize(static_cast<std::size_t>(g.w) * g.h);
      for (int y = 0; y < g.h; ++y)
        std::copy_n(s->bitmap.buffer + y * s->bitmap.pitch, g.w, g.alpha.data() + y * g.w);
    }
    return cache.emplace(key, std::move(g)).first->second;
  }

  // Glyphs with their pen positions and baseline offsets, markup resolved.
  struct Placed {
    const Glyph* g;
    int pen_x, drop;
  };
  std::vector<Placed> layout(std::string_view text, int px, int* advance) {
    std::vector<Placed> out;
    const int sub_px = std::max(6, static_cast<int>(std::lround(px * k_sub_scale)));
    const int sub_drop = static_cast<int>(std::lround(px * k_sub_drop));
    bool sub = false;
    int pen = 0;
    for (std::size_t i = 0; i < text.size();) {
      if (!sub && text.compare(i, 2, "_{") == 0) {
        sub = true;
        i += 2;
        continue;
      }
      if (sub && text[i] == '}') {
        sub = false;
        ++i;
        continue;
      }
      const char32_t cp = next_codepoint(text, i);
      const Glyph& g = glyph(sub ? sub_px : px, cp);
      out.push_back({&g, pen, sub ? sub_drop : 0});
      pen += g.advance;
    }
    *advance = pen;
    return out;
  }

  Canvas render(std::string_view text, int px) {
    Canvas c;
    auto placed = layout(text, px, &c.advance);
    int x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // ink box relative to (pen start, baseline), y down
    for (const auto& p : placed) {
      x0 = std::min(x0, p.pen_x + p.g->left);
      x1 = std::max(x1, p.pen_x + p.g->left + p.g->w);
      y0 = std::min(y0, p.drop - p.g->top);
      y1 = std::max(y1, p.drop - p.g->top + p.g->h);
    }
    c.w = x1 - x0;
    c.h = y1 - y0;
    c.origin_x = -x0;
    c.baseline_row = -y0;
    c.alpha.assign(static_cast<std::size_t>(c.w) * c.h, 0);
    for (const auto& p : placed) {
      const int cx = c.origin_x + p.pen_x + p.g->left;
      const int cy = c.baseline_row + p.drop - p.g->top;
      for (int y = 0; y < p.g->h; ++y)
        for (int x = 0; x < p.g->w; ++x) {
          std::uint8_t& a = c.alpha[(cy + y) * c.w + cx + x];
          a = std::max(a, p.g->alpha[y * p.g->w + x]);
        }
    }
    return c;
  }
};

Font::Font(const std::filesystem::path& ttf) : impl_(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&impl_->lib) != 0) throw std::runtime_error("FreeType: cannot initialise");
  if (FT_New_Face(impl_->lib, ttf.c_str(), 0, &impl_->face) != 0) {
    FT_Done_FreeType(impl_->lib);
    throw std::runtime_error("cannot load the font " + ttf.string() +
                             " (Debian: apt-get install fonts-dejavu-core, or set AEROFRAC_FONT "
                             "to a TrueType file)");
  }
}

Font::~Font() {
  FT_Done_Face(impl_->face);
  FT_Done_FreeType(impl_->lib);
}

int Font::advance(std::string_view text, int px) {
  int adv = 0;
  impl_->layout(text, px, &adv);
  return adv;
}

int Font::cap_height(int px) {
  return impl_->glyph(px, U'H').top;
}

int Font::descent(int px) {
  impl_->set_size(px);
  return static_cast<int>(std::lround(-impl_->face->size->metrics.descender / 64.0));
}

void Font::draw(Image& img, std::string_view text, int px, int x, int y, HAlign h, VAlign v,
                Rgb colour) {
  const Canvas c = impl_->render(text, px);
  const int pen_x = h == HAlign::left ? x : h == HAlign::centre ? x - c.advance / 2 : x - c.advance;
  const int cap = cap_height(px);
  const int base = v == VAlign::top      ? y + cap
                   : v == VAlign::centre ? y + (cap + 1) / 2
                   : v == VAlign::bottom ? y - descent(px)
                                         : y;
  for (int j = 0; j < c.h; ++j)
    for (int i = 0; i < c.w; ++i)
      blend(img, pen_x - c.origin_x + i, base - c.baseline_row + j, colour, c.alpha[j * c.w + i]);
}

void Font::draw_vertical(Image& img, std::string_view text, int px, int cx, int cy, Rgb colour) {
  const Canvas c = impl_->render(text, px);
  const int cap = cap_height(px);
  // Rotating anticlockwise on screen sends the pen's direction to -y and "down" to +x.
  const int bx = cx + cap / 2;
  const int by = cy + c.advance / 2;
  for (int j = 0; j < c.h; ++j)
    for (int i = 0; i < c.w; ++i) {
      const int u = i - c.origin_x, v = j - c.baseline_row;
      blend(img, bx + v, by - u, colour, c.alpha[j * c.w + i]);
    }
}

}  // namespace af::render
