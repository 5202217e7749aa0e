// Issue R, item 2: every value a key accepts either runs sanely or is refused before anything
// is written. This walks every numeric scene key of `aerofrac keys` (from the key table itself,
// so a new key is walked too) at its bounds and at 5e-324, one key at a time on the tiny test
// scene, and asserts for each: exit 2 with the run folder untouched, or a run that goes on
// sanely (exit 0, or exit 130 where AEROFRAC_TEST_STOP_AT_STEP stops a long one after
// kStopStep steps) with only finite numbers in its metrics table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli_util.hpp"
#include "scene/scene_def.hpp"
#include "scene/scene_keys.hpp"

namespace af::test {
namespace {

constexpr int kStopStep = 150;
constexpr double kTimeoutS = 240;

struct Case {
  std::string key, value;
};

std::string text_of(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::vector<Case> bound_cases() {
  SceneDef d = default_scene_def();
  std::vector<Case> out;
  for (const SceneKey& k : scene_keys(d)) {
    if (std::holds_alternative<double*>(k.target)) {
      if (!k.min_exclusive) out.push_back({k.name, text_of(k.min)});
      out.push_back({k.name, text_of(k.max)});
      // The smallest positive double, where the key takes it.
      const double tiny = 5e-324;
      if (tiny > k.min && tiny <= k.max) out.push_back({k.name, "5e-324"});
    } else if (std::holds_alternative<int*>(k.target)) {
      out.push_back({k.name, text_of(k.min)});
      out.push_back({k.name, text_of(k.max)});
    }
  }
  return out;
}

// Every field of every row but the header is a finite number.
bool metrics_finite(const fs::path& run, std::string* bad) {
  std::istringstream in(read_file(run / "metrics.csv"));
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) {
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (end == f.c_str() || !std::isfinite(v)) {
        *bad = line;
        return false;
      }
    }
  }
  if (rows == 0) *bad = "no rows";
  return rows > 0;
}

TEST(KeyBounds, EveryNumericKeyAtItsBoundsRunsSanelyOrIsRefusedUntouched) {
  TempDir tmp;
  const std::vector<Case> cases = bound_cases();
  ASSERT_GT(cases.size(), 60u) << "the key table shrank?";
  ::setenv("AEROFRAC_TEST_STOP_AT_STEP", std::to_string(kStopStep).c_str(), 1);
  // Two at a time, one thread each: the machine has two cores.
  std::size_t next = 0;
  std::vector<std::pair<Proc, std::size_t>> running;
  int refused = 0, ran = 0;
  auto judge = [&](const Outcome& o, std::size_t i) {
    const Case& c = cases[i];
    const fs::path out = tmp / std::string("r").append(std::to_string(i));
    const std::string what = std::string(c.key).append("=").append(c.value);
    if (o.code == 2) {
      ++refused;
      EXPECT_FALSE(fs::exists(out)) << what << ": refused, but wrote " << out;
      EXPECT_NE(o.out.find("aerofrac: "), std::string::npos) << what << ": " << o.out;
      return;
    }
    ++ran;
    EXPECT_TRUE(o.code == 0 || o.code == 130)
        << what << ": exit " << o.code << ", signal " << o.signal << ": " << o.out.substr(0, 1500);
    std::string bad;
    EXPECT_TRUE(metrics_finite(out, &bad)) << what << ": metrics.csv: " << bad;
    if (o.code == 0) {
      EXPECT_TRUE(fs::exists(out / "summary.json")) << what;
    }
    if (o.code == 130) {
      EXPECT_TRUE(fs::exists(out / "checkpoint.bin")) << what;
    }
  };
  while (next < cases.size() || !running.empty()) {
    while (running.size() < 2 && next < cases.size()) {
      const fs::path out = tmp / ("r" + std::to_string(next));
      const auto args = tiny("3e-5", {"--set", cases[next].key + "=" + cases[next].value, "--out",
                                      out.string(), "--threads", "1"});
      running.emplace_back(spawn(args, tmp / ("r" + std::to_string(next) + ".log")), next);
      ++next;
    }
    // The older one first: its outcome is judged while the other runs.
    const auto [p, i] = running.front();
    running.erase(running.begin());
    judge(wait_at_most(p, kTimeoutS), i);
  }
  ::unsetenv("AEROFRAC_TEST_STOP_AT_STEP");
  std::printf("key bounds: %zu cases, %d refused, %d ran\n", cases.size(), refused, ran);
}

}  // namespace
}  // namespace af::test
