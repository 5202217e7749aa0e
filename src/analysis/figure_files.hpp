#pragma once
// analysis/ may include core/, io/ and its own headers only.
//
// The files of one figure, shared by the channel's figures (analysis/figures.cpp) and a radial
// run's (analysis/radial_figures.cpp): its CSV and gnuplot script written to a temporary name
// and renamed, then drawn as a PNG and a PDF; the gnuplot text helpers.
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/figures.hpp"

namespace af::analysis {

// Writes `text` to `path` through a temporary name; false, with a message, on failure.
bool write_atomic(const std::filesystem::path& path, const std::string& text, std::ostream& log);
// A gnuplot string literal ("..." with its escapes).
std::string gnuplot_string(std::string_view s);
// Text for gnuplot's enhanced mode: its markup characters printed as themselves.
std::string enhanced_literal(std::string_view s);
// A curve's label as a paper prints it: P_I with its subscript, the rest literally.
std::string typeset_label(const std::string& label);
// Draws `script` in `dir` into `image` (its format: "png" or "pdf") through a temporary file.
// False, with a message, on failure.
bool draw(const std::string& gnuplot, const std::filesystem::path& dir, const std::string& script,
          const std::string& image, const std::string& format, std::ostream& log);

struct PlotOutcome {
  FigureRecord record;
  bool write_failed = false;
  bool plot_failed = false;
};
// Writes a figure's CSV and script, then draws them (PNG and PDF) when there is data and a
// gnuplot (`gnuplot`: the program found, empty for none; opt.gnuplot what was asked for): the
// common tail of every figure.
PlotOutcome emit_plot(FigureRecord record, const std::string& csv, const std::string& gp,
                      bool has_data, const FiguresOptions& opt, const std::string& gnuplot,
                      std::ostream& log);
// STEM.png, .pdf, .csv and .gp under `id`, with its note.
FigureRecord figure_record(const std::string& id, const std::string& stem, const std::string& note);
// The opening of a figure's gnuplot script: how to redraw it, what its CSV holds, the
// terminals, the output file and the common style.
std::string script_head(const std::string& stem, const std::string& data);
// "array label[N] = [...]\n": the curves' labels, typeset, for `title label[g+1]`.
std::string label_array(const std::vector<std::string>& labels);
// figures.json's "figures" list.
nlohmann::ordered_json figure_list_json(const std::vector<FigureRecord>& all);
// The gnuplot program opt.gnuplot names, found; empty, saying so on `log` (drawing turned off,
// or not found with how to install it), when the figures get their CSVs and scripts only.
std::string find_gnuplot(const FiguresOptions& opt, std::ostream& log);
// Makes opt.out_dir; false, with a message, when it cannot.
bool make_out_dir(const FiguresOptions& opt, std::ostream& log);

}  // namespace af::analysis
