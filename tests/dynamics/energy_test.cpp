// No energy from nowhere (issue 14, part 2), at zero forward speed: the potential-flow 5514
// released from a heave, roll and pitch displacement, with the declared heave, pitch and roll
// damping removed. The energy is the kinetic energy with the added mass, 1/2 nu^T (M_RB + A)
// nu, plus the hydrostatic potential m g z_G - rho g (integral of z over the submerged
// volume), body-exact. With every dissipative term off (cross-flow drag, friction, the
// rudders) it is conserved; with them on it never grows.
// At forward speed, with the declared heave and pitch damping at zero and the computed wave
// radiation damping (forces.radiation_damping) in its place, the heave and roll swings of a
// straight run and of a 20 deg turn at 18 kn do not grow over 600 s (docs/forward-model.md;
// before, the heave swing grew from 0.34 m to 3.9 m in the turn). And the calibrated 5514
// without any declared damping, in 35 deg turns at 24 and 30 kn, settles to a steady heel:
// before the steady Kirchhoff terms were kept to the double body's rigid motions (surge, sway,
// yaw), the shipped ship rolled in a limit cycle there, 12 deg and 29 deg of swing over the
// last 100 s; before the roll rate entered the hull's lift, the 30 kn turn grew without the
// declared roll damping.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "dissel/dynamics/model.h"
#include "dissel/dynamics/simulation.h"
#include "dissel/forces/kinematics.h"
#include "dissel/geometry/submerged.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "support/test_util.h"

