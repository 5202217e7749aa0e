// grains.from (`run --from FILE`): the readers of io/grain_files.hpp and the checks of
// run/start_grains.hpp, each bad-file kind refused with a message naming file, line and what.
// The round trips through real runs and LAMMPS's write_data: tests/export/run_from_test.sh.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/checkpoint.hpp"
#include "io/grain_dump.hpp"
#include "io/grain_files.hpp"
#include "run/checkpoint_state.hpp"
#include "run/start_grains.hpp"
#include "scene/scene_parser.hpp"

namespace af::run {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path d = fs::temp_directory_path() / ("aerofrac-from-" + std::to_string(::getpid()));
  fs::create_directories(d);
  std::ofstream(d / name, std::ios::binary) << text;
  return d / name;
}

// A 4 mm cell; the grains of the files below sit well inside it, apart.
SceneDef scene_from(const fs::path& file) {
  return load_scene(std::nullopt,
                    {"cell.width=0.004", "cell.length=0.004", "grains.from=" + file.string()});
}

// The message load_start_grains refuses `text` (as file `name`) with; "" when it is accepted.
std::string refusal(const std::string& name, const std::string& text) {
  try {
    (void)load_start_grains(scene_from(write(name, text)));
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

const std::string kData =
    "title line, with commas\n\n3 atoms\n1 atom types\n\n0 0.004 xlo xhi\n0 0.004 ylo yhi\n"
    "-1e-4 1e-4 zlo zhi\n\nAtoms # sphere\n\n"
    "7 1 1.4e-4 2500 0.001 0.001 0\n"
    "3 1 1.2e-4 2500 0.002 0.001 0 0 0 0\n"
    "5 1 1.6e-4 2500 0.003 0.003 0\n\nVelocities\n\n5 0.5 -0.25 0 0 0 0\n";

TEST(StartGrains, LammpsDataKeepsFileOrderRadiiAndVelocities) {
  const StartGrains s = load_start_grains(scene_from(write("ok.data", kData)));
  ASSERT_EQ(s.grains.size(), 3u);
  EXPECT_EQ(s.grains.id[0], 0u);  // renumbered 0..n-1 in file order
  EXPECT_EQ(s.grains.id[2], 2u);
  EXPECT_EQ(s.grains.radius[0], 0.7e-4);
  EXPECT_EQ(s.grains.x[1], 0.002);
  EXPECT_EQ(s.grains.vx[2], 0.5);
  EXPECT_EQ(s.grains.vy[2], -0.25);
  EXPECT_EQ(s.grains.vx[0], 0.0);
  EXPECT_EQ(s.report.grains, 3u);
  EXPECT_EQ(s.report.worst_overlap_rel, 0.0);
  SceneDef sc = scene_from(write("ok.data", kData));
  resolve_start_file(sc);
  EXPECT_EQ(sc.grains.from_kind, "lammps-data");  // the title's commas do not make it a CSV
  EXPECT_EQ(sc.grains.from_hash.size(), 16u);
}

// `run --from` reads its file once: the scene is resolved with the bytes read then, and the run
// takes its grains from those bytes. A file changed on disk in between is not read again (its
// grains here are the first text's, three of them, not the second's one), and the hash the
// scene was resolved with is that of the bytes used.
TEST(StartGrains, TheBytesReadToResolveTheSceneAreTheOnesTheRunStartsFrom) {
  const fs::path file = write("once.data", kData);
  SceneDef scene = scene_from(file);
  const StartFile read = resolve_start_file(scene);
  EXPECT_EQ(read.bytes, kData);
  EXPECT_EQ(scene.grains.from_kind, "lammps-data");
  write("once.data", "x,y,radius\n0.002,0.002,1e-4\n");  // changed after it was read
  const StartGrains s = load_start_grains(scene, &read);
  EXPECT_EQ(s.grains.size(), 3u);
  // Without the bytes, the run reads the file, and its new content fails the scene's hash.
  try {
    (void)load_start_grains(scene);
    ADD_FAILURE() << "the changed file was taken";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'grains.from_hash'"), std::string::npos) << e.what();
  }
}

TEST(StartGrains, CsvByHeaderWithOptionalColumns) {
  const StartGrains s =
      load_start_grains(scene_from(write("ok.csv",
                                         "# a comment\nmass, Radius ,x,y,vy\n1,7e-5,0.001,0.002,3\n"
                                         "\n2,6e-5,0.003,0.002,-1\n")));
  ASSERT_EQ(s.grains.size(), 2u);
  EXPECT_EQ(s.grains.radius[0], 7e-5);
  EXPECT_EQ(s.grains.y[1], 0.002);
  EXPECT_EQ(s.grains.vy[0], 3.0);
  EXPECT_EQ(s.grains.vx[1], 0.0);
}

TEST(StartGrains, BadNumbersNameFileLineAndColumn) {
  const std::string f = write("n.csv", "").string();
  EXPECT_EQ(refusal("n.csv", "x,y,radius\n0.001,0.001,7e-5\n0.002, 0.00x1,7e-5\n"),
            f + ":3:8: y: '0.00x1' is not a number");
  EXPECT_EQ(refusal("n.csv", "x,y,radius\n0.001,,7e-5\n"),
            f + ":2:7: y: empty field, expected a number");
  EXPECT_EQ(refusal("n.csv", "x,y,radius\n0.001,0.001,nan\n"),
            f + ":2:13: radius: 'nan' is not a finite number");
  EXPECT_EQ(refusal("n.csv", "x,y,radius\n0.001,0.001\n"), f + ":2: 2 fields, the header has 3");
  const std::string d = write("n.data", "").string();
  std::string data = kData;
  data.replace(data.find("0.002 0.001"), 5, "inf  ");
  EXPECT_EQ(refusal("n.data", data), d + ":13:17: x: 'inf' is not a finite number");
}

TEST(StartGrains, BadFilesAreRefusedWithWhatIsWrong) {
  const fs::path dir = write("x", "").parent_path();
  auto named = [&](const std::string& n) { return (dir / n).string(); };
  EXPECT_EQ(refusal("e.csv", ""), named("e.csv") + ": empty file (no header, no grains)");
  EXPECT_EQ(refusal("h.csv", "x,y,radius\n"), named("h.csv") + ": a header and no grains");
  EXPECT_EQ(refusal("c.csv", "x,y,r\n1,1,1\n"),
            named("c.csv") +
                ":1: the header names no column 'radius' (a grain CSV needs x, y, radius; "
                "optional id, vx, vy; SI units)");
  EXPECT_EQ(refusal("o.csv", "x,y,radius\n0.001,0.001,7e-5\n0.005,0.001,7e-5\n"),
            named("o.csv") +
                ":3: the grain at (0.005, 0.001) m is outside the cell, 0 <= x <= 0.004 "
                "(cell.width), 0 <= y <= 0.004 (cell.length)");
  EXPECT_EQ(refusal("r.csv", "x,y,radius\n0.001,0.001,0\n"),
            named("r.csv") + ":2: radius 0 m: a radius must be positive");
  EXPECT_EQ(refusal("v.csv", "x,y,radius\n0.001,0.001,7e-5\n0.00112,0.001,7e-5\n"),
            named("v.csv") + ":3: the grain overlaps the one of " + named("v.csv") +
                ":2 by 14.3% of their mean diameter; the limit is 10%");
  EXPECT_EQ(refusal("w.csv", "x,y,radius\n0.00001,0.001,7e-5\n"),
            named("w.csv") +
                ":2: the grain overlaps a wall by 42.9% of their mean diameter; "
                "the limit is 10%");
  EXPECT_EQ(refusal("i.csv", "id,x,y,radius\n4,0.001,0.001,7e-5\n4,0.002,0.001,7e-5\n"),
            named("i.csv") + ":3: id 4 again (first at line 2)");
  std::string data = kData;
  data.replace(data.find("\n3 1 1.2e-4"), 2, "\n7");
  EXPECT_EQ(refusal("i.data", data), named("i.data") + ":13: atom id 7 is listed twice in Atoms");
  data = kData;
  data.replace(data.find("# sphere"), 8, "# atomic");
  EXPECT_EQ(refusal("s.data", data),
            named("s.data") +
                ":10: Atoms of atom_style 'atomic': aerofrac reads atom_style sphere (id type "
                "diameter density x y z)");
  data = kData;
  data.replace(data.find("3 atoms"), 7, "4 atoms");
  EXPECT_EQ(refusal("a.data", data),
            named("a.data") + ": the header says 4 atoms, the Atoms section lists 3");
  EXPECT_EQ(refusal("z.data", "title\n\n3 atoms\n"),
            named("z.data") + ": no Atoms section (an empty or foreign file)");
  EXPECT_EQ(refusal("t.afg", std::string("\x89"
                                         "AFGRN\n",
                                         8) +
                                 " garbage"),
            named("t.afg") + ": not a usable aerofrac grain dump: no grain-dump header (magic)");
  EXPECT_NE(refusal("k.bin", std::string("\x89"
                                         "AFCKPT\n",
                                         8) +
                                 "short")
                .find(named("k.bin")),
            std::string::npos);
  const std::string missing = (dir / "none.csv").string();
  try {
    (void)load_start_grains(scene_from(missing));
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              missing + ": cannot open the grain file: No such file or directory (grains.from)");
  }
}

TEST(StartGrains, GrainDumpIdsMustBeDistinctAndTheHashMustHold) {
  GrainFrame f;
  f.width = f.length = 0.004, f.gap = 1e-3;
  for (std::uint32_t i = 0; i < 2; ++i) {
    f.id.push_back(1), f.x.push_back(0.001 + 0.002 * i), f.y.push_back(0.001);
    f.radius.push_back(7e-5), f.mass.push_back(1e-8), f.vx.push_back(0), f.vy.push_back(0);
    f.ffx.push_back(0), f.ffy.push_back(0), f.fx.push_back(0), f.fy.push_back(0);
    f.contact_force.push_back(0);
    f.contacts.push_back(0), f.p_par.push_back(0);
  }
  const fs::path p = write("d.afg", "");
  write_grain_dump(p, f);
  try {
    (void)load_start_grains(scene_from(p));
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ": grain id 1: the id is listed twice");
  }
  SceneDef sc = scene_from(write("h.csv", "x,y,radius\n0.001,0.001,7e-5\n"));
  sc.grains.from_hash = "0123456789abcdef";
  try {
    resolve_start_file(sc);
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("the scene says 0123456789abcdef (the file changed"),
              std::string::npos)
        << e.what();
  }
  sc.grains.from_hash.clear();
  sc.grains.initial_speed = 1.0;
  try {
    (void)load_start_grains(sc);
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'grains.initial_speed': must be 0 with grains.from"),
              std::string::npos);
  }
}

