#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <variant>

#include "grains/cell_list.hpp"
#include "grains/contact_law.hpp"
#include "grains/contacts.hpp"
#include "grains/contacts_scatter.hpp"
#include "grains/grain_store.hpp"
#include "grains/plate_friction.hpp"
#include "grains/walls.hpp"

namespace af {

struct GrainSystemDef {
  Walls walls;
  ContactLaw law;
  double skin = 0.0;      // m, Verlet skin
  bool friction = false;  // plate friction on
  PlateFriction plate;
  double body_fx = 0.0, body_fy = 0.0;  // N per grain (benchmark scenes only)
  bool sort_on_rebuild = true;          // keep grains in cell order (cache locality)
  bool sleeping = true;  // reuse the contact force of grains whose inputs are unchanged
  ContactSums sums = ContactSums::list_order;  // numerics.path: the reference or the fast loop
};

// The grains and everything the grain step needs: the store, the cell and neighbour lists, the
// contact law and the walls. One step is prepare() (rebuild lists when a grain has moved half
// the skin), compute_forces(), then kick_drift() with the forces of other components.
class GrainSystem {
 public:
  GrainSystem() = default;
  GrainSystem(GrainSystemDef def, GrainStore store);

  void prepare();
  // `side`: work of another component run beside the contact loop (compute_contact_forces).
  void compute_forces(const std::function<void()>& side = {});
  void kick_drift(double dt, const double* ext_fx = nullptr, const double* ext_fy = nullptr);

  GrainStore& store() { return g_; }
  const GrainStore& store() const { return g_; }
  const GrainSystemDef& def() const { return def_; }
  const NeighborList& neighbors() const { return nl_; }
  long rebuilds() const { return rebuilds_; }
  // Forces the next prepare() to rebuild (after the store was changed from outside).
  void invalidate() { valid_ = false; }
  // Grain-steps whose contact force was reused (sleeping) and all grain-steps, since the start.
  long long skipped() const { return skipped_; }
  long long evaluated() const { return evaluated_; }
  // Largest squared displacement of a grain since the last list build (m^2).
  double max_move2() const { return max_move2_; }

  // Checkpoint restore: after the store (in its saved order, with x_ref/y_ref) was put back,
  // rebuilds the cell and neighbour lists from x_ref/y_ref without re-sorting, which gives the
  // very lists the saved run had (a list build is a pure function of the positions at build
  // time), and sets the rebuild counter. The next prepare() decides as the saved run would.
  void restore_lists(long rebuild_count);

  // Diagnostics (not in the hot path).
  double kinetic_energy() const;
  double elastic_energy() const;      // the law's energy over grain pairs and wall contacts
  double max_overlap_rel() const;     // worst overlap / pair's mean diameter
  double contacts_per_grain() const;  // grain-grain contacts counted at both grains / N
  std::uint64_t state_hash() const;   // x, y, vx, vy of every grain, in id order

 private:
  void rebuild();
  void fill_damping();
  GrainSystemDef def_;
  GrainStore g_;
  CellList cells_;
  NeighborList nl_;
  GrainStore sort_scratch_;  // rebuild's gather target, swapped with the store's arrays
  PairScratch pair_;         // per-entry pair forces of the pair-once loop (contacts.hpp)
  ScatterScratch scatter_;   // the pair-scatter loop's sums (contacts_scatter.hpp)
  double r_max_ = 0.0;
  double max_move2_ = 0.0;
  // Sleeping: quiet_[i] = 1 when grain i's position and velocity are bitwise what they were at
  // the previous force evaluation (at rest before and after the last kick).
  std::vector<std::uint8_t> quiet_;
  std::vector<std::uint8_t> keep_;  // per step: the grains whose stored force is kept
  SleepTest sleep_;
  bool forces_fresh_ = false;  // the stored forces belong to the current list and order
  long long skipped_ = 0, evaluated_ = 0;
  bool valid_ = false;
  long rebuilds_ = 0;
};

}  // namespace af
