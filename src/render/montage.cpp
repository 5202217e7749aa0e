#include "render/montage.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "io/csv.hpp"
#include "render/colormap.hpp"
#include "render/font.hpp"
#include "render/frame_decor.hpp"
#include "render/frame_series.hpp"
#include "render/image.hpp"
#include "render/layout.hpp"
#include "render/png_io.hpp"

namespace af::render {
namespace {

namespace fs = std::filesystem;

int px(double v) {
  return static_cast<int>(std::lround(v));
}

struct Failure {
  std::string message;
};

// Output index -> time (s) from RUN/metrics.csv; empty when the file or its column t is absent.
std::map<int, double> metrics_times(const fs::path& run) {
  std::map<int, double> times;
  std::ifstream in(run / "metrics.csv");
  std::string line;
  if (!in || !std::getline(in, line)) return times;
  const int col = csv_column(split_csv_line(line), "t");
  if (col < 0) return times;
  for (int row = 0; std::getline(in, line);) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = split_csv_line(line);
    if (static_cast<std::size_t>(col) < cells.size() &&
        !parse_csv_number(cells[static_cast<std::size_t>(col)], &times[row]))
      throw Failure{(run / "metrics.csv").string() + ": row " + std::to_string(row + 1) +
                    " has no number in column t"};
    ++row;
  }
  return times;
}

// Output indices that have a KIND frame.
std::vector<int> frame_indices(const fs::path& run, const std::string& kind) {
  std::vector<int> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(run / "frames", ec)) {
    const std::string name = e.path().filename().string();
    const std::string pre = kind + "_";
    if (!name.starts_with(pre) || !name.ends_with(".png")) continue;
    const std::string digits = name.substr(pre.size(), name.size() - pre.size() - 4);
    const bool numeric = std::all_of(digits.begin(), digits.end(),
                                     [](unsigned char c) { return std::isdigit(c) != 0; });
    if (digits.empty() || !numeric) continue;
    out.push_back(std::stoi(digits));
  }
  std::sort(out.begin(), out.end());
  return out;
}

double number(const PngText& text, const std::string& key, const fs::path& file) {
  double v = 0.0;
  if (!parse_csv_number(find_text(text, key), &v))
    throw Failure{file.string() + ": no " + key + " record; was it written by aerofrac?"};
  return v;
}

struct Panel {
  Image plot;            // the cropped plot area at the frame's resolution
  double time_s;         // the frame's time
  bool stopped = false;  // the run had stopped (its fingers had) before the column's time
};

struct Row {
  fs::path run;
  double injection_pressure = 0.0;
  double width_m = 0.0, length_m = 0.0;
  double rho_s0 = 0.0;         // from the frames; sets the density scale's top
  std::string density_source;  // "grains" or "grid", from the frames (what the grey means)
  bool centred = false;        // a radial cell's frames: axes centred on the hole
  std::vector<Panel> panels;
};

// A run's frames: output index and time, in index order, and its output interval.
struct FrameTimes {
  std::vector<std::pair<int, double>> frames;
  double interval = 0.0;  // s; run.output_interval of the scene, else the frames' median spacing
  bool stalled = false;   // the run ended on a tip stop rule: its last frame is its end
};

// Whether the run ended because its fingers had stopped or only crept (summary.json: stop.reason
// tip_stall or tip_slowed). Its last frame is then the state it ends in, and stands for any
// later time.
bool ended_on_stall(const fs::path& run) {
  std::ifstream in(run / "summary.json");
  if (!in) return false;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("stop") || !j["stop"].is_object()) return false;
  const std::string why = j["stop"].value("reason", std::string());
  return why == "tip_stall" || why == "tip_slowed";
}

// The frame shown for time t: the nearest, if it lies within half an output interval (the
// frames are the output grid: anything farther is a time the run has no picture of). Past the
// last frame, and before the first, is refused with what the run does have, except past the end
// of a run that stopped because its fingers had (the last frame, labelled so).
struct FrameChoice {
  int index;
  double time_s;
  bool stopped;  // the run had ended on its tip stall before t: its last frame stands for t
};

