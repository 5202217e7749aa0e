// summary.json from a known state: every key docs/guide/run-folder.md and the tools read, with its
// value.
#include <gtest/gtest.h>

#include <cctype>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/version.hpp"
#include "run/summary.hpp"

namespace af::run {
namespace {

RunSummary known_summary() {
  RunSummary s;
  s.steps = 1234, s.sim_time = 1.5e-3, s.wall_s = 12.3456, s.step_wall_s = 10.25;
  s.grain_steps_per_s = 1.23456e6, s.threads = 2;
  s.state_hash = 0x1a0599ea4f436f51ULL, s.gas_hash = 0xabcdefULL;
  s.final_tip_y = 0.0125, s.resumed_from_step = 600, s.wall_s_earlier_sessions = 2.0;
  s.stop_reason = "tip_stall", s.tip_last_grew_at_s = 1.25e-3;
  s.info.grains = 900, s.info.dt = 1.1e-7, s.info.contact_time = 2.2e-6, s.info.stiffness = 1e4;
  s.info.kernel_width = 3e-4;
  s.info.packing.area_fraction = 0.8123456, s.info.packing.worst_overlap_rel = 0.012;
  s.info.packing.iterations = 37;
  s.info.rho_s_mean = 0.55, s.info.rho_s_fluctuation = 0.0432,
  s.info.rho_s_fluctuation_interior = 0.021;
  s.info.nx = 13, s.info.ny = 40, s.info.dx = 3e-4, s.info.dy = 3.1e-4;
  s.timers = {1.0, 2.5, 0.125, 3.0, 0.5, 0.75};
  s.sleeping_skipped_fraction = 0.25;
  return s;
}

// The keys of an object, in the order they are written.
std::vector<std::string> keys_of(const nlohmann::ordered_json& j) {
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  return keys;
}

TEST(Summary, EveryKeyHasTheValueOfTheState) {
  const std::string js = summary_json(known_summary());
  EXPECT_EQ(js.front(), '{');
  EXPECT_EQ(js.substr(js.size() - 2), "}\n");
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(js);
  // Counts are JSON integers, hashes hex strings, the rest numbers as the state holds them.
  for (const char* k : {"steps", "threads", "grains", "resumed_from_step"})
    EXPECT_TRUE(j.at(k).is_number_integer()) << k << " in\n" << js;
  EXPECT_EQ(j.at("steps"), 1234);
  EXPECT_EQ(j.at("sim_time_s"), 1.5e-3);
  EXPECT_EQ(j.at("wall_s"), 12.3456);
  EXPECT_EQ(j.at("step_wall_s"), 10.25);
  EXPECT_EQ(j.at("grain_steps_per_s"), 1.23456e6);
  EXPECT_EQ(j.at("threads"), 2);
  EXPECT_EQ(j.at("state_hash"), "1a0599ea4f436f51");
  EXPECT_EQ(j.at("gas_hash"), "0000000000abcdef");
  EXPECT_EQ(j.at("grains"), 900);
  EXPECT_EQ(j.at("dt"), 1.1e-7);
  EXPECT_EQ(j.at("contact_time"), 2.2e-6);
  EXPECT_EQ(j.at("stiffness"), 1e4);
  EXPECT_EQ(j.at("final_tip_y"), 0.0125);
  EXPECT_EQ(j.at("resumed_from_step"), 600);
  EXPECT_EQ(j.at("wall_s_earlier_sessions"), 2.0);
  EXPECT_EQ(j.at("stop"),
            nlohmann::ordered_json::parse(R"({"reason": "tip_stall", "time_s": 0.0015, )"
                                          R"("tip_last_grew_at_s": 0.00125})"));
  EXPECT_EQ(j.at("kernel_width"), 3e-4);
  EXPECT_EQ(j.at("packing"), nlohmann::ordered_json::parse(
                                 R"({"area_fraction": 0.8123456, "rho_s_mean": 0.55, )"
                                 R"("worst_overlap_rel": 0.012, "rho_s_fluctuation": 0.0432, )"
                                 R"("rho_s_fluctuation_interior": 0.021, "iterations": 37})"));
  EXPECT_TRUE(j.at("packing").at("iterations").is_number_integer());
  EXPECT_EQ(j.at("grid"),
            nlohmann::ordered_json::parse(R"({"nx": 13, "ny": 40, "dx": 0.0003, "dy": 0.00031, )"
                                          R"("origin": [0.0, 0.0]})"));
  EXPECT_TRUE(j.at("grid").at("nx").is_number_integer());
  EXPECT_EQ(j.at("timers_s"), nlohmann::ordered_json::parse(
                                  R"({"neighbors": 1.0, "contacts": 2.5, "deposit": 0.125, )"
                                  R"("gas": 3.0, "interpolation": 0.5, )"
                                  R"("integration_and_plate_friction": 0.75})"));
  EXPECT_EQ(j.at("sleeping_skipped_fraction"), 0.25);
  EXPECT_EQ(j.at("warnings"), nlohmann::ordered_json::array());
  EXPECT_TRUE(j.at("from").is_null());  // a generated packing
}

// summary.json is JSON whatever the run held: a number that is not finite is null (not `nan`
// or `inf`), a string with a quote, a newline and invalid UTF-8 reads back (each invalid byte
// as U+FFFD), and the keys keep the order of docs/guide/run-folder.md.
TEST(Summary, IsJsonWithNonFiniteNumbersAndOddStrings) {
  RunSummary s = known_summary();
  s.final_tip_y = std::numeric_limits<double>::quiet_NaN();
  s.grain_steps_per_s = std::numeric_limits<double>::infinity();
  s.info.packing.worst_overlap_rel = -std::numeric_limits<double>::infinity();
  const std::string odd = "say \"hi\"\nthen \xff\xfe stop";
  const std::string back = "say \"hi\"\nthen \xef\xbf\xbd\xef\xbf\xbd stop";
  s.warnings = {odd, "plain"};
  s.from_path = odd, s.from_kind = "csv", s.from_hash = "0123456789abcdef";
  const std::string js = summary_json(s);
  nlohmann::ordered_json j;
  ASSERT_NO_THROW(j = nlohmann::ordered_json::parse(js)) << js;
  EXPECT_TRUE(j.at("final_tip_y").is_null()) << js;
  EXPECT_TRUE(j.at("grain_steps_per_s").is_null()) << js;
  EXPECT_TRUE(j.at("packing").at("worst_overlap_rel").is_null()) << js;
  EXPECT_EQ(j.at("warnings"), nlohmann::ordered_json::array({back, "plain"}));
  const nlohmann::ordered_json from = {
      {"path", back}, {"kind", "csv"}, {"fnv1a64", "0123456789abcdef"}};
  EXPECT_EQ(j.at("from"), from);
  EXPECT_EQ(keys_of(j), (std::vector<std::string>{
                            "aerofrac",    "warnings",          "from",
                            "steps",       "sim_time_s",        "wall_s",
                            "step_wall_s", "grain_steps_per_s", "threads",
                            "state_hash",  "gas_hash",          "grains",
                            "dt",          "contact_time",      "stiffness",
                            "final_tip_y", "resumed_from_step", "wall_s_earlier_sessions",
                            "stop",        "kernel_width",      "packing",
                            "grid",        "timers_s",          "sleeping_skipped_fraction"}));
  EXPECT_EQ(keys_of(j.at("from")), (std::vector<std::string>{"path", "kind", "fnv1a64"}));
  EXPECT_EQ(keys_of(j.at("stop")),
            (std::vector<std::string>{"reason", "time_s", "tip_last_grew_at_s"}));
  EXPECT_EQ(keys_of(j.at("aerofrac")),
            (std::vector<std::string>{"version", "commit", "build", "libraries"}));
}

// The provenance: version, commit, build flags, and the libraries compiled against, each a
// version string; the whole summary is valid JSON.
TEST(Summary, RecordsWhatBuiltIt) {
  const nlohmann::json j = nlohmann::json::parse(summary_json(known_summary()));
  const nlohmann::json& a = j.at("aerofrac");
  EXPECT_EQ(a.at("version"), version());
  EXPECT_EQ(a.at("commit"), commit());
  EXPECT_NE(a.at("build").get<std::string>().find("-march"), std::string::npos);
  const nlohmann::json& lib = a.at("libraries");
  for (const char* name :
       {"fmt", "nlohmann_json", "eigen", "tomlplusplus", "libpng", "cli11", "freetype", "osmesa"}) {
    ASSERT_TRUE(lib.contains(name)) << name << " in " << lib.dump();
    const std::string v = lib.at(name);
    EXPECT_TRUE(v.size() >= 5 && std::isdigit(static_cast<unsigned char>(v[0])) &&
                v.find('.') != std::string::npos)
        << name << " = " << v;
  }
  EXPECT_EQ(lib.at("fftw").get<std::string>().rfind("fftw-3.", 0), 0u) << lib.dump();
  EXPECT_EQ(nlohmann::json::parse(provenance_object().dump()), a);
}

TEST(Summary, AFreshRunSaysSoAndEndsAtItsEndTime) {
  RunSummary s = known_summary();
  s.resumed_from_step = -1, s.stop_reason = "end_time";
  const std::string js = summary_json(s);
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j.at("resumed_from_step"), -1) << js;
  EXPECT_EQ(j.at("stop").at("reason"), "end_time") << js;
}

}  // namespace
}  // namespace af::run
