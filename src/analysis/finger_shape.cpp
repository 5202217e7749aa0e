#include "analysis/finger_shape.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

namespace af::analysis {
namespace {

// The ring of 8 neighbours in Zhang and Suen's order: N, NE, E, SE, S, SW, W, NW (N is j + 1,
// away from the inlet; the order only has to go round).
constexpr std::array<int, 8> kDi = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr std::array<int, 8> kDj = {1, 1, 0, -1, -1, -1, 0, 1};

struct Grid {
  const std::vector<std::uint8_t>& m;
  int nx, ny;
  bool at(int i, int j) const {
    return i >= 0 && i < nx && j >= 0 && j < ny && m[static_cast<std::size_t>(j) * nx + i];
  }
  std::array<bool, 8> ring(int i, int j) const {
    std::array<bool, 8> r{};
    for (int k = 0; k < 8; ++k) r[k] = at(i + kDi[k], j + kDj[k]);
    return r;
  }
};

int set_count(const std::array<bool, 8>& r) {
  return static_cast<int>(std::count(r.begin(), r.end(), true));
}

// Clear-to-set changes going once round the ring.
int crossings(const std::array<bool, 8>& r) {
  int n = 0;
  for (int k = 0; k < 8; ++k) n += !r[k] && r[(k + 1) % 8];
  return n;
}

}  // namespace

int gap_rows(const std::vector<std::uint8_t>& mask, int nx, int ny) {
  int j = 0;
  for (; j < ny; ++j) {
    const std::uint8_t* row = mask.data() + static_cast<std::size_t>(j) * nx;
    const long set = std::count_if(row, row + nx, [](std::uint8_t v) { return v != 0; });
    if (2 * set < nx) break;
  }
  return j;
}

void fill_small_holes(std::vector<std::uint8_t>& mask, int nx, int ny, long max_cells) {
  std::vector<std::uint8_t> seen(mask.size(), 0);
  std::vector<std::size_t> stack, component;
  for (std::size_t start = 0; start < mask.size(); ++start) {
    if (mask[start] || seen[start]) continue;
    // One clear component, 4-connected, with an explicit stack.
    component.clear();
    bool edge = false;
    seen[start] = 1;
    stack.push_back(start);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      component.push_back(c);
      const int i = static_cast<int>(c % nx), j = static_cast<int>(c / nx);
      edge = edge || i == 0 || j == 0 || i == nx - 1 || j == ny - 1;
      const std::pair<int, int> next[] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (auto [ii, jj] : next) {
        if (ii < 0 || ii >= nx || jj < 0 || jj >= ny) continue;
        const std::size_t n = static_cast<std::size_t>(jj) * nx + ii;
        if (!mask[n] && !seen[n]) seen[n] = 1, stack.push_back(n);
      }
    }
    if (!edge && static_cast<long>(component.size()) <= max_cells)
      for (std::size_t c : component) mask[c] = 1;
  }
}

void thin(std::vector<std::uint8_t>& mask, int nx, int ny) {
  std::vector<std::size_t> remove;
  for (bool changed = true; changed;) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      const Grid g{mask, nx, ny};
      remove.clear();
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          if (!g.at(i, j)) continue;
          const std::array<bool, 8> r = g.ring(i, j);
          const int b = set_count(r);
          if (b < 2 || b > 6 || crossings(r) != 1) continue;
          // r[0] N (P2), r[2] E (P4), r[4] S (P6), r[6] W (P8).
          const bool keep = pass == 0 ? (r[0] && r[2] && r[4]) || (r[2] && r[4] && r[6])
                                      : (r[0] && r[2] && r[6]) || (r[0] && r[4] && r[6]);
          if (!keep) remove.push_back(static_cast<std::size_t>(j) * nx + i);
        }
      for (std::size_t c : remove) mask[c] = 0;
      changed = changed || !remove.empty();
    }
  }
}

