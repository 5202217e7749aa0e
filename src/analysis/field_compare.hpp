#pragma once
// analysis/ may include core/, io/ and its own headers only.
//
// Comparisons of a run with a reference run (`aerofrac tradeoff`): error norms of one field or
// series against another, the tip curve on the reference's times, the width-averaged pressure
// profile, and the errors of a whole run.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/run_data.hpp"
#include "io/npy.hpp"

namespace af::analysis {

// Norms of value - reference, summed over the points added, and of the reference itself.
struct ErrorNorms {
  double l1 = 0.0;          // sum |v - r|
  double l2_squared = 0.0;  // sum (v - r)^2
  double max = 0.0;         // max |v - r|
  double ref_l1 = 0.0;      // sum |r|
  double ref_l2_squared = 0.0;
  std::size_t count = 0;

  void add(double value, double reference);
  double l2() const;
  // Relative to the reference's norm; NaN when the reference is zero everywhere.
  double rel_l1() const;
  double rel_l2() const;
};

// The norms of a - ref, element by element (sizes must match).
ErrorNorms difference_norms(const std::vector<double>& a, const std::vector<double>& ref);

// Relative L2 of a series against a reference series: sqrt(sum (a - r)^2 / sum r^2); a zero
// reference gives 0 when a equals it and infinity otherwise.
double relative_l2(const std::vector<double>& a, const std::vector<double>& ref);

// Bilinear sample of a cell-centred field at the fractional position (fx, fy) in [0, 1] of the
// cell, held at the edge cells' values beyond their centres.
double sample_bilinear(const NpyArray& g, double fx, double fy);

// What the comparisons read of one run folder: its metrics and its fields at every output.
struct RunFields {
  RunData metrics;
  std::vector<NpyArray> pressure, solid_fraction;  // per output time; empty where not written
};

// Reads RUN/metrics.csv (read_run) and RUN/fields/{pressure,solid_fraction}_NNNNN.npy for the
// outputs 0 .. outputs-1 (a missing field file leaves that output empty). nullopt and *error
// naming the file when the metrics or an existing field cannot be read.
std::optional<RunFields> read_run_fields(const std::filesystem::path& dir, int outputs,
                                         std::string* error);

// The tip in the run's own coordinate: Y_t, or a radial run's R_t.
const std::vector<double>& tip_of(const RunData& r);

// The tip of run a at the reference's output times (interpolated linearly, held at its end
// values outside its times).
std::vector<double> tip_on(const RunFields& a, const RunFields& ref);

// The width-averaged excess pressure P(y) - P0 of every output time, on the reference's rows
// (P0: the reference's outlet row), concatenated: the gas profile along the cell, which does not
// care where across it a finger is. A radial reference: the averages over rings a cell wide
// around the hole, P(r) - P0, from the hole to the rim.
std::vector<double> profile_on(const RunFields& a, const RunFields& ref);

// Pointwise errors of run a against the reference run of the same seed.
struct RunErrors {
  double tip = 0.0;             // relative L2 of Y_t on the reference's times
  double pressure = 0.0;        // relative L2 of P - P0 over all output fields; NaN without fields
  double solid_fraction = 0.0;  // relative L1 over all output fields; NaN without fields
  double balance = 0.0;         // max |mass_balance_rel| of run a
};
RunErrors compare_runs(const RunFields& a, const RunFields& ref);

}  // namespace af::analysis
