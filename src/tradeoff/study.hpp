#pragma once
// The tradeoff study: a reference at a converged setting, a finer check of it, and the ladder of
// cheaper settings of the same scene, each over the seeds; every run compared with the
// reference of its seed (analysis/field_compare.hpp); tradeoff.csv, .md, .dat, .gp, .png, .pdf.
#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/field_compare.hpp"
#include "io/run_folder.hpp"
#include "scene/scene_def.hpp"
#include "tradeoff/ladder.hpp"
#include "tradeoff/report.hpp"

namespace af::tradeoff {

namespace fs = std::filesystem;
using analysis::RunFields;

// What `aerofrac tradeoff` was asked.
struct TradeoffOptions {
  std::string scene, out = "runs/tradeoff";
  std::vector<std::string> sets, only;
  double size = 0, end_time = 0;  // m, s; 0 = the scene's
  int threads = 0;
  int seeds = 1;
  bool replot = false;
};

// One tradeoff: the base scene, the seeds, the reference runs and their ensemble means.
class Tradeoff {
 public:
  explicit Tradeoff(const TradeoffOptions& a) : a_(a), out_(a.out) {}
  int run();  // the exit code

 private:
  bool setup();         // false: bad input, said, exit 2
  bool lock_folders();  // likewise
  bool wanted(const Rung& rung) const {
    return a_.only.empty() || rung.name == "reference" ||
           std::find(a_.only.begin(), a_.only.end(), rung.name) != a_.only.end();
  }
  std::string run_name(const Rung& rung, std::size_t si) const {
    return a_.seeds > 1 ? fmt::format("{}-s{}", rung.name, seeds_[si]) : rung.name;
  }
  std::optional<Row> run_rung(const Rung& rung);
  std::optional<RunFields> run_one(const Rung& rung, std::size_t si, Row& r);
  void write_report(const std::vector<Row>& rows) const;

  const TradeoffOptions& a_;
  fs::path out_;
  std::optional<fs::path> file_;
  std::vector<std::string> base_;
  SceneDef s0_;
  int outputs_ = 0;
  std::vector<std::uint64_t> seeds_;
  std::vector<std::unique_ptr<RunFolderLock>> locks_;
  std::vector<RunFields> ref_runs_;  // the reference of each seed
  // The reference's ensemble means, made once with its rung: the bias of every rung is against
  // them.
  std::vector<double> ref_tip_mean_, ref_prof_mean_;
};

}  // namespace af::tradeoff
