#include "run/checkpoint_state.hpp"

#include "core/hash.hpp"
#include "io/checkpoint.hpp"
#include "run/metrics_row.hpp"
#include "scene/scene_parser.hpp"

namespace af::run {
namespace {

void put_field(ByteWriter& w, const Field2D& f) {
  w.put<std::int32_t>(f.nx), w.put<std::int32_t>(f.ny), w.put(f.dx), w.put(f.dy);
  w.put_vector(f.data);
}

Field2D get_field(ByteReader& r) {
  Field2D f;
  f.nx = r.get<std::int32_t>(), f.ny = r.get<std::int32_t>();
  f.dx = r.get<double>(), f.dy = r.get<double>();
  f.data = r.get_vector<double>();
  if (f.nx < 0 || f.ny < 0 || f.data.size() != static_cast<std::size_t>(f.nx) * f.ny)
    r.fail("a field's size does not match its grid");
  return f;
}

void put_loop(ByteWriter& w, const LoopState& l) {
  w.tag("LOOP");
  w.put(l.output_index), w.put(l.next_output), w.put(l.last_output_step);
  w.put(l.tip), w.put(l.mass0), w.put(l.wall_s);
  w.put<std::uint8_t>(l.dump_fields ? 1 : 0);
  w.put(l.stall_tip), w.put(l.stall_since);
  w.put_string(l.metrics);
}

void get_loop(ByteReader& r, LoopState& l) {
  r.expect_tag("LOOP");
  l.output_index = r.get<std::int32_t>(), l.next_output = r.get<std::int64_t>();
  l.last_output_step = r.get<std::int64_t>();
  l.tip = r.get<double>(), l.mass0 = r.get<double>(), l.wall_s = r.get<double>();
  l.dump_fields = r.get<std::uint8_t>() != 0;
  l.stall_tip = r.get<double>(), l.stall_since = r.get<double>();
  l.metrics = r.get_string();
}

}  // namespace

LoopState initial_loop_state(MetricsTable table) {
  LoopState l;
  l.metrics = metrics_header(table);
  return l;
}

std::string encode_run_state(const Simulation::State& s, const LoopState& l) {
  ByteWriter w;
  w.tag("GRNS");
  const GrainStore& g = s.grains;
  for (const auto* v :
       {&g.x, &g.y, &g.vx, &g.vy, &g.fx, &g.fy, &g.f_el, &g.radius, &g.mass, &g.x_ref, &g.y_ref})
    w.put_vector(*v);
  w.put_vector(g.id);
  w.put<std::int64_t>(s.rebuilds);
  for (const auto* v : {&s.volume, &s.ffx, &s.ffy, &s.ax, &s.ay}) w.put_vector(*v);
  w.tag("GRID");
  for (const auto* f : {&s.gx, &s.gy, &s.medium.rho_s, &s.medium.ux, &s.medium.uy})
    put_field(w, *f);
  w.tag("GAS_");
  w.put<std::uint8_t>(s.has_gas ? 1 : 0);
  for (const auto* f : {&s.p, &s.phi, &s.kappa}) put_field(w, *f);
  w.put(s.mass_in), w.put(s.mass_out);
  w.put<std::int64_t>(s.counters.updates), w.put<std::int64_t>(s.counters.substeps);
  w.put<std::int64_t>(s.counters.iterations), w.put(s.counters.max_residual);
  w.tag("TIME");
  const StepTimers& tm = s.timers;
  for (double v : {tm.neighbors, tm.contacts, tm.deposit, tm.gas, tm.interpolation, tm.integration})
    w.put(v);
  w.put(s.t), w.put<std::int64_t>(s.steps), w.put<std::int64_t>(s.gas_until);
  put_loop(w, l);
  w.tag("STRT");
  w.put<std::uint8_t>(l.start_known ? 1 : 0);
  const PackingReport& pk = l.start.packing;
  w.put<std::uint64_t>(pk.grains), w.put(pk.area_fraction), w.put(pk.worst_overlap_rel);
  w.put<std::int32_t>(pk.iterations);
  w.put(l.start.rho_s_mean), w.put(l.start.rho_s_fluctuation);
  w.put(l.start.rho_s_fluctuation_interior);
  w.tag("END.");
  return std::move(w.bytes());
}

void decode_run_state(std::string_view payload, const std::string& name, Simulation::State& s,
                      LoopState& l, std::uint32_t version) {
  ByteReader r(payload, name);
  r.expect_tag("GRNS");
  GrainStore& g = s.grains;
  for (auto* v :
       {&g.x, &g.y, &g.vx, &g.vy, &g.fx, &g.fy, &g.f_el, &g.radius, &g.mass, &g.x_ref, &g.y_ref})
    *v = r.get_vector<double>();
  g.id = r.get_vector<std::uint32_t>();
  s.rebuilds = r.get<std::int64_t>();
  for (auto* v : {&s.volume, &s.ffx, &s.ffy, &s.ax, &s.ay}) *v = r.get_vector<double>();
  // Every reader of a state (run --from, export, resume) indexes the grain arrays by the id
  // count: arrays of unequal length are refused here, where the file is named, not later.
  const std::size_t n = g.id.size();
  for (const auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.fx, &g.fy, &g.f_el, &g.radius, &g.mass,
                        &g.x_ref, &g.y_ref, &s.volume})
    if (v->size() != n)
      r.fail("the grain arrays have unequal lengths (" + std::to_string(v->size()) + " against " +
             std::to_string(n) + " ids)");
  for (const auto* v : {&s.ffx, &s.ffy})
    if (!v->empty() && v->size() != n) r.fail("the fluid forces do not fit the grain count");
  r.expect_tag("GRID");
  for (auto* f : {&s.gx, &s.gy, &s.medium.rho_s, &s.medium.ux, &s.medium.uy}) *f = get_field(r);
  r.expect_tag("GAS_");
  s.has_gas = r.get<std::uint8_t>() != 0;
  for (auto* f : {&s.p, &s.phi, &s.kappa}) *f = get_field(r);
  s.mass_in = r.get<double>(), s.mass_out = r.get<double>();
  s.counters.updates = r.get<std::int64_t>(), s.counters.substeps = r.get<std::int64_t>();
  s.counters.iterations = r.get<std::int64_t>(), s.counters.max_residual = r.get<double>();
  r.expect_tag("TIME");
  StepTimers& tm = s.timers;
  for (double* v :
       {&tm.neighbors, &tm.contacts, &tm.deposit, &tm.gas, &tm.interpolation, &tm.integration})
    *v = r.get<double>();
  s.t = r.get<double>(), s.steps = r.get<std::int64_t>();
  s.gas_until = r.get<std::int64_t>();
  get_loop(r, l);
  l.start_known = false, l.start = {};
  if (version >= 4) {
    r.expect_tag("STRT");
    l.start_known = r.get<std::uint8_t>() != 0;
    PackingReport& pk = l.start.packing;
    pk.grains = r.get<std::uint64_t>();
    pk.area_fraction = r.get<double>(), pk.worst_overlap_rel = r.get<double>();
    pk.iterations = r.get<std::int32_t>();
    l.start.rho_s_mean = r.get<double>(), l.start.rho_s_fluctuation = r.get<double>();
    l.start.rho_s_fluctuation_interior = r.get<double>();
    if (l.start_known && pk.grains != g.id.size())
      r.fail("the start's grain count does not match the grains");
  }
  r.expect_tag("END.");
  if (!r.at_end()) r.fail("bytes after the end marker");
  if (!upgrade_metrics_table(l.metrics)) r.fail("the metrics table has another header");
  if (l.output_index < 0 || l.last_output_step > s.steps) r.fail("output counters out of range");
}

