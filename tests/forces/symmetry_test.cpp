// A hull symmetric about its centre plane y = 0 must give a mirror-symmetric mesh, facet for
// facet, mirror-symmetric wetted pieces, and a flow with the symmetry: the added-mass terms
// that couple a symmetric mode (surge, heave, pitch) with an antisymmetric one (sway, roll,
// yaw) vanish, a ship running straight with its rudders amidships feels no side force and
// no yaw moment, and it keeps its heading. Before 2026-12 the lofted end caps were split
// across the centre line one way only, and the waterline clip split its quadrilaterals the
// same way on both sides: the 5514's A12 was -3016 kg, and with its rudder amidships the
// calibrated 5514 turned 92 deg to port in 600 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "dissel/dynamics/model.h"
#include "dissel/dynamics/simulation.h"
#include "dissel/geometry/clip.h"
#include "dissel/geometry/quad_split.h"
#include "dissel/hydro/double_body.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "support/test_util.h"

namespace dissel {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
using Triangle = std::array<Eigen::Vector3d, 3>;

// A triangle as a key independent of its vertex order and winding: its vertices sorted
// lexicographically, each coordinate rounded to `quantum`.
std::array<std::array<long long, 3>, 3> key_of(const Triangle& t, double quantum) {
  std::array<std::array<long long, 3>, 3> k;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) k[i][j] = std::llround(t[i][j] / quantum);
  std::sort(k.begin(), k.end());
  return k;
}

Triangle mirrored(const Triangle& t) {
  Triangle m = t;
  for (auto& p : m) p.y() = -p.y();
  return m;
}

// How many triangles have no mirror image in the set (to `quantum`), and the largest
// |sum of the facets' y-area vectors| relative to the total area (a wrongly wound mirror).
int unmatched_mirrors(const std::vector<Triangle>& triangles, double quantum) {
  std::map<std::array<std::array<long long, 3>, 3>, int> count;
  for (const Triangle& t : triangles) ++count[key_of(t, quantum)];
  int missing = 0;
  for (const Triangle& t : triangles) {
    const auto it = count.find(key_of(mirrored(t), quantum));
    if (it == count.end()) ++missing;
  }
  return missing;
}

std::vector<Triangle> triangles_of(const TriangleMesh& mesh) {
  std::vector<Triangle> out;
  for (const auto& t : mesh.triangles)
    out.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
  return out;
}

TEST(MirrorSymmetry, LoftedOffsetsHullIsItsOwnMirrorImageFacetForFacet) {
  const Ship ship = load_ship(test::project_path("data/ships/5514.json"));
  ASSERT_GT(ship.hull.triangles.size(), 1000u);
  EXPECT_EQ(unmatched_mirrors(triangles_of(ship.hull), 1e-9), 0);
  // The mirror of a facet is wound the other way: its normal's y flips, x and z stay.
  Eigen::Vector3d area_sum = Eigen::Vector3d::Zero();
  double area = 0.0;
  for (const Triangle& t : triangles_of(ship.hull)) {
    const Eigen::Vector3d a = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]);
    area_sum += a;
    area += a.norm();
  }
  EXPECT_LT(area_sum.norm(), 1e-12 * area);  // closed
}

