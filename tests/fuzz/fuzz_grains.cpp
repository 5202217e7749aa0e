// libFuzzer target for the start files of `run --from` (scripts/fuzz grains): LAMMPS data files,
// grain CSVs, grain dumps and checkpoints, their kind told by name and content, through every
// reader and check a user's file goes through (run/start_grains). A finding: a crash, a sanitizer
// report, an exception other than SceneError, a message a terminal cannot print, an accepted
// grain that is not finite, inside the cell and of positive radius.
#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return af::fuzz::report(af::fuzz::check_grain_file_input(
      std::string_view(reinterpret_cast<const char*>(data), size)));
}
