#pragma once
// analysis/ may include core/ and its own headers only.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/field2d.hpp"

namespace af::analysis {

// How the far end of the inlet-connected region is placed inside its farthest cell.
enum class TipEdge {
  // Linear interpolation of solid_fraction along y between the centre of the farthest cell of
  // the region and the centre of the cell beyond it, at the threshold crossing. Y_t then grows
  // continuously as cells cross the threshold, instead of in steps of dy, which matters at early
  // times when the tip is only a few cells long.
  interpolated,
  // The far edge of the farthest cell: (j_max + 1) dy.
  cell_edge,
};

// The low-density region connected to the inlet and how far it reaches.
struct TipRegion {
  int j_max = -1;                // farthest row of the region; -1 when the region is empty
  std::size_t cells = 0;         // number of cells in the region
  double tip_y = 0.0;            // m, Y_t
  std::vector<std::uint8_t> in;  // per cell (row-major, as the field): 1 inside the region
};

// The fingers of the region where they cross a band of rows: on each row j in [j_begin, j_end),
// the runs of region cells along x are the fingers it crosses; `count` is their mean number per
// row and `width` their mean width (m: region cells x dx / runs, over the rows that cross any).
// A spectral <k> mixes finger spacing with finger width; these keep the two apart.
struct FingerRows {
  double count = 0.0;  // fingers per row
  double width = 0.0;  // m
  int rows = 0;        // rows of the band that cross the region
};
FingerRows finger_rows(const TipRegion& region, int nx, double dx, int j_begin, int j_end);
// The band the run's metrics use: the outer half of the region short of its tip, rows from
// Y_t / 2 to 0.9 Y_t, where the fingers are and the open gap at the inlet is not.
FingerRows finger_rows_outer_half(const TipRegion& region, const Field2D& field);

// Flood fill (4-connected, iterative) from every cell of the inlet row j = 0 with
// solid_fraction < threshold, over cells with solid_fraction < threshold. NaN cells never count.
// Works on any resolution: the run loop passes the gas grid's rho_s, a finer field works as is.
// When the region reaches the outlet row, Y_t = L = ny dy.
TipRegion inlet_region(const Field2D& solid_fraction, double threshold,
                       TipEdge edge = TipEdge::interpolated);

// The most advanced finger tip Y_t (m): the distance from the inlet of the farthest point of the
// low-density region (solid_fraction < threshold) connected to the inlet row. 0 when none.
double tip_position(const Field2D& solid_fraction, double threshold,
                    TipEdge edge = TipEdge::interpolated);

// The rows from the inlet to the tip, [0, j_end), that FingerSpectrum::k_mean should see:
// j_end = j_max + 1 of inlet_region, 0 when there is no region.
inline int rows_to_tip(const TipRegion& r) {
  return r.j_max + 1;
}

// <k> = sum k S(k) / sum S(k) (the paper's Eq. 4), S the mean over rows of the power spectrum of
// the density along x (row mean removed, k = 0 left out), k = 2 pi m / (nx dx) in rad/m for
// m = 1 .. nx/2. S is the one-sided power spectrum: |X_m|^2 counted twice for 0 < m < nx/2 (the
// m and -m bins of the full spectrum) and once at the Nyquist bin m = nx/2, so that <k> is the
// mean |k| of the full two-sided spectrum. FFTW plans (FFTW_ESTIMATE: the same plan, hence the
// same bits, every time) are made once per object and reused.
class FingerSpectrum {
 public:
  explicit FingerSpectrum(int nx);
  ~FingerSpectrum();
  FingerSpectrum(const FingerSpectrum&) = delete;
  FingerSpectrum& operator=(const FingerSpectrum&) = delete;

  // Rows j in [j_begin, j_end) count (clamped to [0, ny)). Returns 0 when the rows hold no
  // variation or the range is empty. Throws std::invalid_argument when density.nx != nx.
  double k_mean(const Field2D& density, int j_begin, int j_end);
  // <k> and the peak of the same S(k): k_peak = 2 pi m* / (nx dx) with m* the bin of largest
  // power (the lowest such m on a tie). The peak follows the finger spacing alone; <k> also
  // takes the harmonics of narrow fingers. Both 0 where k_mean returns 0.
  struct Stats {
    double k_mean = 0.0, k_peak = 0.0;  // rad/m
  };
  Stats stats(const Field2D& density, int j_begin, int j_end);

  int nx() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace af::analysis
