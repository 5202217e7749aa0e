#pragma once
// io/ may include core/ only. LAMMPS text formats, SI units (LAMMPS `units si`), 2D
// (`dimension 2`: z = 0, the z box straddles 0):
// - a `dump custom` trajectory (read by OVITO and by LAMMPS's `read_dump`), one block per
//   output: ITEM: TIME (s), ITEM: TIMESTEP (the step), the box, and per grain
//   `id type x y z radius vx vy vz ffx ffy ffz fc contacts ppar` (id 1-based; ff the fluid
//   force, named so that OVITO does not take it for the total force; fc the sum of the contact
//   force magnitudes, ppar the plate-friction stress P_par in Pa);
// - a data file for `read_data` (atom_style sphere): `id type diameter density x y z` with
//   velocities. LAMMPS computes a sphere's mass from its density as 4/3 pi r^3 density, so the
//   density written is mass / (4/3 pi r^3): the masses LAMMPS reads are ours. A disk stands for
//   a column across the gap h, so that is rho_m h / (2 r); the header's comment says so.
#include <filesystem>
#include <string>

#include "io/grain_frame.hpp"

namespace af {

// One dump block as text (append blocks for a trajectory).
std::string lammps_dump_block(const GrainFrame& frame);
// The whole data file as text.
std::string lammps_data_file(const GrainFrame& frame);

}  // namespace af
