// `aerofrac export RUN [--format vtk|lammps-dump|lammps-data|csv] [--out DIR] [--checkpoint]`: a
// run's grain dumps (run.dump_grains), fields (--dump-fields) and checkpoint as files other tools
// read: VTK XML for ParaView (grains_NNNNN.vtp, fields_NNNNN.vti with origin and spacing,
// grains.pvd and fields.pvd with each output's time), a LAMMPS `dump custom` trajectory (OVITO,
// read_dump), or a LAMMPS data file (read_data, atom_style sphere) or a CSV (io/grain_files.hpp) of
// the last state.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/run_data.hpp"
#include "app/commands.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/grain_dump.hpp"
#include "io/grain_files.hpp"
#include "io/lammps_writer.hpp"
#include "io/npy.hpp"
#include "io/vtk_writer.hpp"
#include "run/grain_output.hpp"
#include "scene/scene_parser.hpp"

namespace af::app {
namespace {

namespace fs = std::filesystem;

// Output index -> file of RUN/SUB/PREFIX_NNNNN.EXT.
std::map<int, fs::path> indexed_files(const fs::path& dir, const std::string& prefix,
                                      const std::string& ext) {
  std::map<int, fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (!n.starts_with(prefix) || !n.ends_with(ext)) continue;
    const std::string digits = n.substr(prefix.size(), n.size() - prefix.size() - ext.size());
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    out[std::stoi(digits)] = e.path();
  }
  return out;
}

std::string read_text_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

struct ExportArgs {
  std::string run;
  std::string format = "vtk";
  std::string out;
  bool checkpoint = false;
};

// The frames to export: every grain dump, then (asked for, or when there is no dump) the state
// of the checkpoint.
std::vector<GrainFrame> grain_frames(const ExportArgs& a) {
  std::vector<GrainFrame> frames;
  for (const auto& [k, f] : indexed_files(fs::path(a.run) / "grains", "grains_", ".afg"))
    frames.push_back(read_grain_dump(f));
  if (a.checkpoint || frames.empty()) {
    if (!fs::exists(fs::path(a.run) / "checkpoint.bin")) {
      if (frames.empty())
        throw SceneError(a.run +
                         ": no grain dumps (grains/, run.dump_grains) and no checkpoint.bin "
                         "to export");
      return frames;
    }
    std::fprintf(stderr, "aerofrac export: reading %s/checkpoint.bin\n", a.run.c_str());
    const auto sim = run::load_checkpoint(a.run);
    GrainFrame f = run::grain_frame(*sim);
    if (frames.empty() || f.step > frames.back().step) frames.push_back(std::move(f));
  }
  return frames;
}

// The fields of every output with --dump-fields, as ImageData on the run's grid.
void export_fields(const ExportArgs& a, const fs::path& out, const SceneDef& scene) {
  const fs::path fdir = fs::path(a.run) / "fields";
  const auto pressure = indexed_files(fdir, "pressure_", ".npy");
  const auto rho = indexed_files(fdir, "solid_fraction_", ".npy");
  if (rho.empty()) return;
  std::string err;
  const auto data = analysis::read_run(a.run, &err);
  // Each output's time is its own sidecar's (fields_NNNNN.json, full precision), the time the
  // grains of that output carry too. A metrics row is no stand-in: with run.metrics_interval
  // the table is denser than the outputs. Runs older than the sidecars fall back to the row
  // of the output where the rows are the outputs.
  auto time_of = [&](int k) {
    const fs::path side = fdir / fmt::format("fields_{:05d}.json", k);
    std::error_code ec;
    if (fs::exists(side, ec)) {
      const nlohmann::json j = nlohmann::json::parse(read_text_file(side), nullptr, false);
      if (!j.is_object() || !j.contains("t") || !j["t"].is_number())
        throw SceneError(side.string() + ": not a fields sidecar (no number \"t\")");
      return j["t"].get<double>();
    }
    if (scene.run.metrics_interval == 0.0 && data && k < static_cast<int>(data->t.size()))
      return data->t[static_cast<std::size_t>(k)];
    throw SceneError(side.string() + ": missing, and the output's time cannot be told without it");
  };
  std::vector<std::pair<double, std::string>> series;
  for (const auto& [k, path] : rho) {
    const NpyArray r = read_npy(path);
    Field2D rs(r.nx, r.ny, scene.cell.width / r.nx, scene.cell.length / r.ny);
    rs.data = r.values;
    Field2D p;
    std::vector<std::pair<std::string, const Field2D*>> fields{{"solid_fraction", &rs}};
    if (auto it = pressure.find(k); it != pressure.end()) {
      const NpyArray pa = read_npy(it->second);
      p = Field2D(pa.nx, pa.ny, rs.dx, rs.dy);
      p.data = pa.values;
      fields.insert(fields.begin(), {"pressure", &p});
    }
    const double t = time_of(k);
    const std::string name = fmt::format("fields_{:05d}.vti", k);
    write_vti(out / name, fields, t);
    series.emplace_back(t, name);
  }
  write_pvd(out / "fields.pvd", series);
  std::printf("export: %zu field files and fields.pvd in %s\n", series.size(), out.c_str());
}

int run_export(const ExportArgs& a) {
  const fs::path out = a.out.empty() ? fs::path(a.run) / "export" : fs::path(a.out);
  const SceneDef scene = load_scene(fs::path(a.run) / "scene.toml", {});
  const std::vector<GrainFrame> frames = grain_frames(a);
  ensure_directory(out);
  if (a.format == "vtk") {
    std::vector<std::pair<double, std::string>> series;
    for (const GrainFrame& f : frames) {
      const std::string name = fmt::format("grains_{:05d}.vtp", series.size());
      write_vtp(out / name, f);
      series.emplace_back(f.time, name);
    }
    write_pvd(out / "grains.pvd", series);
    std::printf("export: %zu grain files and grains.pvd in %s\n", series.size(), out.c_str());
    export_fields(a, out, scene);
  } else if (a.format == "lammps-dump") {
    std::string text;
    for (const GrainFrame& f : frames) text += lammps_dump_block(f);
    write_file_atomic(out / "grains.dump", text);
    std::printf("export: %s (%zu outputs)\n", (out / "grains.dump").c_str(), frames.size());
  } else if (a.format == "csv") {
    write_file_atomic(out / "grains.csv", grain_csv(frames.back()));
    std::printf("export: %s (t = %g s)\n", (out / "grains.csv").c_str(), frames.back().time);
  } else {
    write_file_atomic(out / "grains.data", lammps_data_file(frames.back()));
    std::printf("export: %s (t = %g s)\n", (out / "grains.data").c_str(), frames.back().time);
  }
  return 0;
}

}  // namespace

void register_export_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a run's grains (grain dumps of run.dump_grains, or its checkpoint) and fields as VTK "
      "(ParaView: .vtp, .vti, .pvd), a LAMMPS dump (OVITO, read_dump) or a LAMMPS data file");
  cmd->add_option("run", args->run, "Run folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--format", args->format,
                  "vtk, lammps-dump, lammps-data or csv (the last state; `run --from` reads the "
                  "last two)")
      ->check(CLI::IsMember({"vtk", "lammps-dump", "lammps-data", "csv"}))
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Folder for the files (default RUN/export)");
  cmd->add_flag("--checkpoint", args->checkpoint,
                "Also export the state of RUN/checkpoint.bin (used anyway without grain dumps)");
  cmd->callback([args, &exit_code] { exit_code = run_export(*args); });
}

}  // namespace af::app
