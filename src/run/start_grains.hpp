#pragma once
// run/: the grains a run starts from instead of the generated packing (grains.from, `run
// --from FILE`): a LAMMPS data file or a CSV (io/grain_files.hpp), another run's grain dump
// (io/grain_dump.hpp), or a checkpoint (a run folder or its checkpoint.bin: the grains at the
// checkpoint, in id order; the gas is not taken). Positions, radii and velocities are kept,
// masses follow from the scene (grains.density, the gap), ids are renumbered 0..n-1 in file
// order. Refused, naming the file, the line (or the grain id of a binary file) and what is
// wrong: a box (a LAMMPS data file's, a grain dump's cell) that is not the cell, no grain, a
// radius <= 0, a number that is not finite, a centre outside the cell, two
// grains (or a grain and a wall) overlapping by more than kMaxStartOverlap of their mean
// diameter, an id listed twice, grains.initial_speed > 0 (the velocities are the file's).
#include <filesystem>
#include <string>

#include "coupling/simulation.hpp"
#include "scene/scene_def.hpp"

namespace af::run {

inline constexpr double kMaxStartOverlap = 0.10;

// A start file as it was read, once: the file grains.from names (a run folder's checkpoint.bin)
// and its bytes. Empty without grains.from.
struct StartFile {
  std::filesystem::path path;
  std::string bytes;
};

// Fills grains.from_kind (auto: by the content) and grains.from_hash (the file's FNV-1a 64) of a
// scene that has grains.from; a given from_hash must be the file's. Returns the file as read, for
// load_start_grains, so that a run reads its start file once. Nothing without grains.from.
// Throws SceneError naming the file.
StartFile resolve_start_file(SceneDef& scene);

// The grains of scene.grains.from, checked against the scene (its cell; its from_hash, when
// given, must still be the file's). Throws SceneError naming the file, line and what is wrong.
// With `read`, the bytes resolve_start_file read are used (they are hashed again, not read);
// without, the file is read here.
StartGrains load_start_grains(const SceneDef& scene, const StartFile* read = nullptr);

// The same from a file's bytes of a known kind ("lammps-data", "csv", "grain-dump",
// "checkpoint"; io/grain_files.hpp's grain_file_kind tells), `file` naming it in the messages:
// every reader and check a user's start file goes through (the fuzzer's entry).
StartGrains start_grains_of(const SceneDef& scene, const std::filesystem::path& file,
                            const std::string& kind, const std::string& bytes);

// The grains of a checkpoint's state in id order: how a resumed (or exported) run that started
// from a file is built again without that file. The physics of the restored run is bitwise that
// of the uninterrupted one (the grains' order at the start was their id order).
// Throws SceneError naming `name` (the checkpoint) for grains that are not finite, of positive
// radius and inside the cell, or arrays of unequal length.
StartGrains start_from_state(const Simulation::State& state, const SceneDef& scene,
                             const std::string& name);

}  // namespace af::run
