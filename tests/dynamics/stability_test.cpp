// The linear stability analysis (dynamics/stability.h) against closed forms and against the
// time-domain simulation:
// - a floating Wigley hull with no hull force and declared damping ratios: its heave and
//   roll modes are those of linear oscillators, omega = sqrt(C / m) with the hydrostatic
//   stiffness rho g A_wp and Delta g GM_T, and the declared damping ratios;
// - the calibrated 5514 at 18 kn with its heave and pitch undamped (no radiation damping, no
//   declared damping): the analysis finds a growing heave-pitch mode, and a simulation
//   started near the steady run grows at its rate (docs/forward-model.md, part 2).
#include "dissel/dynamics/stability.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dissel/core/error.h"
#include "dissel/dynamics/simulation.h"
#include "dissel/geometry/hydrostatics.h"
#include "dissel/io/ship_file.h"
#include "support/floating_wigley.h"
#include "support/test_util.h"

namespace dissel {
namespace {

const LinearMode& mode_mostly(const StabilityAnalysis& a, int motion) {
  const LinearMode* best = &a.modes.front();
  for (const LinearMode& m : a.modes)
    if (m.kinetic_energy_share[std::size_t(motion)] > best->kinetic_energy_share[std::size_t(motion)]) best = &m;
  return *best;
}

TEST(Stability, FloatingWigleyHasTheHydrostaticPeriodsAndTheDeclaredDamping) {
  const Ship ship = test::floating_wigley(0.1, 0.05);
  const SimulationModel m = build_simulation_model(ship);
  const double lpp = ship.particulars.length_pp_m;
  const Equilibrium eq = solve_equilibrium(ship.hull, ship.water, m.mass_kg, m.cog_hull_m, 0.5 * lpp, lpp, "wigley");
  const double g = ship.water.gravity_m_s2, rho = ship.water.density_kg_m3;
  const double omega_heave = std::sqrt(rho * g * eq.hydrostatics.waterplane_area_m2 / m.mass_kg);
  const double omega_roll = std::sqrt(m.mass_kg * g * eq.gm_transverse_m / m.inertia_kg_m2.x());
  StabilityOptions o;
  o.settle_s = 20.0;
  // Nearly at rest, the propeller stopped: nothing acts in surge, so the run is steady.
  const StabilityAnalysis a = analyse_stability(m, m.parameters, 1e-4, 0.0, 0.0, o);
  ASSERT_TRUE(a.converged) << a.message;
  const LinearMode& heave = mode_mostly(a, 2);
  const LinearMode& roll = mode_mostly(a, 3);
  EXPECT_NEAR(std::abs(heave.eigenvalue) / omega_heave, 1.0, 1e-4);
  EXPECT_NEAR(heave.damping_ratio, 0.1, 1e-4);
  EXPECT_NEAR(std::abs(roll.eigenvalue) / omega_roll, 1.0, 1e-4);
  EXPECT_NEAR(roll.damping_ratio, 0.05, 1e-4);
  EXPECT_GT(heave.kinetic_energy_share[2], 0.999);
  EXPECT_GT(roll.kinetic_energy_share[3], 0.999);
}

// Max |z - z0| over [t0, t1].
double amplitude(const SimulationResult& r, double z0, double t0, double t1) {
  double a = 0.0;
  for (const auto& rec : r.records)
    if (rec.time_s >= t0 && rec.time_s <= t1) a = std::max(a, std::abs(rec.state(kZ) - z0));
  return a;
}

TEST(Stability, Flow5514HeaveModeDecaysInTheSimulationAtTheRateOfItsMode) {
  // The linearisation about the steady run predicts what a simulation from near it does. The
  // 5514 at 18 kn without its computed radiation damping and with a declared 2 % of critical
  // in heave (an explicit extra, for a mode that decays slowly enough to be measured over
  // minutes): the heave mode's amplitude falls between two late windows by exp(sigma dt).
  // (Until 2026-12-21 the undamped mode grew, +0.0061 1/s, through the steady Kirchhoff terms
  // of heave and pitch that the anchor no longer adds: docs/forward-model.md.)
  Ship ship = load_ship(test::project_path("data/ships/5514-calibrated.json"));
  ship.forces.radiation_damping.model = RadiationDampingModel::kNone;
  ship.forces.vertical_damping = {};
  ship.forces.vertical_damping.heave_damping_ratio = 0.02;
  const SimulationModel m = build_simulation_model(ship);
  const double speed = 18 * 1852.0 / 3600.0;
  StabilityOptions o;
  o.settle_s = 30.0;
  const StabilityAnalysis a = analyse_stability(m, m.parameters, speed, 0.0, std::nullopt, o);
  ASSERT_TRUE(a.converged) << a.message;
  // The oscillation that is mostly heave.
  const LinearMode* heave = nullptr;
  for (const LinearMode& mode : a.modes)
    if (mode.period_s > 0.0 && mode.kinetic_energy_share[2] > 0.5) heave = &mode;
  ASSERT_NE(heave, nullptr);
  const double sigma = heave->eigenvalue.real();
  std::cout << "5514 at 18 kn, 2 % heave damping: heave mode " << heave->eigenvalue << " 1/s, period "
            << heave->period_s << " s\n";
  ASSERT_LT(std::abs(sigma), 0.05);
  EXPECT_GT(std::abs(sigma), 1e-3);  // a rate the windows below can measure

  // From the steady run with 1 cm of heave, straight ahead, propeller at its rate.
  SimulationSetup s;
  s.initial_state = a.state;
  s.initial_state(kZ) += 0.01;
  s.propeller_rps = a.propeller_rps;
  s.duration_s = 600.0;
  s.output_interval_s = 0.25;
  s.integrator.time_step_s = 0.05;
  StepRudder amidships(0.0, 0.0);
  const SimulationResult r = simulate(m, m.parameters, s, amidships);
  ASSERT_TRUE(r.completed) << r.message;
  // Late windows, where the faster-decaying modes have died out: the amplitude ratio over 300 s.
  const double measured = amplitude(r, a.state(kZ), 500, 600) / amplitude(r, a.state(kZ), 200, 300);
  const double predicted = std::exp(sigma * 300.0);
  std::cout << "heave amplitude ratio over 300 s: " << measured << " simulated, " << predicted << " linear\n";
  EXPECT_NEAR(measured / predicted, 1.0, 0.05);
}

TEST(Stability, RefusesASpeedThatIsNotPositive) {
  const SimulationModel m = build_simulation_model(load_ship(test::project_path("data/ships/kvlcc2-l7.json")));
  EXPECT_THROW(analyse_stability(m, m.parameters, 0.0, 0.0, std::nullopt), InputError);
  EXPECT_THROW(analyse_stability(m, m.parameters, std::nan(""), 0.0, std::nullopt), InputError);
}

}  // namespace
}  // namespace dissel
