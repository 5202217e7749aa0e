#pragma once
// analysis/ may include core/, io/ and its own headers only.
#include <filesystem>
#include <string>
#include <vector>

#include "core/process.hpp"

namespace af::analysis {

using af::find_program;  // core/process.hpp: the one PATH search

// Runs `program` (a path, as find_program gives) with `args` in the folder `dir`, with no shell
// between (core/process.hpp's run_program): every argument reaches gnuplot as it is, whatever
// quotes or spaces a user's folder name holds. Waits for it. Returns its exit status; -1 when
// it could not be started or was killed by a signal.
int run_gnuplot(const std::string& program, const std::filesystem::path& dir,
                const std::vector<std::string>& args);

// The opening of a script that draws a PNG, or a PDF when run as `gnuplot -e "format='pdf'"`:
// sets `format` ("png" unless given), UTF-8 text and the terminal, enhanced text in DejaVu Sans.
// Sizes as gnuplot takes them ("1200,640" pixels, "17cm,9cm"), fonts in points.
std::string format_terminals(const std::string& png_size, int png_font_pt,
                             const std::string& pdf_size, int pdf_font_pt);

}  // namespace af::analysis
