// libFuzzer target for the scene parser (scripts/fuzz-scene builds and runs it with clang).
// The input is a scene file; lines starting with "!" are taken out of it and passed as
// --set overrides instead (e.g. "!gas.p0=abc"), so the override path is fuzzed too.
// A valid scene must also survive its resolved round trip. Anything but success or a
// SceneError (another exception, a crash, a sanitizer report) is a finding.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene_parser.hpp"

namespace {

// Known finding, now handled by the scene parser itself: Debian's toml++ 3.3.0 reaches
// __builtin_unreachable() for some non-ASCII code points outside comments (upstream
// marzer/tomlplusplus#190, #295). load_scene_text refuses such text before toml++ sees it, so
// those inputs (tests/fuzz/corpus/crash-toml190-*, crash-toml295-*) now end in a SceneError.

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  std::string text;
  std::vector<std::string> sets;
  std::size_t at = 0;
  while (at <= in.size()) {
    std::size_t end = in.find('\n', at);
    if (end == std::string::npos) end = in.size();
    const std::string line = in.substr(at, end - at);
    if (!line.empty() && line[0] == '!')
      sets.push_back(line.substr(1));
    else
      text += line + (end < in.size() ? "\n" : "");
    at = end + 1;
  }
  try {
    const af::SceneDef d = af::load_scene_text(text, "fuzz.toml", sets);
    const std::string resolved = af::resolved_scene_toml(d);
    const af::SceneDef back = af::load_scene_text(resolved, "resolved.toml");
    if (af::resolved_scene_toml(back) != resolved) std::abort();  // round trip must be exact
  } catch (const af::SceneError&) {
  }
  return 0;
}
