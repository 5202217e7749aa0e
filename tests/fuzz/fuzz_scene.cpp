// libFuzzer target for the scene parser (scripts/fuzz scene builds and runs it with clang).
// The input is a scene file; lines starting with "!" are taken out of it and passed as
// --set overrides instead (e.g. "!gas.p0=abc"), so the override path is fuzzed too.
// A valid scene must also survive its resolved round trip. Anything but success or a
// SceneError (another exception, a crash, a sanitizer report) is a finding.
//
// Known finding, now handled by the scene parser itself: Debian's toml++ 3.3.0 reaches
// __builtin_unreachable() for some non-ASCII code points outside comments (upstream
// marzer/tomlplusplus#190, #295). load_scene_text refuses such text before toml++ sees it, so
// those inputs (tests/fuzz/corpus/crash-toml190-*, crash-toml295-*) now end in a SceneError.
#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return af::fuzz::report(
      af::fuzz::check_scene_input(std::string_view(reinterpret_cast<const char*>(data), size)));
}