// Issue R 1: a checkpoint whose checksums are right but whose grain arrays differ in length
// (crafted: x's count 0, radius's halved, the checksums recomputed) once crashed `run --from`
// (rc 139) or read past an array; it is refused by the decoder, naming the file.
TEST(StartGrains, ACheckpointWithGrainArraysOfUnequalLengthIsRefused) {
  Simulation::State st;
  GrainStore& g = st.grains;
  g.resize(4);
  for (std::size_t i = 0; i < 4; ++i)
    g.id[i] = static_cast<std::uint32_t>(i), g.x[i] = 0.001 + 0.0005 * i, g.y[i] = 0.001,
    g.radius[i] = 7e-5;
  st.volume.assign(4, 1e-12);
  for (const int which : {0, 1}) {
    Simulation::State bad = st;
    if (which == 0) bad.grains.x.clear();
    if (which == 1) bad.grains.radius.resize(2);
    const std::string payload = encode_run_state(bad, initial_loop_state());
    const fs::path p = write("crafted" + std::to_string(which) + ".bin", "");
    write_checkpoint(p, CheckpointHeader{}, payload);  // valid checksums
    Simulation::State out;
    LoopState loop;
    try {
      decode_run_state(payload, p.string(), out, loop);
      ADD_FAILURE() << "decoded";
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find("the grain arrays have unequal lengths"),
                std::string::npos)
          << e.what();
    }
    const std::string why = [&] {
      try {
        (void)load_start_grains(scene_from(p));
      } catch (const SceneError& e) {
        return std::string(e.what());
      }
      return std::string();
    }();
    EXPECT_NE(why.find(p.string()), std::string::npos) << why;
    EXPECT_NE(why.find("unequal lengths"), std::string::npos) << why;
  }
}

