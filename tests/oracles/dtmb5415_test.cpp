// The 5415 hull against its published particulars and against itself: the reference STL
// mesh at T = 6.15 m (SIMMAN 2014: 8424 m3, LCB -0.683 % Lpp; this mesh is known to give
// 8386.5 m3 and -0.51 %), the embedded offsets-table hull against the STL hull, and the
// 5514 ship file against the derivation in docs/hydrostatics.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "dissel/geometry/hydrostatics.h"
#include "dissel/io/offsets.h"
#include "dissel/io/ship_file.h"
#include "dissel/io/stl.h"
#include "support/test_util.h"

namespace dissel {
namespace {

constexpr double kLpp = 142.0;
const Water kSeaWater{1026.0, 1.1883e-6, 9.81};

double lcb_percent(const Hydrostatics& h) {
  return (h.centre_of_buoyancy_m.x() - 0.5 * kLpp) / kLpp * 100.0;
}

TEST(Dtmb5415, StlMeshAtSimmanDraftGivesItsKnownVolumeAndLcb) {
  const std::string path = test::shared_data_path("hulls/dtmb5415.stl");
  DISSEL_REQUIRE_FILE(path);
  const TriangleMesh mesh = load_stl_mesh(path);
  const Hydrostatics h = compute_hydrostatics(mesh, kSeaWater, {6.15, 0, 0, 0.5 * kLpp}, kLpp);
  EXPECT_NEAR(h.volume_m3, 8386.5, 0.5);
  EXPECT_NEAR(lcb_percent(h), -0.51, 0.01);
  // Against SIMMAN: 0.45 % less volume, LCB 0.17 % Lpp further forward (docs/hydrostatics.md).
  EXPECT_NEAR((h.volume_m3 - 8424.4) / 8424.4 * 100.0, -0.45, 0.02);
  // Waterline beam of the official particulars.
  EXPECT_NEAR(h.waterplane_area_m2 / (kLpp * 19.06), 0.78, 0.03);  // plausible Cwp of a frigate
}

// How far the offsets hull may be from the STL hull at a draft (the measured figures, in
// docs/hydrostatics.md, fit within these).
struct Fidelity {
  double draft_m;
  double volume;      // relative
  double waterplane;  // relative
  double lcb_m, kb_m, km_m;
};

void expect_offsets_match_stl(const TriangleMesh& stl, const TriangleMesh& offsets,
                              const Fidelity& tol) {
  const HydrostaticCondition at{tol.draft_m, 0, 0, 0.5 * kLpp};
  const auto a = compute_hydrostatics(stl, kSeaWater, at, kLpp);
  const auto b = compute_hydrostatics(offsets, kSeaWater, at, kLpp);
  SCOPED_TRACE("draft " + std::to_string(tol.draft_m));
  EXPECT_NEAR(b.volume_m3 / a.volume_m3 - 1.0, 0.0, tol.volume);
  EXPECT_NEAR(b.waterplane_area_m2 / a.waterplane_area_m2 - 1.0, 0.0, tol.waterplane);
  EXPECT_NEAR(b.centre_of_buoyancy_m.x() - a.centre_of_buoyancy_m.x(), 0.0, tol.lcb_m);
  EXPECT_NEAR(b.centre_of_buoyancy_m.z() - a.centre_of_buoyancy_m.z(), 0.0, tol.kb_m);
  EXPECT_NEAR(b.km_transverse_m - a.km_transverse_m, 0.0, tol.km_m);
}

TEST(Dtmb5415, OffsetsHullMatchesTheStlHull) {
  // Measured (25 girth points, smooth sections, 5892 facets), offsets minus STL:
  //   4.00 m: V -0.04 %, A_wp -0.06 %, LCB -0.020 m, KB +0.005 m, KM_T -0.015 m
  //   6.15 m: V -0.01 %, A_wp -0.04 %, LCB -0.005 m, KB +0.003 m, KM_T -0.003 m
  //   7.00 m: V -0.01 %, A_wp -0.02 %, LCB +0.004 m, KB +0.002 m, KM_T +0.000 m
  // Before the smooth sections and the five stations added at the transom edge and the dome
  // nose (data/hulls/dtmb5415_offsets.csv): -1.17 %, -0.71 %, -0.65 % in volume.
  const std::string path = test::shared_data_path("hulls/dtmb5415.stl");
  DISSEL_REQUIRE_FILE(path);
  const TriangleMesh stl = load_stl_mesh(path);
  const TriangleMesh offsets = mesh_from_offsets(
      read_offsets_csv(test::project_path("data/hulls/dtmb5415_offsets.csv")), 25);
  EXPECT_EQ(offsets.triangles.size(), 5892u);
  for (double draft : {4.0, 6.15, 7.0}) {
    expect_offsets_match_stl(stl, offsets, {draft, 0.0006, 0.001, 0.03, 0.006, 0.02});
  }
}

TEST(Dtmb5415, ShipFileFloatsLevelAtItsDraftWithThePapersGm) {
  const Ship ship = load_ship(test::project_path("data/ships/5514.json"));
  EXPECT_NEAR(ship.mass_kg, 9549e3, 1.0);
  const Equilibrium eq = solve_equilibrium(ship.hull, ship.water, ship.mass_kg,
                                           ship.centre_of_gravity_m, 0.5 * kLpp, kLpp, "5514");
  ASSERT_TRUE(eq.summary.converged) << eq.summary.message;
  EXPECT_NEAR(eq.sinkage_draft_m, ship.particulars.draft_m, 0.005);
  EXPECT_NEAR(eq.trim_rad, 0.0, 1e-4);
  EXPECT_NEAR(eq.heel_rad, 0.0, 1e-9);
  EXPECT_NEAR(eq.gm_transverse_m, 0.91, 0.01);
}

}  // namespace
}  // namespace dissel
