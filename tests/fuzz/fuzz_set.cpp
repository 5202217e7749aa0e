// libFuzzer target for the command line's --set values (scripts/fuzz set): the input is one or
// more key=value arguments separated by NUL bytes (a command line cannot hold NUL), loaded as
// `run` loads them, on the built-in default scene. Any byte may be in a key or a value: newlines,
// control characters, 5 MB. A finding: a crash, another exception than SceneError, a control
// character taken into the scene, an error message that is long or not printable one-line ASCII.
#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return af::fuzz::report(
      af::fuzz::check_set_input(std::string_view(reinterpret_cast<const char*>(data), size)));
}