FrameChoice frame_for(const FrameTimes& ft, double t, const fs::path& run) {
  const auto& c = ft.frames;
  const auto best = std::min_element(c.begin(), c.end(), [t](const auto& a, const auto& b) {
    return std::abs(a.second - t) < std::abs(b.second - t);
  });
  // A single frame has no spacing: it must be the time asked for (to rounding).
  const double tol = ft.interval > 0.0 ? 0.5 * ft.interval * (1.0 + 1e-9) : 1e-9 * std::abs(t);
  if (std::abs(best->second - t) <= tol) return {best->first, best->second, false};
  if (ft.stalled && t > c.back().second) return {c.back().first, c.back().second, true};
  const std::string have = "its frames run from " + time_text(c.front().second) + " to " +
                           time_text(c.back().second) + " every " +
                           time_text(ft.interval).substr(4);
  if (t > c.back().second)
    throw Failure{run.string() + ": " + time_text(t) + " is past the end of the run (" + have +
                  "; times are in seconds: 5 ms is 0.005)"};
  if (t < c.front().second)
    throw Failure{run.string() + ": " + time_text(t) + " is before the run's first frame (" + have +
                  ")"};
  throw Failure{run.string() + ": no frame within half an output interval of " + time_text(t) +
                " (the nearest is at " + time_text(best->second) + "; " + have + ")"};
}

// What the run's scene.toml says of its frames, when it has one.
struct RunFacts {
  std::optional<double> injection_pressure;  // Pa
  double interval = 0.0;                     // s; run.output_interval, 0 when unknown
  // The metrics table has one row per output (run.metrics_interval = 0), so its row k is frame
  // k's time; with denser rows only the frames' own records say when they are.
  bool rows_are_outputs = true;
};

RunFacts run_facts(const fs::path& run) {
  RunFacts f;
  const fs::path scene = run / "scene.toml";
  if (!fs::exists(scene)) return f;
  try {
    const toml::table tbl = toml::parse_file(scene.string());
    f.injection_pressure = tbl.at_path("gas.injection_pressure").value<double>();
    f.interval = tbl.at_path("run.output_interval").value_or(0.0);
    f.rows_are_outputs = !(tbl.at_path("run.metrics_interval").value_or(0.0) > 0.0);
  } catch (const toml::parse_error& e) {
    throw Failure{scene.string() + ": " + std::string(e.description())};
  }
  return f;
}

FrameTimes frame_times(const fs::path& run, const std::string& kind, const RunFacts& facts) {
  FrameTimes ft;
  const auto indices = frame_indices(run, kind);
  if (indices.empty())
    throw Failure{(run / "frames").string() + ": no " + kind + "_NNNNN.png frames"};
  // Times of the frames: the run's metrics table, else what each frame records.
  std::map<int, double> t_of =
      facts.rows_are_outputs ? metrics_times(run) : std::map<int, double>{};
  for (int k : indices) {
    if (auto it = t_of.find(k); it != t_of.end()) {
      ft.frames.emplace_back(k, it->second);
    } else {
      PngText text;
      std::string err;
      const fs::path f = frame_path(run / "frames", kind, k);
      if (!read_png_text(f, &text, &err)) throw Failure{err};
      ft.frames.emplace_back(k, number(text, "aerofrac:time_s", f));
    }
  }
  ft.interval = facts.interval;
  ft.stalled = ended_on_stall(run);
  if (!(ft.interval > 0.0) && ft.frames.size() > 1) {
    std::vector<double> gaps;
    for (std::size_t i = 1; i < ft.frames.size(); ++i)
      gaps.push_back(ft.frames[i].second - ft.frames[i - 1].second);
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
    ft.interval = gaps[gaps.size() / 2];
  }
  return ft;
}

