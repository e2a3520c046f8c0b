// Every manoeuvre measure the CLI and the report print converges with the time step, and at
// the defaults (the CLI's dopri5, RK4 at 0.05 s, the report campaign's 0.5 s on the 5514) it is within
// 0.05 deg and 0.1 % of L of its converged value; the adaptive dopri5 at its default
// tolerances meets the fixed-step RK4 converged track. Before 2026-12 the zigzag reversal
// came at the end of the step that crossed the check angle, a step order was read at the
// step's start (an execute a rounding error before a step's start was missed for the whole
// step), and the KVLCC2 10/10 first overshoot moved from 5.08 deg at 0.1 s to 4.91 deg at
// 0.0025 s; dopri5 ended a 180 s turn 23 m from RK4.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "dissel/dynamics/model.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "dissel/manoeuvres/measures.h"
#include "support/test_util.h"

namespace dissel {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
using Measures = std::map<std::string, double>;

Measures turning(const SimulationModel& m, double speed, double rudder_deg, double duration, double dt,
                 Integrator method = Integrator::kRk4) {
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = speed;
  setup.duration_s = duration;
  setup.output_interval_s = 0.5;
  setup.integrator.time_step_s = dt;
  setup.integrator.method = method;
  const ManoeuvreRun run = run_turning(m, m.parameters, setup, rudder_deg * kDeg);
  EXPECT_TRUE(run.result.completed) << run.result.message;
  const TurningMeasures t = turning_measures(track_samples(run.result), run.execute_time_s, "turn");
  Measures out;
  auto put = [&](const char* k, const std::optional<double>& v) {
    if (v) out[k] = *v;
  };
  put("advance_m", t.advance_m);
  put("transfer_m", t.transfer_m);
  put("tactical_diameter_m", t.tactical_diameter_m);
  put("steady_diameter_m", t.steady_diameter_m);
  put("time_to_90_s", t.time_to_90_s);
  put("time_to_180_s", t.time_to_180_s);
  put("steady_heel_deg", t.steady_heel_rad ? std::optional<double>(*t.steady_heel_rad / kDeg) : std::nullopt);
  put("steady_drift_deg", t.steady_drift_rad ? std::optional<double>(*t.steady_drift_rad / kDeg) : std::nullopt);
  put("speed_loss_pct", t.speed_loss_ratio ? std::optional<double>(100 * *t.speed_loss_ratio) : std::nullopt);
  return out;
}

Measures zigzag(const SimulationModel& m, double speed, double angle_deg, double duration, double dt,
                Integrator method = Integrator::kRk4) {
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = speed;
  setup.duration_s = duration;
  setup.output_interval_s = 0.5;
  setup.integrator.time_step_s = dt;
  setup.integrator.method = method;
  const ManoeuvreRun run = run_zigzag(m, m.parameters, setup, angle_deg * kDeg, std::abs(angle_deg) * kDeg);
  EXPECT_TRUE(run.result.completed) << run.result.message;
  const ZigzagMeasures z =
      zigzag_measures(track_samples(run.result), run.execute_time_s, std::abs(angle_deg) * kDeg, std::abs(angle_deg) * kDeg, "zigzag");
  Measures out;
  if (z.first_overshoot_rad) out["first_overshoot_deg"] = *z.first_overshoot_rad / kDeg;
  if (z.second_overshoot_rad) out["second_overshoot_deg"] = *z.second_overshoot_rad / kDeg;
  if (z.time_to_second_execute_s) out["time_to_second_execute_s"] = *z.time_to_second_execute_s;
  return out;
}

// Each measure of `coarse` within its tolerance of `fine`: 0.05 deg for angles, 0.1 % of L
// for lengths, and for times the time the ship takes to run 0.1 % of L; speed loss to 0.1
// percentage points. Both must hold the same measures.
void expect_converged(const Measures& coarse, const Measures& fine, double lpp, double speed,
                      const std::string& what) {
  ASSERT_EQ(coarse.size(), fine.size()) << what;
  ASSERT_GE(fine.size(), 3u) << what;
  for (const auto& [k, v] : fine) {
    ASSERT_TRUE(coarse.count(k)) << what << ": " << k;
    double tol = 0.05;  // deg
    if (k.ends_with("_m")) tol = 1e-3 * lpp;
    if (k.ends_with("_s")) tol = 1e-3 * lpp / speed;
    if (k.ends_with("_pct")) tol = 0.1;
    EXPECT_NEAR(coarse.at(k), v, tol) << what << ": " << k;
  }
}

SimulationModel ship(const std::string& name) {
  return build_simulation_model(load_ship(test::project_path("data/ships/" + name)));
}

TEST(StepConvergence, Kvlcc2MeasuresAtTheCliDefaultStep) {
  const SimulationModel m = ship("kvlcc2-l7.json");
  const double lpp = m.ship.particulars.length_pp_m, v = 1.1725;
  for (double rudder : {35.0, -35.0}) {
    const Measures fine = turning(m, v, rudder, 300.0, 0.005);
    expect_converged(turning(m, v, rudder, 300.0, 0.05), fine, lpp, v, "turn 0.05 s");
    // Four times the default step is still within the tolerances: the default has margin.
    expect_converged(turning(m, v, rudder, 300.0, 0.2), fine, lpp, v, "turn 0.2 s");
  }
  for (double angle : {10.0, 20.0}) {
    const Measures fine = zigzag(m, v, angle, 200.0, 0.005);
    expect_converged(zigzag(m, v, angle, 200.0, 0.05), fine, lpp, v, "zigzag 0.05 s");
    expect_converged(zigzag(m, v, angle, 200.0, 0.2), fine, lpp, v, "zigzag 0.2 s");
    // Fourth order: halving 0.2 s takes the first overshoot's error down by far more than 2.
    const double e1 = std::abs(zigzag(m, v, angle, 200.0, 0.2).at("first_overshoot_deg") - fine.at("first_overshoot_deg"));
    const double e2 = std::abs(zigzag(m, v, angle, 200.0, 0.1).at("first_overshoot_deg") - fine.at("first_overshoot_deg"));
    EXPECT_GT(e1, 6.0 * e2) << "errors " << e1 << " and " << e2 << " deg";
  }
}

// dopri5 at its default tolerances (the CLI's default integrator since 2026-12-21), with the
// CLI's first step, on both sides of the turn and in both zigzags, and in a zigzag whose
// rudder goes to port first (its reversals are located switches).
TEST(StepConvergence, Kvlcc2Dopri5AtItsDefaultTolerancesMeetsTheConvergedRk4) {
  const SimulationModel m = ship("kvlcc2-l7.json");
  const double lpp = m.ship.particulars.length_pp_m, v = 1.1725;
  for (double rudder : {35.0, -35.0})
    expect_converged(turning(m, v, rudder, 300.0, 0.05, Integrator::kDopri5), turning(m, v, rudder, 300.0, 0.005), lpp, v,
                     "dopri5 turn");
  for (double angle : {10.0, 20.0, -10.0})
    expect_converged(zigzag(m, v, angle, 200.0, 0.05, Integrator::kDopri5), zigzag(m, v, angle, 200.0, 0.005), lpp, v,
                     "dopri5 zigzag");
}

// The report campaign's 0.5 s step on the 5514 (data/campaigns/5514.json), against 0.1 s.
TEST(StepConvergence, Flow5514MeasuresAtTheReportStep) {
  const SimulationModel m = ship("5514-calibrated.json");
  const double lpp = m.ship.particulars.length_pp_m, v = 18.0 * 1852.0 / 3600.0;
  expect_converged(turning(m, v, 35.0, 400.0, 0.5), turning(m, v, 35.0, 400.0, 0.1), lpp, v, "5514 turn");
  expect_converged(zigzag(m, v, 10.0, 200.0, 0.5), zigzag(m, v, 10.0, 200.0, 0.1), lpp, v, "5514 10/10");
  // The CLI's default, dopri5, on the potential-flow hull.
  expect_converged(turning(m, v, 35.0, 400.0, 0.05, Integrator::kDopri5), turning(m, v, 35.0, 400.0, 0.1), lpp, v,
                   "5514 turn dopri5");
  expect_converged(zigzag(m, v, 10.0, 200.0, 0.05, Integrator::kDopri5), zigzag(m, v, 10.0, 200.0, 0.1), lpp, v,
                   "5514 10/10 dopri5");
}

}  // namespace
}  // namespace dissel
