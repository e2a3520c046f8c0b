// The KVLCC2 L7 on the potential-flow hull (data/ships/kvlcc2-l7-dissel.json): the full-scale
// offsets table scaled to the model, against the published particulars; and the model's
// self-propulsion rate against the free-running tests' (../shared/data/kvlcc2; the file's
// header: about 10.3 rps at 1.1725 m/s). The turning circles and derivatives, which do not
// yet meet their targets, are tabled in docs/validation.md.
#include <gtest/gtest.h>

#include <cmath>

#include "dissel/dynamics/simulation.h"
#include "dissel/geometry/hydrostatics.h"
#include "dissel/io/ship_file.h"
#include "support/test_util.h"

namespace dissel {
namespace {

TEST(Kvlcc2Hull, TheScaledFullScaleTableHasThePublishedParticulars) {
  const Ship ship = load_ship(test::project_path("data/ships/kvlcc2-l7-dissel.json"));
  HydrostaticCondition c;
  c.draft_m = ship.particulars.draft_m;
  c.x_ref_m = 0.5 * ship.particulars.length_pp_m;
  const Hydrostatics h = compute_hydrostatics(ship.hull, ship.water, c, ship.particulars.length_pp_m);
  // Official: volume 312,622 m^3, LCB 171.136 m from the AP, Lpp 320 m; the ship file's
  // scale is 7/320 rather than 1/45.714 (Lpp 7.0000 m rather than 7.0001 m).
  const double s = ship.hull_source.scale;
  EXPECT_NEAR(s, 7.0 / 320.0, 1e-15);
  EXPECT_NEAR(h.volume_m3 / (312622.0 * s * s * s), 1.0, 0.005);
  EXPECT_NEAR(h.centre_of_buoyancy_m.x() / s, 171.136, 0.1);
  const double gm = h.centre_of_buoyancy_m.z() + h.waterplane_inertia_transverse_m4 / h.volume_m3 -
                    ship.centre_of_gravity_m.z();
  EXPECT_NEAR(gm / s, 5.71, 0.05);  // SIMMAN 2008: GM 5.71 m full scale with KG 18.6 m
}

TEST(Kvlcc2Hull, SelfPropulsionRateIsTheFreeRunningTestsRate) {
  const SimulationModel model =
      build_simulation_model(load_ship(test::project_path("data/ships/kvlcc2-l7-dissel.json")));
  const double rps = self_propulsion_rps(model, model.parameters, 1.1725);
  // The tests held 91.5-91.9 rpm full scale, 10.3 rps at model scale, through the approach.
  EXPECT_NEAR(rps / 10.3, 1.0, 0.03) << rps << " rps";
}

}  // namespace
}  // namespace dissel