Row load_row(const fs::path& run, const std::vector<double>& times, const std::string& kind) {
  Row row;
  row.run = run;

  // P_I and the output interval: the scene first (the authority), else the frames' own record.
  const RunFacts facts = run_facts(run);
  bool have_pi = facts.injection_pressure.has_value();
  if (have_pi) row.injection_pressure = *facts.injection_pressure;
  const FrameTimes ft = frame_times(run, kind, facts);

  std::map<int, double> shown;  // frame index -> the first time that chose it
  std::map<int, Image> loaded;  // frame index -> its plot (a stopped run's last frame, again)
  for (double t : times) {
    const auto [index, t_frame, stopped] = frame_for(ft, t, run);
    if (stopped) {
      std::cerr << "montage: " << run.string() << ": its fingers had stopped by "
                << time_text(t_frame) << ", its end; showing that frame for " << time_text(t)
                << ", labelled so\n";
    } else if (auto [it, fresh] = shown.emplace(index, t); !fresh) {
      throw Failure{run.string() + ": " + time_text(it->second) + " and " + time_text(t) +
                    " would both show the frame at " + time_text(t_frame) +
                    "; give times one output interval apart or more"};
    } else if (std::abs(t_frame - t) > 1e-3 * ft.interval) {
      // Six digits: the label's two decimals can print the two times alike (a frame 0.3% of an
      // interval off the grid, where dt is a sizeable part of the interval).
      char msg[160];
      std::snprintf(msg, sizeof msg,
                    ": no frame at t = %.6g ms; showing the nearest, t = %.6g ms, labelled so\n",
                    t * 1e3, t_frame * 1e3);
      std::cerr << "montage: " << run.string() << msg;
    }
    if (auto it = loaded.find(index); it != loaded.end()) {
      row.panels.push_back({it->second, t_frame, stopped});
      continue;
    }
    const fs::path f = frame_path(run / "frames", kind, index);
    Image frame;
    PngText text;
    std::string err;
    if (!read_png(f, &frame, &text, &err)) throw Failure{err};
    Rect r;
    std::istringstream(find_text(text, "aerofrac:plot")) >> r.x >> r.y >> r.w >> r.h;
    if (r.w <= 0 || r.h <= 0 || r.right() > frame.width || r.bottom() > frame.height)
      throw Failure{f.string() + ": no valid aerofrac:plot record; was it written by aerofrac?"};
    double w = 0, l = 0;
    std::istringstream(find_text(text, "aerofrac:cell_m")) >> w >> l;
    if (!(w > 0) || !(l > 0)) throw Failure{f.string() + ": no aerofrac:cell_m record"};
    if (row.width_m == 0.0) row.width_m = w, row.length_m = l;
    if (row.rho_s0 == 0.0) row.rho_s0 = number(text, "aerofrac:rho_s0", f);
    if (row.density_source.empty()) row.density_source = find_text(text, "aerofrac:density_source");
    if (row.panels.empty()) row.centred = find_text(text, "aerofrac:inlet") == "centre";
    if (!have_pi) {
      row.injection_pressure = number(text, "aerofrac:injection_pressure_pa", f);
      have_pi = true;
    }
    row.panels.push_back({crop(frame, r), t_frame, stopped});
    loaded.emplace(index, row.panels.back().plot);
  }
  return row;
}

// Five columns on the output grid: frames of the longest run evenly spread by index, up to the
// last frame every run has, where a run that stopped on its fingers' stall has them all (its
// last frame stands for later times).
std::vector<double> default_times(const std::vector<fs::path>& runs, const std::string& kind) {
  double t_end = std::numeric_limits<double>::infinity(), t_longest = 0.0;
  std::vector<std::pair<int, double>> first;
  for (const auto& run : runs) {
    FrameTimes ft = frame_times(run, kind, run_facts(run));
    if (!ft.stalled) t_end = std::min(t_end, ft.frames.back().second);
    if (first.empty() || ft.frames.back().second > t_longest) {
      t_longest = ft.frames.back().second;
      first = std::move(ft.frames);
    }
  }
  while (first.size() > 1 && first.back().second > t_end) first.pop_back();
  std::vector<double> out;
  const std::size_t n = first.size() - 1,
                    cols = std::min<std::size_t>(5, std::max<std::size_t>(n, 1));
  for (std::size_t c = 1; c <= cols; ++c) out.push_back(first[n * c / cols].second);
  return out;
}

bool same(double a, double b) {
  return std::abs(a - b) <= 1e-3 * std::max(std::abs(a), std::abs(b));
}

// The time each column shows: its first row whose run was still going then (every row's, when
// all had stopped: the time asked for).
std::vector<double> column_times(const std::vector<Row>& rows, const std::vector<double>& times) {
  std::vector<double> out = times;
  for (std::size_t c = 0; c < out.size(); ++c)
    for (const Row& r : rows)
      if (!r.panels[c].stopped) {
        out[c] = r.panels[c].time_s;
        break;
      }
  return out;
}

