#include "tradeoff/ladder.hpp"

#include <fmt/format.h>

#include "scene/presets.hpp"
#include "setup/setup.hpp"

namespace af::tradeoff {

RungSettings resolve_rung(const Rung& rung, const std::vector<std::string>& base,
                          const SceneDef& s0) {
  RungSettings r;
  r.sets = base;
  // Before the base keys, so that the user's --set still wins over the preset.
  if (rung.change == Rung::Change::preset)
    for (const auto& p : preset_overrides(rung.preset)) r.sets.insert(r.sets.begin(), p);
  r.sets.insert(r.sets.end(), rung.keys.begin(), rung.keys.end());
  const double w0 = resolve_scene(s0).gas.kernel_width, d0 = s0.grains.diameter;
  switch (rung.change) {
    case Rung::Change::perturb:
      r.perturb = rung.factor * d0;
      break;
    case Rung::Change::diameter:
      r.sets.push_back(fmt::format("grains.diameter={:.9g}", rung.factor * d0));
      break;
    case Rung::Change::dx_of_kernel:
      r.sets.push_back(fmt::format("gas.dx={:.9g}", w0 / rung.factor));
      break;
    case Rung::Change::kernel_width:
      r.sets.push_back(fmt::format("gas.kernel_width={:.9g}", rung.factor * d0));
      break;
    case Rung::Change::none:
    case Rung::Change::preset:
      break;
  }
  return r;
}

std::vector<Rung> ladder() {
  using C = Rung::Change;
  const std::string n20 = "grains.steps_per_contact=20";
  return {
      {"reference",
       "n = 40 steps per contact, explicit gas every step",
       {"grains.steps_per_contact=40"}},
      {"finer", "n = 80 (convergence check of the reference)", {"grains.steps_per_contact=80"}},
      {"perturbed",
       "the reference, every grain moved by 1e-9 d at t = 0 (the chaos floor)",
       {"grains.steps_per_contact=40"},
       C::perturb,
       1e-9},
      {"n20", "n = 20 (the default)", {n20}},
      // The fast numerics path (docs/numerics.md): the same physics in another order.
      {"fast_path",
       "n = 20, numerics.path = \"fast\" (each contact pair added to both grains)",
       {n20, "numerics.path=\"fast\""}},
      {"n10", "n = 10", {"grains.steps_per_contact=10"}},
      {"n5", "n = 5", {"grains.steps_per_contact=5"}},
      {"gas_every_5", "n = 20, gas every 5 grain steps", {n20, "gas.update_interval=5"}},
      {"gas_every_20", "n = 20, gas every 20 grain steps", {n20, "gas.update_interval=20"}},
      {"implicit", "n = 20, implicit gas (theta = 1)", {n20, "gas.solver=\"implicit\""}},
      {"implicit_every_10",
       "n = 20, implicit gas every 10 steps",
       {n20, "gas.solver=\"implicit\"", "gas.update_interval=10"}},
      {"skin_0.5", "n = 20, Verlet skin 0.5 d", {n20, "grains.skin=0.5"}},
      {"frames_256", "n = 20, frames 256 px", {n20, "render.long_side_px=256"}},
      {"grains_x2",
       "n = 20, grains 2x the diameter (1/4 as many; dx = 3 d follows)",
       {n20},
       C::diameter,
       2},
      // The mesh and the averaging kernel (issue I). A grid coarser than the kernel is refused
      // (the cloud-in-cell deposit alone averages over dx), so the mesh rungs only refine.
      {"dx_half",
       "n = 20, gas grid dx = W/2 at the same kernel W = 3 d",
       {n20},
       C::dx_of_kernel,
       2},
      {"dx_third",
       "n = 20, gas grid dx = W/3 at the same kernel W = 3 d",
       {n20},
       C::dx_of_kernel,
       3},
      {"kernel_2d", "n = 20, kernel W = 2 d (and dx = W)", {n20}, C::kernel_width, 2},
      {"kernel_5d", "n = 20, kernel W = 5 d (and dx = W)", {n20}, C::kernel_width, 5},
      {"preset_preview", "the preview preset", {}, C::preset, 0, "preview"},
      {"preset_standard", "the standard preset", {}, C::preset, 0, "standard"},
  };
}

std::vector<std::string> rung_names() {
  std::vector<std::string> names;
  for (const Rung& r : ladder()) names.push_back(r.name);
  return names;
}

}  // namespace af::tradeoff
