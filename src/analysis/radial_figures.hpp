#pragma once
// analysis/ may include core/, io/ and its own headers only.
//
// The figures of radial runs (issue P, item 4), from their metrics tables and, for the fingers
// against radius, their last solid-fraction field (fields/, with run.dump_fields):
// - radial_tip_t: R_t(t), a curve per group (the mean over its seeds, the band their range);
// - radial_tip_pi: R_t against P_I, a point per run, at the latest time every run reached and at
//   the run's end;
// - radial_fingers_r: the number of fingers on circles of growing radius in each run's last
//   field, a group's mean over its seeds;
// - radial_dimension: the pattern's box-counting and mass-radius dimensions at the end against
//   P_I, a point per run;
// and figures.json (each run's final values, the figure list).
#include <ostream>
#include <vector>

#include "analysis/figures.hpp"
#include "analysis/run_data.hpp"

namespace af::analysis {

// The fingers on circles a gas cell apart from the hole's edge out to the tip in a radial run's
// last solid-fraction field (RUN/fields/solid_fraction_NNNNN.npy, the highest NNNNN), with the
// region rho_s < rho_s0 / 2 connected to the hole: radii (m, from the centre) and counts.
// Empty when the run has no fields.
struct FingerProfile {
  std::vector<double> r, count;
  double t = 0.0;  // s, the field's time (its fields_NNNNN.json), NaN when unknown
};
FingerProfile finger_profile(const RunData& run, double rho_s0);

// Every run must be radial (RunData::radial). Same contract as write_figures: files to
// temporary names, renamed; exit code 0, or 1 when a file could not be written or gnuplot failed.
FiguresResult write_radial_figures(const std::vector<RunData>& runs, const FiguresOptions& opt,
                                   std::ostream& log);

}  // namespace af::analysis
