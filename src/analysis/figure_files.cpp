#include "analysis/figure_files.hpp"

#include <fmt/format.h>

#include <system_error>

#include "analysis/gnuplot.hpp"
#include "io/atomic_file.hpp"

namespace af::analysis {

namespace fs = std::filesystem;

bool write_atomic(const fs::path& path, const std::string& text, std::ostream& log) {
  try {
    write_file_atomic(path, text);
  } catch (const IoError& e) {
    log << "aerofrac figures: cannot write: " << e.what() << "\n";
    return false;
  }
  return true;
}

std::string gnuplot_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string enhanced_literal(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~')
      out += '\\';
    out += c;
  }
  return out;
}

std::string typeset_label(const std::string& label) {
  std::string out = enhanced_literal(label);
  const std::string plain = enhanced_literal("P_I");
  for (std::size_t at = out.find(plain); at != std::string::npos; at = out.find(plain, at))
    out.replace(at, plain.size(), "{/:Italic P}_{I}");
  return out;
}

bool draw(const std::string& gnuplot, const fs::path& dir, const std::string& script,
          const std::string& image, const std::string& format, std::ostream& log) {
  const fs::path final_image = dir / image;
  const std::string tmp = temp_path(final_image).filename().string();
  std::error_code ec;
  const fs::path tmp_path = dir / tmp;
  // gnuplot opens its output following links: only a fresh name, and only over a regular file.
  try {
    check_regular_target(final_image);
    if (fs::is_symlink(tmp_path, ec) || fs::exists(tmp_path, ec)) fs::remove(tmp_path, ec);
  } catch (const IoError& e) {
    log << "aerofrac figures: " << e.what() << "\n";
    return false;
  }
  log.flush();
  const int status =
      run_gnuplot(gnuplot, dir, {"-e", "outfile='" + tmp + "'; format='" + format + "'", script});
  if (status != 0) {
    log << "aerofrac figures: gnuplot failed on " << (dir / script).string() << " (exit " << status
        << ")\n";
    fs::remove(tmp_path, ec);
    return false;
  }
  if (!fs::is_regular_file(tmp_path, ec) || fs::file_size(tmp_path, ec) == 0) {
    log << "aerofrac figures: gnuplot wrote no image for " << (dir / script).string() << "\n";
    fs::remove(tmp_path, ec);
    return false;
  }
  fs::rename(tmp_path, final_image, ec);
  if (ec) {
    log << "aerofrac figures: cannot rename " << tmp_path.string() << ": " << ec.message() << "\n";
    fs::remove(tmp_path, ec);
    return false;
  }
  return true;
}

PlotOutcome emit_plot(FigureRecord record, const std::string& csv, const std::string& gp,
                      bool has_data, const FiguresOptions& opt, const std::string& gnuplot,
                      std::ostream& log) {
  PlotOutcome o;
  o.record = std::move(record);
  const std::string note = o.record.note;
  const std::string stem = o.record.script.substr(0, o.record.script.rfind('.'));
  const fs::path dir = opt.out_dir;
  if (!write_atomic(dir / o.record.csv, csv, log) ||
      !write_atomic(dir / o.record.script, gp, log)) {
    o.write_failed = true;
    o.record.note = "could not write its files";
    return o;
  }
  if (!has_data) {
    o.record.note = "no data to draw: " + note;
    log << "aerofrac figures: " << stem << ": no run has data for it; CSV and script written, "
        << "no image\n";
    return o;
  }
  if (gnuplot.empty()) {
    // --gnuplot "" asks for the data and scripts only: not a failure. A gnuplot that was asked
    // for and not found is.
    o.plot_failed = !opt.gnuplot.empty();
    o.record.note = std::string(opt.gnuplot.empty() ? "drawing turned off" : "gnuplot not found") +
                    ": run `gnuplot " + o.record.script + "` in this folder";
    return o;
  }
  if (!draw(gnuplot, dir, o.record.script, o.record.png, "png", log) ||
      !draw(gnuplot, dir, o.record.script, o.record.pdf, "pdf", log)) {
    o.plot_failed = true;
    o.record.note = "gnuplot failed: " + note;
    return o;
  }
  o.record.drawn = true;
  return o;
}

FigureRecord figure_record(const std::string& id, const std::string& stem,
                           const std::string& note) {
  FigureRecord r;
  r.id = id;
  r.png = stem + ".png";
  r.pdf = stem + ".pdf";
  r.csv = stem + ".csv";
  r.script = stem + ".gp";
  r.note = note;
  return r;
}

std::string script_head(const std::string& stem, const std::string& data) {
  std::string gp = fmt::format(
      "# {0}.gp, written by `aerofrac figures`. Restyle it freely, then redraw in this folder:\n"
      "#   gnuplot {0}.gp                       (the PNG)\n"
      "#   gnuplot -e \"format='pdf'\" {0}.gp    (the PDF)\n"
      "# Data: {0}.csv: {1}\n",
      stem, data);
  gp += format_terminals("1200,640", 12, "17cm,9cm", 9);
  gp += fmt::format("if (!exists(\"outfile\")) outfile = \"{}.\" . format\n", stem);
  gp += "set output outfile\nset datafile separator comma\nset grid\n";
  gp += "set key outside right top Left reverse samplen 2\n";
  return gp;
}

std::string label_array(const std::vector<std::string>& labels) {
  std::string a = fmt::format("array label[{}] = [", labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    a += (i ? ", " : "") + gnuplot_string(typeset_label(labels[i]));
  return a + "]\n";
}

nlohmann::ordered_json figure_list_json(const std::vector<FigureRecord>& all) {
  auto file_or_null = [](const std::string& name) {
    return name.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(name);
  };
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const FigureRecord& f : all)
    list.push_back({{"id", f.id},
                    {"png", file_or_null(f.png)},
                    {"pdf", file_or_null(f.pdf)},
                    {"csv", file_or_null(f.csv)},
                    {"script", file_or_null(f.script)},
                    {"drawn", f.drawn},
                    {"note", f.note}});
  return list;
}

std::string find_gnuplot(const FiguresOptions& opt, std::ostream& log) {
  std::string gnuplot = find_program(opt.gnuplot);
  if (gnuplot.empty()) {
    log << "aerofrac figures: "
        << (opt.gnuplot.empty() ? std::string("drawing turned off")
                                : "gnuplot not found (looked for '" + opt.gnuplot +
                                      "'; on Debian: sudo apt-get install gnuplot-nox)")
        << ": writing the CSVs and gnuplot scripts only; draw later with `gnuplot FILE.gp` in "
        << opt.out_dir.string() << "\n";
  }
  return gnuplot;
}

bool make_out_dir(const FiguresOptions& opt, std::ostream& log) {
  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (ec || !fs::is_directory(opt.out_dir)) {
    log << "aerofrac figures: cannot make the output folder " << opt.out_dir.string() << "\n";
    return false;
  }
  return true;
}

}  // namespace af::analysis
