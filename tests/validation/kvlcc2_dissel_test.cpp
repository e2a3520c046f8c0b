// The KVLCC2 L7 on the potential-flow hull (data/ships/kvlcc2-l7-dissel.json): the full-scale
// offsets table scaled to the model, against the published particulars; and the model's
// self-propulsion rate against the free-running tests' (../shared/data/kvlcc2; the file's
// header: about 10.3 rps at 1.1725 m/s). The turning circles and derivatives, which do not
// yet meet their targets, are tabled in docs/validation.md.
#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "dissel/core/error.h"
#include "dissel/dynamics/simulation.h"
#include "dissel/manoeuvres/manoeuvres.h"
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

TEST(Kvlcc2Flow, SelfPropulsionRateIsTheFreeRunningTestsRate) {
  const SimulationModel model =
      build_simulation_model(load_ship(test::project_path("data/ships/kvlcc2-l7-dissel.json")));
  const double rps = self_propulsion_rps(model, model.parameters, 1.1725);
  // The tests held 91.5-91.9 rpm full scale, 10.3 rps at model scale, through the approach.
  EXPECT_NEAR(rps / 10.3, 1.0, 0.03) << rps << " rps";
}

// "inflow_angle": "hull_flow": the Kutta condition makes the flow leave the stern profile
// along the centreplane, so in pure drift the blade, close behind it, meets no lateral flow
// and a rudder amidships gives no force; in pure yaw it meets the yaw rate's lateral
// velocity relative to the trailing edge, r (x_R - x_TE), not r (x_R - x_G). With the
// geometric inflow the same drift loads the rudder.
TEST(Kvlcc2Flow, TheHullStraightensTheFlowAtTheRudder) {
  Ship ship = load_ship(test::project_path("data/ships/kvlcc2-l7-dissel.json"));
  ASSERT_EQ(ship.forces.rudder.inflow_angle, RudderInflowAngle::kHullFlow);
  const SimulationModel model = build_simulation_model(ship);
  ASSERT_EQ(model.rudder_trailing_edge_x_m.size(), 1u);
  CaptiveCondition drift;
  drift.speed_m_s = 1.1725;
  drift.drift_rad = 0.15;
  drift.propeller_rps = 10.3;
  const CaptiveForces straightened = captive_forces(model, model.parameters, drift);
  EXPECT_NEAR(straightened.rudders.force.y(), 0.0, 1e-12);
  ship.forces.rudder.inflow_angle = RudderInflowAngle::kGeometric;
  const SimulationModel geometric = build_simulation_model(ship);  // the hull's data are cached
  const CaptiveForces raw = captive_forces(geometric, geometric.parameters, drift);
  EXPECT_LT(raw.rudders.force.y(), -0.01 * std::abs(straightened.hull.force.y()));  // stern pushed to starboard
  // The trailing edge at the rudder's depth lies between the rudder stock (the AP) and G,
  // within the stern's last 5 % of the length.
  const double x_te = model.rudder_trailing_edge_x_m[0];
  EXPECT_GT(x_te, ship.rudders[0].position_m.x());
  EXPECT_LT(x_te, 0.05 * ship.particulars.length_pp_m);
}

// The hull is its own mirror image, so the double body is solved as two half systems
// (docs/dissel-hull.md) and its flow has the symmetry: no added-mass coupling between the
// symmetric modes (surge, heave, pitch) and the antisymmetric ones (sway, roll, yaw), and
// straight ahead with the rudder amidships no side force or yaw moment from the hull.
TEST(Kvlcc2Flow, TheDoubleBodyHasTheHullsMirrorSymmetry) {
  const SimulationModel model =
      build_simulation_model(load_ship(test::project_path("data/ships/kvlcc2-l7-dissel.json")));
  const DisselHullModel& hull = std::get<DisselHullModel>(model.hull_model);
  ASSERT_TRUE(hull.data->body.mirrored);
  const Matrix6d& a = hull.data->body.added_mass;
  for (int i : {0, 2, 4})
    for (int j : {1, 3, 5}) {
      const double scale = std::sqrt(a(i, i) * a(j, j));
      EXPECT_LE(std::abs(a(i, j)), 1e-6 * scale) << "A" << i + 1 << j + 1;
      EXPECT_LE(std::abs(a(j, i)), 1e-6 * scale) << "A" << j + 1 << i + 1;
    }
  CaptiveCondition ahead;
  ahead.speed_m_s = 1.1725;
  ahead.propeller_rps = 10.3;
  const CaptiveForces f = captive_forces(model, model.parameters, ahead);
  const double resistance = std::abs(f.hull.force.x());
  ASSERT_GT(resistance, 1.0);  // newtons: the model's resistance is some 20 N
  EXPECT_LE(std::abs(f.hull.force.y()), 1e-9 * resistance);
  EXPECT_LE(std::abs(f.hull.moment.z()), 1e-9 * resistance * model.ship.particulars.length_pp_m);
}

// "hull_flow" needs the potential-flow hull's lift sheet: on the MMG hull it is refused,
// naming the field.
TEST(Kvlcc2Hull, HullFlowInflowNeedsThePotentialFlowHull) {
  Ship ship = load_ship(test::project_path("data/ships/kvlcc2-l7.json"));
  ship.forces.rudder = RudderModelSpec{};
  ship.forces.rudder.inflow_angle = RudderInflowAngle::kHullFlow;
  try {
    build_simulation_model(ship);
    FAIL() << "accepted hull_flow on the MMG hull";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location(), "/forces/rudder/inflow_angle");
  }
}

}  // namespace
}  // namespace dissel
