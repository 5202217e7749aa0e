#pragma once
// analysis/ may include core/, io/ and its own headers only.
#include <string>

#include "analysis/run_data.hpp"

namespace af::analysis {

// Whether a run fingers, from its metrics alone.
//
// A fingering packing opens thin channels from the inlet and leaves most of every row closed;
// a packing pushed off the inlet as a block opens a gap across the whole cell, with broad lobes
// ahead of it (the paper's cell at P_I = 50 kPa). The measure is the gap's share of the open
// region's reach, gap_depth / Y_t (metrics.csv, analysis/finger_shape.hpp), taken as its median
// over the rows of the run's growth: Y_t at least a tenth of its largest value and not yet nine
// tenths of it (the start, when a tip a few cells long is all gap, and the arrest, when the tips
// stop and the gap deepens, are left out). At kPushedGapFraction or more the run is `pushed`.
// docs/regimes.md gives the runs this threshold sits between.
enum class FingeringKind { fingers, pushed, unknown };
inline constexpr double kPushedGapFraction = 0.4;
inline constexpr int kMinFingeringRows = 3;

struct FingeringClass {
  FingeringKind kind = FingeringKind::unknown;
  double gap_fraction = 0.0;  // the median of gap_depth / Y_t; 0 when unknown
  int rows = 0;               // rows it is the median of
  std::string reason;         // why unknown: the column missing, too few rows
};

FingeringClass classify_fingering(const RunData& r);

// "fingers", "pushed", "unknown".
const char* fingering_name(FingeringKind k);

}  // namespace af::analysis
