// summary.json from a known state: every key the README and the tools read, with its value.
#include <gtest/gtest.h>

#include <cctype>
#include <nlohmann/json.hpp>
#include <string>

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

TEST(Summary, EveryKeyHasTheValueOfTheState) {
  const std::string js = summary_json(known_summary());
  for (const char* kv :
       {"\"steps\": 1234,",
        "\"sim_time_s\": 0.0015,",
        "\"wall_s\": 12.346,",
        "\"step_wall_s\": 10.250,",
        "\"grain_steps_per_s\": 1.235e+06,",
        "\"threads\": 2,",
        "\"state_hash\": \"1a0599ea4f436f51\",",
        "\"gas_hash\": \"0000000000abcdef\",",
        "\"grains\": 900,",
        "\"dt\": 1.1e-07,",
        "\"contact_time\": 2.2e-06,",
        "\"stiffness\": 10000,",
        "\"final_tip_y\": 0.0125,",
        "\"resumed_from_step\": 600,",
        "\"wall_s_earlier_sessions\": 2.000,",
        "\"stop\": {\"reason\": \"tip_stall\", \"time_s\": 0.0015, \"tip_last_grew_at_s\": "
        "0.00125},",
        "\"kernel_width\": 0.0003,",
        "\"packing\": {\"area_fraction\": 0.812346, \"rho_s_mean\": 0.550000, "
        "\"worst_overlap_rel\": 0.012, \"rho_s_fluctuation\": 0.0432, "
        "\"rho_s_fluctuation_interior\": 0.021, \"iterations\": 37},",
        "\"grid\": {\"nx\": 13, \"ny\": 40, \"dx\": 0.0003, \"dy\": 0.00031, \"origin\": [0.0, "
        "0.0]},",
        "\"timers_s\": {\"neighbors\": 1.000, \"contacts\": 2.500, \"deposit\": 0.125, \"gas\": "
        "3.000, \"interpolation\": 0.500, \"integration_and_plate_friction\": 0.750},",
        "\"sleeping_skipped_fraction\": 0.25\n}"})
    EXPECT_NE(js.find(kv), std::string::npos) << "missing " << kv << " in\n" << js;
  EXPECT_EQ(js.front(), '{');
  EXPECT_EQ(js.substr(js.size() - 2), "}\n");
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
  EXPECT_EQ(nlohmann::json::parse(provenance_json()), a);
}

TEST(Summary, AFreshRunSaysSoAndEndsAtItsEndTime) {
  RunSummary s = known_summary();
  s.resumed_from_step = -1, s.stop_reason = "end_time";
  const std::string js = summary_json(s);
  EXPECT_NE(js.find("\"resumed_from_step\": -1,"), std::string::npos) << js;
  EXPECT_NE(js.find("\"reason\": \"end_time\""), std::string::npos) << js;
}

}  // namespace
}  // namespace af::run
