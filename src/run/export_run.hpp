#pragma once
// `aerofrac export`: a run's grain dumps (run.dump_grains), fields (--dump-fields) and
// checkpoint as files other tools read. Each format is one entry of export_formats(): its name,
// what it writes and its writer; the command's choices are the table's names.
#include <filesystem>
#include <string>
#include <vector>

#include "io/grain_frame.hpp"
#include "scene/scene_def.hpp"

namespace af::run {

struct ExportRequest {
  std::string run;             // the run folder
  std::string format = "vtk";  // an export_formats() name
  std::string out;             // default RUN/export
  bool checkpoint = false;     // also the checkpoint's state (used anyway without grain dumps)
};

// What a format's writer is given: the frames (every grain dump, then the checkpoint's state
// when asked for or when there is no dump), the run's scene and the request.
struct ExportInput {
  const ExportRequest& request;
  const SceneDef& scene;
  const std::vector<GrainFrame>& frames;
  std::filesystem::path out;
};

struct ExportFormat {
  std::string name, what;
  void (*write)(const ExportInput& in);
};
// vtk (ParaView: grains_NNNNN.vtp, fields_NNNNN.vti, grains.pvd and fields.pvd with each
// output's time), lammps-dump (a `dump custom` trajectory: OVITO, read_dump), lammps-data
// (read_data, atom_style sphere) and csv (the last state; `run --from` reads these two).
const std::vector<ExportFormat>& export_formats();
std::vector<std::string> export_format_names();

// Writes the request's format into its folder; throws SceneError (a run without grains, a
// format not in the table) or IoError.
void export_run(const ExportRequest& request);

}  // namespace af::run
