#include <omp.h>

#include <cstdio>
#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "analysis/run_summary.hpp"
#include "app/bench_scenes.hpp"
#include "app/commands.hpp"
#include "app/run_loop.hpp"
#include "core/json_text.hpp"
#include "core/parallel.hpp"
#include "coupling/simulation.hpp"
#include "gas/pressure_solver.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "scene/scene_parser.hpp"

namespace af::app {
namespace {

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A run's summary.json (a copy of it may sit under another name), read by the one JSON reader.
analysis::RunSummary summary_of(const std::filesystem::path& file) {
  std::string error;
  std::optional<analysis::RunSummary> s =
      analysis::parse_summary(read_text(file), file.string(), &error);
  if (!s) throw std::runtime_error(error);
  return *s;
}

double summary_number(const analysis::RunSummary& s, const std::string& key,
                      const std::filesystem::path& file) {
  if (const auto v = s.number(key)) return *v;
  throw std::runtime_error(file.string() + ": no number \"" + key + "\" in the summary");
}

// The rebuild counter (cumulative) of a metrics.csv's last row; -1 when it cannot be read.
long last_rebuilds(const std::filesystem::path& file) {
  std::stringstream in(read_text(file));
  std::string line, header, last;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  const int col = csv_column(split_csv_line(header), "rebuilds");
  const std::vector<std::string> f = split_csv_line(last);
  double v = -1.0;
  if (col < 0 || static_cast<std::size_t>(col) >= f.size() ||
      !parse_csv_number(f[static_cast<std::size_t>(col)], &v))
    return -1;
  return static_cast<long>(v);
}

// v at the precision printf's `format` gives it (what a bench line has always shown: timings
// are not worth 17 digits), back as a double for the JSON line; not finite stays so (null).
double printed(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return std::strtod(buf, nullptr);
}

constexpr const char* kTimerKeys[] = {
    "neighbors", "contacts", "deposit", "gas", "interpolation", "integration_and_plate_friction"};

// The late phase of the paper run, reproducibly: the run itself is made once up to the start
// time into `cache` (its checkpoint.bin, several minutes; an interrupted making is continued),
// and every timing resumes a copy of it through the run loop's own --resume machinery, so the
// state is bitwise the one a longer run has there. The split is the difference of the
// cumulative step timers the run loop writes into summary.json before and after.
int bench_late(const std::vector<std::string>& user_sets, const std::string& scene_file,
               const std::filesystem::path& cache, double start, long steps, int threads) {
  namespace fs = std::filesystem;
  std::vector<std::string> sets;
  if (scene_file.empty())
    sets = {"cell.width=0.07",          "cell.length=0.07",     "gas.injection_pressure=2e5",
            "run.output_interval=1e-3", "render.enabled=false", "render.movie=false"};
  sets.insert(sets.end(), user_sets.begin(), user_sets.end());
  auto scene_until = [&](double end) {
    std::vector<std::string> s = sets;
    char buf[64];
    std::snprintf(buf, sizeof buf, "run.end_time=%.17g", end);
    s.emplace_back(buf);
    return load_scene(scene_file.empty() ? std::nullopt : std::optional<fs::path>(scene_file), s);
  };
  RunOptions opt;
  opt.threads = threads;
  opt.progress = run::Progress::off;
  opt.quiet = true;
  opt.out_dir = cache;
  if (!fs::exists(cache / "checkpoint.bin")) {
    std::fprintf(stderr,
                 "aerofrac: bench coupled --late: making the checkpoint at t = %g s in %s "
                 "(once; minutes)\n",
                 start, cache.string().c_str());
    fs::create_directories(cache.parent_path().empty() ? fs::path(".") : cache.parent_path());
    run_scene(scene_until(start), opt);
  } else if (read_checkpoint(cache / "checkpoint.bin").header.time < start * (1.0 - 1e-9)) {
    // An interrupted making of the cache: continue it (bit for bit) up to the start.
    std::fprintf(stderr, "aerofrac: bench coupled --late: continuing %s up to t = %g s\n",
                 cache.string().c_str(), start);
    opt.resume = true;
    run_scene(scene_until(start), opt);
  }
  const CheckpointHeader head = read_checkpoint(cache / "checkpoint.bin").header;
  const double dt = head.time / static_cast<double>(head.step);
  // A copy: --resume takes over its folder. First 2 steps (the list restore and a warm-up),
  // whose summary is the base of the difference, then the timed steps.
  const fs::path work = cache.string() + ".work";
  fs::remove_all(work);
  fs::create_directories(work);
  for (const char* f : {"checkpoint.bin", "scene.toml", "metrics.csv"})
    fs::copy_file(cache / f, work / f);
  opt.out_dir = work;
  opt.resume = true;
  run_scene(scene_until(static_cast<double>(head.step + 2) * dt), opt);
  const fs::path base = cache.string() + ".base.json";
  fs::copy_file(work / "summary.json", base, fs::copy_options::overwrite_existing);
  const long rebuilds0 = last_rebuilds(work / "metrics.csv");
  const RunResult res =
      run_scene(scene_until(static_cast<double>(head.step + 2 + steps) * dt), opt);
  const fs::path after_file = work / "summary.json";
  const analysis::RunSummary after = summary_of(after_file), before = summary_of(base);
  auto number = [&](const std::string& key) { return summary_number(after, key, after_file); };
  const long n = res.steps - res.resumed_from_step;
  double total = 0.0;
  nlohmann::ordered_json split;
  for (const char* k : kTimerKeys) {
    const std::string key = std::string("timers_s.") + k;
    const double ms = 1e3 * (number(key) - summary_number(before, key, base)) / n;
    total += ms;
    split[k] = printed("%.3f", ms);
  }
  split["total"] = printed("%.3f", total);
  const double grains = number("grains");
  const nlohmann::ordered_json line = {
      {"bench", "coupled-late"},
      {"from", cache.string()},
      {"t0", printed("%.6g", head.time)},
      {"steps", n},
      {"grains", std::llround(grains)},
      {"threads", max_threads()},
      {"ms_per_step", split},
      {"session_wall_ms_per_step", printed("%.3f", 1e3 * number("step_wall_s") / n)},
      {"grain_steps_per_s", printed("%.4g", grains * 1e3 / total)},
      {"rebuilds", last_rebuilds(work / "metrics.csv") - rebuilds0},
      {"state_hash", after.text("state_hash").value_or("")}};
  std::printf("%s\n", json_line(line).c_str());
  fs::remove_all(work);
  fs::remove(base);
  return 0;
}

// Grain-only scene of the LAMMPS peer (bench/lammps/).
void register_bench_grains(CLI::App* bench, int& exit_code) {
  auto* grains = bench->add_subcommand("grains", "Grain-only scene of the LAMMPS peer");
  struct Args {
    std::string scene = "dense";
    long grains = 200000;
    long steps = 2000;
    long warmup = 200;
    int threads = 0;
    std::string data;
  };
  auto a = std::make_shared<Args>();
  grains->add_option("--scene", a->scene, "loose | dense")
      ->check(CLI::IsMember({"loose", "dense"}));
  grains->add_option("--grains", a->grains, "Number of grains (sets the box side)")
      ->check(CLI::Range(100L, 100000000L));
  grains->add_option("--steps", a->steps, "Timed steps")->check(CLI::Range(1L, 100000000L));
  grains->add_option("--warmup", a->warmup, "Untimed steps first")
      ->check(CLI::Range(0L, 100000000L));
  grains->add_option("--threads", a->threads, "OpenMP threads")
      ->check(CLI::Range(1, af::kMaxThreads));
  grains->add_option(
      "--data", a->data,
      "Dense scene from the peer's LAMMPS data file (in.dense_prep's dense_L.data): both codes "
      "start from the same state; --grains is then the file's");
  grains->callback([a, &exit_code] {
    set_threads(a->threads);
    if (!a->data.empty() && a->scene != "dense") {
      std::fprintf(stderr, "aerofrac: bench grains --data: only with --scene dense\n");
      exit_code = 2;
      return;
    }
    std::optional<BenchScene> made;
    try {
      made.emplace(a->data.empty() ? make_bench_scene(a->scene, a->grains, 12345)
                                   : read_lammps_dense(a->data));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "aerofrac: bench grains: %s\n", e.what());
      exit_code = 2;
      return;
    }
    BenchScene& s = *made;
    auto step = [&] {
      s.system.prepare();
      s.system.compute_forces();
      s.system.kick_drift(s.dt);
    };
    for (long i = 0; i < a->warmup; ++i) step();
    s.system.prepare();  // the neighbour list, which --warmup 0 has not built yet
    const double z = s.system.contacts_per_grain();
    const double ke0 = s.system.kinetic_energy();
    const long rebuilds0 = s.system.rebuilds();
    const double t0 = omp_get_wtime();
    for (long i = 0; i < a->steps; ++i) step();
    const double wall = omp_get_wtime() - t0;
    const std::size_t n = s.system.store().size();
    const nlohmann::ordered_json line = {
        {"bench", "grains"},
        {"scene", a->data.empty() ? a->scene : std::string("dense-peer-data")},
        {"grains", n},
        {"steps", a->steps},
        {"threads", max_threads()},
        {"box", {printed("%.6g", s.box_width), printed("%.6g", s.box_length)}},
        {"contacts_per_grain", printed("%.3f", z)},
        {"kinetic_energy", {printed("%.3g", ke0), printed("%.3g", s.system.kinetic_energy())}},
        {"rebuilds", s.system.rebuilds() - rebuilds0},
        {"wall_s", printed("%.4f", wall)},
        {"grain_steps_per_s", printed("%.4g", static_cast<double>(n) * a->steps / wall)}};
    std::printf("%s\n", json_line(line).c_str());
    exit_code = 0;
  });
}

// Gas stencil against the machine's memory bandwidth, measured in the same run.
void register_bench_gas(CLI::App* bench, int& exit_code) {
  auto* gas =
      bench->add_subcommand("gas", "Explicit stencil vs a STREAM triad; implicit solve time");
  struct GasArgs {
    int n = 167;  // the paper grid: 7 cm / (3 x 140 um)
    int threads = 0;
    int repeats = 5;
  };
  auto ga = std::make_shared<GasArgs>();
  gas->add_option("--cells", ga->n, "Grid cells per side (167 = the paper grid)")
      ->check(CLI::Range(4, 20000));
  gas->add_option("--threads", ga->threads, "OpenMP threads")
      ->check(CLI::Range(1, af::kMaxThreads));
  gas->add_option("--repeats", ga->repeats, "Repeats (the median is reported)")
      ->check(CLI::Range(1, 100));
  gas->callback([ga, &exit_code] {
    set_threads(ga->threads);
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    // STREAM triad a = b + s c on arrays far larger than the caches; 24 bytes an element.
    const std::size_t m = 20'000'000;
    std::vector<double> a(m), b(m, 1.0), c(m, 2.0);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < m; ++i) a[i] = 0.0;
    std::vector<double> triad;
    for (int r = 0; r < ga->repeats; ++r) {
      const double t0 = omp_get_wtime();
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < m; ++i) a[i] = b[i] + 3.0 * c[i];
      triad.push_back(24.0 * m / (omp_get_wtime() - t0));
    }
    const double stream = median(triad);
    // Explicit stencil on the paper grid, uniform packing, air at full overpressure.
    const int n = ga->n;
    const double dx = 4.2e-4;
    GasParams gp{18e-3, 70e-6, 1e-6 / 12.0, 1e-3, false};
    GasBoundary bc{1e5, 2e5, 0.0, true, true};
    MediumFields med;
    med.rho_s = Field2D(n, n, dx, dx, 0.42);
    med.ux = Field2D(n, n, dx, dx);
    med.uy = Field2D(n, n, dx, dx);
    // A fracture: the open-gap cap along a channel, as in a real run.
    for (int j = 0; j < n / 2; ++j) med.rho_s(n / 2, j) = 0.0;
    auto ex = make_explicit_solver(n, n, dx, dx, gp, bc, 0.8);
    ex->set_medium(med.rho_s);
    const double limit = ex->explicit_limit(med);
    std::vector<double> rate;
    long substeps = 0;
    for (int r = 0; r < ga->repeats; ++r) {
      const double t0 = omp_get_wtime();
      const GasStepStats st = ex->advance(med, 0.0, 200.0 * limit);
      const double wall = omp_get_wtime() - t0;
      substeps = st.substeps;
      rate.push_back(static_cast<double>(st.substeps) * n * n / wall);
    }
    const double cups = median(rate);
    // Bytes a cell update must move at least: read P, phi, kappa, ux, uy; write and read the
    // two face fluxes; write P: 10 doubles.
    const double bytes = 80.0;
    // Implicit: one theta step of a grain-step length, as in a run (6.7e-8 s at 2e5 Pa).
    auto im = make_implicit_solver(n, n, dx, dx, gp, bc, 1.0, 1e-10);
    im->set_medium(med.rho_s);
    std::vector<double> solve;
    int iters = 0;
    for (int r = 0; r < ga->repeats; ++r) {
      const double t0 = omp_get_wtime();
      const GasStepStats st = im->advance(med, r * 6.7e-8, 6.7e-8);
      solve.push_back(omp_get_wtime() - t0);
      iters = st.iterations;
    }
    std::vector<double> solve_big;
    int iters_big = 0;
    for (int r = 0; r < ga->repeats; ++r) {
      const double t0 = omp_get_wtime();
      const GasStepStats st = im->advance(med, 1e-6 + r * 1e-5, 1e-5);
      solve_big.push_back(omp_get_wtime() - t0);
      iters_big = st.iterations;
    }
    const nlohmann::ordered_json line = {
        {"bench", "gas"},
        {"grid", {n, n}},
        {"threads", max_threads()},
        {"stream_triad_GBps", printed("%.3f", stream / 1e9)},
        {"explicit_substeps", substeps},
        {"explicit_cell_updates_per_s", printed("%.4g", cups)},
        {"explicit_GBps_at_80B", printed("%.3f", cups * bytes / 1e9)},
        {"explicit_fraction_of_triad", printed("%.3f", cups * bytes / stream)},
        {"implicit_step_s", printed("%.4g", median(solve))},
        {"implicit_iterations", iters},
        {"implicit_step_1e-5s_s", printed("%.4g", median(solve_big))},
        {"implicit_iterations_1e-5s", iters_big}};
    std::printf("%s\n", json_line(line).c_str());
    exit_code = 0;
  });
}

