// libFuzzer target for the checkpoint's payload decoder (scripts/fuzz payload): the input is the
// payload behind a checkpoint's header, decoded as run --resume, run --from and export decode it,
// then turned into the grains a run starts from. A finding: a crash, a sanitizer report, an
// exception other than the decoder's CheckpointError, a decoded state with grain arrays of
// unequal length. Seeds: a tiny run's payload and the crafted ones of issue R 1.
#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return af::fuzz::report(
      af::fuzz::check_payload_input(std::string_view(reinterpret_cast<const char*>(data), size)));
}