// rects receives the panels' rectangles, row-major, top row first.
Image compose(const std::vector<Row>& rows, const std::vector<double>& times, Scale scale,
              const MontageDef& def, Font& font, std::vector<Rect>* rects) {
  const double wm = rows[0].width_m, lm = rows[0].length_m;
  const int n_rows = static_cast<int>(rows.size());
  const int n_cols = static_cast<int>(times.size());

  // Panel and type sizes from the panel's long side.
  const int long_px = std::max(64, def.panel_px);
  const int pw = wm >= lm ? long_px : std::max(8, px(long_px * wm / lm));
  const int ph = wm >= lm ? std::max(8, px(long_px * lm / wm)) : long_px;
  const double f = std::max(10.0, std::round(0.05 * long_px));
  AxisStyle st;
  st.font_px = px(f);
  st.label_px = px(1.1 * f);
  st.line_px = std::max(1, px(long_px / 300.0));
  st.tick_px = px(0.4 * f);
  st.gap_px = std::max(2, px(0.3 * f));
  const int margin = px(0.5 * f);
  const int text_line = px(1.2 * st.label_px);
  const int space = std::max(3 * st.line_px, px(0.6 * f));  // between panels

  double xstep = 1, ystep = 1;
  const bool centred = rows[0].centred;
  const int nx_ticks = std::clamp(pw / px(2.2 * f), 3, 8),
            ny_ticks = std::clamp(ph / px(1.8 * f), 3, 8);
  const auto xticks = centred ? centred_ticks(wm * 50.0, nx_ticks, &xstep)
                              : nice_ticks(wm * 100.0, nx_ticks, &xstep);
  const auto yticks = centred ? centred_ticks(lm * 50.0, ny_ticks, &ystep)
                              : nice_ticks(lm * 100.0, ny_ticks, &ystep);
  const double x0 = centred ? -wm * 50.0 : 0.0, y0 = centred ? -lm * 50.0 : 0.0;
  std::size_t ylabel_chars = 1;
  for (double t : yticks) ylabel_chars = std::max(ylabel_chars, tick_text(t, ystep).size());

  // Canvas: y label | y ticks | grid | row labels | colour bar | its label.
  const int axis_out = st.line_px + st.tick_px + st.gap_px;
  const int left = margin + text_line + st.gap_px + px(0.64 * f * ylabel_chars) + axis_out;
  const int top = margin + text_line + st.gap_px + st.line_px;
  const int grid_w = n_cols * pw + (n_cols - 1) * space;
  const int grid_h = n_rows * ph + (n_rows - 1) * space;
  const int strip_x = left + grid_w + st.line_px + st.gap_px;
  const Rect bar{strip_x + text_line + px(f), top, px(f), grid_h};
  const int width = bar.right() + axis_out + px(0.64 * f * 3) + 2 * st.gap_px + text_line + margin;
  const int height = top + grid_h + axis_out + px(f) + 2 * st.gap_px + text_line + margin;
  Image canvas(width + width % 2, height + height % 2, k_white);

  // Every label is the time of the frame shown, not the time asked for. A column is headed by
  // its top row's frame; a panel whose run has its frame at another time as printed (another
  // output grid; runs at other pressures have another dt, so their frames differ below the
  // printed digits) carries its own label in its top left corner.
  // A panel of a run that had stopped before its column's time (its last frame) carries
  // "stopped" and its own time; the heading is the first running row's.
  const std::vector<double> shown = column_times(rows, times);
  const std::vector<std::string> headings = time_texts(shown);
  for (int r = 0; r < n_rows; ++r) {
    const int y = top + r * (ph + space);
    std::vector<double> own;
    for (const Panel& p : rows[r].panels) own.push_back(p.time_s);
    std::vector<std::string> own_text = time_texts(own);
    for (int c = 0; c < n_cols; ++c)
      if (rows[r].panels[c].stopped) own_text[c] = "stopped: " + own_text[c];
    for (int c = 0; c < n_cols; ++c) {
      const Rect p{left + c * (pw + space), y, pw, ph};
      rects->push_back(p);
      blit(canvas, resample_area(rows[r].panels[c].plot, pw, ph), p.x, p.y);
      if (own_text[c] != headings[c]) {
        const int pad = st.gap_px;
        const int tw = font.advance(own_text[c], st.font_px) + 2 * pad;
        const Rect box{p.x + st.line_px, p.y + st.line_px, std::min(tw, pw - 2 * st.line_px),
                       px(1.3 * st.font_px)};
        fill_rect(canvas, box, k_white);
        font.draw(canvas, own_text[c], st.font_px, box.x + pad, box.y + box.h / 2, HAlign::left,
                  VAlign::centre);
      }
      frame_rect(canvas, p, st.line_px, k_black);
      if (r == 0)
        font.draw(canvas, headings[c], st.label_px, p.x + pw / 2, top - st.line_px - st.gap_px,
                  HAlign::centre, VAlign::bottom);
      if (r == n_rows - 1)
        draw_x_ticks(canvas, font, p, wm * 100.0, xticks, xstep, st, true, c == n_cols - 1, x0);
      if (c == 0)
        draw_y_ticks(canvas, font, p, lm * 100.0, yticks, ystep, st, true, r == n_rows - 1, y0);
    }
    // Row label at the right end of the row, as a facet strip.
    font.draw_vertical(canvas, injection_text(rows[r].injection_pressure), st.label_px,
                       strip_x + text_line / 2, y + ph / 2);
  }

  // Shared axis labels and the one colour bar.
  font.draw(canvas, "x (cm)", st.label_px, left + grid_w / 2, canvas.height - margin,
            HAlign::centre, VAlign::bottom);
  font.draw_vertical(canvas, centred ? "y (cm)" : "distance from inlet (cm)", st.label_px,
                     margin + text_line / 2, top + grid_h / 2);
  const BarScale b = bar_scale(scale, rows[0].density_source != "grid", rows[0].rho_s0);
  draw_colour_bar(canvas, font, bar, b, st, canvas.width - margin - text_line / 2);
  return canvas;
}

}  // namespace

