// The checkpoint's state codec: round trips, the byte layout of the run loop's section (format
// version 3, the bytes on disk), and clear errors for truncated or corrupt payloads.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "core/hash.hpp"
#include "io/checkpoint.hpp"
#include "run/checkpoint_state.hpp"
#include "run/metrics_row.hpp"
#include "scene/scene_parser.hpp"

namespace af::run {
namespace {

const std::string kName = "RUN/checkpoint.bin";

Field2D field(int nx, int ny, double base) {
  Field2D f;
  f.nx = nx, f.ny = ny, f.dx = 1e-3, f.dy = 2e-3;
  f.data.resize(static_cast<std::size_t>(nx) * ny);
  for (std::size_t i = 0; i < f.data.size(); ++i) f.data[i] = base + 0.5 * i;
  return f;
}

// A small state with a distinct value in every field, so that a field read in the wrong place
// changes the re-encoded bytes.
Simulation::State small_state() {
  Simulation::State s;
  GrainStore& g = s.grains;
  double v = 1.0;
  for (auto* a :
       {&g.x, &g.y, &g.vx, &g.vy, &g.fx, &g.fy, &g.f_el, &g.radius, &g.mass, &g.x_ref, &g.y_ref})
    *a = {v, v + 0.25}, v += 1.0;
  g.id = {7, 3};
  s.rebuilds = 11;
  for (auto* a : {&s.volume, &s.ffx, &s.ffy, &s.ax, &s.ay}) *a = {v, -v}, v += 1.0;
  s.gx = field(2, 3, 100), s.gy = field(2, 3, 200);
  s.medium.rho_s = field(2, 3, 300), s.medium.ux = field(2, 3, 400);
  s.medium.uy = field(2, 3, 500);
  s.has_gas = true;
  s.p = field(2, 3, 600), s.phi = field(2, 3, 700), s.kappa = field(2, 3, 800);
  s.mass_in = 1.5e-9, s.mass_out = 0.5e-9;
  s.counters = {5, 40, 321, 1e-10};
  s.timers = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  s.t = 2.5e-4, s.steps = 250, s.gas_until = 260;
  return s;
}

LoopState small_loop() {
  LoopState l = initial_loop_state();
  l.output_index = 3, l.next_output = 300, l.last_output_step = 200;
  l.tip = 0.0125, l.mass0 = 2e-7, l.wall_s = 42.5, l.dump_fields = true;
  l.stall_tip = 0.011, l.stall_since = 1e-4;
  l.metrics += "0,0,0\n";
  return l;
}

template <class T>
void put_raw(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

TEST(CheckpointState, EncodeDecodeEncodeGivesIdenticalBytes) {
  const std::string a = encode_run_state(small_state(), small_loop());
  Simulation::State s;
  LoopState l;
  decode_run_state(a, kName, s, l);
  EXPECT_EQ(encode_run_state(s, l), a);
  EXPECT_EQ(s.grains.id, (std::vector<std::uint32_t>{7, 3}));
  EXPECT_EQ(s.gas_until, 260);
  EXPECT_EQ(l.next_output, 300);
  EXPECT_TRUE(l.dump_fields);
  EXPECT_EQ(l.stall_since, 1e-4);
  EXPECT_EQ(l.metrics, metrics_header() + "0,0,0\n");
}

TEST(CheckpointState, TheLoopAndStartSectionsHaveTheVersion4Layout) {
  // Hand-written: tag, int32 output index, int64 next output, int64 last output step, doubles
  // tip, mass0, wall_s, one byte dump_fields, doubles stall_tip, stall_since, the metrics as a
  // uint64 length and its bytes; then STRT: one byte (the start known), uint64 grains, doubles
  // area fraction and worst overlap, int32 iterations, doubles rho_s mean, fluctuation and
  // interior fluctuation; then the end tag.
  LoopState l = small_loop();
  l.start_known = true;
  l.start.packing = {2, 0.63, 1.5e-3, 17};
  l.start.rho_s_mean = 0.41, l.start.rho_s_fluctuation = 0.02;
  l.start.rho_s_fluctuation_interior = 0.01;
  std::string want = "LOOP";
  put_raw<std::int32_t>(want, 3), put_raw<std::int64_t>(want, 300);
  put_raw<std::int64_t>(want, 200);
  put_raw(want, 0.0125), put_raw(want, 2e-7), put_raw(want, 42.5);
  put_raw<std::uint8_t>(want, 1);
  put_raw(want, 0.011), put_raw(want, 1e-4);
  put_raw<std::uint64_t>(want, l.metrics.size());
  want += l.metrics + "STRT";
  put_raw<std::uint8_t>(want, 1), put_raw<std::uint64_t>(want, 2);
  put_raw(want, 0.63), put_raw(want, 1.5e-3), put_raw<std::int32_t>(want, 17);
  put_raw(want, 0.41), put_raw(want, 0.02), put_raw(want, 0.01);
  want += "END.";
  const std::string bytes = encode_run_state(small_state(), l);
  ASSERT_GT(bytes.size(), want.size());
  EXPECT_EQ(bytes.substr(bytes.size() - want.size()), want);
  EXPECT_EQ(bytes.substr(0, 4), "GRNS");
  // The whole payload, counted by hand: GRNS 11 arrays of 2 doubles (24 bytes each), 2 ids (16),
  // rebuilds (8), 5 arrays (120); GRID 5 fields of 6 cells (80 each); GAS_ 1 byte, 3 fields,
  // mass in/out (16), counters (32); TIME 6 timers, t, step, gas window (72); tags 4 each.
  const std::size_t simulation_part =
      4 + 11 * 24 + 16 + 8 + 5 * 24 + 4 + 5 * 80 + 4 + 1 + 3 * 80 + 16 + 32 + 4 + 72;
  EXPECT_EQ(bytes.size(), simulation_part + want.size());
  // Pinned (written by the run loop before the move to src/run/ too, 418845fcac2e94f2 until the
  // metrics header gained k_peak, 37ee4e7b97d54768 until it gained gap_depth, finger_length and
  // branch_points: the table's text, not the layout, which the suffix check above holds;
  // 6a8656502529189f until format 4 added the STRT section): a
  // change of the layout needs a new kCheckpointVersion.
  Hasher h;
  h.add_bytes(bytes.data(), bytes.size());
  EXPECT_EQ(Hasher::to_hex(h.value()), "314d4689af331caf");
}

TEST(CheckpointState, EveryTruncationIsAClearError) {
  const std::string a = encode_run_state(small_state(), small_loop());
  for (std::size_t n = 0; n < a.size(); ++n) {
    Simulation::State s;
    LoopState l;
    try {
      decode_run_state(std::string_view(a).substr(0, n), kName, s, l);
      ADD_FAILURE() << "a payload cut at " << n << " of " << a.size() << " bytes was read";
    } catch (const CheckpointError& e) {
      ASSERT_EQ(std::string(e.what()).rfind(kName + ": inconsistent checkpoint payload: ", 0), 0u)
          << e.what();
    }
  }
}

std::string decode_error_as(const std::string& payload, std::uint32_t version) {
  Simulation::State s;
  LoopState l;
  try {
    decode_run_state(payload, kName, s, l, version);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

std::string decode_error(const std::string& payload) {
  return decode_error_as(payload, kCheckpointVersion);
}

TEST(CheckpointState, CorruptPayloadsSayWhatIsWrong) {
  const std::string a = encode_run_state(small_state(), small_loop());
  EXPECT_EQ(decode_error(a + "x"),
            kName + ": inconsistent checkpoint payload: bytes after the end marker");
  std::string bad_tag = a;
  bad_tag.replace(bad_tag.find("GRID"), 4, "GRIX");
  EXPECT_NE(decode_error(bad_tag).find("section 'GRID' expected at byte"), std::string::npos);
  LoopState other = small_loop();
  other.metrics = "t,step\n";
  EXPECT_EQ(decode_error(encode_run_state(small_state(), other)),
            kName + ": inconsistent checkpoint payload: the metrics table has another header");
  other = small_loop();
  other.last_output_step = 251;  // after the state's step 250
  EXPECT_EQ(decode_error(encode_run_state(small_state(), other)),
            kName + ": inconsistent checkpoint payload: output counters out of range");
  Simulation::State bad_field = small_state();
  bad_field.p.nx = 5;  // 5 x 3 cells, 6 values
  EXPECT_EQ(decode_error(encode_run_state(bad_field, small_loop())),
            kName + ": inconsistent checkpoint payload: a field's size does not match its grid");
}

TEST(CheckpointState, ASimulationsSnapshotRoundTripsAndRestores) {
  const SceneDef scene = load_scene(std::nullopt, {"cell.width=0.004", "cell.length=0.004"});
  Simulation sim(scene);
  for (int i = 0; i < 5; ++i) sim.step();
  const std::string a = encode_run_state(sim.snapshot(), initial_loop_state());
  Simulation::State s;
  LoopState l;
  decode_run_state(a, kName, s, l);
  EXPECT_EQ(encode_run_state(s, l), a);
  Simulation fresh(scene);
  fresh.restore(s);
  EXPECT_EQ(fresh.steps(), 5);
  EXPECT_EQ(fresh.state_hash(), sim.state_hash());
  EXPECT_EQ(fresh.gas_hash(), sim.gas_hash());
}

TEST(CheckpointState, TheCorpusV3SeedStillLoadsAndItsToyPayloadIsRefusedClearly) {
  const std::string path =
      std::string(AF_SOURCE_DIR) + "/tests/fuzz/corpus_checkpoint/seed-valid-v3";
  const LoadedCheckpoint ck = read_checkpoint(path);
  EXPECT_EQ(ck.header.version, 3u);
  // Its payload is a few arrays and a string, not a run's state.
  EXPECT_EQ(decode_error(std::string(ck.payload()))
                .rfind(kName + ": inconsistent checkpoint payload: ", 0),
            0u);
}

TEST(CheckpointState, TheSceneHashIgnoresOnlyTheKeysAResumeMayChange) {
  const SceneDef a = load_scene(std::nullopt, {});
  for (const char* key :
       {"run.end_time=7", "run.checkpoint_interval=1e-3", "run.checkpoint_wall_minutes=5",
        "run.stop_after_tip_stall=0.1", "numerics.path=fast"}) {
    EXPECT_TRUE(resume_may_change(std::string(key).substr(0, std::string(key).find('='))));
    EXPECT_EQ(checkpoint_scene_hash(load_scene(std::nullopt, {key})), checkpoint_scene_hash(a))
        << key;
  }
  // The reference path leaves the canonical text (the hash of every checkpoint made before the
  // key existed); the readable scene.toml names it, and the fast path there.
  EXPECT_EQ(resolved_scene_toml(a, SceneText::canonical).find("path ="), std::string::npos);
  EXPECT_NE(resolved_scene_toml(a, SceneText::readable).find("path = \"reference\""),
            std::string::npos);
  EXPECT_NE(
      resolved_scene_toml(load_scene(std::nullopt, {"numerics.path=fast"}), SceneText::readable)
          .find("[numerics]\npath = \"fast\""),
      std::string::npos);
  EXPECT_FALSE(resume_may_change("run.output_interval"));
  EXPECT_NE(checkpoint_scene_hash(load_scene(std::nullopt, {"run.output_interval=1e-3"})),
            checkpoint_scene_hash(a));
  EXPECT_NE(checkpoint_scene_hash(load_scene(std::nullopt, {"gas.injection_pressure=12345"})),
            checkpoint_scene_hash(a));
}

}  // namespace
}  // namespace af::run

namespace af::run {
namespace {

// Version 3 (no STRT section) is still read, as version 3; a version-4 payload must have it,
// and its start must count the state's grains.
TEST(CheckpointState, AVersion3PayloadReadsWithTheStartUnknown) {
  LoopState l = small_loop();
  l.start_known = true;
  l.start.packing.grains = 2;
  l.start.rho_s_mean = 0.4;
  const std::string v4 = encode_run_state(small_state(), l);
  // The version-3 layout: the same bytes without the STRT section (1 + 8 + 8 + 8 + 4 + 24).
  const std::size_t at = v4.rfind("STRT");
  ASSERT_NE(at, std::string::npos);
  const std::string v3 = v4.substr(0, at) + "END.";
  Simulation::State s;
  LoopState r;
  decode_run_state(v3, kName, s, r, 3);
  EXPECT_FALSE(r.start_known);
  EXPECT_EQ(r.metrics, l.metrics);
  decode_run_state(v4, kName, s, r, 4);
  EXPECT_TRUE(r.start_known);
  EXPECT_EQ(r.start.packing.grains, 2u);
  EXPECT_EQ(r.start.rho_s_mean, 0.4);
  EXPECT_NE(decode_error_as(v3, 4).find("section 'STRT' expected"), std::string::npos);
  EXPECT_NE(decode_error_as(v4, 3).find("section 'END.' expected"), std::string::npos);
  l.start.packing.grains = 3;  // the state holds 2
  EXPECT_EQ(decode_error_as(encode_run_state(small_state(), l), 4),
            kName +
                ": inconsistent checkpoint payload: the start's grain count does not match "
                "the grains");
}

// The scene hash of the built-in scene and of a paper scene, pinned: every checkpoint written
// so far carries one, and a resume refuses another. A new scene key must leave the canonical
// text while at its default (resolved_scene_toml; ARCHITECTURE.md, "How to add a scene key"),
// or every existing run would be refused its resume: this fails first.
TEST(CheckpointState, TheSceneHashOfExistingScenesStaysPinned) {
  EXPECT_EQ(Hasher::to_hex(checkpoint_scene_hash(load_scene(std::nullopt, {}))),
            "68c141203acbc130");
  EXPECT_EQ(Hasher::to_hex(checkpoint_scene_hash(
                load_scene(std::string(AF_SOURCE_DIR) + "/configs/paper/PI100kPa.toml", {}))),
            "a48fc35a657a44e0");
}

}  // namespace
}  // namespace af::run
