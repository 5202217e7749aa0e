#pragma once
// The outputs a run writes at every output time of its schedule (run/schedule.hpp's
// OutputTrigger): the density and pressure frames, the grain dumps, the fields. Each is one
// writer: the name of its files' entries in io/run_files.hpp's list (the folder rules read
// them there) and how it writes them. RunSession keeps the loop and calls the list; a new
// output is a writer here and its entry there (ARCHITECTURE.md, "How to add an output").
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "coupling/simulation.hpp"
#include "run/grain_output.hpp"

namespace af::run {

// What a writer is given at an output: the simulation at the output's step, the run folder,
// the output's index, and the velocities before the step (the grain dump's total force).
struct OutputContext {
  const Simulation& sim;
  const std::filesystem::path& dir;
  int index = 0;
  const VelocitySnapshot* before = nullptr;
};

class OutputWriter {
 public:
  virtual ~OutputWriter() = default;
  // The writer of io/run_files.hpp's entries for its files ("frames", "grains", "fields").
  virtual std::string files_of() const = 0;
  // Makes its folders, once, before the first output of a session.
  virtual void prepare(const std::filesystem::path& dir) = 0;
  virtual void write(const OutputContext& c) = 0;
};

// frames/{density,pressure}_NNNNN.png through the OSMesa renderer (render.long_side_px,
// render.density_source; `threads` for its rasteriser).
std::unique_ptr<OutputWriter> make_frame_writer(const SceneSetup& setup, int threads);
// grains/grains_NNNNN.afg: every grain at the output (run.dump_grains).
std::unique_ptr<OutputWriter> make_grain_dump_writer();
// fields/{pressure,solid_fraction}_NNNNN.npy and their sidecar fields_NNNNN.json
// (run.dump_fields, --dump-fields).
std::unique_ptr<OutputWriter> make_field_writer();

}  // namespace af::run
