#include "run/preflight.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "render/layout.hpp"
#include "scene/scene_parser.hpp"

namespace af::run {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;
constexpr double kBytesPerGrain = 1.1e3;       // measured 1.03 KB
constexpr double kBytesPerCellExplicit = 460;  // measured 0.41 KB
constexpr double kBytesPerCellImplicit = 700;  // measured 0.62 KB (matrix, factor, CG vectors)
constexpr double kBase = 60 * kMiB;            // measured 53 MB with no frames
constexpr double kRenderer1024 = 50 * kMiB;    // measured 44 MB at 1024 px

std::string size_text(double bytes) {
  if (bytes >= 1024 * kMiB) return fmt::format("{:.3g} GB", bytes / (1024 * kMiB));
  return fmt::format("{:.3g} MB", bytes / kMiB);
}

}  // namespace

double MemoryEstimate::address_space() const {
  return resident() + (render ? 350 * kMiB : 100 * kMiB);
}

MemoryEstimate estimate_memory(const SceneSetup& setup) {
  const SceneDef& s = setup.def;
  MemoryEstimate m;
  m.grains = setup.grains.expected_count * kBytesPerGrain;
  // The grid exists even with gas off (the analysis deposits rho_s on it).
  const bool implicit = setup.gas.on() && setup.gas.implicit();
  m.grid = setup.grid.cell_count * (implicit ? kBytesPerCellImplicit : kBytesPerCellExplicit);
  m.render = s.render.enabled;
  if (m.render) {
    const double f = static_cast<double>(s.render.long_side_px) / 1024.0;
    m.renderer = kRenderer1024 * std::max(0.25, f * f);
  }
  m.base = kBase;
  return m;
}

MemoryLimits memory_limits() {
  MemoryLimits l;
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (f >> key >> kb >> unit)
    if (key == "MemAvailable:") {
      l.available = kb * 1024.0;
      break;
    }
  rlimit r{};
  if (::getrlimit(RLIMIT_AS, &r) == 0 && r.rlim_cur != RLIM_INFINITY)
    l.address_space = static_cast<double>(r.rlim_cur);
  return l;
}

void preflight(const SceneSetup& setup, const MemoryLimits& lim) {
  const SceneDef& s = setup.def;
  const MemoryEstimate m = estimate_memory(setup);
  const std::string parts =
      fmt::format("grains {}, gas grid {}, frames {}, program {}", size_text(m.grains),
                  size_text(m.grid), size_text(m.renderer), size_text(m.base));
  // Leave a tenth of what is free to the rest of the machine.
  if (lim.available > 0 && m.resident() > 0.9 * lim.available)
    throw SceneError(fmt::format(
        "this scene needs about {} of memory ({}); {} is available here: use a smaller cell "
        "(cell.width, cell.length), larger grains (grains.diameter) or a coarser grid (gas.dx)",
        size_text(m.resident()), parts, size_text(lim.available)));
  if (lim.address_space > 0 && m.address_space() > lim.address_space)
    throw SceneError(fmt::format(
        "this scene needs about {} of address space ({}, and the renderer's and threads' "
        "mappings); the limit here (ulimit -v) is {}",
        size_text(m.address_space()), parts, size_text(lim.address_space)));
  if (s.render.enabled) {
    try {
      (void)render::frame_layout(s.cell.width, s.cell.length, s.render.long_side_px);
    } catch (const std::invalid_argument& e) {
      throw SceneError(fmt::format(
          "key 'render.long_side_px' = {}: the {} x {} m cell does not fit a frame ({}); "
          "raise render.long_side_px, use a less elongated cell, or set render.enabled = false",
          s.render.long_side_px, s.cell.width, s.cell.length, e.what()));
    }
  }
}

}  // namespace af::run
