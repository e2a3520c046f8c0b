// The KVLCC2 L7 model with the MMG standard method (published constants, nothing tuned):
// the 35 deg port turning circle against the SIMMAN 2008 free-running test (advance 3.11
// Lpp, tactical diameter 3.08 Lpp; ../shared/data/kvlcc2/free_running_turning.csv), and the
// straight run that must hold its course, speed and attitude.
#include <gtest/gtest.h>

#include <cmath>

#include "dissel/io/csv.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "support/test_util.h"

namespace dissel {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

SimulationModel kvlcc2() {
  return build_simulation_model(load_ship(test::project_path("data/ships/kvlcc2-l7.json")));
}

TEST(Kvlcc2, PortTurningCircleMatchesTheFreeRunningTestWithinFivePercent) {
  const std::string data = test::shared_data_path("kvlcc2/free_running_turning.csv");
  DISSEL_REQUIRE_FILE(data);
  const CsvTable table = read_csv(data);
  double advance = 0, tactical = 0;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const std::string q = table.rows[i].cells[table.column("quantity")];
    if (q == "advance") advance = table.number(i, table.column("measured"));
    if (q == "tactical_diameter") tactical = table.number(i, table.column("measured"));
  }
  ASSERT_GT(advance, 0);
  ASSERT_GT(tactical, 0);
  const SimulationModel model = kvlcc2();
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = 1.1725;  // propeller at the self-propulsion point of this speed
  setup.duration_s = 300.0;  // long enough for a steady turn (the speed still falls at 120 s)
  setup.integrator.time_step_s = 0.05;
  const ManoeuvreRun run = run_turning(model, model.parameters, setup, -35.0 * kDeg);
  ASSERT_TRUE(run.result.completed) << run.result.message;
  const TurningMeasures m = turning_measures(track_samples(run.result), run.execute_time_s, "kvlcc2");
  const double lpp = model.ship.particulars.length_pp_m;
  ASSERT_TRUE(m.advance_m && m.tactical_diameter_m);
  EXPECT_NEAR(*m.advance_m / lpp / advance, 1.0, 0.05) << "advance " << *m.advance_m / lpp << " Lpp";
  EXPECT_NEAR(*m.tactical_diameter_m / lpp / tactical, 1.0, 0.05)
      << "tactical diameter " << *m.tactical_diameter_m / lpp << " Lpp";
  // A port turn heels the ship outward, to starboard, and slows it down.
  ASSERT_TRUE(m.steady_heel_rad && m.speed_loss_ratio);
  EXPECT_GT(*m.steady_heel_rad, 0.0);
  EXPECT_GT(*m.speed_loss_ratio, 0.2);
}

// A turn stopped a little after 180 deg of heading change (what the calibration does when it
// wants only the advance, transfer and tactical diameter) gives exactly the full run's records
// up to there, and so exactly its measures, in a fraction of the time.
TEST(Kvlcc2, TurnStoppedAfter180DegreesKeepsTheEarlyMeasuresExactly) {
  const SimulationModel model = kvlcc2();
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = 1.1725;
  setup.duration_s = 300.0;
  setup.integrator.time_step_s = 0.1;
  const ManoeuvreRun full = run_turning(model, model.parameters, setup, 35.0 * kDeg);
  setup.stop_after_heading_change_rad = 190.0 * kDeg;
  const ManoeuvreRun part = run_turning(model, model.parameters, setup, 35.0 * kDeg);
  ASSERT_TRUE(full.result.completed && part.result.completed) << part.result.message;
  EXPECT_FALSE(full.result.stopped_early);
  EXPECT_TRUE(part.result.stopped_early);
  const auto& pr = part.result.records;
  ASSERT_GT(pr.size(), 2u);
  ASSERT_LT(pr.size(), full.result.records.size() / 2);
  const double psi0 = pr.front().state(kYaw);
  // It ends at the first record past 190 deg.
  EXPECT_GT(std::abs(pr.back().state(kYaw) - psi0), 190.0 * kDeg);
  EXPECT_LE(std::abs(pr[pr.size() - 2].state(kYaw) - psi0), 190.0 * kDeg);
  for (std::size_t i = 0; i < pr.size(); ++i) {
    ASSERT_EQ(pr[i].time_s, full.result.records[i].time_s);
    ASSERT_EQ(pr[i].state, full.result.records[i].state) << "record " << i;
  }
  const TurningMeasures a = turning_measures(track_samples(full.result), full.execute_time_s, "full");
  const TurningMeasures b = turning_measures(track_samples(part.result), part.execute_time_s, "part");
  ASSERT_TRUE(a.tactical_diameter_m && b.tactical_diameter_m && b.advance_m && b.transfer_m && b.time_to_180_s);
  EXPECT_EQ(*a.tactical_diameter_m, *b.tactical_diameter_m);
  EXPECT_EQ(*a.advance_m, *b.advance_m);
  EXPECT_EQ(*a.transfer_m, *b.transfer_m);
  EXPECT_EQ(*a.time_to_180_s, *b.time_to_180_s);
}

