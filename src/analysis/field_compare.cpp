#include "analysis/field_compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/power_law_fit.hpp"
#include "io/atomic_file.hpp"

namespace af::analysis {

namespace fs = std::filesystem;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void ErrorNorms::add(double value, double reference) {
  const double d = value - reference;
  l1 += std::abs(d);
  l2_squared += d * d;
  max = std::max(max, std::abs(d));
  ref_l1 += std::abs(reference);
  ref_l2_squared += reference * reference;
  ++count;
}

double ErrorNorms::l2() const {
  return std::sqrt(l2_squared);
}
double ErrorNorms::rel_l1() const {
  return ref_l1 > 0 ? l1 / ref_l1 : kNaN;
}
double ErrorNorms::rel_l2() const {
  return ref_l2_squared > 0 ? std::sqrt(l2_squared / ref_l2_squared) : kNaN;
}

ErrorNorms difference_norms(const std::vector<double>& a, const std::vector<double>& ref) {
  ErrorNorms n;
  for (std::size_t i = 0; i < ref.size() && i < a.size(); ++i) n.add(a[i], ref[i]);
  return n;
}

double relative_l2(const std::vector<double>& a, const std::vector<double>& ref) {
  const ErrorNorms n = difference_norms(a, ref);
  if (n.ref_l2_squared > 0) return n.rel_l2();
  return n.l2_squared > 0 ? std::numeric_limits<double>::infinity() : 0.0;
}

double sample_bilinear(const NpyArray& g, double fx, double fy) {
  const int nx = g.nx, ny = g.ny;
  const double x = std::clamp(fx * nx - 0.5, 0.0, nx - 1.0),
               y = std::clamp(fy * ny - 0.5, 0.0, ny - 1.0);
  const int i = std::min(static_cast<int>(x), nx - 2 < 0 ? 0 : nx - 2);
  const int j = std::min(static_cast<int>(y), ny - 2 < 0 ? 0 : ny - 2);
  const double ax = nx > 1 ? x - i : 0.0, ay = ny > 1 ? y - j : 0.0;
  auto v = [&](int a, int b) { return g(std::min(a, nx - 1), std::min(b, ny - 1)); };
  return (1 - ay) * ((1 - ax) * v(i, j) + ax * v(i + 1, j)) +
         ay * ((1 - ax) * v(i, j + 1) + ax * v(i + 1, j + 1));
}

std::optional<RunFields> read_run_fields(const fs::path& dir, int outputs, std::string* error) {
  RunFields f;
  auto m = read_run(dir, error);
  if (!m) return std::nullopt;
  f.metrics = std::move(*m);
  auto field = [&](const std::string& name, std::vector<NpyArray>& out) {
    const fs::path p = dir / "fields" / name;
    std::error_code ec;
    out.push_back(fs::exists(p, ec) ? read_npy(p) : NpyArray{});
  };
  try {
    for (int k = 0; k < outputs; ++k) {
      const std::string idx = fmt::format("{:05d}", k);
      field("pressure_" + idx + ".npy", f.pressure);
      field("solid_fraction_" + idx + ".npy", f.solid_fraction);
    }
  } catch (const IoError& e) {
    if (error) *error = e.what();
    return std::nullopt;
  }
  return f;
}

const std::vector<double>& tip_of(const RunData& r) {
  return r.radial ? r.tip_radius : r.tip_y;
}

std::vector<double> tip_on(const RunFields& a, const RunFields& ref) {
  std::vector<double> v;
  constexpr double kHeld = std::numeric_limits<double>::infinity();  // no time is too far out
  for (double t : ref.metrics.t) v.push_back(interpolate(a.metrics.t, tip_of(a.metrics), t, kHeld));
  return v;
}

namespace {
// The outlet row of the reference (about P0): excess pressures are taken against it.
double outlet_pressure(const NpyArray& p) {
  return p.values[static_cast<std::size_t>(p.ny - 1) * p.nx];
}
}  // namespace

std::vector<double> profile_on(const RunFields& a, const RunFields& ref) {
  std::vector<double> v;
  for (std::size_t k = 0; k < ref.pressure.size() && k < a.pressure.size(); ++k) {
    const NpyArray& pb = ref.pressure[k];
    const NpyArray& pa = a.pressure[k];
    if (pb.empty() || pa.empty()) continue;
    const double base = outlet_pressure(pb);
    if (ref.metrics.radial) {
      // Rings a cell wide about the centre, from the hole's edge to the rim (fractions of the
      // box: the hole and rim radii over 2 R).
      const double R = ref.metrics.outer_radius, h = 2.0 * R / pb.nx;
      const int rings = static_cast<int>((R - ref.metrics.hole_radius) / h);
      std::vector<double> sum(static_cast<std::size_t>(std::max(rings, 0)), 0.0);
      std::vector<double> count(sum.size(), 0.0);
      for (int j = 0; j < pb.ny; ++j)
        for (int i = 0; i < pb.nx; ++i) {
          const double r = std::hypot((i + 0.5) * h - R, (j + 0.5) * h - R);
          const int k = static_cast<int>((r - ref.metrics.hole_radius) / h);
          if (r <= ref.metrics.hole_radius || k >= rings) continue;
          sum[k] += sample_bilinear(pa, (i + 0.5) / pb.nx, (j + 0.5) / pb.ny) - base;
          count[k] += 1.0;
        }
      for (std::size_t k = 0; k < sum.size(); ++k)
        if (count[k] > 0.0) v.push_back(sum[k] / count[k]);
      continue;
    }
    for (int j = 0; j < pb.ny; ++j) {
      double sum = 0;
      for (int i = 0; i < pb.nx; ++i)
        sum += sample_bilinear(pa, (i + 0.5) / pb.nx, (j + 0.5) / pb.ny) - base;
      v.push_back(sum / pb.nx);
    }
  }
  return v;
}

RunErrors compare_runs(const RunFields& a, const RunFields& b) {
  RunErrors e;
  e.tip = relative_l2(tip_on(a, b), tip_of(b.metrics));
  for (double v : a.metrics.mass_balance) e.balance = std::max(e.balance, std::abs(v));
  // Fields at every output time, sampled on the reference grid. The pressure error is on P - P0.
  ErrorNorms p, rho;
  const std::size_t outputs = std::min(a.pressure.size(), b.pressure.size());
  for (std::size_t k = 0; k < outputs; ++k) {
    const NpyArray &pa = a.pressure[k], &pb = b.pressure[k];
    const NpyArray &sa = a.solid_fraction[k], &sb = b.solid_fraction[k];
    if (pa.empty() || pb.empty() || sa.empty() || sb.empty()) continue;
    const double base = outlet_pressure(pb);
    for (int j = 0; j < pb.ny; ++j)
      for (int i = 0; i < pb.nx; ++i) {
        const double fx = (i + 0.5) / pb.nx, fy = (j + 0.5) / pb.ny;
        p.add(sample_bilinear(pa, fx, fy) - base, pb(i, j) - base);
        rho.add(sample_bilinear(sa, fx, fy), sb(i, j));
      }
  }
  e.pressure = p.rel_l2();
  e.solid_fraction = rho.rel_l1();
  return e;
}

}  // namespace af::analysis
