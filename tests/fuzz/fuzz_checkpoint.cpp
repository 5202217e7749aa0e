// libFuzzer target for the checkpoint reader (scripts/fuzz checkpoint): the input is the bytes of
// a RUN/checkpoint.bin. The run loop's payload decoder lives in the aerofrac executable, not in
// a library, so what is fuzzed is parse_checkpoint (read_checkpoint's check of the file's bytes)
// and the bounds-checked ByteReader the decoder reads with, on the input made consistent (the
// checksums recomputed) so that the fuzzer gets past them. A finding: a crash, a sanitizer report,
// an exception other than CheckpointError, a consistent checkpoint refused.
#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return af::fuzz::report(af::fuzz::check_checkpoint_input(
      std::string_view(reinterpret_cast<const char*>(data), size)));
}
