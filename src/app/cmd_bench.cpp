#include <omp.h>

#include <cstdio>

#include "app/bench_scenes.hpp"
#include "app/commands.hpp"
#include "core/parallel.hpp"

namespace af::app {

void register_bench_command(CLI::App& app, int& exit_code) {
  auto* bench = app.add_subcommand("bench", "Benchmarks (timing only; see bench/RESULTS.md)");
  bench->require_subcommand(1);
  auto* grains = bench->add_subcommand("grains", "Grain-only scene of the LAMMPS peer");
  struct Args {
    std::string scene = "dense";
    long grains = 200000;
    long steps = 2000;
    long warmup = 200;
    int threads = 0;
  };
  auto a = std::make_shared<Args>();
  grains->add_option("--scene", a->scene, "loose | dense")->check(CLI::IsMember({"loose", "dense"}));
  grains->add_option("--grains", a->grains, "Number of grains (sets the box side)")
      ->check(CLI::Range(100L, 100000000L));
  grains->add_option("--steps", a->steps, "Timed steps")->check(CLI::Range(1L, 100000000L));
  grains->add_option("--warmup", a->warmup, "Untimed steps first");
  grains->add_option("--threads", a->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  grains->callback([a, &exit_code] {
    set_threads(a->threads);
    BenchScene s = make_bench_scene(a->scene, a->grains, 12345);
    auto step = [&] {
      s.system.prepare();
      s.system.compute_forces();
      s.system.kick_drift(s.dt);
    };
    for (long i = 0; i < a->warmup; ++i) step();
    const double z = s.system.contacts_per_grain();
    const double ke0 = s.system.kinetic_energy();
    const long rebuilds0 = s.system.rebuilds();
    const double t0 = omp_get_wtime();
    for (long i = 0; i < a->steps; ++i) step();
    const double wall = omp_get_wtime() - t0;
    const double n = static_cast<double>(s.system.store().size());
    std::printf(
        "{\"bench\": \"grains\", \"scene\": \"%s\", \"grains\": %.0f, \"steps\": %ld, "
        "\"threads\": %d, \"box\": [%.6g, %.6g], \"contacts_per_grain\": %.3f, "
        "\"kinetic_energy\": [%.3g, %.3g], \"rebuilds\": %ld, \"wall_s\": %.4f, \"grain_steps_per_s\": %.4g}\n",
        a->scene.c_str(), n, a->steps, max_threads(), s.box_width, s.box_length, z, ke0,
        s.system.kinetic_energy(),
        s.system.rebuilds() - rebuilds0, wall, n * a->steps / wall);
    exit_code = 0;
  });
}

}  // namespace af::app