// The coupled step's time split on a scene (default: the paper scene, 200,000 grains), or of
// the paper run's late phase (bench_late).
void register_bench_coupled(CLI::App* bench, int& exit_code) {
  auto* coupled = bench->add_subcommand("coupled", "Time split of the coupled step");
  struct CoupledArgs {
    std::string scene;
    std::vector<std::string> sets;
    long steps = 200;
    int threads = 0;
    bool late = false;
    std::string cache = "build/late-cache/PI200kPa_2ms";
    double late_start = 2e-3;
  };
  auto ca = std::make_shared<CoupledArgs>();
  coupled->add_option("scene", ca->scene, "Scene (default configs/paper/PI200kPa.toml's numbers)");
  coupled->add_option("--set", ca->sets, "Override a scene key")->take_all();
  coupled->add_option("--steps", ca->steps, "Timed steps")->check(CLI::Range(1L, 100000000L));
  coupled->add_option("--threads", ca->threads, "OpenMP threads")
      ->check(CLI::Range(1, af::kMaxThreads));
  coupled->add_flag("--late", ca->late,
                    "Time the late phase: resume the run's checkpoint at --late-start (made once "
                    "into --cache, minutes) for --steps steps");
  coupled->add_option("--cache", ca->cache, "Folder of the cached late-phase run (--late)");
  coupled->add_option("--late-start", ca->late_start, "Simulated time of the cached checkpoint (s)")
      ->check(CLI::PositiveNumber);
  coupled->callback([ca, &exit_code] {
    set_threads(ca->threads);
    if (ca->late) {
      try {
        exit_code =
            bench_late(ca->sets, ca->scene, ca->cache, ca->late_start, ca->steps, ca->threads);
      } catch (const SceneError& e) {
        std::fprintf(stderr, "aerofrac: %s\n", e.what());
        exit_code = 2;
      } catch (const CheckpointError& e) {  // e.g. a cache of another scene: bad input
        std::fprintf(stderr, "aerofrac: bench coupled --late: %s\n", e.what());
        exit_code = 2;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "aerofrac: bench coupled --late: %s\n", e.what());
        exit_code = 1;
      }
      return;
    }
    SceneDef sc;
    try {
      std::vector<std::string> sets = {"cell.width=0.07", "cell.length=0.07",
                                       "render.enabled=false"};
      if (!ca->scene.empty()) sets.clear();
      sets.insert(sets.end(), ca->sets.begin(), ca->sets.end());
      sc = load_scene(
          ca->scene.empty() ? std::nullopt : std::optional<std::filesystem::path>(ca->scene), sets);
    } catch (const SceneError& e) {
      std::fprintf(stderr, "aerofrac: %s\n", e.what());
      exit_code = 2;
      return;
    }
    Simulation sim(sc);
    // Let the gap open first: the split of a fracturing packing, not of one at rest.
    for (int k = 0; k < 100; ++k) sim.step();
    const StepTimers t0 = sim.timers();
    const double w0 = omp_get_wtime();
    for (long k = 0; k < ca->steps; ++k) sim.step();
    const double wall = omp_get_wtime() - w0;
    const StepTimers t1 = sim.timers();
    const std::size_t n = sim.info().grains;
    auto ms = [&](double a, double b) { return printed("%.3f", 1e3 * (b - a) / ca->steps); };
    const nlohmann::ordered_json split = {
        {"neighbors", ms(t0.neighbors, t1.neighbors)},
        {"contacts", ms(t0.contacts, t1.contacts)},
        {"deposit", ms(t0.deposit, t1.deposit)},
        {"gas", ms(t0.gas, t1.gas)},
        {"interpolation", ms(t0.interpolation, t1.interpolation)},
        {"integration_and_plate_friction", ms(t0.integration, t1.integration)},
        {"total", printed("%.3f", 1e3 * wall / ca->steps)}};
    const nlohmann::ordered_json line = {
        {"bench", "coupled"},
        {"grains", n},
        {"grid", {sim.info().nx, sim.info().ny}},
        {"threads", max_threads()},
        {"solver", sc.gas.solver},
        {"ms_per_step", split},
        {"grain_steps_per_s", printed("%.4g", static_cast<double>(n) * ca->steps / wall)}};
    std::printf("%s\n", json_line(line).c_str());
    exit_code = 0;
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
