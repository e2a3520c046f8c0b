// The rigid body with body-exact hydrostatics and no hydrodynamic forces: energy is
// conserved, and the heave and roll free-decay periods match hydrostatics and inertia
// (methods.md: T_z = 2 pi sqrt((m + A33) / (rho g A_wp)), T_phi = 2 pi sqrt((I44 + A44) / (W GM))).
#include <gtest/gtest.h>

#include <cmath>

#include "dissel/dynamics/simulation.h"
#include "dissel/geometry/hydrostatics.h"
#include "dissel/io/ship_file.h"
#include "support/floating_wigley.h"
#include "support/test_util.h"

namespace dissel {
namespace {

constexpr double kPi = 3.14159265358979323846;

SimulationModel wigley_without_hull_forces() {
  Ship ship = load_ship(test::project_path("data/ships/wigley.json"));
  ship.rudders.clear();
  ship.forces = ForcesSpec{};  // hull "none", no damping
  ship.forces.radiation_damping.model = RadiationDampingModel::kNone;
  return build_simulation_model(ship);
}

double energy(const SimulationModel& m, const StateVector<double>& x) {
  Vector6<double> nu;
  nu << x(kU), x(kV), x(kW), x(kP), x(kQ), x(kR);
  const double kinetic = 0.5 * nu.dot((m.rigid_body_mass + m.added_mass) * nu);
  Placement<double> p;
  p.rotation = rotation_from_euler(x(kRoll), x(kPitch), x(kYaw));
  p.translation = Eigen::Vector3d(x(kX), x(kY), x(kZ)) - p.rotation * m.cog_hull_m;
  const auto s = integrate_submerged(m.ship.hull, p);
  const double g = m.ship.water.gravity_m_s2, rho = m.ship.water.density_kg_m3;
  // Gravity at G, and buoyancy from U_b = -rho g (integral of z over the submerged volume).
  return kinetic + m.mass_kg * g * x(kZ) - rho * g * s.volume_moment.z();
}

// Mean period between upward zero crossings of signal(t) - its mean.
double measured_period(const SimulationResult& r, int index, double rest) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < r.records.size(); ++i) {
    const double a = r.records[i - 1].state(index) - rest, b = r.records[i].state(index) - rest;
    if (a < 0 && b >= 0) {
      const double s = -a / (b - a);
      crossings.push_back(r.records[i - 1].time_s + s * (r.records[i].time_s - r.records[i - 1].time_s));
    }
  }
  EXPECT_GE(crossings.size(), 3u);
  return (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}

TEST(FreeMotion, UndampedFloatingBodyConservesEnergy) {
  const SimulationModel m = wigley_without_hull_forces();
  SimulationSetup setup;
  setup.initial_state = rest_state(m, 0.0, 0.3);
  setup.initial_state(kZ) += 0.4;
  setup.initial_state(kRoll) += 4 * kPi / 180;
  setup.initial_state(kPitch) += 0.3 * kPi / 180;
  setup.initial_state(kV) = 0.5;  // a drift, and a yaw rate, to exercise the Coriolis terms
  setup.initial_state(kR) = 0.01;
  setup.duration_s = 60.0;
  setup.output_interval_s = 0.5;
  setup.integrator.time_step_s = 0.02;
  StepRudder rudder(0.0, 0.0);
  const SimulationResult r = simulate(m, m.parameters, setup, rudder);
  ASSERT_TRUE(r.completed) << r.message;
  const double e0 = energy(m, r.records.front().state);
  const double e_rest = energy(m, rest_state(m, 0.0, 0.0));
  double worst = 0.0;
  for (const auto& rec : r.records) worst = std::max(worst, std::abs(energy(m, rec.state) - e0));
  // Relative to the energy of the disturbance itself.
  EXPECT_LT(worst / (e0 - e_rest), 2e-3) << "energy of the disturbance " << e0 - e_rest << " J";
}

TEST(FreeMotion, HeaveAndRollPeriodsMatchHydrostaticsAndInertia) {
  const SimulationModel m = wigley_without_hull_forces();
  const Ship& ship = m.ship;
  const double lpp = ship.particulars.length_pp_m;
  const Equilibrium eq = solve_equilibrium(ship.hull, ship.water, m.mass_kg, m.cog_hull_m, 0.5 * lpp,
                                           lpp, "wigley");
  ASSERT_TRUE(eq.summary.converged);
  const double g = ship.water.gravity_m_s2, rho = ship.water.density_kg_m3;
  const double heave_period = 2 * kPi * std::sqrt(m.mass_kg / (rho * g * eq.hydrostatics.waterplane_area_m2));
  const double roll_period = 2 * kPi * std::sqrt(m.inertia_kg_m2.x() / (m.mass_kg * g * eq.gm_transverse_m));

  SimulationSetup setup;
  setup.integrator.time_step_s = 0.01;
  setup.output_interval_s = 0.05;
  StepRudder rudder(0.0, 0.0);
  {
    setup.initial_state = rest_state(m, 0.0, 0.0);
    setup.initial_state(kZ) += 0.02;  // small: the period is the linear one
    setup.duration_s = 6 * heave_period;
    const SimulationResult r = simulate(m, m.parameters, setup, rudder);
    ASSERT_TRUE(r.completed) << r.message;
    EXPECT_NEAR(measured_period(r, kZ, m.rest_cog_z_m) / heave_period, 1.0, 0.01)
        << "heave period from hydrostatics " << heave_period << " s";
  }
  {
    setup.initial_state = rest_state(m, 0.0, 0.0);
    setup.initial_state(kRoll) += 0.5 * kPi / 180;
    setup.duration_s = 4 * roll_period;
    setup.output_interval_s = 0.1;
    const SimulationResult r = simulate(m, m.parameters, setup, rudder);
    ASSERT_TRUE(r.completed) << r.message;
    EXPECT_NEAR(measured_period(r, kRoll, m.rest_heel_rad) / roll_period, 1.0, 0.01)
        << "roll period from GM and inertia " << roll_period << " s";
  }
}

// Peaks of signal(t) - rest (local maxima above zero).
std::vector<double> peaks(const SimulationResult& r, int index, double rest) {
  std::vector<double> out;
  for (std::size_t i = 1; i + 1 < r.records.size(); ++i) {
    const double a = r.records[i - 1].state(index) - rest, b = r.records[i].state(index) - rest,
                 c = r.records[i + 1].state(index) - rest;
    if (b > 0 && b >= a && b > c) out.push_back(b);
  }
  return out;
}

// A declared fraction of critical damping zeta gives the logarithmic decrement of a linear
// oscillator, ln(x_n / x_n+1) = 2 pi zeta / sqrt(1 - zeta^2), and the damped period.
TEST(FreeMotion, DampingRatiosGiveTheirLogarithmicDecrement) {
  const Ship ship = test::floating_wigley(0.1, 0.05);  // the declared ratios alone
  const SimulationModel m = build_simulation_model(ship);
  const double lpp = ship.particulars.length_pp_m;
  const Equilibrium eq = solve_equilibrium(ship.hull, ship.water, m.mass_kg, m.cog_hull_m, 0.5 * lpp, lpp, "wigley");
  const double g = ship.water.gravity_m_s2, rho = ship.water.density_kg_m3;
  const double heave_period = 2 * kPi * std::sqrt(m.mass_kg / (rho * g * eq.hydrostatics.waterplane_area_m2));
  const double roll_period = 2 * kPi * std::sqrt(m.inertia_kg_m2.x() / (m.mass_kg * g * eq.gm_transverse_m));
  SimulationSetup setup;
  setup.integrator.time_step_s = 0.01;
  setup.output_interval_s = 0.01;
  StepRudder rudder(0.0, 0.0);
  for (const auto& [index, zeta, kick] : {std::tuple{int(kZ), 0.1, 0.02}, std::tuple{int(kRoll), 0.05, 0.5 * kPi / 180}}) {
    setup.initial_state = rest_state(m, 0.0, 0.0);
    setup.initial_state(index) += kick;
    setup.duration_s = 4.5 * (index == kZ ? heave_period : roll_period);
    const SimulationResult r = simulate(m, m.parameters, setup, rudder);
    ASSERT_TRUE(r.completed) << r.message;
    const double rest = index == kZ ? m.rest_cog_z_m : m.rest_heel_rad;
    const std::vector<double> p = peaks(r, index, rest);
    ASSERT_GE(p.size(), 3u);
    const double decrement = std::log(p[1] / p[2]);
    EXPECT_NEAR(decrement / (2 * kPi * zeta / std::sqrt(1 - zeta * zeta)), 1.0, 0.03)
        << "state " << index << ", peaks " << p[0] << ", " << p[1] << ", " << p[2];
  }
}

// The computed radiation damping (forces.radiation_damping) acts as the linear damping it is:
// the heave decay of the Wigley hull gives the logarithmic decrement of its damping ratio
// B33 / (2 sqrt(C33 m)), and the ratio is that of a wave-making hull, not zero.
TEST(FreeMotion, RadiationDampingGivesItsLogarithmicDecrement) {
  Ship ship = load_ship(test::project_path("data/ships/wigley.json"));
  ship.rudders.clear();
  ship.forces = ForcesSpec{};
  ship.forces.radiation_damping.model = RadiationDampingModel::kFroudeKrylov;
  const SimulationModel m = build_simulation_model(ship);
  const double lpp = ship.particulars.length_pp_m;
  const Equilibrium eq = solve_equilibrium(ship.hull, ship.water, m.mass_kg, m.cog_hull_m, 0.5 * lpp, lpp, "wigley");
  const double stiffness = ship.water.density_kg_m3 * ship.water.gravity_m_s2 * eq.hydrostatics.waterplane_area_m2;
  const double zeta = m.radiation_damping(0, 0) / (2 * std::sqrt(stiffness * m.mass_kg));
  ASSERT_GT(zeta, 0.05);
  ASSERT_LT(zeta, 0.5);
  SimulationSetup setup;
  setup.integrator.time_step_s = 0.01;
  setup.output_interval_s = 0.01;
  StepRudder rudder(0.0, 0.0);
  setup.initial_state = rest_state(m, 0.0, 0.0);
  setup.initial_state(kZ) += 0.02;
  setup.duration_s = 4.5 * 2 * kPi / m.natural_frequency_rad_s[0];
  const SimulationResult r = simulate(m, m.parameters, setup, rudder);
  ASSERT_TRUE(r.completed) << r.message;
  const std::vector<double> p = peaks(r, kZ, m.rest_cog_z_m);
  ASSERT_GE(p.size(), 3u);
  EXPECT_NEAR(std::log(p[1] / p[2]) / (2 * kPi * zeta / std::sqrt(1 - zeta * zeta)), 1.0, 0.03)
      << "zeta " << zeta << ", peaks " << p[0] << ", " << p[1] << ", " << p[2];
}

TEST(FreeMotion, RestStateStaysAtRest) {
  const SimulationModel m = wigley_without_hull_forces();
  SimulationSetup setup;
  setup.initial_state = rest_state(m, 0.0, 0.0);
  setup.duration_s = 30.0;
  StepRudder rudder(0.0, 0.0);
  const SimulationResult r = simulate(m, m.parameters, setup, rudder);
  ASSERT_TRUE(r.completed);
  const StateVector<double> d = r.records.back().state - setup.initial_state;
  EXPECT_LT(d.norm(), 1e-6) << d.transpose();
}

}  // namespace
}  // namespace dissel
