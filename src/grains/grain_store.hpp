#pragma once
// grains/ may include core/ only: it knows nothing of the gas (coupling/ joins the two).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace af {

// Grain state as structure of arrays. The hot arrays are what every step reads or writes; the
// cold ones are touched on neighbour-list rebuilds and at output times only (Box2D's
// b2BodyState / b2BodySim split). Grains are kept in spatial (cell) order; `id` is the grain's
// original index, so that hashes and outputs can be taken in a fixed order.
struct GrainStore {
  // hot
  std::vector<double> x, y;    // m, centre
  std::vector<double> vx, vy;  // m/s
  std::vector<double> fx, fy;  // N, contact + wall + body force of the current step
  std::vector<double> f_el;    // N, sum of the magnitudes of the elastic contact forces
  std::vector<double> radius;  // m
  std::vector<double> mass;    // kg
  // cold
  std::vector<double> x_ref, y_ref;  // positions at the last neighbour-list build
  std::vector<std::uint32_t> id;     // original index

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) {
    for (auto* v : {&x, &y, &vx, &vy, &fx, &fy, &f_el, &radius, &mass, &x_ref, &y_ref})
      v->assign(n, 0.0);
    id.resize(n);
    for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
  }
};

}  // namespace af
