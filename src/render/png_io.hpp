#pragma once
// PNG files through libpng. Frames carry their own layout in tEXt chunks (keys "aerofrac:..."),
// so that a montage can crop the plot area out of a frame without knowing the scene.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "render/image.hpp"

namespace af::render {

using PngText = std::vector<std::pair<std::string, std::string>>;

// Fast settings: zlib level 2 and the SUB filter, which on these frames is within a few percent
// of the best filter's size at a fraction of adaptive filtering's time.
struct PngOptions {
  int zlib_level = 2;
};

// Writes img to `path + ".tmp"` and renames it to path, so a killed run never leaves a
// truncated PNG under the real name. Throws std::runtime_error naming the file on failure.
void write_png(const std::filesystem::path& path, const Image& img, const PngText& text = {},
               const PngOptions& opt = {});

// Reads any PNG as 8-bit RGB (alpha dropped). Returns false with a message in
// *error (if given) on failure. `text` (if given) receives the tEXt/zTXt/iTXt chunks.
bool read_png(const std::filesystem::path& path, Image* img, PngText* text, std::string* error);

// Only the text chunks before the image data (no pixels decoded): cheap enough to scan a
// whole frames/ folder.
bool read_png_text(const std::filesystem::path& path, PngText* text, std::string* error);

// The value of `key` in text, or "" when absent.
std::string find_text(const PngText& text, const std::string& key);

}  // namespace af::render
