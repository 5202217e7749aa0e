// aerofrac tradeoff [SCENE]: speed against accuracy, measured (issue E item 2). Runs a reference
// at a converged setting, a finer check of it, and a ladder of cheaper settings of the same
// scene; compares each with the reference in Y_t(t), the pressure field and the solid fraction at
// the output times, and the gas mass balance (analysis/field_compare.hpp); writes tradeoff.csv,
// tradeoff.md, tradeoff.png and tradeoff.pdf.
#include <cmath>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "core/parallel.hpp"
#include "scene/scene_parser.hpp"
#include "tradeoff/study.hpp"

namespace af::app {
namespace {

// CLI11's PositiveNumber lets nan and inf through; a size or a time must be a real number > 0.
CLI::Validator positive_finite() {
  return CLI::Validator(
      [](std::string& text) {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size() || !std::isfinite(v) || !(v > 0))
          return "'" + clip_for_message(text) + "' is not allowed: a positive finite number";
        return std::string();
      },
      "POSITIVE");
}

}  // namespace

void register_tradeoff_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "tradeoff", "Speed against accuracy: a reference and a ladder of cheaper settings");
  auto a = std::make_shared<tradeoff::TradeoffOptions>();
  cmd->add_option("scene", a->scene, "Scene file (TOML; default: the built-in default scene)");
  cmd->add_option("--set", a->sets, "Override a scene key for every setting")->take_all();
  cmd->add_option("--out", a->out,
                  "Output folder (tradeoff.csv, tradeoff.md, tradeoff.png and .pdf, runs/)");
  cmd->add_option("--size", a->size, "Cell width and length, m (a reduced scene: fewer grains)")
      ->check(positive_finite());
  cmd->add_option("--end-time", a->end_time, "Simulated time, s")->check(positive_finite());
  cmd->add_option("--threads", a->threads, "OpenMP threads per run")
      ->check(CLI::Range(1, af::kMaxThreads));
  cmd->add_option(
         "--seeds", a->seeds,
         "Packings per setting (run.seed = 1..N, each against the reference of its seed); the bias "
         "columns need N >= 2")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--only", a->only, "Run only these settings (names from the table)")
      ->take_all()
      ->check(CLI::IsMember(tradeoff::rung_names()));
  cmd->add_flag("--replot", a->replot,
                "Draw tradeoff.gp, .png and .pdf again from --out's tradeoff.dat, running nothing");
  cmd->callback([a, &exit_code] {
    exit_code = a->replot ? tradeoff::replot(a->out) : tradeoff::Tradeoff(*a).run();
  });
}

}  // namespace af::app
