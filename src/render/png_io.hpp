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

// Fast settings: zlib level 2 and one fixed filter, SUB (issue 4 asks for SUB or UP), never
// libpng's adaptive choice, which tries all five per row. Measured on 1024 px frames: level 2
// costs about the same as level 1 and is 3-20 % smaller; levels 3 and up are slower for
// little gain. The unfiltered rows (PNG_FILTER_NONE, 0x08) came out 15-25 % smaller and no
// slower than SUB on both frame kinds, so that is the one-line change if size matters.
struct PngOptions {
  int zlib_level = 2;
  int filter = 0x10;  // a libpng PNG_FILTER_* mask: SUB (0x10)
};

// Encodes img and writes it with af::write_file_atomic (a temporary renamed to path, never
// through a link, never over anything but a regular file), so a killed run never leaves a
// truncated PNG under the real name. Throws std::runtime_error (af::IoError for the file)
// naming the file on failure.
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
