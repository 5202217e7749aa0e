#pragma once
// io/ may include core/ only. One output's grains as plain arrays, in id order: what the grain
// dumps hold and what the exporters (VTK, LAMMPS) write. Filled by the run layer from the
// simulation; io/ knows nothing of the simulation itself.
#include <cstdint>
#include <string>
#include <vector>

namespace af {

struct GrainFrame {
  std::int64_t step = 0;
  double time = 0.0;              // s
  double width = 0.0;             // m, the cell's x extent
  double length = 0.0;            // m, its y extent (inlet at y = 0)
  double gap = 0.0;               // m, the plate separation h
  std::vector<std::uint32_t> id;  // original grain index (0-based)
  std::vector<double> x, y;       // m
  std::vector<double> radius;     // m
  std::vector<double> mass;       // kg
  std::vector<double> vx, vy;     // m/s
  std::vector<double> ffx, ffy;   // N, fluid force
  // N, the total force of the step that led to this frame, m (v(n+1/2) - v(n-1/2)) / dt: the
  // contacts, the walls, the gas and the plate friction together. NaN where the velocities before
  // that step are not known (a frame made from a checkpoint, a dump of format version 1).
  std::vector<double> fx, fy;
  std::vector<double> contact_force;    // N, sum of the magnitudes of the contact forces (|F_I|)
  std::vector<std::uint32_t> contacts;  // grain-grain and grain-wall contacts
  std::vector<double> p_par;            // Pa, the in-plane granular stress of the plate friction

  std::size_t size() const { return x.size(); }
  // Throws std::runtime_error naming the first array whose length is not size().
  void check_sizes(const std::string& what) const;
};

}  // namespace af