void prune_spurs(std::vector<std::uint8_t>& skeleton, int nx, int ny, double max_len) {
  const Grid g{skeleton, nx, ny};
  std::vector<std::size_t> erase, path;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (!g.at(i, j) || set_count(g.ring(i, j)) != 1) continue;
      // Walk from the end point along cells of two neighbours until a junction.
      path.clear();
      int ci = i, cj = j, pi = -1, pj = -1;
      double len = 0.0;
      bool spur = false;
      while (len < max_len) {
        const std::array<bool, 8> r = g.ring(ci, cj);
        if (!path.empty() && crossings(r) >= 3) {
          spur = true;  // reached a junction: the path before it is the spur
          break;
        }
        path.push_back(static_cast<std::size_t>(cj) * nx + ci);
        // The next cell: a set neighbour other than where we came from, axial ones first.
        int best = -1;
        for (int k : {0, 2, 4, 6, 1, 3, 5, 7}) {
          const int ni = ci + kDi[k], nj = cj + kDj[k];
          if (!r[k] || (ni == pi && nj == pj)) continue;
          if (std::find(path.begin(), path.end(), static_cast<std::size_t>(nj) * nx + ni) !=
              path.end())
            continue;
          best = k;
          break;
        }
        if (best < 0) break;  // an isolated segment: not a spur of anything
        pi = ci, pj = cj;
        ci += kDi[best], cj += kDj[best];
        len += (kDi[best] != 0 && kDj[best] != 0) ? std::sqrt(2.0) : 1.0;
      }
      if (spur) erase.insert(erase.end(), path.begin(), path.end());
    }
  for (std::size_t c : erase) skeleton[c] = 0;
}

int junctions(const std::vector<std::uint8_t>& skeleton, int nx, int ny, int j_begin) {
  const Grid g{skeleton, nx, ny};
  std::vector<std::uint8_t> junction(skeleton.size(), 0);
  for (int j = std::max(j_begin, 0); j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (g.at(i, j) && crossings(g.ring(i, j)) >= 3)
        junction[static_cast<std::size_t>(j) * nx + i] = 1;
  // Clusters of 8-adjacent junction cells are one junction.
  int count = 0;
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < junction.size(); ++start) {
    if (junction[start] != 1) continue;
    ++count;
    junction[start] = 2;
    stack.push_back(start);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      const int i = static_cast<int>(c % nx), j = static_cast<int>(c / nx);
      for (int k = 0; k < 8; ++k) {
        const int ii = i + kDi[k], jj = j + kDj[k];
        if (ii < 0 || ii >= nx || jj < 0 || jj >= ny) continue;
        const std::size_t n = static_cast<std::size_t>(jj) * nx + ii;
        if (junction[n] == 1) junction[n] = 2, stack.push_back(n);
      }
    }
  }
  return count;
}

double skeleton_length(const std::vector<std::uint8_t>& skeleton, int nx, int ny, double dx,
                       double dy, int j_begin) {
  const Grid g{skeleton, nx, ny};
  const double diag = std::hypot(dx, dy);
  double len = 0.0;
  for (int j = std::max(j_begin, 0); j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (!g.at(i, j)) continue;
      // Each link once: to E and N, and to NE and NW where no axial corner joins the two.
      if (g.at(i + 1, j)) len += dx;
      if (g.at(i, j + 1)) len += dy;
      if (g.at(i + 1, j + 1) && !g.at(i + 1, j) && !g.at(i, j + 1)) len += diag;
      if (g.at(i - 1, j + 1) && !g.at(i - 1, j) && !g.at(i, j + 1)) len += diag;
    }
  return len;
}

FingerShape finger_shape(const TipRegion& region, int nx, double dx, double dy,
                         double finger_width) {
  FingerShape s;
  if (region.j_max < 0 || nx <= 0 || region.in.empty()) return s;
  const int ny = static_cast<int>(region.in.size() / static_cast<std::size_t>(nx));
  std::vector<std::uint8_t> mask = region.in;
  for (std::uint8_t& v : mask) v = v != 0;
  const int gap = gap_rows(mask, nx, ny);
  s.gap_depth = gap * dy;
  const double w_cells = std::max(1.0, finger_width / dx);
  fill_small_holes(mask, nx, ny, static_cast<long>(std::floor(w_cells * w_cells)));
  thin(mask, nx, ny);
  prune_spurs(mask, nx, ny, w_cells);
  s.finger_length = skeleton_length(mask, nx, ny, dx, dy, gap);
  s.branch_points = junctions(mask, nx, ny, gap + static_cast<int>(std::ceil(finger_width / dy)));
  return s;
}

}  // namespace af::analysis
