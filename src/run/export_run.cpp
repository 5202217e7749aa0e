#include "run/export_run.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>

#include "analysis/run_data.hpp"
#include "io/atomic_file.hpp"
#include "io/grain_dump.hpp"
#include "io/grain_files.hpp"
#include "io/lammps_writer.hpp"
#include "io/npy.hpp"
#include "io/run_files.hpp"
#include "io/vtk_writer.hpp"
#include "run/grain_output.hpp"
#include "scene/scene_parser.hpp"

namespace af::run {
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

// The frames to export: every grain dump, then (asked for, or when there is no dump) the state
// of the checkpoint.
std::vector<GrainFrame> grain_frames(const ExportRequest& a) {
  std::vector<GrainFrame> frames;
  for (const auto& [k, f] : indexed_files(fs::path(a.run) / run_file::kGrains, "grains_", ".afg"))
    frames.push_back(read_grain_dump(f));
  if (a.checkpoint || frames.empty()) {
    if (!fs::exists(fs::path(a.run) / run_file::kCheckpoint)) {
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
void export_fields(const ExportRequest& a, const fs::path& out, const SceneDef& scene) {
  const fs::path fdir = fs::path(a.run) / run_file::kFields;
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
    const fs::path side = fs::path(a.run) / run_file::field_side(k);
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

void write_vtk(const ExportInput& in) {
  std::vector<std::pair<double, std::string>> series;
  for (const GrainFrame& f : in.frames) {
    const std::string name = fmt::format("grains_{:05d}.vtp", series.size());
    write_vtp(in.out / name, f);
    series.emplace_back(f.time, name);
  }
  write_pvd(in.out / "grains.pvd", series);
  std::printf("export: %zu grain files and grains.pvd in %s\n", series.size(), in.out.c_str());
  export_fields(in.request, in.out, in.scene);
}

void write_lammps_dump(const ExportInput& in) {
  std::string text;
  for (const GrainFrame& f : in.frames) text += lammps_dump_block(f);
  write_file_atomic(in.out / "grains.dump", text);
  std::printf("export: %s (%zu outputs)\n", (in.out / "grains.dump").c_str(), in.frames.size());
}

void write_csv(const ExportInput& in) {
  write_file_atomic(in.out / "grains.csv", grain_csv(in.frames.back()));
  std::printf("export: %s (t = %g s)\n", (in.out / "grains.csv").c_str(), in.frames.back().time);
}

void write_lammps_data(const ExportInput& in) {
  write_file_atomic(in.out / "grains.data", lammps_data_file(in.frames.back()));
  std::printf("export: %s (t = %g s)\n", (in.out / "grains.data").c_str(), in.frames.back().time);
}

}  // namespace

const std::vector<ExportFormat>& export_formats() {
  static const std::vector<ExportFormat> formats = {
      {"vtk", "VTK XML for ParaView: grains .vtp, fields .vti, .pvd series", write_vtk},
      {"lammps-dump", "a LAMMPS dump custom trajectory (OVITO, read_dump)", write_lammps_dump},
      {"lammps-data", "a LAMMPS data file of the last state (read_data)", write_lammps_data},
      {"csv", "a CSV of the last state (x, y, radius, ...)", write_csv},
  };
  return formats;
}

std::vector<std::string> export_format_names() {
  std::vector<std::string> names;
  for (const ExportFormat& f : export_formats()) names.push_back(f.name);
  return names;
}

void export_run(const ExportRequest& a) {
  const ExportFormat* format = nullptr;
  for (const ExportFormat& f : export_formats())
    if (f.name == a.format) format = &f;
  if (!format) throw SceneError("export: no format \"" + a.format + "\"");
  const fs::path out = a.out.empty() ? fs::path(a.run) / "export" : fs::path(a.out);
  const SceneDef scene = load_scene(fs::path(a.run) / run_file::kScene, {});
  const std::vector<GrainFrame> frames = grain_frames(a);
  ensure_directory(out);
  format->write({a, scene, frames, out});
}

}  // namespace af::run
