#include "analysis/run_data.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <charconv>
#include <fstream>
#include <sstream>
#include <system_error>

#include "io/csv.hpp"

namespace af::analysis {

namespace {

bool fail(std::string* error, std::string msg) {
  if (error) *error = std::move(msg);
  return false;
}

bool read_scene(const std::filesystem::path& file, RunData& run, std::string* error) {
  toml::table tbl;
  try {
    tbl = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << file.string() << ":" << e.source().begin.line << ": malformed TOML: " << e.description();
    return fail(error, m.str());
  }
  auto number = [&](std::string_view section, std::string_view key) -> std::optional<double> {
    return tbl[section][key].value<double>();
  };
  auto p = number("gas", "injection_pressure");
  if (!p)
    return fail(error, file.string() +
                           ": no number gas.injection_pressure (Pa) under [gas]; the figures "
                           "group runs by it");
  run.injection_pressure = *p;
  if (auto s = tbl["run"]["seed"].value<std::int64_t>()) {
    run.seed = static_cast<std::uint64_t>(*s);
  } else {
    run.warnings.push_back(file.string() + ": no run.seed; taken as 0");
  }
  for (const auto& [section, node] : tbl)
    if (const auto* t = node.as_table())
      for (const auto& [key, value] : *t) {
        std::string text;
        if (auto f = value.as_floating_point())
          text = fmt::format("{}", f->get());
        else if (auto i = value.as_integer())
          text = std::to_string(i->get());
        else if (auto b = value.as_boolean())
          text = b->get() ? "true" : "false";
        else if (auto v = value.as_string())
          text = v->get();
        run.keys.emplace_back(std::string(section.str()) + "." + std::string(key.str()), text);
      }
  if (auto l = number("cell", "length")) run.length = *l;
  if (auto w = number("cell", "width")) run.width = *w;
  run.radial = tbl["cell"]["shape"].value<std::string>().value_or("channel") == "radial";
  if (auto h = number("cell", "hole_radius")) run.hole_radius = *h;
  if (auto r = number("cell", "radius")) run.outer_radius = *r;
  return true;
}

bool read_metrics(const std::filesystem::path& file, RunData& run, std::string* error) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return fail(error, file.string() + ": cannot open");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const bool ends_with_newline = !text.empty() && text.back() == '\n';
  std::vector<std::string> lines;
  {
    std::istringstream ss(text);
    std::string line;
    while (std::getline(ss, line)) lines.push_back(line);
  }
  if (lines.empty()) return fail(error, file.string() + ": empty, expected a header row");
  std::vector<std::string> header = split_csv_line(lines[0]);
  auto column = [&](const std::string& name) -> int {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return static_cast<int>(c);
    return -1;
  };
  const int ct = column("t"), cy = column("tip_y"), ck = column("k_mean");
  const int cb = column("mass_balance_rel");  // optional
  // Optional too: the finger shape's columns, with the vector each fills; a radial table's
  // pattern columns all but tip_radius, which it needs.
  const std::pair<int, std::vector<double>*> shape[] = {
      {column("gap_depth"), &run.gap_depth},
      {column("finger_length"), &run.finger_length},
      {column("branch_points"), &run.branch_points},
      {column("tip_radius"), &run.tip_radius},
      {column("finger_count"), &run.finger_count},
      {column("compacted_radius"), &run.compacted_radius},
      {column("dimension_box"), &run.dimension_box},
      {column("dimension_mass"), &run.dimension_mass}};
  const std::vector<std::pair<int, const char*>> needed =
      run.radial
          ? std::vector<std::pair<int, const char*>>{{ct, "t"},
                                                     {column("tip_radius"), "tip_radius"}}
          : std::vector<std::pair<int, const char*>>{{ct, "t"}, {cy, "tip_y"}, {ck, "k_mean"}};
  for (auto [c, name] : needed)
    if (c < 0)
      return fail(error, file.string() + ": no column '" + name + "' in the header (" + lines[0] +
                             ")" +
                             (run.radial ? " (scene.toml says cell.shape = \"radial\")" : ""));
  for (std::size_t l = 1; l < lines.size(); ++l) {
    const std::string& line = lines[l];
    if (line.find_first_not_of(" \t\r\"") == std::string::npos) continue;
    std::vector<std::string> f = split_csv_line(line);
    const std::string where = file.string() + ":" + std::to_string(l + 1);
    if (f.size() != header.size()) {
      if (l + 1 == lines.size() && !ends_with_newline && f.size() < header.size()) {
        run.warnings.push_back(where + ": incomplete last row left out (run still writing?)");
        break;
      }
      return fail(error, where + ": " + std::to_string(f.size()) + " fields, the header has " +
                             std::to_string(header.size()));
    }
    double t, y = 0.0, k = 0.0, b = 0.0;
    if (!parse_csv_number(f[ct], &t) ||
        (!run.radial && (!parse_csv_number(f[cy], &y) || !parse_csv_number(f[ck], &k))))
      return fail(error, where + (run.radial ? ": t is not a number"
                                             : ": t, tip_y or k_mean is not a number"));
    if (cb >= 0 && !parse_csv_number(f[cb], &b))
      return fail(error, where + ": mass_balance_rel is not a number");
    if (!run.t.empty() && !(t > run.t.back()))
      return fail(error, where + ": t = " + f[ct] + " does not increase");
    run.t.push_back(t);
    if (!run.radial) run.tip_y.push_back(y), run.k_mean.push_back(k);
    if (cb >= 0) run.mass_balance.push_back(b);
    for (auto [c, values] : shape) {
      if (c < 0) continue;
      double v = 0.0;
      if (!parse_csv_number(f[c], &v))
        return fail(error, where + ": " + header[c] + " is not a number");
      values->push_back(v);
    }
  }
  if (run.t.empty()) return fail(error, file.string() + ": no data rows below the header");
  return true;
}

}  // namespace

std::optional<RunData> read_run(const std::filesystem::path& dir, std::string* error) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    fail(error, dir.string() + ": no such run folder");
    return std::nullopt;
  }
  RunData run;
  run.dir = dir;
  for (const char* name : {"scene.toml", "metrics.csv"})
    if (!std::filesystem::is_regular_file(dir / name, ec)) {
      fail(error, (dir / name).string() +
                      ": missing (a run folder holds scene.toml and "
                      "metrics.csv)");
      return std::nullopt;
    }
  if (!read_scene(dir / "scene.toml", run, error)) return std::nullopt;
  if (!read_metrics(dir / "metrics.csv", run, error)) return std::nullopt;
  return run;
}

}  // namespace af::analysis