TEST(Kvlcc2, SelfPropelledStraightRunHoldsCourseSpeedAndAttitude) {
  const SimulationModel model = kvlcc2();
  const double rps = self_propulsion_rps(model, model.parameters, 1.1725);
  // With R0' = 0.022 and w_P0 = 0.40 the MMG constants balance at about 11.8 rps; the
  // free-running test's 17.95 rps would give 130 N of thrust against 49 N of resistance
  // (docs/validation.md).
  EXPECT_GT(rps, 5.0);
  EXPECT_LT(rps, 17.95);
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = 1.1725;
  setup.duration_s = 200.0;
  const ManoeuvreRun run = run_turning(model, model.parameters, setup, 0.0);
  ASSERT_TRUE(run.result.completed) << run.result.message;
  const StateVector<double> first = run.result.records.front().state;
  const StateVector<double> last = run.result.records.back().state;
  EXPECT_NEAR(last(kYaw), first(kYaw), 1e-9);
  EXPECT_NEAR(last(kU), first(kU), 1e-6);
  EXPECT_NEAR(last(kV), 0.0, 1e-9);
  EXPECT_NEAR(last(kRoll), first(kRoll), 1e-9);
  EXPECT_NEAR(last(kZ), first(kZ), 1e-6);
  EXPECT_NEAR(last(kY), first(kY), 1e-6);
}

}  // namespace
}  // namespace dissel

namespace dissel {
namespace {

TEST(Kvlcc2, ZigzagReversesTheRudderExactlyAtTheCheckHeading) {
  const SimulationModel model = kvlcc2();
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = 1.1725;
  setup.duration_s = 150.0;
  setup.output_interval_s = 0.05;
  setup.integrator.time_step_s = 0.05;
  const double check = 10 * kDeg;
  const ManoeuvreRun run = run_zigzag(model, model.parameters, setup, 10 * kDeg, check);
  ASSERT_TRUE(run.result.completed) << run.result.message;
  const double psi0 = run.result.records.front().state(kYaw);
  int reversals = 0;
  for (std::size_t i = 1; i < run.result.records.size(); ++i) {
    const auto& a = run.result.records[i - 1];
    const auto& b = run.result.records[i];
    if (a.rudder_order_rad * b.rudder_order_rad < 0) {
      ++reversals;
      // The order flips in the output interval in which the heading change passes the check.
      EXPECT_LT(std::abs(a.state(kYaw) - psi0), check) << "t = " << a.time_s;
      EXPECT_GE(std::abs(b.state(kYaw) - psi0), check) << "t = " << b.time_s;
    }
  }
  EXPECT_GE(reversals, 4);
  // At the located switches themselves the heading change is the check angle, to the
  // integrator's accuracy (the switch time is bracketed to 1e-9 s).
  ASSERT_EQ(run.result.switch_times_s.size(), std::size_t(reversals));
  for (const StateVector<double>& x : run.result.switch_states)
    EXPECT_NEAR(std::abs(x(kYaw) - psi0), check, 1e-8);
  const ZigzagMeasures m =
      zigzag_measures(track_samples(run.result), run.execute_time_s, 10 * kDeg, check, "kvlcc2");
  ASSERT_TRUE(m.first_overshoot_rad && m.second_overshoot_rad);
  EXPECT_GT(*m.first_overshoot_rad, 0.0);
  EXPECT_GT(*m.second_overshoot_rad, *m.first_overshoot_rad);  // a course-unstable tanker
}

TEST(Kvlcc2, AdaptiveAndFixedStepIntegratorsAgree) {
  const SimulationModel model = kvlcc2();
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = 1.1725;
  setup.duration_s = 60.0;
  setup.integrator.time_step_s = 0.02;
  const ManoeuvreRun rk4 = run_turning(model, model.parameters, setup, 35 * kDeg);
  setup.integrator.method = Integrator::kDopri5;
  setup.integrator.relative_tolerance = 1e-8;
  setup.integrator.absolute_tolerance = 1e-8;
  const ManoeuvreRun dp = run_turning(model, model.parameters, setup, 35 * kDeg);
  ASSERT_TRUE(rk4.result.completed && dp.result.completed);
  ASSERT_EQ(rk4.result.records.size(), dp.result.records.size());
  const StateVector<double> d = rk4.result.records.back().state - dp.result.records.back().state;
  EXPECT_LT(std::hypot(d(kX), d(kY)), 1e-3) << "track difference after 70 s";
  EXPECT_LT(std::abs(d(kYaw)), 1e-5);
  EXPECT_LT(dp.result.rhs_evaluations, rk4.result.rhs_evaluations);
}

}  // namespace
}  // namespace dissel
