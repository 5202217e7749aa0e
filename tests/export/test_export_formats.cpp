// The grain dump (round trip, refusals) and the export formats read by the real readers: VTK's
// Python readers (tests/export/check_vtk.py) and LAMMPS itself (`lmp`: read_data, read_dump).
// A missing reader is a failure, not a skip: scripts/install-deps installs them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/hash.hpp"
#include "io/atomic_file.hpp"
#include "io/grain_dump.hpp"
#include "io/lammps_writer.hpp"
#include "io/vtk_writer.hpp"

namespace af {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("aerofrac-export-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// 60 grains on a jittered lattice in a 1 x 2 cm cell; output k moves them and changes their
// velocities, so that two outputs differ in every array.
GrainFrame make_frame(int k) {
  GrainFrame f;
  f.step = 1000 * (k + 1);
  f.time = 1.25e-4 * (k + 1);
  f.width = 0.01, f.length = 0.02, f.gap = 1e-3;
  for (std::uint32_t i = 0; i < 60; ++i) {
    const double r = 6.5e-5 + 1e-6 * (i % 7);
    f.id.push_back(i);
    f.x.push_back(1e-3 + 1.3e-3 * (i % 6) + 1e-5 * k + 1e-7 * i);
    f.y.push_back(1e-3 + 1.7e-3 * (i / 6) + 2e-5 * k);
    f.radius.push_back(r);
    f.mass.push_back(2500.0 * 2.0 / 3.0 * M_PI * r * r * f.gap);
    f.vx.push_back(0.01 * i - 0.3 + k);
    f.vy.push_back(-0.02 * i + 0.1 * k);
    f.ffx.push_back(1e-6 * i);
    f.ffy.push_back(-2e-6 * i + 1e-7 * k);
    f.fx.push_back(3e-6 * i - 4e-7 * k);  // the total force, told apart from the fluid's
    f.fy.push_back(-5e-7 * i + 2e-6 * k);
    f.contact_force.push_back(3e-5 * (i % 5));
    f.contacts.push_back(i % 5);
    f.p_par.push_back(10.0 * i + k);
  }
  return f;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& cmd, std::string* out) {
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out->append(buf, n);
  const int st = ::pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(GrainDump, RoundTripIsBitwise) {
  const fs::path d = fresh_dir("dump");
  const GrainFrame f = make_frame(1);
  write_grain_dump(d / "g.afg", f);
  const GrainFrame g = read_grain_dump(d / "g.afg");
  EXPECT_EQ(g.step, f.step);
  EXPECT_EQ(g.time, f.time);
  EXPECT_EQ(g.width, f.width);
  EXPECT_EQ(g.gap, f.gap);
  EXPECT_EQ(g.id, f.id);
  EXPECT_EQ(g.x, f.x);
  EXPECT_EQ(g.vy, f.vy);
  EXPECT_EQ(g.ffy, f.ffy);
  EXPECT_EQ(g.fx, f.fx);
  EXPECT_EQ(g.fy, f.fy);
  EXPECT_EQ(g.contacts, f.contacts);
  EXPECT_EQ(g.p_par, f.p_par);
  EXPECT_EQ(g.mass, f.mass);
}

// A dump of format version 1 (before the total force) is still read, its fx and fy NaN: made
// here from a version 2 file by cutting those two arrays out and fixing the header.
TEST(GrainDump, VersionOneIsReadWithoutTheTotalForce) {
  const fs::path d = fresh_dir("dump-v1");
  const GrainFrame f = make_frame(0);
  write_grain_dump(d / "g.afg", f);
  std::string b = slurp(d / "g.afg");
  const std::size_t n = f.size(), arrays = 72 + n * (4 + 8 * 8);  // after id and 8 float arrays
  b.erase(arrays, 2 * n * 8);
  const std::uint32_t one = 1;
  std::memcpy(b.data() + 8, &one, 4);
  Hasher h;
  h.add_bytes(b.data() + 72, b.size() - 72);
  const std::uint64_t sum = h.value();
  std::memcpy(b.data() + 64, &sum, 8);
  write_file_atomic(d / "v1.afg", b);
  const GrainFrame g = read_grain_dump(d / "v1.afg");
  EXPECT_EQ(g.ffy, f.ffy);
  EXPECT_EQ(g.contact_force, f.contact_force);
  EXPECT_EQ(g.p_par, f.p_par);
  ASSERT_EQ(g.fx.size(), n);
  EXPECT_TRUE(std::isnan(g.fx[3]) && std::isnan(g.fy[n - 1]));
}

TEST(GrainDump, RefusesTruncatedCorruptAndForeignFiles) {
  const fs::path d = fresh_dir("dump-bad");
  write_grain_dump(d / "g.afg", make_frame(0));
  const std::string good = slurp(d / "g.afg");
  auto expect_error = [&](const std::string& bytes, const std::string& fragment) {
    write_file_atomic(d / "b.afg", bytes);
    try {
      read_grain_dump(d / "b.afg");
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find((d / "b.afg").string()), std::string::npos) << m;
      EXPECT_NE(m.find(fragment), std::string::npos) << m;
    }
  };
  expect_error(good.substr(0, good.size() - 8), "truncated");
  std::string flipped = good;
  flipped[good.size() / 2] ^= 1;
  expect_error(flipped, "checksum mismatch");
  expect_error("not a dump at all, just text that is long enough to have a header .......",
               "magic");
  std::string other = good;
  other[8] = 9;
  expect_error(other, "format version 9");
  GrainFrame short_arrays = make_frame(0);
  short_arrays.vy.pop_back();
  EXPECT_THROW(write_grain_dump(d / "c.afg", short_arrays), std::runtime_error);
}

// Two outputs as ParaView would get them from `aerofrac export --format vtk`.
fs::path write_vtk_series(const std::string& name) {
  const fs::path d = fresh_dir(name);
  std::vector<std::pair<double, std::string>> grains, fields;
  std::ostringstream expect;
  expect.precision(17);
  const int nx = 8, ny = 5;
  for (int k = 0; k < 2; ++k) {
    const GrainFrame f = make_frame(k);
    const std::string g = "grains_0000" + std::to_string(k) + ".vtp";
    write_vtp(d / g, f);
    grains.emplace_back(f.time, g);
    Field2D p(nx, ny, 1.25e-3, 4e-3), rho(nx, ny, 1.25e-3, 4e-3, 0.42);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) p(i, j) = i + 100 * j + 1000 * k;
    const std::string v = "fields_0000" + std::to_string(k) + ".vti";
    write_vti(d / v, {{"pressure", &p}, {"rho_s", &rho}}, f.time);
    fields.emplace_back(f.time, v);
    expect << "probe_" << k << " = " << f.x[17] << " " << f.y[17] << " " << f.vx[17] << " "
           << f.vy[17] << " " << f.id[17] << "\n";
  }
  write_pvd(d / "grains.pvd", grains);
  write_pvd(d / "fields.pvd", fields);
  expect << "grains = 60\nprobe = 17\ntimes = " << grains[0].first << " " << grains[1].first
         << "\ngrid = " << nx << " " << ny << "\nspacing = 0.00125 0.004\n"
         << "fields = pressure rho_s\n";
  std::ofstream(d / "expect.txt") << expect.str();
  return d;
}

TEST(Export, VtkReadersReadOurFiles) {
  const fs::path d = write_vtk_series("vtk");
  std::string out;
  const int rc = run(AF_PYTHON " " AF_EXPORT_TEST_DIR "/check_vtk.py " + d.string(), &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("2 grain files, 2 field files, 0 failures"), std::string::npos) << out;
}

TEST(Export, TheVtkCheckerCatchesAWrongFile) {
  // The oracle can fail: a .pvd whose times do not match its files'.
  const fs::path d = write_vtk_series("vtk-bad");
  write_pvd(d / "grains.pvd", {{0.5, "grains_00000.vtp"}, {0.75, "grains_00001.vtp"}});
  std::string out;
  EXPECT_NE(run(AF_PYTHON " " AF_EXPORT_TEST_DIR "/check_vtk.py " + d.string(), &out), 0) << out;
  EXPECT_NE(out.find("FAIL"), std::string::npos) << out;
}

double lammps_value(const std::string& out, const std::string& key) {
  const auto at = out.find(key + " ");
  if (at == std::string::npos) return NAN;
  return std::stod(out.substr(at + key.size() + 1));
}

TEST(Export, LammpsReadsOurDataFileAndDump) {
  const fs::path d = fresh_dir("lammps");
  const GrainFrame f0 = make_frame(0), f1 = make_frame(1);
  write_file_atomic(d / "grains.data", lammps_data_file(f0));
  write_file_atomic(d / "grains.dump", lammps_dump_block(f0) + lammps_dump_block(f1));
  std::ofstream(d / "in.check")
      << "units si\ndimension 2\nboundary f f p\natom_style sphere\natom_modify map array\n"
         "read_data grains.data\n"
         "variable n equal count(all)\n"
         "variable x equal x[18]\nvariable y equal y[18]\n"
         "variable m equal mass[18]\nvariable v equal vx[18]\n"
         "print \"CHECK n ${n} x ${x} y ${y} m ${m} vx ${v}\"\n"
         "read_dump grains.dump 2000 x y vx vy fx fy box yes\n"
         "variable fx equal fx[18]\nvariable fy equal fy[18]\n"
         "print \"AFTER n ${n} x ${x} y ${y} vx ${v} fx ${fx} fy ${fy}\"\n";
  std::string out;
  const int rc =
      run("cd " + d.string() + " && lmp -in in.check -log none -echo none -nocite", &out);
  ASSERT_EQ(rc, 0) << out;
  // Atom id 18 is our id 17. LAMMPS prints variables with 15 significant digits.
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-13 * std::abs(b); };
  EXPECT_EQ(lammps_value(out, "CHECK n"), 60.0) << out;
  EXPECT_TRUE(near(lammps_value(out, "CHECK n 60 x"), f0.x[17])) << out;
  const auto after = out.substr(out.find("AFTER"));
  EXPECT_EQ(lammps_value(after, "AFTER n"), 60.0) << out;
  EXPECT_TRUE(near(lammps_value(after, "x"), f1.x[17])) << out;
  EXPECT_TRUE(near(lammps_value(after, "y"), f1.y[17])) << out;
  EXPECT_TRUE(near(lammps_value(after, "vx"), f1.vx[17])) << out;
  // LAMMPS's fx fy are the total force (OVITO's "Force"), not the fluid force ffx ffy.
  EXPECT_TRUE(near(lammps_value(after, "fx"), f1.fx[17])) << out;
  EXPECT_TRUE(near(lammps_value(after, "fy"), f1.fy[17])) << out;
  const auto check = out.substr(out.find("CHECK"));
  EXPECT_TRUE(near(lammps_value(check, "y"), f0.y[17])) << out;
  EXPECT_TRUE(near(lammps_value(check, "m"), f0.mass[17])) << out;
  EXPECT_TRUE(near(lammps_value(check, "vx"), f0.vx[17])) << out;
}

}  // namespace
}  // namespace af
