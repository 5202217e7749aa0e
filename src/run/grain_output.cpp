#include "run/grain_output.hpp"

#include <cmath>
#include <optional>

#include "io/checkpoint.hpp"
#include "io/run_files.hpp"
#include "run/checkpoint_state.hpp"
#include "run/start_grains.hpp"
#include "scene/scene_parser.hpp"

namespace af::run {

void VelocitySnapshot::take(const Simulation& sim) {
  const GrainStore& g = sim.grains().store();
  step = sim.steps();
  vx.resize(g.size()), vy.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) vx[g.id[i]] = g.vx[i], vy[g.id[i]] = g.vy[i];
}

GrainFrame grain_frame(const Simulation& sim, const VelocitySnapshot* before) {
  const GrainStore& g = sim.grains().store();
  const NeighborList& nl = sim.grains().neighbors();
  const SceneDef& s = sim.scene();
  const std::size_t n = g.size();
  GrainFrame f;
  f.step = sim.steps(), f.time = sim.time();
  f.width = s.cell.width, f.length = s.cell.length, f.gap = s.cell.gap;
  for (auto* v :
       {&f.x, &f.y, &f.radius, &f.mass, &f.vx, &f.vy, &f.ffx, &f.ffy, &f.contact_force, &f.p_par})
    v->resize(n);
  // The leapfrog's kick is the one place a velocity changes, so m dv / dt over the last step is
  // the whole force it applied, the plate friction's stick or slip included.
  const bool known = before && before->step + 1 == sim.steps() && before->vx.size() == n;
  f.fx.assign(n, std::nan("")), f.fy.assign(n, std::nan(""));
  f.id.resize(n), f.contacts.resize(n);
  const bool column = sim.setup().grains.stress == PlateStress::column;
  const auto& ffx = sim.fluid_fx();
  const auto& ffy = sim.fluid_fy();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = g.id[i];  // the grains are kept in cell order; files go by id
    const double a = g.radius[i];
    f.id[k] = k;
    f.x[k] = g.x[i], f.y[k] = g.y[i], f.radius[k] = a, f.mass[k] = g.mass[i];
    f.vx[k] = g.vx[i], f.vy[k] = g.vy[i];
    if (known) {
      f.fx[k] = g.mass[i] * (g.vx[i] - before->vx[k]) / sim.dt();
      f.fy[k] = g.mass[i] * (g.vy[i] - before->vy[k]) / sim.dt();
    }
    f.ffx[k] = i < ffx.size() ? ffx[i] : 0.0;
    f.ffy[k] = i < ffy.size() ? ffy[i] : 0.0;
    f.contact_force[k] = g.f_el[i];
    f.p_par[k] = g.f_el[i] / (column ? 2.0 * M_PI * a * s.cell.gap : 4.0 * M_PI * a * a);
    // Contacts: list neighbours that overlap, and the walls it touches.
    std::uint32_t c = 0;
    if (i + 1 < nl.offset.size())
      for (std::uint32_t e = nl.offset[i]; e < nl.offset[i + 1]; ++e) {
        const std::uint32_t j = nl.index[e];
        const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], r = a + g.radius[j];
        if (dx * dx + dy * dy < r * r) ++c;
      }
    c += (g.x[i] < a) + (g.x[i] > s.cell.width - a) + (g.y[i] < a) + (g.y[i] > s.cell.length - a);
    f.contacts[k] = c;
  }
  return f;
}

std::unique_ptr<Simulation> load_checkpoint(const std::filesystem::path& run_dir) {
  const std::filesystem::path scene_file = run_dir / run_file::kScene;
  const SceneDef scene = load_scene(scene_file, {});
  const LoadedCheckpoint ck = read_checkpoint(run_dir / run_file::kCheckpoint);
  if (ck.header.scene_hash != checkpoint_scene_hash(scene))
    throw CheckpointError((run_dir / run_file::kCheckpoint).string() +
                          ": the checkpoint is of another scene than " + scene_file.string());
  Simulation::State state;
  LoopState loop;
  decode_run_state(ck.payload(), (run_dir / run_file::kCheckpoint).string(), state, loop,
                   ck.header.version);
  // A run started from a file is built from its checkpoint's grains: the file is not needed.
  std::optional<StartGrains> start;
  if (!scene.grains.from.empty())
    start = start_from_state(state, scene, (run_dir / run_file::kCheckpoint).string());
  auto sim = std::make_unique<Simulation>(scene, 0.0, start ? &*start : nullptr);
  try {
    sim->restore(state);
  } catch (const std::invalid_argument& e) {
    throw CheckpointError((run_dir / run_file::kCheckpoint).string() +
                          ": the checkpoint does not fit its scene (" + scene_file.string() +
                          "): " + e.what());
  }
  return sim;
}

}  // namespace af::run
