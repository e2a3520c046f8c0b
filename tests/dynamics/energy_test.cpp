// No energy from nowhere (issue 14, part 2), at zero forward speed: the potential-flow 5514
// released from a heave, roll and pitch displacement, with the declared heave, pitch and roll
// damping removed. The energy is the kinetic energy with the added mass, 1/2 nu^T (M_RB + A)
// nu, plus the hydrostatic potential m g z_G - rho g (integral of z over the submerged
// volume), body-exact. With every dissipative term off (cross-flow drag, friction, the
// rudders) it is conserved; with them on it never grows. At forward speed the growth the
// issue describes is still there (docs/forward-model.md): not tested here yet.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "dissel/dynamics/model.h"
#include "dissel/dynamics/simulation.h"
#include "dissel/forces/kinematics.h"
#include "dissel/geometry/submerged.h"
#include "dissel/io/ship_file.h"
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

}  // namespace
}  // namespace dissel