// Issue R 7: without an `N atoms` line, an Atoms line starting with a non-number was taken as a
// section header and every later atom dropped (301 of 653 used, exit 0); with a Velocities
// section the message blamed the velocities. It is refused at that line, as LAMMPS does.
TEST(StartGrains, AnAtomsLineThatIsNoNumberIsRefusedNotTakenAsASection) {
  const fs::path dir = write("x", "").parent_path();
  std::string data = kData;
  data.erase(data.find("3 atoms\n"), 8);
  data.replace(data.find("3 1 1.2e-4"), 1, "x");
  EXPECT_EQ(refusal("n.data", data),
            (dir / "n.data").string() +
                ":12: 'x 1 1.2e-4 2500 0.002 0.001 0 0 0 0' is neither a number of Atoms nor a "
                "LAMMPS data-file section (Atoms, Velocities, Masses, ...)");
  // The section names LAMMPS writes still read (Masses before Atoms, Pair Coeffs after).
  data = kData;
  data.replace(data.find("Atoms # sphere"), 0, "Masses\n\n1 1e-9\n\nPair Coeffs # gran\n\n1\n\n");
  EXPECT_EQ(refusal("m.data", data), "");
}

// Issue R 14: a start file larger than any run can hold (a 2 GB sparse file was read in full
// before "no Atoms section") is refused before it is read.
TEST(StartGrains, AStartFileLargerThanTheLimitIsRefusedUnread) {
  const fs::path p = write("huge.data", "");
  ASSERT_EQ(::truncate(p.c_str(), static_cast<off_t>(kMaxGrainFileBytes) + 1), 0);
  try {
    (void)load_start_grains(scene_from(p));
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ": 1024 MiB, larger than a grain file may "
                                                      "be (1024 MiB)"),
              std::string::npos)
        << e.what();
  }
  fs::remove(p);
}

