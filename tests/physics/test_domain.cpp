// domain/: the geometry as data. The channel's face table is what the gas loops assume today
// (sides sealed, inlet below row 0, outlet above the last row, a sealed end a wall) and its
// walls are the box; the radial cell's table is checked face by face against its definition
// (a brute-force oracle from the cell centres' radii), its staircase area converges on the
// annulus at first order in dx, and its walls hold grains inside the rim and outside the hole.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "domain/domain.hpp"
#include "gas/pressure_solver.hpp"
#include "scene/scene_parser.hpp"
#include "setup/setup.hpp"

namespace af {
namespace {

// Three values at the end (not insert of a brace list: GCC 12 warns falsely on it).
void push3(std::vector<double>& v, double a, double b, double c) {
  v.push_back(a);
  v.push_back(b);
  v.push_back(c);
}

TEST(Domain, TheChannelsFaceTableIsTheGasLoopsBoundary) {
  for (bool in : {true, false})
    for (bool out : {true, false}) {
      const Domain d = channel_domain(0.02, 0.05, in, out);
      const FaceTable t = face_table(d, 7, 11);
      for (int j = 0; j < 11; ++j)
        for (int i = 0; i <= 7; ++i)
          EXPECT_EQ(t.x_face(i, j), i == 0 || i == 7 ? FaceKind::wall : FaceKind::interior);
      for (int j = 0; j <= 11; ++j)
        for (int i = 0; i < 7; ++i) {
          const FaceKind want = j == 0    ? (in ? FaceKind::inlet : FaceKind::wall)
                                : j == 11 ? (out ? FaceKind::outlet : FaceKind::wall)
                                          : FaceKind::interior;
          EXPECT_EQ(t.y_face(i, j), want) << i << " " << j;
        }
      EXPECT_DOUBLE_EQ(cell_area(d, t), 0.02 * 0.05);
      EXPECT_EQ(d.distance_from_source(0.013, 0.021), 0.021);
    }
}

// The box's contacts are the four sides' in order, bit for bit as the channel's walls were
// written before they were a list (the oracle), and no circle is there.
TEST(Domain, TheChannelsWallsAreTheBoxBitForBit) {
  const Domain d = channel_domain(0.02, 0.05, true, true);
  EXPECT_TRUE(d.walls.box);
  EXPECT_TRUE(d.walls.circles.empty());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-0.001, 0.021), uy(-0.001, 0.051), ur(1e-5, 2e-3);
  int touching = 0;
  for (int k = 0; k < 20000; ++k) {
    const double x = ux(rng), y = uy(rng), r = ur(rng);
    std::vector<double> want, got;
    const double W = 0.02, L = 0.05;
    if (x < r) push3(want, r - x, 1.0, 0.0);
    if (x > W - r) push3(want, r - (W - x), -1.0, 0.0);
    if (y < r) push3(want, r - y, 0.0, 1.0);
    if (y > L - r) push3(want, r - (L - y), 0.0, -1.0);
    d.walls.for_each_contact(x, y, r,
                             [&](double ov, double nx, double ny) { push3(got, ov, nx, ny); });
    ASSERT_EQ(got, want) << x << " " << y << " " << r;
    touching += !got.empty();
  }
  EXPECT_GT(touching, 1000);
}

// Every face of the radial table against its definition: interior between two cells whose
// centres lie in the annulus, the inlet where the other cell's centre is in the hole, the
// outlet (open rim) or a wall (closed) where it is beyond the rim, a wall between outside cells.
TEST(Domain, TheRadialFaceTableFaceByFace) {
  const double R = 0.01, rh = 0.0015;
  for (bool open : {true, false}) {
    const Domain d = radial_domain(R, rh, open);
    const int n = 37;
    const FaceTable t = face_table(d, n, n);
    const double h = 2.0 * R / n;
    auto radius = [&](int i, int j) { return std::hypot((i + 0.5) * h - R, (j + 0.5) * h - R); };
    auto in = [&](int i, int j) {
      return i >= 0 && j >= 0 && i < n && j < n && radius(i, j) > rh && radius(i, j) < R;
    };
    auto kind = [&](int ia, int ja, int ib, int jb) {
      if (in(ia, ja) && in(ib, jb)) return FaceKind::interior;
      if (!in(ia, ja) && !in(ib, jb)) return FaceKind::wall;
      const int io = in(ia, ja) ? ib : ia, jo = in(ia, ja) ? jb : ja;
      if (radius(io, jo) <= rh) return FaceKind::inlet;
      return open ? FaceKind::outlet : FaceKind::wall;
    };
    int inlets = 0, outlets = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i <= n; ++i) {
        ASSERT_EQ(t.x_face(i, j), kind(i - 1, j, i, j)) << i << " " << j;
        inlets += t.x_face(i, j) == FaceKind::inlet;
        outlets += t.x_face(i, j) == FaceKind::outlet;
      }
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(t.y_face(i, j), kind(i, j - 1, i, j)) << i << " " << j;
        inlets += t.y_face(i, j) == FaceKind::inlet;
        outlets += t.y_face(i, j) == FaceKind::outlet;
      }
    // A staircase circle of radius r crosses about 8 r / h faces (4 / pi of its perimeter / h).
    EXPECT_NEAR(inlets, 8.0 * rh / h, 0.5 * 8.0 * rh / h);
    if (open)
      EXPECT_NEAR(outlets, 8.0 * R / h, 0.1 * 8.0 * R / h);
    else
      EXPECT_EQ(outlets, 0);
    EXPECT_DOUBLE_EQ(d.distance_from_source(R + 0.004, R), 0.004 - rh);
  }
}

