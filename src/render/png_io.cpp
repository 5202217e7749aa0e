#include "render/png_io.hpp"

#include <png.h>

#include "io/atomic_file.hpp"

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace af::render {
namespace {

// libpng reports errors by longjmp; the message is kept here first. Nothing with a destructor
// is created between a setjmp and the calls that may jump back to it.
struct PngErr {
  char message[256] = "";
};

void on_error(png_structp png, png_const_charp msg) {
  auto* e = static_cast<PngErr*>(png_get_error_ptr(png));
  std::snprintf(e->message, sizeof e->message, "%s", msg);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

void append_bytes(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}
void flush_nothing(png_structp) {}

// Encodes into `out`; the file is written by write_file_atomic, the one safe path for outputs.
bool encode(std::string* out, const Image& img, png_text* chunks, int n_chunks,
            const PngOptions& opt, PngErr* err) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, append_bytes, flush_nothing);
  png_set_compression_level(png, opt.zlib_level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, opt.filter);
  png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Text before the image data, so read_png_text finds it without inflating anything.
  if (n_chunks > 0) png_set_text(png, info, chunks, n_chunks);
  png_write_info(png, info);
  for (int y = 0; y < img.height; ++y) png_write_row(png, img.at(0, y));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

void collect_text(png_structp png, png_infop info, PngText* text) {
  if (!text) return;
  png_textp chunks = nullptr;
  int n = 0;
  png_get_text(png, info, &chunks, &n);
  for (int i = 0; i < n; ++i) {
    text->emplace_back(chunks[i].key, chunks[i].text ? chunks[i].text : "");
  }
}

// pixels == nullptr: stop after the header and the text chunks before the image data.
bool read_file(std::FILE* f, Image* pixels, PngText* text, PngErr* err) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, err, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  collect_text(png, info, text);
  if (pixels) {
    // Any PNG to 8-bit RGB: expand palettes and low bit depths, strip 16-bit, grey to RGB,
    // alpha dropped (the frames have none).
    png_set_expand(png);
    png_set_strip_16(png);
    png_set_gray_to_rgb(png);
    png_set_strip_alpha(png);
    png_read_update_info(png, info);
    const int w = static_cast<int>(png_get_image_width(png, info));
    const int h = static_cast<int>(png_get_image_height(png, info));
    if (png_get_rowbytes(png, info) != static_cast<png_size_t>(w) * 3) {
      std::snprintf(err->message, sizeof err->message, "unexpected row layout");
      png_destroy_read_struct(&png, &info, nullptr);
      return false;
    }
    pixels->width = w;
    pixels->height = h;
    pixels->rgb.assign(static_cast<std::size_t>(w) * h * 3, 0);
    const int passes = png_set_interlace_handling(png);
    for (int p = 0; p < passes; ++p)
      for (int y = 0; y < h; ++y) png_read_row(png, pixels->at(0, y), nullptr);
    png_read_end(png, info);
    if (text) {
      text->clear();
      collect_text(png, info, text);
    }
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

bool read_impl(const std::filesystem::path& path, Image* img, PngText* text, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    const int err = errno;
    if (error)
      *error =
          path.string() + ": cannot open" + (err ? std::string(": ") + std::strerror(err) : "");
    return false;
  }
  if (text) text->clear();
  PngErr err;
  const bool ok = read_file(f, img, text, &err);
  std::fclose(f);
  if (!ok && error) *error = path.string() + ": not a readable PNG (" + err.message + ")";
  return ok;
}

}  // namespace

void write_png(const std::filesystem::path& path, const Image& img, const PngText& text,
               const PngOptions& opt) {
  std::vector<png_text> chunks(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    chunks[i].compression = PNG_TEXT_COMPRESSION_NONE;
    chunks[i].key = const_cast<char*>(text[i].first.c_str());
    chunks[i].text = const_cast<char*>(text[i].second.c_str());
    chunks[i].text_length = text[i].second.size();
  }
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(img.width) * img.height);
  PngErr err;
  if (!encode(&bytes, img, chunks.data(), static_cast<int>(chunks.size()), opt, &err))
    throw std::runtime_error(path.string() + ": PNG encoding failed: " + err.message);
  write_file_atomic(path, bytes);
}

bool read_png(const std::filesystem::path& path, Image* img, PngText* text, std::string* error) {
  Image tmp;
  if (!read_impl(path, &tmp, text, error)) return false;
  *img = std::move(tmp);
  return true;
}

bool read_png_text(const std::filesystem::path& path, PngText* text, std::string* error) {
  return read_impl(path, nullptr, text, error);
}

std::string find_text(const PngText& text, const std::string& key) {
  for (const auto& [k, v] : text)
    if (k == key) return v;
  return {};
}

}  // namespace af::render
