// Scenes a machine cannot run are refused before anything is written (issue M items 13-15):
// exit 2, a message saying what the scene needs and what there is, and no run folder.
#include <sys/wait.h>

#include <cstdlib>

#include "cli_util.hpp"

namespace af::test {
namespace {

void expect_refused(const Outcome& o, const fs::path& out, const std::string& message) {
  EXPECT_EQ(o.code, 2) << o.out;
  EXPECT_NE(o.out.find(message), std::string::npos) << o.out;
  EXPECT_FALSE(fs::exists(out)) << "the refused run wrote " << out;
}

TEST(Preflight, ASceneWithoutGrainsIsRefused) {
  TempDir d;
  const Outcome o =
      run(cat(tiny("1e-4"), {"--set", "grains.rho_s0=1e-9", "--out", d / "run"}), d / "log");
  expect_refused(o, d / "run", "key 'grains.rho_s0': the 0.003 x 0.003 m cell holds no grain");
}

TEST(Preflight, AGridLargerThanTheMachineIsRefusedWithItsSize) {
  TempDir d;
  const Outcome o = run(
      {"run", "--set", "cell.width=10", "--set", "cell.length=10", "--set", "grains.diameter=1e-5",
       "--set", "gas.dx=1e-5", "--set", "grains.rho_s0=1e-9", "--out", (d / "run").string()},
      d / "log");
  // No grain at this solid fraction is refused first; with grains it is the grid's memory.
  EXPECT_EQ(o.code, 2) << o.out;
  const Outcome m = run({"run", "--set", "cell.width=3", "--set", "cell.length=3", "--set",
                         "gas.dx=1.4e-4", "--out", (d / "run").string()},
                        d / "log2");
  expect_refused(m, d / "run", "of memory (grains ");
  EXPECT_NE(m.out.find("is available here"), std::string::npos) << m.out;
}

TEST(Preflight, AnAddressSpaceLimitBelowTheRunsNeedIsRefused) {
  if (kUnderAsan) GTEST_SKIP() << "AddressSanitizer's shadow memory needs more than any such limit";
  TempDir d;
  std::string cmd = "ulimit -v 250000 && exec " + aerofrac_bin();
  for (const auto& a : tiny("1e-4", {"--out", (d / "run").string()})) cmd += " '" + a + "'";
  cmd += " > " + (d / "log").string() + " 2>&1";
  const int status = std::system(("sh -c \"" + cmd + "\"").c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = read_file(d / "log");
  expect_refused(o, d / "run", "of address space");
  EXPECT_NE(o.out.find("the limit here (ulimit -v) is 244 MB"), std::string::npos) << o.out;
}

TEST(Preflight, ACellTooThinForItsFrameIsRefusedUpFront) {
  TempDir d;
  const Outcome o =
      run({"run", "--set", "cell.width=0.0004", "--set", "cell.length=0.07", "--set",
           "gas.dx=1.4e-4", "--set", "run.end_time=1e-6", "--out", (d / "run").string()},
          d / "log");
  expect_refused(o, d / "run", "key 'render.long_side_px' = 1024: the 0.0004 x 0.07 m cell");
  // Without frames the same strip runs.
  const Outcome r = run({"run", "--set", "cell.width=0.0004", "--set", "cell.length=0.07", "--set",
                         "gas.dx=1.4e-4", "--set", "run.end_time=1e-6", "--set",
                         "render.enabled=false", "--out", (d / "run").string()},
                        d / "log2");
  EXPECT_EQ(r.code, 0) << r.out;
}

}  // namespace
}  // namespace af::test