namespace dissel {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

double energy(const SimulationModel& m, const StateVector<double>& x) {
  Eigen::Matrix<double, 6, 1> nu;
  nu << x(kU), x(kV), x(kW), x(kP), x(kQ), x(kR);
  const KinematicState<double> k = kinematic_state(x);
  Placement<double> p;
  p.rotation = k.rotation;
  p.translation = k.cog_earth - k.rotation * m.cog_hull_m;
  const SubmergedIntegrals<double> s = integrate_submerged(m.ship.hull, p);
  const double g = 9.81, rho = m.ship.water.density_kg_m3;
  return 0.5 * nu.dot((m.rigid_body_mass + m.added_mass) * nu) + m.mass_kg * g * x(kZ) -
         rho * g * s.volume_moment.z();
}

// The energy over 200 s (about 25 heave periods and 8 roll periods) from a 0.3 m heave,
// 5 deg roll and 0.3 deg pitch displacement, relative to the energy of that displacement.
std::vector<double> released(Ship ship, bool dissipation) {
  ship.forces.vertical_damping = {};
  ship.forces.roll_damping = {};
  if (!dissipation) {
    ship.forces.radiation_damping.model = RadiationDampingModel::kNone;
    ship.forces.hull.dissel.friction = false;
    ship.rudders.clear();
  }
  const SimulationModel m = build_simulation_model(ship);
  ModelParameters<double> params = m.parameters;
  if (!dissipation) params.hull_cross_flow_drag = 0.0;
  SimulationSetup s;
  s.initial_state = rest_state(m, 0.0, 0.0);
  const double e_rest = energy(m, s.initial_state);
  s.initial_state(kZ) += 0.3;
  s.initial_state(kRoll) += 5.0 * kDeg;
  s.initial_state(kPitch) += 0.3 * kDeg;
  s.duration_s = 200.0;
  s.output_interval_s = 1.0;
  s.integrator.time_step_s = 0.05;
  StepRudder amidships(0.0, 0.0);
  const SimulationResult r = simulate(m, params, s, amidships);
  EXPECT_TRUE(r.completed) << r.message;
  const double e0 = energy(m, s.initial_state);
  std::vector<double> out;
  for (const auto& rec : r.records) out.push_back((energy(m, rec.state) - e0) / (e0 - e_rest));
  return out;
}

TEST(Energy, Flow5514FreeHeaveRollPitchAtZeroSpeedIsConservedWithoutDissipation) {
  const Ship ship = load_ship(test::project_path("data/ships/5514-calibrated.json"));
  const std::vector<double> e = released(ship, false);
  double worst = 0.0;
  for (double v : e) worst = std::max(worst, std::abs(v));
  std::cout << "no dissipation: largest |energy change| " << 100 * worst << " % of the displacement's\n";
  EXPECT_LT(worst, 0.01) << "largest energy change " << 100 * worst << " % of the initial displacement's";
}

TEST(Energy, Flow5514FreeHeaveRollPitchAtZeroSpeedNeverGainsEnergy) {
  const Ship ship = load_ship(test::project_path("data/ships/5514-calibrated.json"));
  const std::vector<double> e = released(ship, true);
  double largest = -1.0;
  for (double v : e) largest = std::max(largest, v);
  std::cout << "with dissipation: largest rise " << 100 * largest << " %, at the end " << 100 * e.back() << " %\n";
  EXPECT_LE(largest, 1e-4) << "the energy rose by " << 100 * largest << " % of the initial displacement's";
  EXPECT_LT(e.back(), 0.0);  // the rudders and friction take some out
}

// Max - min of a state over [t0, t1] of the run's records.
double swing(const SimulationResult& r, int index, double t0, double t1) {
  double lo = 1e300, hi = -1e300;
  for (const auto& rec : r.records) {
    if (rec.time_s < t0 || rec.time_s > t1) continue;
    lo = std::min(lo, rec.state(index));
    hi = std::max(hi, rec.state(index));
  }
  return hi - lo;
}

TEST(Energy, Flow5514AtSpeedHeaveAndRollSwingsDoNotGrowWithoutDeclaredVerticalDamping) {
  Ship ship = load_ship(test::project_path("data/ships/5514-calibrated.json"));
  ship.forces.vertical_damping = {};
  ASSERT_EQ(ship.forces.radiation_damping.model, RadiationDampingModel::kFroudeKrylov);
  const SimulationModel m = build_simulation_model(ship);
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = 18 * 1852.0 / 3600.0;
  setup.duration_s = 590.0;
  setup.output_interval_s = 0.5;
  setup.integrator.time_step_s = 0.1;
  for (double rudder_deg : {0.0, 20.0}) {
    const ManoeuvreRun run = run_turning(m, m.parameters, setup, rudder_deg * kDeg);
    ASSERT_TRUE(run.result.completed) << run.result.message;
    const double end = run.result.records.back().time_s;
    const double heave_early = swing(run.result, kZ, 50, 150), heave_late = swing(run.result, kZ, end - 100, end);
    const double roll_early = swing(run.result, kRoll, 50, 150) / kDeg,
                 roll_late = swing(run.result, kRoll, end - 100, end) / kDeg;
    std::cout << rudder_deg << " deg rudder: heave swing " << heave_early << " m over 50-150 s, " << heave_late
              << " m over the last 100 s; roll swing " << roll_early << " deg, " << roll_late << " deg\n";
    EXPECT_LE(heave_late, heave_early + 0.01) << rudder_deg << " deg rudder";
    EXPECT_LE(roll_late, roll_early + 0.1) << rudder_deg << " deg rudder";
    // And the late swing is that of a settled run, not of a slow oscillation.
    EXPECT_LT(heave_late, 0.01) << rudder_deg << " deg rudder";
    EXPECT_LT(roll_late, 0.1) << rudder_deg << " deg rudder";
  }
}

TEST(Energy, Flow5514SettlesToASteadyHeelIn35DegreeTurnsAt24And30KnotsWithoutDeclaredDamping) {
  // With no declared damping at all: the roll damping that settles the turn is the computed
  // one, the lift of the hull's centreplane in roll at forward speed (and the radiation
  // damping). The shipped 8 % of critical in roll is a named viscous extra, not what keeps
  // the ship upright (before the roll rate entered the lift, the 30 kn turn grew without it).
  Ship ship = load_ship(test::project_path("data/ships/5514-calibrated.json"));
  ship.forces.roll_damping = {};
  ship.forces.vertical_damping = {};
  const SimulationModel m = build_simulation_model(ship);
  for (double knots : {24.0, 30.0}) {
    ManoeuvreSetup setup;
    setup.approach_speed_m_s = knots * 1852.0 / 3600.0;
    setup.duration_s = 590.0;
    setup.output_interval_s = 0.5;
    setup.integrator.time_step_s = 0.1;
    const ManoeuvreRun run = run_turning(m, m.parameters, setup, 35.0 * kDeg);
    ASSERT_TRUE(run.result.completed) << run.result.message;
    const double end = run.result.records.back().time_s;
    const double roll_late = swing(run.result, kRoll, end - 100, end) / kDeg;
    const double heel = std::abs(run.result.records.back().state(kRoll)) / kDeg;
    std::cout << knots << " kn, 35 deg rudder: roll swing " << roll_late << " deg over the last 100 s, heel "
              << heel << " deg\n";
    EXPECT_LT(roll_late, 0.5) << knots << " kn";  // the criterion of a steady heel
    // A turn at speed heels outward by degrees (the rudder's and the hull's side forces act
    // below G; docs/forward-model.md), not by nothing.
    EXPECT_GT(heel, 3.0) << knots << " kn";
  }
}

}  // namespace
}  // namespace dissel
