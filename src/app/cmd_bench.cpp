// aerofrac bench grains | gas | coupled: the options of the timing benchmarks
// (src/benchmarks/), each printing the benchmark's JSON line.
#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "app/report_error.hpp"
#include "benchmarks/benchmarks.hpp"
#include "core/json_text.hpp"
#include "core/parallel.hpp"

namespace af::app {
namespace {

// Runs a benchmark and prints its line; a bad input (a scene's, the bench's own options) is
// exit 2, a failure exit 1, as the other commands say them.
template <class F>
int print_line(const char* who, F&& bench) {
  try {
    std::printf("%s\n", json_line(bench()).c_str());
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", who, e.what());
    return 2;
  } catch (...) {
    return report_error(who);
  }
}

void register_bench_grains(CLI::App* bench, int& exit_code) {
  auto* grains = bench->add_subcommand("grains", "Grain-only scene of the LAMMPS peer");
  auto a = std::make_shared<benchmarks::GrainsBench>();
  auto threads = std::make_shared<int>(0);
  grains->add_option("--scene", a->scene, "loose | dense")
      ->check(CLI::IsMember({"loose", "dense"}));
  grains->add_option("--grains", a->grains, "Number of grains (sets the box side)")
      ->check(CLI::Range(100L, 100000000L));
  grains->add_option("--steps", a->steps, "Timed steps")->check(CLI::Range(1L, 100000000L));
  grains->add_option("--warmup", a->warmup, "Untimed steps first")
      ->check(CLI::Range(0L, 100000000L));
  grains->add_option("--threads", *threads, "OpenMP threads")
      ->check(CLI::Range(1, af::kMaxThreads));
  grains->add_option(
      "--data", a->data,
      "Dense scene from the peer's LAMMPS data file (in.dense_prep's dense_L.data): both codes "
      "start from the same state; --grains is then the file's");
  grains->callback([a, threads, &exit_code] {
    set_threads(*threads);
    exit_code = print_line("aerofrac: bench grains", [&] { return benchmarks::bench_grains(*a); });
  });
}

void register_bench_gas(CLI::App* bench, int& exit_code) {
  auto* gas =
      bench->add_subcommand("gas", "Explicit stencil vs a STREAM triad; implicit solve time");
  auto a = std::make_shared<benchmarks::GasBench>();
  auto threads = std::make_shared<int>(0);
  gas->add_option("--cells", a->cells, "Grid cells per side (167 = the paper grid)")
      ->check(CLI::Range(4, 20000));
  gas->add_option("--threads", *threads, "OpenMP threads")->check(CLI::Range(1, af::kMaxThreads));
  gas->add_option("--repeats", a->repeats, "Repeats (the median is reported)")
      ->check(CLI::Range(1, 100));
  gas->callback([a, threads, &exit_code] {
    set_threads(*threads);
    exit_code = print_line("aerofrac: bench gas", [&] { return benchmarks::bench_gas(*a); });
  });
}

void register_bench_coupled(CLI::App* bench, int& exit_code) {
  auto* coupled = bench->add_subcommand("coupled", "Time split of the coupled step");
  auto a = std::make_shared<benchmarks::LateBench>();
  auto late = std::make_shared<bool>(false);
  coupled->add_option("scene", a->scene, "Scene (default configs/paper/PI200kPa.toml's numbers)");
  coupled->add_option("--set", a->sets, "Override a scene key")->take_all();
  coupled->add_option("--steps", a->steps, "Timed steps")->check(CLI::Range(1L, 100000000L));
  coupled->add_option("--threads", a->threads, "OpenMP threads")
      ->check(CLI::Range(1, af::kMaxThreads));
  coupled->add_flag("--late", *late,
                    "Time the late phase: resume the run's checkpoint at --late-start (made once "
                    "into --cache, minutes) for --steps steps");
  coupled->add_option("--cache", a->cache, "Folder of the cached late-phase run (--late)");
  coupled->add_option("--late-start", a->start, "Simulated time of the cached checkpoint (s)")
      ->check(CLI::PositiveNumber);
  coupled->callback([a, late, &exit_code] {
    set_threads(a->threads);
    if (*late) {
      exit_code =
          print_line("aerofrac: bench coupled --late", [&] { return benchmarks::bench_late(*a); });
      return;
    }
    const benchmarks::CoupledBench c{a->scene, a->sets, a->steps};
    exit_code = print_line("aerofrac: bench coupled", [&] { return benchmarks::bench_coupled(c); });
  });
}

}  // namespace

void register_bench_command(CLI::App& app, int& exit_code) {
  auto* bench = app.add_subcommand("bench", "Benchmarks (timing only; see bench/RESULTS.md)");
  bench->require_subcommand(1);
  register_bench_grains(bench, exit_code);
  register_bench_gas(bench, exit_code);
  register_bench_coupled(bench, exit_code);
}

}  // namespace af::app
