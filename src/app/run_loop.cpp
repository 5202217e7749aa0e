#include "app/run_loop.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "analysis/finger_analysis.hpp"
#include "core/hash.hpp"
#include "core/parallel.hpp"
#include "coupling/simulation.hpp"
#include "io/atomic_file.hpp"
#include "render/frame_series.hpp"
#include "scene/scene_parser.hpp"

namespace af::app {
namespace fs = std::filesystem;
namespace {

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A run folder may be reused only by the same scene: never overwrite another scene's results.
void claim_run_dir(const fs::path& dir, const std::string& scene_text) {
  const fs::path existing = dir / "scene.toml";
  if (fs::exists(existing) && read_text(existing) != scene_text)
    throw SceneError(dir.string() + ": this folder holds the run of a different scene (" +
                     existing.string() + "); choose another --out folder");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir.string() + ": cannot create the run folder: " + ec.message());
}

struct MetricsTable {
  std::string text =
      "t,step,kinetic_energy,max_overlap_rel,contacts_per_grain,gas_mass,gas_mass_in,"
      "gas_mass_out,mass_balance_rel,p_max,p_mean,gas_substeps,solver_iterations,solver_residual,"
      "tip_y,k_mean,rebuilds,wall_s\n";
};

}  // namespace

RunResult run_scene(const SceneDef& scene, const RunOptions& opt) {
  const std::string scene_text = resolved_scene_toml(scene);
  claim_run_dir(opt.out_dir, scene_text);
  set_threads(opt.threads);
  const double wall0 = omp_get_wtime();
  Simulation sim(scene);
  const SimulationInfo& info = sim.info();
  write_file_atomic(opt.out_dir / "scene.toml", scene_text);

  const bool dump = opt.dump_fields || scene.run.dump_fields;
  if (dump) fs::create_directories(opt.out_dir / "fields");
  std::unique_ptr<render::FrameSeries> frames;
  if (scene.render.enabled) {
    render::RenderDef rd;
    rd.long_side_px = scene.render.long_side_px;
    rd.density_from_grid = scene.render.density_source == "grid";
    rd.threads = opt.threads > 0 ? opt.threads : max_threads();
    fs::create_directories(opt.out_dir / "frames");
    frames = std::make_unique<render::FrameSeries>(rd, opt.out_dir / "frames");
  }
  analysis::FingerSpectrum spectrum(info.nx);
  const double tip_threshold = 0.5 * scene.grains.rho_s0;
  const double mass0 = sim.gas() ? sim.gas()->gas_mass() : 0.0;

  if (!opt.quiet) {
    std::printf("aerofrac: %zu grains, dt = %.3g s (t_c = %.3g s, k = %.3g N/m), %d x %d gas grid\n",
                info.grains, info.dt, info.contact_time, info.stiffness, info.nx, info.ny);
    std::printf("aerofrac: packing: area fraction %.4f (rho_s %.4f), worst overlap %.2e d, "
                "rho_s fluctuation %.3f (interior %.3f) on %.3g m cells\n",
                info.packing.area_fraction, info.rho_s_mean, info.packing.worst_overlap_rel,
                info.rho_s_fluctuation, info.rho_s_fluctuation_interior, info.dx);
  }

  MetricsTable metrics;
  const long total_steps = std::max(1L, std::lround(scene.run.end_time / info.dt));
  const double interval_steps = scene.run.output_interval / info.dt;
  int output_index = 0;
  long next_output = 0;
  double tip = 0.0;
  const bool tty = opt.progress && ::isatty(2);
  double last_progress = 0.0;

  auto output = [&]() {
    // One metrics row, the frames and the fields of this output time.
    const GrainSystem& gs = sim.grains();
    Simulation::GasCounters gc = sim.take_gas_counters();
    double gm = 0, p_max = 0, p_mean = 0, balance = 0;
    if (sim.gas()) {
      const auto& p = sim.gas()->pressure().data;
      gm = sim.gas()->gas_mass();
      for (double v : p) p_max = std::max(p_max, v), p_mean += v;
      p_mean /= static_cast<double>(p.size());
      const double expect = mass0 + sim.gas()->mass_in() - sim.gas()->mass_out();
      balance = (gm - expect) / mass0;
    }
    Field2D rho = sim.medium().rho_s;
    const analysis::TipRegion region = analysis::inlet_region(rho, tip_threshold);
    tip = region.tip_y;
    const int tip_rows = analysis::rows_to_tip(region);
    const double kmean = tip_rows > 0 ? spectrum.k_mean(rho, 0, tip_rows) : 0.0;
    metrics.text += fmt::format(
        "{:.9g},{},{:.9g},{:.6g},{:.4f},{:.12g},{:.9g},{:.9g},{:.3e},{:.9g},{:.9g},{},{},{:.3e},"
        "{:.6g},{:.6g},{},{:.3f}\n",
        sim.time(), sim.steps(), gs.kinetic_energy(), gs.max_overlap_rel(),
        gs.contacts_per_grain(), gm, sim.gas() ? sim.gas()->mass_in() : 0.0,
        sim.gas() ? sim.gas()->mass_out() : 0.0, balance, p_max, p_mean, gc.substeps,
        gc.iterations, gc.max_residual, tip, kmean, gs.rebuilds(), omp_get_wtime() - wall0);
    write_file_atomic(opt.out_dir / "metrics.csv", metrics.text);
    Field2D pn;
    if (sim.gas()) pn = sim.pressure_norm();
    if (frames) {
      const auto& g = gs.store();
      render::FrameInput in;
      in.width_m = scene.cell.width;
      in.length_m = scene.cell.length;
      in.time_s = sim.time();
      in.rho_s0 = scene.grains.rho_s0;
      in.injection_pressure = scene.gas.injection_pressure;
      in.grains = {g.x, g.y, g.radius};
      in.solid_fraction = &sim.medium().rho_s;
      in.pressure_norm = sim.gas() ? &pn : nullptr;
      frames->write(output_index, in);
    }
    if (dump) {
      const std::string idx = fmt::format("{:05d}", output_index);
      if (sim.gas())
        write_file_atomic(opt.out_dir / "fields" / ("pressure_" + idx + ".npy"),
                          npy_bytes(sim.gas()->pressure().data.data(), info.ny, info.nx));
      write_file_atomic(opt.out_dir / "fields" / ("solid_fraction_" + idx + ".npy"),
                        npy_bytes(sim.medium().rho_s.data.data(), info.ny, info.nx));
    }
    ++output_index;
    next_output = std::lround(output_index * interval_steps);
  };

  output();
  const double run_wall0 = omp_get_wtime();
  while (sim.steps() < total_steps) {
    sim.step();
    if (sim.steps() >= next_output || sim.steps() == total_steps) {
      // Keep the grid's rho_s current for the analysis when grains move but the gas is off.
      if (sim.grains_move() && !sim.has_gas()) sim.refresh_medium();
      output();
    }
    if (tty) {
      const double now = omp_get_wtime();
      if (now - last_progress > 0.5) {
        last_progress = now;
        const double frac = static_cast<double>(sim.steps()) / total_steps;
        const double eta = (now - run_wall0) * (1.0 - frac) / std::max(frac, 1e-9);
        std::fprintf(stderr, "\r  t = %.4g s  step %ld/%ld  %5.1f%%  ETA %.0f s   ", sim.time(),
                     sim.steps(), total_steps, 100.0 * frac, eta);
      }
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  const double wall = omp_get_wtime() - wall0;
  const double run_wall = omp_get_wtime() - run_wall0;

  RunResult res;
  res.steps = sim.steps();
  res.sim_time = sim.time();
  res.wall_s = wall;
  res.state_hash = sim.state_hash();
  res.final_tip_y = tip;
  const StepTimers& tm = sim.timers();
  const double gsps = sim.grains_move() ? info.grains * static_cast<double>(res.steps) / run_wall : 0.0;
  std::string js = fmt::format(
      "{{\n  \"steps\": {},\n  \"sim_time_s\": {:.9g},\n  \"wall_s\": {:.3f},\n"
      "  \"step_wall_s\": {:.3f},\n  \"grain_steps_per_s\": {:.4g},\n  \"threads\": {},\n"
      "  \"state_hash\": \"{}\",\n  \"gas_hash\": \"{}\",\n  \"grains\": {},\n  \"dt\": {:.6g},\n"
      "  \"contact_time\": {:.6g},\n  \"stiffness\": {:.6g},\n  \"final_tip_y\": {:.6g},\n"
      "  \"packing\": {{\"area_fraction\": {:.6f}, \"rho_s_mean\": {:.6f}, "
      "\"worst_overlap_rel\": {:.4g}, \"rho_s_fluctuation\": {:.4g}, "
      "\"rho_s_fluctuation_interior\": {:.4g}, \"iterations\": {}}},\n"
      "  \"grid\": {{\"nx\": {}, \"ny\": {}, \"dx\": {:.9g}, \"dy\": {:.9g}, \"origin\": [0.0, 0.0]}},\n"
      "  \"timers_s\": {{\"neighbors\": {:.3f}, \"contacts\": {:.3f}, \"deposit\": {:.3f}, "
      "\"gas\": {:.3f}, \"interpolation\": {:.3f}, \"integration_and_plate_friction\": {:.3f}}}\n}}\n",
      res.steps, res.sim_time, wall, run_wall, gsps, max_threads(), Hasher::to_hex(res.state_hash),
      Hasher::to_hex(sim.gas_hash()), info.grains, info.dt, info.contact_time, info.stiffness, tip,
      info.packing.area_fraction, info.rho_s_mean, info.packing.worst_overlap_rel,
      info.rho_s_fluctuation, info.rho_s_fluctuation_interior, info.packing.iterations, info.nx,
      info.ny, info.dx, info.dy, tm.neighbors, tm.contacts, tm.deposit, tm.gas, tm.interpolation,
      tm.integration);
  write_file_atomic(opt.out_dir / "summary.json", js);
  if (frames && scene.render.movie) render::encode_movies(opt.out_dir, scene.render.movie_fps);
  if (!opt.quiet)
    std::printf("aerofrac: %ld steps to t = %.4g s in %.1f s (%.3g grain-steps/s), state_hash %s, "
                "tip %.3g m -> %s\n",
                res.steps, res.sim_time, wall, gsps, Hasher::to_hex(res.state_hash).c_str(), tip,
                opt.out_dir.c_str());
  return res;
}

}  // namespace af::app
