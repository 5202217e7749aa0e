#include "benchmarks/benchmarks.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "analysis/run_summary.hpp"
#include "benchmarks/scenes.hpp"
#include "core/parallel.hpp"
#include "coupling/simulation.hpp"
#include "gas/pressure_solver.hpp"
#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "run/run_scene.hpp"
#include "scene/scene_parser.hpp"

namespace af::benchmarks {
using run::run_scene;
using run::RunOptions;
using run::RunResult;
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

}  // namespace

// The late phase of the paper run, reproducibly: the run itself is made once up to the start
// time into `cache` (its checkpoint.bin, several minutes; an interrupted making is continued),
// and every timing resumes a copy of it through the run loop's own --resume machinery, so the
// state is bitwise the one a longer run has there. The split is the difference of the
// cumulative step timers the run loop writes into summary.json before and after.
nlohmann::ordered_json bench_late(const LateBench& b) {
  const std::vector<std::string>& user_sets = b.sets;
  const std::string& scene_file = b.scene;
  const std::filesystem::path& cache = b.cache;
  const double start = b.start;
  const long steps = b.steps;
  const int threads = b.threads;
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
  fs::remove_all(work);
  fs::remove(base);
  return line;
}

nlohmann::ordered_json bench_grains(const GrainsBench& b) {
  if (!b.data.empty() && b.scene != "dense")
    throw std::invalid_argument("--data: only with --scene dense");
  std::optional<BenchScene> made;
  try {
    made.emplace(b.data.empty() ? make_bench_scene(b.scene, b.grains, 12345)
                                : read_lammps_dense(b.data));
  } catch (const std::runtime_error& e) {  // the peer's data file: bad input
    throw std::invalid_argument(e.what());
  }
  BenchScene& s = *made;
  auto step = [&] {
    s.system.prepare();
    s.system.compute_forces();
    s.system.kick_drift(s.dt);
  };
  for (long i = 0; i < b.warmup; ++i) step();
  s.system.prepare();  // the neighbour list, which --warmup 0 has not built yet
  const double z = s.system.contacts_per_grain();
  const double ke0 = s.system.kinetic_energy();
  const long rebuilds0 = s.system.rebuilds();
  const double t0 = omp_get_wtime();
  for (long i = 0; i < b.steps; ++i) step();
  const double wall = omp_get_wtime() - t0;
  const std::size_t n = s.system.store().size();
  const nlohmann::ordered_json line = {
      {"bench", "grains"},
      {"scene", b.data.empty() ? b.scene : std::string("dense-peer-data")},
      {"grains", n},
      {"steps", b.steps},
      {"threads", max_threads()},
      {"box", {printed("%.6g", s.box_width), printed("%.6g", s.box_length)}},
      {"contacts_per_grain", printed("%.3f", z)},
      {"kinetic_energy", {printed("%.3g", ke0), printed("%.3g", s.system.kinetic_energy())}},
      {"rebuilds", s.system.rebuilds() - rebuilds0},
      {"wall_s", printed("%.4f", wall)},
      {"grain_steps_per_s", printed("%.4g", static_cast<double>(n) * b.steps / wall)}};
  return line;
}

nlohmann::ordered_json bench_gas(const GasBench& opt) {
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
  for (int r = 0; r < opt.repeats; ++r) {
    const double t0 = omp_get_wtime();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < m; ++i) a[i] = b[i] + 3.0 * c[i];
    triad.push_back(24.0 * m / (omp_get_wtime() - t0));
  }
  const double stream = median(triad);
  // Explicit stencil on the paper grid, uniform packing, air at full overpressure.
  const int n = opt.cells;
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
  for (int r = 0; r < opt.repeats; ++r) {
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
  for (int r = 0; r < opt.repeats; ++r) {
    const double t0 = omp_get_wtime();
    const GasStepStats st = im->advance(med, r * 6.7e-8, 6.7e-8);
    solve.push_back(omp_get_wtime() - t0);
    iters = st.iterations;
  }
  std::vector<double> solve_big;
  int iters_big = 0;
  for (int r = 0; r < opt.repeats; ++r) {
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
  return line;
}

nlohmann::ordered_json bench_coupled(const CoupledBench& b) {
  std::vector<std::string> sets = {"cell.width=0.07", "cell.length=0.07", "render.enabled=false"};
  if (!b.scene.empty()) sets.clear();
  sets.insert(sets.end(), b.sets.begin(), b.sets.end());
  const SceneDef sc = load_scene(
      b.scene.empty() ? std::nullopt : std::optional<std::filesystem::path>(b.scene), sets);
  Simulation sim(sc);
  // Let the gap open first: the split of a fracturing packing, not of one at rest.
  for (int k = 0; k < 100; ++k) sim.step();
  const StepTimers t0 = sim.timers();
  const double w0 = omp_get_wtime();
  for (long k = 0; k < b.steps; ++k) sim.step();
  const double wall = omp_get_wtime() - w0;
  const StepTimers t1 = sim.timers();
  const std::size_t n = sim.info().grains;
  auto ms = [&](double from, double to) { return printed("%.3f", 1e3 * (to - from) / b.steps); };
  const nlohmann::ordered_json split = {
      {"neighbors", ms(t0.neighbors, t1.neighbors)},
      {"contacts", ms(t0.contacts, t1.contacts)},
      {"deposit", ms(t0.deposit, t1.deposit)},
      {"gas", ms(t0.gas, t1.gas)},
      {"interpolation", ms(t0.interpolation, t1.interpolation)},
      {"integration_and_plate_friction", ms(t0.integration, t1.integration)},
      {"total", printed("%.3f", 1e3 * wall / b.steps)}};
  const nlohmann::ordered_json line = {
      {"bench", "coupled"},
      {"grains", n},
      {"grid", {sim.info().nx, sim.info().ny}},
      {"threads", max_threads()},
      {"solver", sc.gas.solver},
      {"ms_per_step", split},
      {"grain_steps_per_s", printed("%.4g", static_cast<double>(n) * b.steps / wall)}};
  return line;
}

}  // namespace af::benchmarks
