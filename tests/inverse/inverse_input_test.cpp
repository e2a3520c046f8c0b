// Bad input to the inverse: each case gets an InputError that names the file and the line,
// or a flagged result; never a silent answer.
#include <stdexcept>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "dissel/core/error.h"
#include "dissel/inverse/inverse.h"
#include "inverse/inverse_cases.h"

namespace dissel {
namespace {

std::string straight_csv(int n, double speed, double dt = 1.0) {
  std::string s = "time_s,x_m,y_m\n";
  for (int i = 0; i < n; ++i) s += std::to_string(i * dt) + "," + std::to_string(speed * i * dt) + ",0\n";
  return s;
}

void expect_input_error(const std::string& text, const std::string& location_part, const std::string& expected_part) {
  try {
    parse_track_csv(text, "track.csv");
    FAIL() << "no error for:\n" << text.substr(0, 200);
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "track.csv");
    EXPECT_NE(e.location().find(location_part), std::string::npos) << e.what();
    EXPECT_NE(e.expected().find(expected_part), std::string::npos) << e.what();
  }
}

TEST(InverseInput, ReadsAGoodTrackWithHeadingsUnwrapped) {
  std::string s = "time_s,x_m,y_m,heading_deg,speed_m_s\n";
  for (int i = 0; i < 12; ++i)
    s += std::to_string(i) + "," + std::to_string(i * 8.0) + ",0," + (i % 2 ? "179" : "-179") + ",8\n";
  const Track t = parse_track_csv(s, "track.csv");
  ASSERT_EQ(t.size(), 12u);
  EXPECT_NEAR(t.heading_rad[1] - t.heading_rad[0], -2 * test::kInvDeg, 1e-12);
  EXPECT_EQ(t.line[0], 2);
}

TEST(InverseInput, TimesNotIncreasing) {
  std::string s = straight_csv(12, 8.0);
  s += "10,1000,0\n";
  expect_input_error(s, "line 14, column time_s", "strictly increasing");
}

TEST(InverseInput, NanField) {
  std::string s = straight_csv(12, 8.0);
  s += "12,nan,0\n";
  expect_input_error(s, "line 14", "finite");
}

TEST(InverseInput, TooFewPoints) { expect_input_error(straight_csv(5, 8.0), "", "at least 10 fixes"); }

TEST(InverseInput, MissingColumn) { expect_input_error("time_s,x_m\n0,0\n", "", ""); }

TEST(InverseInput, TrackFarOffTheShipsSpeed) {
  const SimulationModel model = build_simulation_model(test::kvlcc2_full_scale());
  const Track t = parse_track_csv(straight_csv(60, 3.0), "slow.csv");  // 3 m/s against 7.97 m/s
  InverseOptions o;
  o.approach_speed_m_s = test::kKvlcc2SpeedMs;
  o.noise_m = 0.5;
  try {
    invert_track(model, model.parameters, t, o);
    FAIL() << "no error for a track at 3 m/s";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "slow.csv");
    EXPECT_NE(e.expected().find("approach speed"), std::string::npos) << e.what();
  }
}

TEST(InverseInput, FunctionToleranceOutsideZeroToOne) {
  const SimulationModel model = build_simulation_model(test::kvlcc2_full_scale());
  const Track t = parse_track_csv(straight_csv(60, test::kKvlcc2SpeedMs), "track.csv");
  for (double tolerance : {0.0, -1e-6, 1.0, std::nan("")}) {
    InverseOptions o;
    o.approach_speed_m_s = test::kKvlcc2SpeedMs;
    o.noise_m = 0.5;
    o.function_tolerance = tolerance;
    try {
      invert_track(model, model.parameters, t, o);
      FAIL() << "no error for a function tolerance of " << tolerance;
    } catch (const InputError& e) {
      EXPECT_EQ(e.location(), "function_tolerance");
      EXPECT_NE(e.expected().find("(0, 1)"), std::string::npos) << e.what();
    }
  }
}

TEST(InverseInput, StallChi2AndThreadsOutOfRange) {
  const SimulationModel model = build_simulation_model(test::kvlcc2_full_scale());
  const Track t = parse_track_csv(straight_csv(60, test::kKvlcc2SpeedMs), "track.csv");
  for (int which = 0; which < 3; ++which) {
    InverseOptions o;
    o.approach_speed_m_s = test::kKvlcc2SpeedMs;
    o.noise_m = 0.5;
    if (which == 0) o.stall_chi2 = -0.5;
    if (which == 1) o.stall_chi2 = std::nan("");
    if (which == 2) o.num_threads = -1;
    try {
      invert_track(model, model.parameters, t, o);
      FAIL() << "no error for case " << which;
    } catch (const InputError& e) {
      EXPECT_EQ(e.location(), which < 2 ? "stall_chi2" : "num_threads") << e.what();
    }
  }
}

TEST(InverseInput, NoiseEstimatedFromTheTrack) {
  // A straight run with 0.5 m noise: the third-difference estimate comes back near 0.5 m.
  test::RoundTripCase c;
  Track t;
  std::mt19937 gen(3);
  std::normal_distribution<double> n(0.0, 0.5);
  for (int i = 0; i < 400; ++i) {
    t.time_s.push_back(i);
    t.x_m.push_back(8.0 * i + n(gen));
    t.y_m.push_back(0.001 * i * i + n(gen));
  }
  EXPECT_NEAR(estimate_position_noise(t), 0.5, 0.06);
}

TEST(InverseInput, RudderPriorNames) {
  // The names the CLI and the report campaigns accept, and nothing else.
  EXPECT_EQ(rudder_prior_from_name(kRudderPriorNames[0]), InverseOptions::RudderPrior::kSmooth);
  EXPECT_EQ(rudder_prior_from_name("held"), InverseOptions::RudderPrior::kHeld);
  EXPECT_THROW(rudder_prior_from_name("stepwise"), std::invalid_argument);
  EXPECT_THROW(rudder_prior_from_name("Held"), std::invalid_argument);
}

}  // namespace
}  // namespace dissel
