#pragma once
// io/ may include core/ only. The grain dump: one file per output (RUN/grains/grains_NNNNN.afg),
// every grain's state at that output in a compact binary form, read back by `aerofrac export`
// and by `run --from`.
//
// Layout (little-endian, as written by this machine; the endian marker refuses others):
//   offset  size  field
//        0     8  magic "\x89" "AFGRN\n\0"
//        8     4  format version (2; version 1 lacks fx, fy)
//       12     4  endian marker 0x01020304
//       16     8  grain count n
//       24     8  step (int64)
//       32     8  time (float64, s)
//       40    24  cell width, length, gap (float64, m)
//       64     8  FNV-1a 64 of the arrays that follow
//       72     .  arrays of n values each, in this order: id (uint32), x, y, radius, mass, vx, vy,
//                 ffx, ffy, fx, fy, contact_force (float64), contacts (uint32), p_par (float64)
#include <filesystem>

#include "io/grain_frame.hpp"

namespace af {

// Written through write_file_atomic (temporary name, rename).
void write_grain_dump(const std::filesystem::path& path, const GrainFrame& frame);
// Throws std::runtime_error naming the file and what is wrong (truncated, corrupt, foreign).
GrainFrame read_grain_dump(const std::filesystem::path& path);
// The same from the file's bytes (`name` in the messages): what `run --from` and the fuzzer read.
GrainFrame parse_grain_dump(std::string_view bytes, const std::string& name);

}  // namespace af
