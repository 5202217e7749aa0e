// Bad scenes: each kind gets its own message naming the file, line and key.
#include <gtest/gtest.h>

#include "scene/scene_parser.hpp"

namespace af {
namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_scene_text(text, "bad.toml", sets);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, DefaultsAreMODELValues) {
  const SceneDef d = load_scene(std::nullopt, {});
  EXPECT_EQ(d.grains.rho_s0, 0.42);
  EXPECT_EQ(d.gas.viscosity, 18e-3);
  EXPECT_EQ(d.plates.gamma_lambda, 4.0);
  EXPECT_DOUBLE_EQ(effective_stiffness(d), 300 * 1e-3 * 2e5);
  EXPECT_DOUBLE_EQ(grid_spacing(d), 3 * 140e-6);
}

TEST(Scene, OverridesAndResolvedRoundTrip) {
  const SceneDef d = load_scene_text("[gas]\ninjection_pressure = 1.5e5\nsolver = \"implicit\"\n",
                                     "ok.toml", {"run.seed=7", "gas.theta=0.5"});
  EXPECT_EQ(d.gas.injection_pressure, 1.5e5);
  EXPECT_EQ(d.gas.solver, "implicit");
  EXPECT_EQ(d.run.seed, 7u);
  EXPECT_EQ(d.gas.theta, 0.5);
  const std::string resolved = resolved_scene_toml(d);
  const SceneDef back = load_scene_text(resolved, "resolved.toml");
  EXPECT_EQ(resolved_scene_toml(back), resolved);
  EXPECT_NE(resolved.find("injection_pressure = 150000"), std::string::npos);
}