// The staircase's area error is a sum over the boundary cells: of order the perimeter times dx,
// so it falls with the grid (first order on average; single grids scatter about the line).
TEST(Domain, TheRadialStaircaseAreaConvergesOnTheAnnulus) {
  const Domain d = radial_domain(0.01, 0.002, true);
  const double exact = d.area();
  EXPECT_DOUBLE_EQ(exact, M_PI * (1e-4 - 4e-6));
  double worst_scaled = 0.0;
  for (int n : {40, 80, 160, 320}) {
    const double h = 0.02 / n;
    const double err = std::abs(cell_area(d, face_table(d, n, n)) - exact);
    const double perimeter = 2.0 * M_PI * (0.01 + 0.002);
    worst_scaled = std::max(worst_scaled, err / (perimeter * h));
  }
  EXPECT_LT(worst_scaled, 0.5);
  EXPECT_LT(std::abs(cell_area(d, face_table(d, 320, 320)) - exact) / exact, 2e-3);
}

// The rim holds a grain inside (the wall pushes it towards the centre), the hole's net keeps
// it out (pushed away from the centre), a grain between touches nothing.
TEST(Domain, TheRadialWallsHoldGrainsInTheAnnulus) {
  const double R = 0.01, rh = 0.0015, r = 1e-4;
  const Domain d = radial_domain(R, rh, true);
  EXPECT_FALSE(d.walls.box);
  auto contacts = [&](double x, double y) {
    std::vector<double> c;
    d.walls.for_each_contact(x, y, r,
                             [&](double ov, double nx, double ny) { push3(c, ov, nx, ny); });
    return c;
  };
  const double s = std::sqrt(0.5);
  const auto rim = contacts(R + (R - 0.5 * r) * s, R + (R - 0.5 * r) * s);
  ASSERT_EQ(rim.size(), 3u);
  EXPECT_NEAR(rim[0], 0.5 * r, 1e-12);
  EXPECT_NEAR(rim[1], -s, 1e-12);
  EXPECT_NEAR(rim[2], -s, 1e-12);
  const auto hole = contacts(R + rh + 0.25 * r, R);
  ASSERT_EQ(hole.size(), 3u);
  EXPECT_NEAR(hole[0], 0.75 * r, 1e-12);
  EXPECT_NEAR(hole[1], 1.0, 1e-12);
  EXPECT_NEAR(hole[2], 0.0, 1e-12);
  EXPECT_TRUE(contacts(R + 0.005, R + 0.002).empty());
  EXPECT_TRUE(d.walls.holds(R + 0.005, R + 0.002, r));
  EXPECT_FALSE(d.walls.holds(R + 0.5 * rh, R, r));                   // in the hole
  EXPECT_FALSE(d.walls.holds(R + 1.2 * R * s, R + 1.2 * R * s, r));  // beyond the rim
}

