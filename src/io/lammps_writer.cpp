#include "io/lammps_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace af {
namespace {

// The z box of a 2D LAMMPS system must contain z = 0; make it as thick as the largest grain.
double z_half(const GrainFrame& f) {
  double r = 0.0;
  for (double v : f.radius) r = std::max(r, v);
  return r > 0.0 ? 2.0 * r : 1e-3;
}

void line(std::string& s, const char* fmt, auto... v) {
  char b[512];
  const int n = std::snprintf(b, sizeof b, fmt, v...);
  s.append(b, static_cast<std::size_t>(std::min<int>(n, sizeof b - 1)));
}

}  // namespace

std::string lammps_dump_block(const GrainFrame& f) {
  f.check_sizes("LAMMPS dump");
  std::string s;
  s.reserve(160 * f.size() + 512);
  const double z = z_half(f);
  // TIME before TIMESTEP, as LAMMPS's own `dump_modify time yes` writes it (and read_dump expects).
  line(s, "ITEM: TIME\n%.17g\nITEM: TIMESTEP\n%lld\n", f.time, static_cast<long long>(f.step));
  line(s, "ITEM: NUMBER OF ATOMS\n%zu\n", f.size());
  line(s, "ITEM: BOX BOUNDS ff ff ff\n%.17g %.17g\n%.17g %.17g\n%.17g %.17g\n", 0.0, f.width, 0.0,
       f.length, -z, z);
  // fx fy fz are the total force, as LAMMPS and OVITO ("Force") read them; the fluid force has
  // its own name.
  s += "ITEM: ATOMS id type x y z radius vx vy vz fx fy fz ffx ffy ffz fc contacts ppar\n";
  for (std::size_t i = 0; i < f.size(); ++i)
    line(s, "%u 1 %.17g %.17g 0 %.17g %.17g %.17g 0 %.17g %.17g 0 %.17g %.17g 0 %.17g %u %.17g\n",
         f.id[i] + 1, f.x[i], f.y[i], f.radius[i], f.vx[i], f.vy[i], f.fx[i], f.fy[i], f.ffx[i],
         f.ffy[i], f.contact_force[i], f.contacts[i], f.p_par[i]);
  return s;
}

std::string lammps_data_file(const GrainFrame& f) {
  f.check_sizes("LAMMPS data file");
  std::string s;
  s.reserve(120 * f.size() + 512);
  const double z = z_half(f);
  line(s, "aerofrac grains at t = %.17g s (step %lld), SI units, 2D\n", f.time,
       static_cast<long long>(f.step));
  // The density column surprises a LAMMPS user (16,000-19,000 kg/m^3 for glass): say what it is.
  line(s,
       "# Atoms' density (kg/m^3) is mass / (4/3 pi r^3), so that LAMMPS's masses are aerofrac's:\n"
       "# each disk stands for a column of grains across the %.6g m gap, mass = rho_m 2/3 pi r^2 "
       "h,\n"
       "# so the column is rho_m h / (2 r), not the grains' material density rho_m.\n\n",
       f.gap);
  line(s, "%zu atoms\n1 atom types\n\n", f.size());
  line(s, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n", 0.0, f.width, 0.0,
       f.length, -z, z);
  s += "Atoms # sphere\n\n";
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double r = f.radius[i];
    const double density = f.mass[i] / (4.0 / 3.0 * M_PI * r * r * r);
    line(s, "%u 1 %.17g %.17g %.17g %.17g 0\n", f.id[i] + 1, 2.0 * r, density, f.x[i], f.y[i]);
  }
  s += "\nVelocities\n\n";
  for (std::size_t i = 0; i < f.size(); ++i)
    line(s, "%u %.17g %.17g 0 0 0 0\n", f.id[i] + 1, f.vx[i], f.vy[i]);
  return s;
}

}  // namespace af
