#include "analysis/gnuplot.hpp"

namespace af::analysis {

namespace fs = std::filesystem;

int run_gnuplot(const std::string& program, const fs::path& dir,
                const std::vector<std::string>& args) {
  SpawnOptions o;
  o.cwd = dir;
  return run_program(program, args, o);
}

std::string format_terminals(const std::string& png_size, int png_font_pt,
                             const std::string& pdf_size, int pdf_font_pt) {
  return "if (!exists(\"format\")) format = \"png\"\n"
         "set encoding utf8\n"
         "if (format eq \"pdf\") {\n"
         "  set terminal pdfcairo size " +
         pdf_size + " enhanced font \"DejaVu Sans," + std::to_string(pdf_font_pt) +
         "\"\n"
         "} else {\n"
         "  set terminal pngcairo size " +
         png_size + " enhanced font \"DejaVu Sans," + std::to_string(png_font_pt) +
         "\"\n"
         "}\n";
}

}  // namespace af::analysis
