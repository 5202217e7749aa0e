#pragma once
// What each fuzz target checks of one input, shared by the libFuzzer targets (scripts/fuzz, which
// abort on a finding) and the corpus replay (reliability.FuzzCorpus.*, which fails the test).
// Each returns "" when the input was handled as it must be, else what went wrong.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/hash.hpp"
#include "io/checkpoint.hpp"
#include "scene/scene_parser.hpp"

namespace af::fuzz {

// A scene that loads must survive its resolved round trip bit for bit.
inline std::string check_round_trip(const SceneDef& d) {
  const std::string resolved = resolved_scene_toml(d);
  if (resolved_scene_toml(load_scene_text(resolved, "resolved.toml")) != resolved)
    return "the resolved scene does not read back to itself";
  return "";
}

// The scene target's input: a scene file; lines starting with "!" are taken out of it and passed
// as --set overrides instead (e.g. "!gas.p0=abc").
inline std::string check_scene_input(std::string_view in) {
  std::string text;
  std::vector<std::string> sets;
  std::size_t at = 0;
  while (at <= in.size()) {
    std::size_t end = in.find('\n', at);
    if (end == std::string_view::npos) end = in.size();
    const std::string_view line = in.substr(at, end - at);
    if (!line.empty() && line[0] == '!')
      sets.emplace_back(line.substr(1));
    else
      text += std::string(line) + (end < in.size() ? "\n" : "");
    at = end + 1;
  }
  try {
    return check_round_trip(load_scene_text(text, "fuzz.toml", sets));
  } catch (const SceneError& e) {
    return std::string(e.what()).empty() ? "a SceneError without a message" : "";
  } catch (const std::exception& e) {
    return std::string("not a SceneError: ") + e.what();
  }
}

// A message must be one line of printable ASCII and short, whatever the user typed: values are
// echoed cut to 80 characters with control bytes escaped (a 5 MB --set value, a newline).
inline std::string check_message(std::string_view m) {
  if (m.empty()) return "an error without a message";
  if (m.size() > 2000) return "an error message of " + std::to_string(m.size()) + " bytes";
  for (char c : m)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f)
      return "a control or non-ASCII byte in the message: " + clip_for_message(m, 300);
  return "";
}

// The --set target's input: --set arguments separated by NUL bytes, through load_scene (what
// `run` calls) on the built-in default scene. A value holding a control character must be
// refused, never cut short.
inline std::string check_set_input(std::string_view in) {
  std::vector<std::string> sets;
  std::size_t at = 0;
  while (at <= in.size()) {
    std::size_t end = in.find('\0', at);
    if (end == std::string_view::npos) end = in.size();
    sets.emplace_back(in.substr(at, end - at));
    at = end + 1;
  }
  try {
    const SceneDef d = load_scene(std::nullopt, sets);
    for (const auto& s : sets)
      for (char c : s)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
          return "--set " + clip_for_message(s) + " was taken despite a control character";
    return check_round_trip(d);
  } catch (const SceneError& e) {
    return check_message(e.what());
  } catch (const std::exception& e) {
    return std::string("not a SceneError: ") + e.what();
  }
}

// Walks a payload the way a decoder does, the payload's own bytes choosing each read: every read
// must stay in bounds and refuse with a CheckpointError, never allocate what is not there.
inline void walk_payload(std::string_view payload) {
  ByteReader r(payload, "fuzz.bin");
  while (!r.at_end()) {
    switch (r.get<std::uint8_t>() % 6) {
      case 0:
        (void)r.get<std::uint64_t>();
        break;
      case 1:
        (void)r.get<double>();
        break;
      case 2:
        (void)r.get_vector<double>();
        break;
      case 3:
        (void)r.get_vector<std::int32_t>(1000);
        break;
      case 4:
        (void)r.get_string();
        break;
      default:
        r.expect_tag("GRNS");
        break;
    }
  }
}

// The checkpoint target's input: the bytes of a checkpoint file. parse_checkpoint (what
// read_checkpoint runs on the file's bytes) accepts it or refuses it with a CheckpointError.
// Then the same bytes made consistent (magic, version, sizes and both checksums set to match) must
// be accepted, and their payload walked: that is the code behind the checksums, which random
// bytes never reach.
inline std::string check_checkpoint_input(std::string_view in) {
  try {
    const CheckpointHeader h = parse_checkpoint(in, "fuzz.bin");
    if (h.payload_size != in.size() - kCheckpointHeaderSize)
      return "accepted with a payload size that is not the file's";
  } catch (const CheckpointError& e) {
    if (std::string(e.what()).find("fuzz.bin: ") != 0) return "a refusal that names no file";
  } catch (const std::exception& e) {
    return std::string("not a CheckpointError: ") + e.what();
  }
  if (in.size() < kCheckpointHeaderSize) return "";
  std::string fixed(in);
  auto put = [&](std::size_t at, auto v) { std::memcpy(fixed.data() + at, &v, sizeof v); };
  auto fnv = [](std::string_view s) {
    Hasher h;
    h.add_bytes(s.data(), s.size());
    return h.value();
  };
  std::memcpy(fixed.data(), kCheckpointMagic, 8);
  put(8, kCheckpointVersion);
  put(12, std::uint32_t{0x01020304u});
  put(16, std::uint64_t{kCheckpointHeaderSize});
  put(24, std::uint64_t{fixed.size() - kCheckpointHeaderSize});
  put(32, fnv(std::string_view(fixed).substr(kCheckpointHeaderSize)));
  put(80, fnv(std::string_view(fixed).substr(0, 80)));
  try {
    (void)parse_checkpoint(fixed, "fuzz.bin");
  } catch (const std::exception& e) {
    return std::string("a consistent checkpoint was refused: ") + e.what();
  }
  try {
    walk_payload(std::string_view(fixed).substr(kCheckpointHeaderSize));
  } catch (const CheckpointError&) {
  } catch (const std::exception& e) {
    return std::string("the payload reader threw a non-CheckpointError: ") + e.what();
  }
  return "";
}

// A libFuzzer finding: the message, then abort, which libFuzzer records with the input.
inline int report(const std::string& finding) {
  if (finding.empty()) return 0;
  std::fprintf(stderr, "fuzz: %s\n", finding.c_str());
  std::abort();
}

}  // namespace af::fuzz