// Issue Q 6: `--set run.end_time=5ms` was refused while `montage --times 1ms` took units. A value
// with its key's unit, or a prefixed one, is the same double as the number written out.
TEST(Scene, SetTakesAValueWithItsUnitAsTheSameDouble) {
  const SceneDef d = load_scene(
      std::nullopt,
      {"run.end_time=5ms", "run.output_interval=250us", "gas.injection_pressure=150kPa",
       "gas.p0=0.1MPa", "grains.diameter=0.14mm", "cell.width=4e-3m", "cell.length=1.1e1mm"});
  EXPECT_EQ(d.run.end_time, 5e-3);
  EXPECT_EQ(d.run.output_interval, 250e-6);
  EXPECT_EQ(d.gas.injection_pressure, 150e3);
  EXPECT_EQ(d.gas.p0, 0.1e6);
  EXPECT_EQ(d.grains.diameter, 0.14e-3);
  EXPECT_EQ(d.cell.width, 4e-3);
  EXPECT_EQ(d.cell.length, 1.1e1 * 1e-3 == 11e-3 ? 11e-3 : 1.1e-2);
  EXPECT_EQ(*number_with_unit("1.1ms", "s"), 1.1e-3);  // not 1.1 * 1e-3, one ulp off
  EXPECT_EQ(*number_with_unit("2", "s"), 2.0);
  for (const char* bad : {"5kms", "5 ms", "ms", "5mPa", "5kPa", "5e3e3s", "1e999ms"})
    EXPECT_FALSE(number_with_unit(bad, bad[1] == 'm' && bad[2] == 'P' ? "Pa" : "s")) << bad;
  EXPECT_FALSE(number_with_unit("5kPa", "s"));
  EXPECT_FALSE(number_with_unit("5mPa", "Pa")) << "no millipascals: a pressure is not written so";
  try {
    (void)load_scene(std::nullopt, {"run.end_time=5min"});
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("'5min' is not a number in s (or ms, us)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Scene, EachKindOfBadSceneHasItsOwnMessage) {
  const std::string malformed = error_of("[gas\nmode = 1\n");
  EXPECT_NE(malformed.find("bad.toml:1"), std::string::npos) << malformed;
  EXPECT_NE(malformed.find("malformed TOML"), std::string::npos) << malformed;

  const std::string unknown = error_of("[gas]\n\nviscosty = 1.0\n");
  EXPECT_NE(unknown.find("bad.toml:3"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("unknown key 'gas.viscosty'"), std::string::npos) << unknown;

  const std::string section = error_of("[solver]\nx = 1\n");
  EXPECT_NE(section.find("unknown key 'solver.x'"), std::string::npos) << section;

  const std::string type = error_of("[run]\nseed = \"abc\"\n");
  EXPECT_NE(type.find("bad.toml:2"), std::string::npos) << type;
  EXPECT_NE(type.find("key 'run.seed': wrong type"), std::string::npos) << type;

  const std::string range = error_of("[grains]\nrho_s0 = 0.65\n");
  EXPECT_NE(range.find("bad.toml:2"), std::string::npos) << range;
  EXPECT_NE(range.find("key 'grains.rho_s0': value 0.65 out of range"), std::string::npos) << range;
  EXPECT_NE(range.find("allowed: a number in (0, 0.55]"), std::string::npos) << range;

  const std::string negative = error_of("[gas]\nviscosity = -1\n");
  EXPECT_NE(negative.find("key 'gas.viscosity'"), std::string::npos) << negative;
  EXPECT_NE(negative.find("out of range"), std::string::npos) << negative;

  const std::string choice = error_of("[gas]\nsolver = \"magic\"\n");
  EXPECT_NE(choice.find("value \"magic\" not allowed; allowed: one of \"explicit\" \"implicit\""),
            std::string::npos)
      << choice;

  const std::string small = error_of("[cell]\nwidth = 1e-4\n");
  EXPECT_NE(small.find("bad.toml:2: key 'cell.width': the cell"), std::string::npos) << small;
  EXPECT_NE(small.find("too small"), std::string::npos) << small;

  const std::string set_nan = error_of("", {"gas.p0=abc"});
  EXPECT_NE(set_nan.find("--set gas.p0=abc: key 'gas.p0': 'abc' is not a valid value"),
            std::string::npos)
      << set_nan;
  const std::string set_unknown = error_of("", {"gas.nothing=1"});
  EXPECT_NE(set_unknown.find("unknown key 'gas.nothing'"), std::string::npos) << set_unknown;

  // Non-ASCII outside comments never reaches toml++ (undefined behaviour there, see the parser).
  const std::string micro =
      error_of("[grains]\n# 140 \xc2\xb5m is fine in a comment\ndiameter = 1.4e-4\xc2\xb5\n");
  EXPECT_NE(micro.find("bad.toml:3: non-ASCII character outside a comment"), std::string::npos)
      << micro;
  EXPECT_EQ(error_of("[grains]\n# 140 \xc2\xb5m\ndiameter = 1.4e-4\n"), "");

  try {
    load_scene(std::filesystem::path("/nonexistent/scene.toml"), {});
    FAIL() << "a missing file must be refused";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.toml: cannot open"),
              std::string::npos);
  }
}

// What an error message quotes of the user's text: one short line, however long or odd the text.
TEST(Scene, MessagesQuoteUserTextShortAndPrintable) {
  EXPECT_EQ(clip_for_message("1e-3\nfoo"), "1e-3\\x0afoo");
  EXPECT_EQ(clip_for_message(std::string(5'000'000, 'x')), std::string(80, 'x') + "...");
  EXPECT_EQ(number_for_message(1e308), "1e+308");
  EXPECT_EQ(number_for_message(-5e4), "-50000");
  EXPECT_EQ(number_for_message(1e-4), "0.0001");
  EXPECT_EQ(number_for_message(0.1234567), "0.1234567");  // more digits when 6 do not read back
}

// A fixed stiffness (issue J): refused below 150 h P_I, warned between that and the automatic
// 300 h P_I, silent at or above it and whenever the gas cannot load the grains.
TEST(Scene, FixedStiffnessIsRefusedOnlyBeyondTheContactModel) {
  const std::string at = "[gas]\ninjection_pressure = 2e5\n[grains]\nstiffness = ";
  const std::string refused = error_of(at + "2.9e4\n");
  EXPECT_NE(refused.find("bad.toml"), std::string::npos) << refused;
  EXPECT_NE(refused.find("key 'grains.stiffness': 29000 N/m is too soft"), std::string::npos)
      << refused;
  EXPECT_NE(refused.find("the limit is k >= 150 h P_I = 30000 N/m"), std::string::npos) << refused;
  EXPECT_EQ(error_of(at + "3e4\n"), "");
  const auto warned = scene_warnings(load_scene_text(at + "4e4\n", "ok.toml"));
  ASSERT_EQ(warned.size(), 1u);
  EXPECT_NE(warned[0].find("grains.stiffness = 40000 N/m is below the automatic rule 300 h P_I = "
                           "60000 N/m"),
            std::string::npos)
      << warned[0];
  EXPECT_NE(warned[0].find("0.5% of d"), std::string::npos) << warned[0];
  EXPECT_TRUE(scene_warnings(load_scene_text(at + "6e4\n", "ok.toml")).empty());
  EXPECT_TRUE(scene_warnings(load_scene_text(at + "0\n", "ok.toml")).empty());
  EXPECT_TRUE(scene_warnings(load_scene_text(at + "1e3\n", "ok.toml", {"gas.mode=off"})).empty());
}

}  // namespace
}  // namespace af
