#pragma once
// io/ may include core/ only. VTK XML files for ParaView (and VTK's own readers): grains as
// PolyData points (.vtp) with their radius, velocity, forces, contacts and P_par; fields as
// ImageData (.vti) with origin and spacing (cell data: the fields are cell-centred); and a .pvd
// collection that gives each file its time. Binary, appended raw, little-endian, UInt64
// headers: compact and exact (every double as computed).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/field2d.hpp"
#include "io/grain_frame.hpp"

namespace af {

// Every grain a vertex at (x, y, 0); point data: id, radius (m), mass (kg), velocity (m/s, 3
// components), fluid_force (N, 3), contact_force (N), contacts, P_par (Pa).
void write_vtp(const std::filesystem::path& path, const GrainFrame& frame);

// Named cell-centred fields of one grid, all nx x ny of spacing dx, dy, the grid's corner at
// the origin (the cell's corner at the inlet: x = 0, y = 0).
void write_vti(const std::filesystem::path& path,
               const std::vector<std::pair<std::string, const Field2D*>>& fields, double time);

// A time series: (time in s, file name relative to the .pvd) per entry.
void write_pvd(const std::filesystem::path& path,
               const std::vector<std::pair<double, std::string>>& entries);

}  // namespace af