std::uint64_t checkpoint_scene_hash(const SceneDef& s) {
  SceneDef d = s;
  d.run.end_time = 1.0;
  d.run.checkpoint_interval = 0.0;
  d.run.checkpoint_wall_minutes = 0.0;
  d.run.stop_after_tip_stall = 0.0;
  d.run.tip_stall_fraction = 0.0;
  d.numerics.path = "reference";
  const std::string text = resolved_scene_toml(d);
  Hasher h;
  h.add_bytes(text.data(), text.size());
  return h.value();
}

const std::vector<std::string>& resume_changeable_keys() {
  static const std::vector<std::string> keys = {"run.end_time",
                                                "run.checkpoint_interval",
                                                "run.checkpoint_wall_minutes",
                                                "run.stop_after_tip_stall",
                                                "run.tip_stall_fraction",
                                                "numerics.path"};
  return keys;
}

bool resume_may_change(const std::string& key) {
  for (const std::string& k : resume_changeable_keys())
    if (k == key) return true;
  return false;
}

std::string resume_changeable_text() {
  const auto& k = resume_changeable_keys();
  std::string s;
  for (std::size_t i = 0; i < k.size(); ++i)
    s += (i == 0 ? "" : i + 1 == k.size() ? " and " : ", ") + k[i];
  return s;
}

}  // namespace af::run