// Issue R 12: a relative start file inside a folder whose name holds non-ASCII or a quote made
// a scene.toml that no resume or export could read; it is refused before the run.
TEST(StartGrains, AStartPathASceneFileCannotHoldIsRefused) {
  const fs::path dir = write("x", "").parent_path() / "caf\xc3\xa9";
  fs::create_directories(dir);
  std::ofstream(dir / "g.csv") << "x,y,radius\n0.001,0.001,7e-5\n";
  SceneDef sc = scene_from("g.csv");
  sc.grains.from = (dir / "g.csv").string();
  try {
    resolve_start_file(sc);
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'grains.from': the start file's absolute path"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("a link to the file will do"), std::string::npos);
  }
}

TEST(StartGrains, SceneKeysCheckTheirValues) {
  EXPECT_THROW((void)load_scene(std::nullopt, {"grains.from_hash=abc", "grains.from=x"}),
               SceneError);
  EXPECT_THROW((void)load_scene(std::nullopt, {"grains.from_kind=csv"}), SceneError);
  EXPECT_THROW((void)load_scene(std::nullopt, {"grains.from=a\"b"}), SceneError);
  // A generated packing writes no start-file key: the scenes of older runs read the same.
  // In a scene file, a relative start file is beside the scene; with --set, in the working folder.
  EXPECT_EQ(load_scene_text("[grains]\nfrom = \"p.csv\"\n", "/data/scenes/a.toml").grains.from,
            "/data/scenes/p.csv");
  EXPECT_EQ(load_scene(std::nullopt, {"grains.from=p.csv"}).grains.from, "p.csv");
  const std::string text = resolved_scene_toml(load_scene(std::nullopt, {}));
  EXPECT_EQ(text.find("\nfrom"), std::string::npos);
  EXPECT_NE(resolved_scene_toml(load_scene(std::nullopt, {"grains.from=p.csv"}))
                .find("\nfrom = \"p.csv\""),
            std::string::npos);
}

}  // namespace
}  // namespace af::run
