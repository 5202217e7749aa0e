#pragma once
// CPU-side 8-bit RGB images: the frames after readback, and the canvas for text, axes and
// montages. Row 0 is the top row.
#include <cstdint>
#include <vector>

namespace af::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

inline constexpr Rgb k_white{255, 255, 255};
inline constexpr Rgb k_black{0, 0, 0};

// Pixel rectangle, y down.
struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
  int right() const { return x + w; }
  int bottom() const { return y + h; }
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row-major, top row first

  Image() = default;
  Image(int w, int h, Rgb fill = k_white);

  std::uint8_t* at(int x, int y) {
    return rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3;
  }
  const std::uint8_t* at(int x, int y) const {
    return rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3;
  }
  Rgb pixel(int x, int y) const {
    const std::uint8_t* p = at(x, y);
    return {p[0], p[1], p[2]};
  }
  void set(int x, int y, Rgb c) {
    std::uint8_t* p = at(x, y);
    p[0] = c.r, p[1] = c.g, p[2] = c.b;
  }
};

// Fills r clipped to the image.
void fill_rect(Image& img, Rect r, Rgb c);
// Draws a rectangle's outline `line` px thick just outside r, leaving r's pixels untouched.
void frame_rect(Image& img, Rect r, int line, Rgb c);
// Mixes c into pixel (x, y) with coverage alpha in [0, 255]; ignores pixels outside.
void blend(Image& img, int x, int y, Rgb c, int alpha);
// Copies src into dst with its top-left corner at (x, y), clipped.
void blit(Image& dst, const Image& src, int x, int y);
Image crop(const Image& src, Rect r);
// Area-weighted resampling (box filter over each output pixel's footprint): the right way to
// shrink a density image, whose mean grey must survive.
Image resample_area(const Image& src, int w, int h);

}  // namespace af::render
