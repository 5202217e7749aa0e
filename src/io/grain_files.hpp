#pragma once
// io/ may include core/ only. The grain files `run --from` starts from, read as they come (the
// run layer checks them against the scene) and the CSV that `aerofrac export --format csv`
// writes:
// - a LAMMPS data file of atom_style sphere, as `export --format lammps-data` and LAMMPS's own
//   `write_data` write it: the Atoms section (told by its `# sphere` comment or by its 7 or 10
//   columns `id type diameter density x y z [ix iy iz]`; the diameter gives the radius, the
//   density is ignored) and the optional Velocities section (`id vx vy vz ...`), SI units;
// - a CSV whose header names at least x, y and radius (optional id, vx, vy; other columns are
//   ignored), SI units, one grain a row; blank lines and lines starting with # are skipped.
// The text readers are strict: a bad number (empty, trailing text, NaN, Inf) is an error naming
// FILE:LINE:COLUMN, never a silent 0.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>
#include "core/error.hpp"

#include "io/grain_frame.hpp"

namespace af {

// A grain file that cannot be read: the message names the file, the line (and column) and
// what is wrong.
class GrainFileError : public Error {
 public:
  explicit GrainFileError(const std::string& what) : Error(what, ExitCode::bad_input) {}
};

// Grains as a file gives them, in file order.
struct GrainTable {
  std::vector<double> x, y, radius, vx, vy;  // m, m/s (vx, vy zero when the file has none)
  std::vector<std::int64_t> id;              // the file's ids; empty when it has none
  std::vector<long> line;                    // the grain's line in a text file; empty for binary
  // A LAMMPS data file's box ("xlo xhi", "ylo yhi" lines; m), a grain dump's cell (0 to its
  // width and length); all 0 when the file has none.
  double xlo = 0.0, xhi = 0.0, ylo = 0.0, yhi = 0.0;
};

// The kind of a grains.from file ("auto" is not one): a directory is a run folder (its
// checkpoint.bin); then the magic of a grain dump or a checkpoint; a name ending .csv is a CSV;
// a text with an Atoms section a LAMMPS data file; else a CSV when its first line that is not
// blank or a comment holds a comma, a LAMMPS data file when not.
std::string grain_file_kind(const std::filesystem::path& path, std::string_view bytes);

// The largest start file read (bytes): about 10 million grains of a LAMMPS data file.
inline constexpr double kMaxGrainFileBytes = 1024.0 * 1024.0 * 1024.0;

// The bytes of a regular file (a directory, a FIFO, a device are refused without blocking; a
// file over kMaxGrainFileBytes before it is read). Throws GrainFileError naming the path.
std::string read_grain_file_bytes(const std::filesystem::path& path);

GrainTable read_lammps_data(const std::string& name, std::string_view text);
GrainTable read_grain_csv(const std::string& name, std::string_view text);

// A frame as that CSV: id,x,y,radius,vx,vy,mass,ffx,ffy,contact_force,contacts,p_par (every
// digit of each double: read back, it is the same number).
std::string grain_csv(const GrainFrame& frame);

}  // namespace af
