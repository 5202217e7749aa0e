#pragma once
// analysis/ may include core/ and its own headers only.
#include <memory>

#include "core/field2d.hpp"

namespace af::analysis {

// The most advanced finger tip Y_t (m): the distance from the inlet of the farthest point of the
// low-density region (solid_fraction < threshold) connected to the inlet row. 0 when none.
double tip_position(const Field2D& solid_fraction, double threshold);

// <k> = sum k S(k) / sum S(k) (the paper's Eq. 4), S the mean over rows of the power spectrum of
// the density along x (row mean removed, k = 0 left out), k in rad/m. FFTW plans are made once
// per row length and reused.
class FingerSpectrum {
 public:
  explicit FingerSpectrum(int nx);
  ~FingerSpectrum();
  FingerSpectrum(const FingerSpectrum&) = delete;
  FingerSpectrum& operator=(const FingerSpectrum&) = delete;
  // Rows j in [j_begin, j_end) count. Returns 0 when the rows hold no variation.
  double k_mean(const Field2D& density, int j_begin, int j_end);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace af::analysis
