#include "render/image.hpp"

#include <algorithm>
#include <cmath>

namespace af::render {

Image::Image(int w, int h, Rgb fill)
    : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3) {
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r, rgb[i + 1] = fill.g, rgb[i + 2] = fill.b;
  }
}

void fill_rect(Image& img, Rect r, Rgb c) {
  const int x0 = std::max(r.x, 0), x1 = std::min(r.right(), img.width);
  const int y0 = std::max(r.y, 0), y1 = std::min(r.bottom(), img.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) img.set(x, y, c);
}

void frame_rect(Image& img, Rect r, int line, Rgb c) {
  fill_rect(img, {r.x - line, r.y - line, r.w + 2 * line, line}, c);
  fill_rect(img, {r.x - line, r.bottom(), r.w + 2 * line, line}, c);
  fill_rect(img, {r.x - line, r.y, line, r.h}, c);
  fill_rect(img, {r.right(), r.y, line, r.h}, c);
}

void blend(Image& img, int x, int y, Rgb c, int alpha) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height || alpha <= 0) return;
  std::uint8_t* p = img.at(x, y);
  const int a = std::min(alpha, 255);
  p[0] = static_cast<std::uint8_t>((p[0] * (255 - a) + c.r * a + 127) / 255);
  p[1] = static_cast<std::uint8_t>((p[1] * (255 - a) + c.g * a + 127) / 255);
  p[2] = static_cast<std::uint8_t>((p[2] * (255 - a) + c.b * a + 127) / 255);
}

void blit(Image& dst, const Image& src, int x, int y) {
  const int x0 = std::max(0, -x), x1 = std::min(src.width, dst.width - x);
  if (x1 <= x0) return;
  for (int sy = std::max(0, -y); sy < src.height && sy + y < dst.height; ++sy) {
    std::copy_n(src.at(x0, sy), (x1 - x0) * 3, dst.at(x + x0, y + sy));
  }
}

Image crop(const Image& src, Rect r) {
  Image out(r.w, r.h);
  blit(out, src, -r.x, -r.y);
  return out;
}

namespace {

// Weights of the source samples that each output sample's footprint covers along one axis.
struct Tap {
  int first = 0;
  std::vector<float> w;
};

std::vector<Tap> area_taps(int n_src, int n_dst) {
  std::vector<Tap> taps(n_dst);
  const double step = static_cast<double>(n_src) / n_dst;
  for (int i = 0; i < n_dst; ++i) {
    double a = i * step, b = (i + 1) * step;
    if (step < 1.0) {  // enlarging: fall back to the nearest source sample
      a = std::floor((i + 0.5) * step);
      b = a + 1.0;
    }
    const int s0 = static_cast<int>(std::floor(a));
    const int s1 = std::min(n_src, static_cast<int>(std::ceil(b)));
    taps[i].first = s0;
    for (int s = s0; s < s1; ++s) {
      const double overlap = std::min(b, s + 1.0) - std::max(a, static_cast<double>(s));
      taps[i].w.push_back(static_cast<float>(overlap / (b - a)));
    }
  }
  return taps;
}

}  // namespace

Image resample_area(const Image& src, int w, int h) {
  const auto tx = area_taps(src.width, w);
  const auto ty = area_taps(src.height, h);
  // Horizontal pass into floats, then vertical, so each pass is a short 1D sum.
  std::vector<float> mid(static_cast<std::size_t>(w) * src.height * 3);
  for (int y = 0; y < src.height; ++y) {
    for (int x = 0; x < w; ++x) {
      float acc[3] = {0, 0, 0};
      for (std::size_t k = 0; k < tx[x].w.size(); ++k) {
        const std::uint8_t* p = src.at(tx[x].first + static_cast<int>(k), y);
        for (int c = 0; c < 3; ++c) acc[c] += tx[x].w[k] * p[c];
      }
      for (int c = 0; c < 3; ++c) mid[(static_cast<std::size_t>(y) * w + x) * 3 + c] = acc[c];
    }
  }
  Image out(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float acc[3] = {0, 0, 0};
      for (std::size_t k = 0; k < ty[y].w.size(); ++k) {
        const float* p = &mid[(static_cast<std::size_t>(ty[y].first + k) * w + x) * 3];
        for (int c = 0; c < 3; ++c) acc[c] += ty[y].w[k] * p[c];
      }
      std::uint8_t* q = out.at(x, y);
      for (int c = 0; c < 3; ++c)
        q[c] = static_cast<std::uint8_t>(std::clamp(std::lround(acc[c]), 0L, 255L));
    }
  }
  return out;
}

}  // namespace af::render
