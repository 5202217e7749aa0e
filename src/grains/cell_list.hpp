#pragma once
#include <cstdint>
#include <vector>

namespace af {

// Uniform bins over [0, width] x [0, length], built by count, exclusive scan and fill with
// per-thread counts, so that each cell lists its grains in increasing index: the order never
// depends on the thread count (Cabana's count/scan/permute, without its atomics).
class CellList {
 public:
  void build(const double* x, const double* y, std::size_t n, double width, double length,
             double min_cell);
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int cell_of(double x, double y) const;
  // After the grains were reordered as members() lists them (new grain i = old members()[i],
  // passed as perm): the list build() would make of the new order, without binning again.
  // Each cell's grains are then consecutive, so members() is the identity.
  void renumber_sorted(const std::uint32_t* perm);
  // The cell of grain i at the last build.
  std::uint32_t cell(std::size_t i) const { return cell_[i]; }
  // Grains of cell c are members()[start(c) .. start(c + 1)).
  const std::vector<std::uint32_t>& members() const { return members_; }
  std::uint32_t start(int c) const { return start_[c]; }
  const std::uint32_t* starts() const { return start_.data(); }

 private:
  int nx_ = 0, ny_ = 0;
  double inv_w_ = 0, inv_h_ = 0;
  std::vector<std::uint32_t> start_, members_, cell_;
  std::vector<std::uint32_t> count_, chunk_, scratch_;  // build's scratch
};

// Full neighbour list in CSR form: every grain lists every grain j != i with
// |x_i - x_j| < r_i + r_j + skin, in cell-sweep order. With full lists each grain computes and
// writes only its own force (miniMD's compute_fullneigh): no atomics, fixed summation order.
struct NeighborList {
  std::vector<std::uint32_t> offset;  // size n + 1
  std::vector<std::uint32_t> index;
  // The same pairs once each (i < j), grouped by i in row order: pair p joins pair_i[p] and
  // pair_j[p]; grain i's are [half_offset[i], half_offset[i + 1]). slot[q]: the pair of entry q.
  std::vector<std::uint32_t> half_offset, pair_i, pair_j, slot;
  std::vector<double> pair_damping;  // per pair: its dashpot coefficient (N s/m; set by the owner)
  std::vector<std::vector<std::uint32_t>> buffers_;  // build's per-thread scratch

  void build(const CellList& cells, const double* x, const double* y, const double* r,
             std::size_t n, double skin);
  // Fills the half list from the full one (once after each build(), which counts its rows)
  // (pair_damping is sized, not set); the list is symmetric (the cut-off test is), so every entry
  // finds its pair. Count, scan, fill: the same for any thread count.
  void build_pairs();
  std::size_t pairs() const { return index.size(); }
};

}  // namespace af
