#pragma once
// What each fuzz target checks of one input, shared by the libFuzzer targets (scripts/fuzz, which
// abort on a finding) and the corpus replay (reliability.FuzzCorpus.*, which fails the test).
// Each returns "" when the input was handled as it must be, else what went wrong.
#include <cmath>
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
#include "io/grain_files.hpp"
#include "run/checkpoint_state.hpp"
#include "run/start_grains.hpp"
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

// The 4 mm cell the start-file and payload targets check grains against (the repro scene of
// issue R: tiny.toml).
inline SceneDef fuzz_cell_scene() {
  return load_scene(std::nullopt, {"cell.width=0.004", "cell.length=0.004"});
}

// The payload target's input: the payload of a checkpoint (behind its header), through the
// decoder every reader of a checkpoint runs (decode_run_state: run --resume, run --from, export)
// and, when it decodes, the grains a run --from or a resumed --from run is built from
// (start_from_state). Only a CheckpointError may refuse it; a decoded state's grain arrays must
// all have the ids' length (issue R 1: they once did not, and the readers indexed past them).
// Read as each format version the readers take (4, then 3: version 3 has no STRT section).
inline std::string check_payload_input(std::string_view in) {
  Simulation::State st;
  run::LoopState loop;
  bool decoded = false;
  for (const std::uint32_t version : {kCheckpointVersion, kOldestCheckpointVersion}) {
    try {
      run::decode_run_state(in, "fuzz.bin", st, loop, version);
      decoded = true;
      break;
    } catch (const CheckpointError& e) {
      if (std::string(e.what()).rfind("fuzz.bin: ", 0) != 0) return "a refusal that names no file";
    } catch (const std::exception& e) {
      return std::string("the payload decoder threw a non-CheckpointError: ") + e.what();
    }
  }
  if (!decoded) return "";
  const GrainStore& g = st.grains;
  const std::vector<double>& volume = st.volume;
  for (const std::vector<double>* v : {&g.x, &g.y, &g.vx, &g.vy, &g.radius, &g.mass, &volume})
    if (v->size() != g.id.size()) return "decoded grain arrays of unequal length";
  try {
    const StartGrains s = run::start_from_state(st, fuzz_cell_scene(), "fuzz.bin");
    if (s.grains.size() != g.id.size()) return "start_from_state lost or made grains";
  } catch (const SceneError&) {
  } catch (const std::exception& e) {
    return std::string("start_from_state threw a non-SceneError: ") + e.what();
  }
  return "";
}

// The start-file target's input: a file `run --from` reads. Its first byte picks the name it
// is read under (a .csv, a .data, or no extension: the content decides), then the kind is told
// from name and content as `run --from` tells it, and the file goes through every reader and
// check of run/start_grains (start_grains_of) on the 4 mm cell. Only a SceneError may refuse
// it, with a message a terminal can print (one line of printable ASCII, at most 2,000 bytes); an
// accepted file's grains are finite, inside the cell and of positive radius.
inline std::string check_grain_file_input(std::string_view in) {
  const char* names[] = {"fuzz.csv", "fuzz.data", "fuzz"};
  const std::string name = names[in.empty() ? 0 : static_cast<unsigned char>(in[0]) % 3];
  const std::string bytes(in.empty() ? in : in.substr(1));
  const SceneDef scene = fuzz_cell_scene();
  try {
    const std::string kind = grain_file_kind(name, bytes);
    const StartGrains s = run::start_grains_of(scene, name, kind, bytes);
    const GrainStore& g = s.grains;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (!(g.radius[i] > 0.0) || !(g.x[i] >= 0.0 && g.x[i] <= scene.cell.width) ||
          !(g.y[i] >= 0.0 && g.y[i] <= scene.cell.length) || !std::isfinite(g.vx[i]) ||
          !std::isfinite(g.vy[i]))
        return "an accepted grain with a bad radius, position or velocity";
  } catch (const SceneError& e) {
    return check_message(e.what());
  } catch (const std::exception& e) {
    return std::string("not a SceneError: ") + e.what();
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