// The radial keys' refusals, each naming its key: a box given that is not 2 R, the channel's
// end keys, a hole that is not well inside the rim or that the gas grid cannot resolve; and a
// radial scene resolves to its box and its domain.
TEST(Domain, TheRadialKeysAreCheckedAndTheBoxFollowsTheRadius) {
  auto refused = [](std::vector<std::string> keys) {
    keys.insert(keys.begin(), "cell.shape=\"radial\"");
    try {
      (void)load_scene(std::nullopt, keys);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refused({"cell.width=0.05"})
                .find("key 'cell.width': the radial cell's box is 2 "
                      "cell.radius = 0.02 m"),
            std::string::npos);
  EXPECT_NE(refused({"gas.outlet_open=false"}).find("key 'gas.outlet_open'"), std::string::npos);
  EXPECT_NE(refused({"cell.hole_radius=0.006"}).find("key 'cell.hole_radius': must be under half"),
            std::string::npos);
  EXPECT_NE(refused({"cell.hole_radius=2e-4"}).find("less than a gas cell"), std::string::npos);
  EXPECT_NE(refused({"cell.radius=0.0008", "cell.hole_radius=3e-4", "gas.mode=\"off\""})
                .find("key 'cell.radius': the annulus"),
            std::string::npos);
  EXPECT_EQ(refused({"cell.width=0.02", "cell.length=0.02"}), "accepted");
  const SceneDef d = load_scene(std::nullopt, {"cell.shape=\"radial\"", "cell.radius=0.004"});
  EXPECT_EQ(d.cell.width, 0.008);
  EXPECT_EQ(d.cell.length, 0.008);
  const SceneSetup s = resolve_scene(d);
  EXPECT_EQ(s.domain.shape, DomainShape::radial);
  EXPECT_EQ(s.domain.area(), M_PI * (0.004 * 0.004 - 1e-3 * 1e-3));
  EXPECT_EQ(s.grid.nx, s.grid.ny);
  // Its scene text names the shape and reads back to the same scene.
  const std::string text = resolved_scene_toml(d, SceneText::readable);
  EXPECT_NE(text.find("shape = \"radial\""), std::string::npos);
  EXPECT_EQ(resolved_scene_toml(load_scene_text(text, "scene.toml", {}), SceneText::readable),
            text);
  // The channel's text has none of the radial keys.
  EXPECT_EQ(resolved_scene_toml(load_scene(std::nullopt, {}), SceneText::readable).find("shape"),
            std::string::npos);
}

// A third geometry from primitives, built where a test can: the channel with a round obstacle
// in its middle (box walls and a circle the grains stay out of; the obstacle's cells masked,
// their faces walls). The gas solver and the grains' walls take it as they are: the gas goes
// round the obstacle conserving its content, no gas enters the obstacle, and a grain at the
// obstacle is pushed away from its centre.
TEST(Domain, AThirdDomainFromPrimitivesNeedsNothingElse) {
  const double W = 0.004, L = 0.006, ox = 0.002, oy = 0.003, orad = 8e-4;
  const int nx = 20, ny = 30;
  const double h = W / nx;
  Domain d = channel_domain(W, L, true, true);
  d.walls.circles.push_back({ox, oy, orad, false});
  auto in_obstacle = [&](int i, int j) {
    return std::hypot((i + 0.5) * h - ox, (j + 0.5) * h - oy) < orad;
  };
  const FaceTable t = make_face_table(
      nx, ny, [&](int i, int j) { return !in_obstacle(i, j); },
      [&](int i, int j) {
        if (j < 0) return FaceKind::inlet;
        if (j >= ny) return FaceKind::outlet;
        return FaceKind::wall;  // the sides and the obstacle
      });
  // Away from the obstacle the table is the channel's.
  const FaceTable c = channel_faces(nx, ny, true, true);
  EXPECT_EQ(t.y_face(3, 0), c.y_face(3, 0));
  EXPECT_EQ(t.y_face(3, ny), c.y_face(3, ny));
  EXPECT_EQ(t.x_face(0, 5), FaceKind::wall);
  EXPECT_EQ(t.x_face(10, 2), FaceKind::interior);
  EXPECT_EQ(t.x_face(10, 15), FaceKind::wall);  // beside an obstacle cell
  GasParams gp;  // the paper's viscosity, 18 mPa s: a few sub-steps an update
  GasBoundary bc;
  bc.p0 = 1e5, bc.p_injection = 1e5;
  auto gas = make_explicit_solver(nx, ny, h, h, gp, bc, 0.8, t);
  MediumFields m{Field2D(nx, ny, h, h, 0.5), Field2D(nx, ny, h, h), Field2D(nx, ny, h, h)};
  gas->set_medium(m.rho_s);
  const double m0 = gas->gas_mass();
  for (int k = 0; k < 20; ++k) gas->advance(m, 1e-4 * k, 1e-4);
  EXPECT_GT(gas->mass_in(), 0.0);
  EXPECT_GT(gas->mass_out(), 0.0);
  EXPECT_LT(std::abs(gas->gas_mass() - (m0 + gas->mass_in() - gas->mass_out())) /
                (m0 + gas->mass_in() + gas->mass_out()),
            1e-12);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (in_obstacle(i, j)) {
        ASSERT_EQ(gas->pressure()(i, j), 1e5);
      }
  // A grain touching the obstacle on its right is pushed to +x.
  std::vector<double> got;
  d.walls.for_each_contact(ox + orad + 5e-5, oy, 1e-4,
                           [&](double ov, double nxv, double nyv) { push3(got, ov, nxv, nyv); });
  ASSERT_EQ(got.size(), 3u);
  EXPECT_NEAR(got[0], 5e-5, 1e-12);
  EXPECT_NEAR(got[1], 1.0, 1e-12);
  EXPECT_FALSE(d.walls.holds(ox, oy + 0.5 * orad, 1e-4));
}

}  // namespace
}  // namespace af
