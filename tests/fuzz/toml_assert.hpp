#pragma once
// Force-included into the fuzzer build (scripts/fuzz-scene). toml++ 3.3.0 checks internal
// preconditions with TOML_ASSERT_ASSUME, and malformed input breaks several of them (the
// fuzzer's first findings, kept in tests/fuzz/corpus/crash-toml*):
//  - parse_key() entered at a character that cannot start a key: "[\0", "[[[1]]]", "[[="
//    (upstream marzer/tomlplusplus#301, fixed after 3.3.0);
//  - parse_value() entered at a value terminator: "a = [}";
//  - parse_time() entered at a non-digit: "seed = 1979-05-27T:20".
// aerofrac links Debian's libtomlplusplus.so, built with NDEBUG by g++: there these checks are
// TOML_ASSUME, which is nothing on g++ (no __builtin_assume), and the parser goes on to report a
// normal parse error. The fuzzer does the same: a failed toml++ assertion is reported once per
// place and the parse continues, under ASan and UBSan, so what the fuzzer finds is what the
// release build would do wrong (memory errors, undefined behaviour, crashes, wrong results).
#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>
#include <string>

inline void af_fuzz_toml_assert(const char* expr, const char* file, int line) {
  static std::mutex m;
  static std::set<std::string> seen;
  std::lock_guard<std::mutex> lock(m);
  if (seen.insert(std::string(file) + ":" + std::to_string(line)).second)
    std::fprintf(
        stderr,
        "fuzz: toml++ precondition failed at %s:%d: %s (continuing, as the release build does)\n",
        file, line, expr);
}
#define TOML_ASSERT(expr) \
  ((expr) ? static_cast<void>(0) : af_fuzz_toml_assert(#expr, __FILE__, __LINE__))
