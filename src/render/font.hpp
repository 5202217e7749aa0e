#pragma once
// Text for axes, labels and colour bars: FreeType glyphs blended into an Image on the CPU.
// Strings are UTF-8 with one piece of markup, `_{...}` for a subscript ("P_{I}", "ρ_{s0}").
#include <filesystem>
#include <map>
#include <memory>
#include <string_view>

#include "render/image.hpp"

namespace af::render {

// $AEROFRAC_FONT when set, else Debian's fonts-dejavu-core DejaVuSans.ttf.
std::filesystem::path default_font_path();

enum class HAlign { left, centre, right };
// top/centre/bottom refer to the size's cap height and descender, not to this string's ink, so
// that labels of one size line up whatever letters they hold.
enum class VAlign { top, centre, baseline, bottom };

class Font {
 public:
  // Throws std::runtime_error naming the file (and the Debian package) when it cannot load.
  explicit Font(const std::filesystem::path& ttf = default_font_path());
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  int advance(std::string_view text, int px);  // width of the pen's travel (px)
  int cap_height(int px);                      // height of "H" (px)
  int descent(int px);                         // the face's descender below the baseline (px)

  // Horizontal text anchored at (x, y).
  void draw(Image& img, std::string_view text, int px, int x, int y, HAlign h, VAlign v,
            Rgb colour = k_black);
  // Text turned 90 degrees anticlockwise (read bottom to top, as a y-axis label), its advance
  // and cap height centred on (cx, cy).
  void draw_vertical(Image& img, std::string_view text, int px, int cx, int cy,
                     Rgb colour = k_black);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace af::render
