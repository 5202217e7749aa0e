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

// Known finding, not yet handled by the scene parser: Debian's toml++ 3.3.0 reaches
// __builtin_unreachable() (undefined behaviour) in is_non_ascii_horizontal_whitespace() for
// some non-ASCII code points outside comments (upstream marzer/tomlplusplus#190, #295; fixed by
// #305 after 3.3.0). Inputs in tests/fuzz/corpus/crash-toml190-* and crash-toml295-*. Until the
// parser refuses non-ASCII text outside comments before calling toml++, the fuzzer skips such
// inputs so that it can look for other bugs. Returns true when `s` has a byte >= 0x80 outside
// a comment (strings included: scene strings are ASCII choices).
bool non_ascii_outside_comments(std::string_view s) {
  enum { code, comment, basic, literal, ml_basic, ml_literal } st = code;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (st == comment) {
      if (c == '\n') st = code;
      continue;
    }
    if (c >= 0x80) return true;
    switch (st) {
      case code:
        if (c == '#') st = comment;
        else if (s.substr(i, 3) == "\"\"\"") st = ml_basic, i += 2;
        else if (s.substr(i, 3) == "'''") st = ml_literal, i += 2;
        else if (c == '"') st = basic;
        else if (c == '\'') st = literal;
        break;
      case basic:
      case ml_basic:
        if (c == '\\' && i + 1 < s.size() && s[i + 1] != '\n') ++i;
        else if (st == basic && (c == '"' || c == '\n')) st = code;
        else if (st == ml_basic && s.substr(i, 3) == "\"\"\"") st = code, i += 2;
        break;
      case literal:
        if (c == '\'' || c == '\n') st = code;
        break;
      case ml_literal:
        if (s.substr(i, 3) == "'''") st = code, i += 2;
        break;
      case comment:
        break;
    }
  }
  return false;
}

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
  if (non_ascii_outside_comments(text)) return -1;  // the known toml++ finding: not added
  for (const auto& s : sets)
    for (char c : s)
      if (static_cast<unsigned char>(c) >= 0x80) return -1;
  try {
    const af::SceneDef d = af::load_scene_text(text, "fuzz.toml", sets);
    const std::string resolved = af::resolved_scene_toml(d);
    const af::SceneDef back = af::load_scene_text(resolved, "resolved.toml");
    if (af::resolved_scene_toml(back) != resolved) std::abort();  // round trip must be exact
  } catch (const af::SceneError&) {
  }
  return 0;
}
