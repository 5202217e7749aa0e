// `aerofrac export RUN [--format vtk|lammps-dump|lammps-data|csv] [--out DIR] [--checkpoint]`: a
// run's grain dumps (run.dump_grains), fields (--dump-fields) and checkpoint as files other tools
// read: VTK XML for ParaView (grains_NNNNN.vtp, fields_NNNNN.vti with origin and spacing,
// grains.pvd and fields.pvd with each output's time), a LAMMPS `dump custom` trajectory (OVITO,
// read_dump), or a LAMMPS data file (read_data, atom_style sphere) or a CSV (io/grain_files.hpp) of
// the last state.
#include <CLI/CLI.hpp>

#include <memory>

#include "app/commands.hpp"
#include "run/export_run.hpp"

namespace af::app {

void register_export_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<run::ExportRequest>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a run's grains (grain dumps of run.dump_grains, or its checkpoint) and fields as VTK "
      "(ParaView: .vtp, .vti, .pvd), a LAMMPS dump (OVITO, read_dump) or a LAMMPS data file");
  cmd->add_option("run", args->run, "Run folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--format", args->format,
                  "vtk, lammps-dump, lammps-data or csv (the last state; `run --from` reads the "
                  "last two)")
      ->check(CLI::IsMember(run::export_format_names()))
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Folder for the files (default RUN/export)");
  cmd->add_flag("--checkpoint", args->checkpoint,
                "Also export the state of RUN/checkpoint.bin (used anyway without grain dumps)");
  cmd->callback([args, &exit_code] {
    run::export_run(*args);
    exit_code = 0;
  });
}

}  // namespace af::app