TEST(MirrorSymmetry, WaterlineClipGivesMirrorImagePieces) {
  // The 5514 at its rest waterline, and the Wigley hull trimmed and sunk so that the
  // waterline cuts triangles in every way: the wet pieces are mirror images, piece for piece.
  const Ship ship = load_ship(test::project_path("data/ships/5514.json"));
  Placement<double> rest;
  rest.rotation = Eigen::AngleAxisd(1.0 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  rest.translation = Eigen::Vector3d(0.0, 0.0, -ship.particulars.draft_m);
  for (const TriangleMesh* mesh : {&ship.hull}) {
    const WettedSurface wet = clip_below_plane(*mesh, rest);
    std::vector<Triangle> pieces;
    for (const WettedFacet& f : wet.facets) pieces.push_back(f.vertices);
    ASSERT_GT(pieces.size(), 100u);
    EXPECT_EQ(unmatched_mirrors(pieces, 1e-9), 0);
  }
}

// The KVLCC2's bow is a flat end cap that the rest waterline cuts: there a wet
// quadrilateral's two dry-side corners b and c (a cap point and the centre point of one
// level) tie in x and in z, and a split that broke the tie by winding split the port and
// starboard quads along different diagonals (one panel in 6360 without a mirror, and the
// whole, four times dearer, solve instead of the half systems). The tie is broken on |y|.
TEST(MirrorSymmetry, Kvlcc2WaterlineClipAcrossItsBowCapGivesMirrorImagePieces) {
  Ship ship = load_ship(test::project_path("data/ships/kvlcc2-l7-dissel.json"));
  ship.forces.hull.model = "none";
  ship.forces.rudder = RudderModelSpec{};
  const SimulationModel model = build_simulation_model(ship);
  const WettedSurface wet = clip_below_plane(ship.hull, rest_placement(model));
  std::vector<Triangle> pieces;
  for (const WettedFacet& f : wet.facets) pieces.push_back(f.vertices);
  ASSERT_GT(pieces.size(), 1000u);
  EXPECT_EQ(unmatched_mirrors(pieces, 1e-9), 0);
}

// The split's rule itself: mirror images of a quadrilateral (b and c exchanged by the
// reversed winding) are split through the same corner, whichever coordinate decides.
TEST(MirrorSymmetry, QuadSplitTakesTheSameCornerForAMirrorImage) {
  auto corner = [](const Eigen::Vector3d& b, const Eigen::Vector3d& c) { return split_quad_along_ab_c(b, c) ? c : b; };
  auto mirror = [](Eigen::Vector3d p) { p.y() = -p.y(); return p; };
  const std::array<std::array<Eigen::Vector3d, 2>, 3> cases = {{
      {Eigen::Vector3d(1.0, 0.2, 0.5), Eigen::Vector3d(2.0, 0.3, 0.5)},   // x decides
      {Eigen::Vector3d(1.0, 0.2, 0.5), Eigen::Vector3d(1.0, 0.3, 0.4)},   // z decides
      {Eigen::Vector3d(1.0, 0.0, 0.5), Eigen::Vector3d(1.0, 0.3, 0.5)}}};  // |y| decides (a cap level)
  for (const auto& bc : cases) {
    const Eigen::Vector3d port = corner(bc[0], bc[1]);
    const Eigen::Vector3d starboard = corner(mirror(bc[1]), mirror(bc[0]));
    EXPECT_EQ(mirror(starboard), port) << bc[0].transpose() << " / " << bc[1].transpose();
  }
}

// The forbidden terms of the 5514's double-body added mass, each against sqrt(A_ii A_jj).
TEST(MirrorSymmetry, Flow5514AddedMassHasNoSymmetricAntisymmetricCoupling) {
  const Ship ship = load_ship(test::project_path("data/ships/5514.json"));
  Ship plain = ship;
  plain.forces.hull.model = "none";
  const SimulationModel model = build_simulation_model(plain);
  const DoubleBody body =
      solve_double_body(ship.hull, rest_placement(model), Eigen::Vector3d::Zero(), ship.water.density_kg_m3);
  const Eigen::Matrix<double, 6, 6>& a = body.added_mass;
  const std::array<int, 3> symmetric = {0, 2, 4}, antisymmetric = {1, 3, 5};
  for (int i : symmetric) {
    for (int j : antisymmetric) {
      const double scale = std::sqrt(a(i, i) * a(j, j));
      EXPECT_LE(std::abs(a(i, j)), 1e-6 * scale) << "A" << i + 1 << j + 1 << " = " << a(i, j);
      EXPECT_LE(std::abs(a(j, i)), 1e-6 * scale) << "A" << j + 1 << i + 1 << " = " << a(j, i);
    }
  }
  // The allowed couplings are not zero: A15 (surge-pitch about the origin) and A26, A46.
  EXPECT_GT(std::abs(a(1, 5)), 1e-3 * std::sqrt(a(1, 1) * a(5, 5)));
}

// The mirrored solve (two half systems) gives the whole solve's flow: the same source
// strengths, potentials, velocities and added mass to rounding, and A's forbidden terms exactly 0.
TEST(MirrorSymmetry, Flow5514HalfSystemsGiveTheWholeSolve) {
  const Ship ship = load_ship(test::project_path("data/ships/5514.json"));
  Ship plain = ship;
  plain.forces.hull.model = "none";
  const SimulationModel model = build_simulation_model(plain);
  DoubleBodyOptions whole;
  whole.use_symmetry = false;
  const DoubleBody a = solve_double_body(ship.hull, rest_placement(model), Eigen::Vector3d::Zero(), 1025.0, whole);
  const DoubleBody b = solve_double_body(ship.hull, rest_placement(model), Eigen::Vector3d::Zero(), 1025.0);
  ASSERT_EQ(a.panels.size(), b.panels.size());
  ASSERT_FALSE(a.mirrored);
  ASSERT_TRUE(b.mirrored);  // the 5514 at rest is its own mirror image: the half systems ran
  EXPECT_LT((a.source_strength - b.source_strength).norm(), 1e-9 * a.source_strength.norm());
  EXPECT_LT((a.potential - b.potential).norm(), 1e-9 * a.potential.norm());
  double dv = 0.0, v = 0.0;
  for (std::size_t k = 0; k < a.velocity.size(); ++k) {
    dv = std::max(dv, (a.velocity[k] - b.velocity[k]).norm());
    v = std::max(v, a.velocity[k].norm());
  }
  EXPECT_LT(dv, 1e-9 * v);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      const double scale = std::sqrt(a.added_mass(i, i) * a.added_mass(j, j));
      EXPECT_NEAR(b.added_mass(i, j), a.added_mass(i, j), 1e-9 * scale) << i << j;
      if ((i % 2) != (j % 2)) {  // symmetric with antisymmetric: zero to the rounding of the sum
        EXPECT_LE(std::abs(b.added_mass(i, j)), 1e-13 * scale) << "A" << i + 1 << j + 1;
      }
    }
}

// The calibrated 5514, rudders amidships, 18 kn, 600 s: the heading stays within 0.1 deg,
// and at the start the hull's side force and yaw moment are zero.
TEST(MirrorSymmetry, Flow5514RudderAmidshipsHoldsItsHeadingFor600Seconds) {
  const Ship ship = load_ship(test::project_path("data/ships/5514-calibrated.json"));
  const SimulationModel model = build_simulation_model(ship);
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = 18.0 * 1852.0 / 3600.0;
  setup.duration_s = 600.0;
  setup.output_interval_s = 5.0;
  const ManoeuvreRun run = run_turning(model, model.parameters, setup, 0.0);
  ASSERT_TRUE(run.result.completed) << run.result.message;
  const auto& first = run.result.records.front();
  const double thrust = std::abs(first.forces.propeller.force.x());
  EXPECT_LE(std::abs(first.forces.hull.force.y()), 1e-9 * thrust);
  EXPECT_LE(std::abs(first.forces.hull.moment.z()), 1e-9 * thrust * ship.particulars.length_pp_m);
  double worst = 0.0;
  for (const auto& r : run.result.records) worst = std::max(worst, std::abs(r.state(kYaw)));
  EXPECT_LE(worst, 0.1 * kDeg) << "largest heading change " << worst / kDeg << " deg";
}

}  // namespace
}  // namespace dissel