bool make_montage(const std::vector<fs::path>& runs, const std::vector<double>& times,
                  const std::string& kind, const fs::path& out_png, std::string* error,
                  const MontageDef& def, std::vector<double>* shown) {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (kind != "density" && kind != "pressure")
    return fail("montage: kind must be density or pressure, not \"" + kind + "\"");
  if (runs.empty()) return fail("montage: no runs given");
  std::vector<double> columns = times;
  // write_png renames over the path: never over a folder or a device such as /dev/full.
  std::error_code ec;
  const auto st = fs::status(out_png, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st))
    return fail("montage: " + out_png.string() +
                " exists and is not a regular file (a folder or a device): give the path of "
                "a .png file to write");
  try {
    // Step 1: one row per run, panels cropped from the frames nearest each time.
    std::vector<Row> rows;
    if (columns.empty()) columns = default_times(runs, kind);
    for (const auto& run : runs) rows.push_back(load_row(run, columns, kind));
    for (const auto& r : rows)
      if (!same(r.width_m, rows[0].width_m) || !same(r.length_m, rows[0].length_m))
        return fail("montage: " + r.run.string() + " has a different cell size from " +
                    rows[0].run.string() + "; shared axes need one size");
    for (const auto& r : rows)
      if (kind == "density" &&
          (!same(r.rho_s0, rows[0].rho_s0) || r.density_source != rows[0].density_source))
        return fail("montage: " + r.run.string() + " has a different rho_s0 or density source " +
                    "(grains or grid) from " + rows[0].run.string() +
                    "; one colour bar needs one density scale");

    // Step 2: highest P_I on top, as in the paper; runs of equal P_I keep their order.
    std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
      return a.injection_pressure > b.injection_pressure;
    });

    // Step 3: compose and write.
    Font font;
    std::vector<Rect> rects;
    const Image canvas = compose(
        rows, columns, kind == "pressure" ? Scale::pressure : Scale::density, def, font, &rects);
    // The panels' places, row-major from the top left, for tests and for anyone post-editing.
    std::ostringstream panels, order;
    for (std::size_t i = 0; i < rects.size(); ++i) {
      const Rect& r = rects[i];
      panels << (i ? ";" : "") << r.x << " " << r.y << " " << r.w << " " << r.h;
    }
    for (std::size_t i = 0; i < rows.size(); ++i) order << (i ? ";" : "") << rows[i].run.string();
    if (out_png.has_parent_path()) fs::create_directories(out_png.parent_path());
    write_png(out_png, canvas,
              {{"Software", "aerofrac"},
               {"aerofrac:kind", "montage-" + kind},
               {"aerofrac:panels", panels.str()},
               {"aerofrac:rows", order.str()}});
    if (shown) *shown = column_times(rows, columns);
  } catch (const Failure& e) {
    return fail("montage: " + e.message);
  } catch (const std::exception& e) {
    return fail(std::string("montage: ") + e.what());
  }
  return true;
}

}  // namespace af::render
