#include "dissel/manoeuvres/measures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "dissel/core/error.h"

namespace dissel {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// ---------------------------------------------------------------------------------------
// Analytic tracks. Each is written for a port turn from the origin along earth x, then
// placed: rotated to an initial heading, offset, and mirrored for a starboard turn.

struct Local {
  double xi = 0, eta = 0, theta = 0;  // position and heading change, port-turn frame
  double u = 0, v = 0, r = 0, drift = 0, roll = 0, rudder = 0;
};

struct Placement {
  double heading0 = 0.0;
  double x0 = 0.0, y0 = 0.0;
  int direction = 1;  // +1 port, -1 starboard (mirror about the original course)
};

TrackSample place(double t, const Local& l, const Placement& p) {
  const double sg = p.direction;
  const double c = std::cos(p.heading0), s = std::sin(p.heading0);
  const double eta = sg * l.eta;
  TrackSample a;
  a.time_s = t;
  a.x_m = p.x0 + c * l.xi - s * eta;
  a.y_m = p.y0 + s * l.xi + c * eta;
  a.heading_rad = p.heading0 + sg * l.theta;
  a.u_m_s = l.u;
  a.v_m_s = sg * l.v;
  a.yaw_rate_rad_s = sg * l.r;
  a.drift_rad = sg * l.drift;
  a.roll_rad = sg * l.roll;
  a.rudder_rad = sg * l.rudder;
  return a;
}

// Uneven sampling (alternating 0.5 s and 1.5 s steps, as an adaptive integrator might give),
// so that time means must be weighted by time and interpolation cannot rely on a grid.
std::vector<double> uneven_times(double t0, double t1) {
  std::vector<double> t;
  double now = t0;
  for (int k = 0; now <= t1 + 1e-9; ++k) {
    t.push_back(now);
    now += k % 2 == 0 ? 0.5 : 1.5;
  }
  return t;
}

// A straight approach at Va that enters, at te, a circle of radius R tangent to its course
// (centre on the port side). On the circle the speed decays from Va to Vs with time constant
// tau, so the heading change is s(τ)/R with the closed-form arc length s(τ). The geometry is
// an exact circle whatever the speed, which makes advance = transfer = R, tactical diameter
// = steady diameter = 2R exactly.
struct CircleRun {
  double radius = 400.0;
  double v_approach = 8.0;
  double v_steady = 6.0;
  double tau = 60.0;
  double te = 30.0;
  // Roll and drift channels: linear ramps from te (port-turn signs: heel outward positive,
  // drift negative), so that their time means over any span are known exactly. The
  // measures only average these channels, so they need not be consistent with (u, v).
  double roll0 = 0.02, roll1 = 1e-5;
  double drift0 = -0.08, drift1 = -2e-5;

  double arc(double tau_s) const {  // s(τ), τ = t - te
    return v_steady * tau_s + (v_approach - v_steady) * tau * (1.0 - std::exp(-tau_s / tau));
  }
  double speed(double tau_s) const {
    return v_steady + (v_approach - v_steady) * std::exp(-tau_s / tau);
  }
  // The time after te at which the arc is s: s(τ) is increasing and concave, so Newton from
  // s / Va, left of the root, converges monotonically.
  double tau_at_arc(double s) const {
    double x = s / v_approach;
    for (int i = 0; i < 100; ++i) {
      const double dx = (arc(x) - s) / speed(x);
      x -= dx;
      if (std::fabs(dx) < 1e-15 * (1.0 + x)) break;
    }
    return x;
  }
  Local at(double t) const {
    Local l;
    if (t < te) {
      l.xi = v_approach * (t - te);
      l.u = v_approach;
      return l;
    }
    const double tau_s = t - te;
    l.theta = arc(tau_s) / radius;
    l.xi = radius * std::sin(l.theta);
    l.eta = radius * (1.0 - std::cos(l.theta));
    l.u = speed(tau_s);
    l.r = l.u / radius;
    l.roll = roll0 + roll1 * tau_s;
    l.drift = drift0 + drift1 * tau_s;
    l.rudder = -35.0 * kDeg;  // port turn: negative rudder
    return l;
  }
  std::vector<TrackSample> samples(double turn_rad, const Placement& p) const {
    const double t_end = te + tau_at_arc(turn_rad * radius);
    std::vector<TrackSample> s;
    for (double t : uneven_times(0.0, t_end)) s.push_back(place(t, at(t), p));
    // End exactly at the requested heading change, so that the steady span is known.
    if (s.back().time_s < t_end - 1e-9) s.push_back(place(t_end, at(t_end), p));
    return s;
  }
};

void expect_rel(double actual, double expected, double rel, const std::string& what) {
  EXPECT_NEAR(actual, expected, rel * std::fabs(expected)) << what;
}

// The measures of CircleRun in closed form, for a run that turns `turn` radians.
void expect_circle_measures(const TurningMeasures& m, const CircleRun& c, double turn,
                            int direction) {
  const double R = c.radius;
  EXPECT_EQ(m.direction, direction);
  EXPECT_TRUE(m.reached_90);
  EXPECT_TRUE(m.reached_180);
  ASSERT_TRUE(m.advance_m && m.transfer_m && m.tactical_diameter_m);
  ASSERT_TRUE(m.time_to_90_s && m.time_to_180_s);
  expect_rel(*m.advance_m, R, 1e-6, "advance");
  expect_rel(*m.transfer_m, R, 1e-6, "transfer");
  expect_rel(*m.tactical_diameter_m, 2 * R, 1e-6, "tactical diameter");
  expect_rel(*m.time_to_90_s, c.tau_at_arc(0.5 * kPi * R), 1e-9, "time to 90");
  expect_rel(*m.time_to_180_s, c.tau_at_arc(kPi * R), 1e-9, "time to 180");
  EXPECT_DOUBLE_EQ(m.approach_speed_m_s, c.v_approach);

  ASSERT_TRUE(m.steady_diameter_m && m.steady_fit_span_rad && m.steady_fit_start_time_s);
  expect_rel(*m.steady_diameter_m, 2 * R, 1e-6, "steady diameter");
  EXPECT_LT(*m.steady_fit_rms_m, 1e-6 * R);
  // The window: the last 360° when the run turned 540° or more, else everything after 180°.
  const double start_turn = turn >= 3 * kPi ? turn - 2 * kPi : kPi;
  EXPECT_EQ(m.steady_fit_basis,
            turn >= 3 * kPi ? SteadyFitBasis::kLast360 : SteadyFitBasis::kAfter180);
  EXPECT_NEAR(*m.steady_fit_span_rad, turn - start_turn, 1e-9);
  const double tau_start = c.tau_at_arc(start_turn * R);
  const double tau_end = c.tau_at_arc(turn * R);
  EXPECT_NEAR(*m.steady_fit_start_time_s, c.te + tau_start, 1e-6);

  // Means over [start, end]: the speed mean is the arc over the time; yaw rate likewise;
  // roll and drift are linear ramps, for which the trapezoidal mean is exact. The speed
  // mean carries the trapezoidal error of the exponential, h²/12 |V''| / V: up to 6e-7 when
  // the span starts at 180°, where the speed is still falling (1.5 s steps, τ = 60 s).
  const double duration = tau_end - tau_start;
  const double v_mean = (turn - start_turn) * R / duration;
  expect_rel(*m.steady_speed_m_s, v_mean, 2e-6, "steady speed");
  expect_rel(*m.steady_yaw_rate_rad_s, (turn - start_turn) / duration, 2e-6, "steady yaw rate");
  const double tau_mid = 0.5 * (tau_start + tau_end);
  expect_rel(*m.steady_heel_rad, c.roll0 + c.roll1 * tau_mid, 1e-9, "steady heel (outward)");
  expect_rel(*m.steady_drift_rad, -(c.drift0 + c.drift1 * tau_mid), 1e-9,
             "steady drift (bow inside)");
  expect_rel(*m.steady_speed_ratio, v_mean / c.v_approach, 2e-6, "speed ratio");
  EXPECT_NEAR(*m.speed_loss_ratio, 1.0 - v_mean / c.v_approach, 2e-6);
}

TEST(TurningMeasures, CircleTangentToTheCourseGivesTheExactMeasures) {
  const CircleRun c;
  const double turn = 720.0 * kDeg;
  const auto s = c.samples(turn, {});
  const TurningMeasures m = turning_measures(s, c.te, "circle");
  expect_circle_measures(m, c, turn, 1);
  EXPECT_TRUE(m.warnings.empty());
  // The centre of the steady circle is R to port of the execute point.
  EXPECT_NEAR(*m.steady_centre_x_m, 0.0, 1e-6 * c.radius);
  EXPECT_NEAR(*m.steady_centre_y_m, c.radius, 1e-6 * c.radius);
}

TEST(TurningMeasures, MirroredRotatedAndOffsetTracksGiveTheSameMeasures) {
  const CircleRun c;
  const double turn = 600.0 * kDeg;
  const TurningMeasures base = turning_measures(c.samples(turn, {}), c.te, "base");
  for (const Placement p : {Placement{0.0, 0.0, 0.0, -1}, Placement{2.3, 1234.0, -567.0, 1},
                            Placement{-4.0, -8.0e4, 3.0e5, -1}}) {
    SCOPED_TRACE("heading0 " + std::to_string(p.heading0) + ", direction " +
                 std::to_string(p.direction));
    const TurningMeasures m = turning_measures(c.samples(turn, p), c.te, "placed");
    expect_circle_measures(m, c, turn, p.direction);
    // And equal to the unplaced run beyond the analytic tolerance: only rounding differs.
    EXPECT_NEAR(*m.advance_m, *base.advance_m, 1e-6);
    EXPECT_NEAR(*m.transfer_m, *base.transfer_m, 1e-6);
    EXPECT_NEAR(*m.tactical_diameter_m, *base.tactical_diameter_m, 1e-6);
    EXPECT_NEAR(*m.steady_diameter_m, *base.steady_diameter_m, 1e-6);
    EXPECT_NEAR(*m.time_to_90_s, *base.time_to_90_s, 1e-9);
    EXPECT_NEAR(*m.steady_heel_rad, *base.steady_heel_rad, 1e-12);
    EXPECT_NEAR(*m.steady_drift_rad, *base.steady_drift_rad, 1e-12);
    EXPECT_NEAR(*m.steady_yaw_rate_rad_s, *base.steady_yaw_rate_rad_s, 1e-12);
  }
}

TEST(TurningMeasures, ShortRunFitsTheSteadyCircleAfter180Degrees) {
  const CircleRun c;
  const double turn = 450.0 * kDeg;  // below 540°: no full turn after the first 180°
  // From 180° the speed is still falling (1.6 % over the span): the means are checked here,
  // so without the steadiness test (TurningMeasures.UnsteadyValuesAreLeftOutWithAWarning).
  const TurningMeasures m = turning_measures(c.samples(turn, {1.0, 5.0, 7.0, -1}), c.te, "short",
                                             SteadyTolerances::none());
  expect_circle_measures(m, c, turn, -1);
  EXPECT_NEAR(*m.steady_fit_span_rad, 270.0 * kDeg, 1e-9);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("less than 540"), std::string::npos) << m.warnings[0];
}

TEST(TurningMeasures, ExecuteBetweenSamplesOnTheStraightApproach) {
  // The order is given 3.3 s before the track leaves the straight (as a rudder's travel
  // delays the turn), on a 1 s grid that holds neither instant. The reference is then
  // interpolated on the straight, where the cubic is exact, and the closed forms shift by
  // the straight run: advance R + V·3.3 s, times + 3.3 s; transfer and diameters unchanged.
  const CircleRun c;
  const double delay = 3.3, t_order = c.te - delay;
  const double turn = 720.0 * kDeg;
  std::vector<TrackSample> s;
  for (double t = 0.45; t < c.te + c.tau_at_arc(turn * c.radius); t += 1.0) {
    s.push_back(place(t, c.at(t), {0.6, 0.0, -30.0, -1}));
  }
  const TurningMeasures m = turning_measures(s, t_order, "between");
  ASSERT_TRUE(m.advance_m && m.tactical_diameter_m && m.steady_diameter_m);
  expect_rel(*m.advance_m, c.radius + c.v_approach * delay, 1e-6, "advance");
  expect_rel(*m.transfer_m, c.radius, 1e-6, "transfer");
  expect_rel(*m.tactical_diameter_m, 2 * c.radius, 1e-6, "tactical diameter");
  expect_rel(*m.time_to_90_s, delay + c.tau_at_arc(0.5 * kPi * c.radius), 1e-9, "time to 90");
  expect_rel(*m.time_to_180_s, delay + c.tau_at_arc(kPi * c.radius), 1e-9, "time to 180");
  expect_rel(*m.steady_diameter_m, 2 * c.radius, 1e-6, "steady diameter");
}

TEST(TurningMeasures, UnreachedHeadingChangesLeaveTheMeasuresEmpty) {
  const CircleRun c;
  const TurningMeasures m60 = turning_measures(c.samples(60.0 * kDeg, {}), c.te, "60");
  EXPECT_FALSE(m60.reached_90);
  EXPECT_FALSE(m60.reached_180);
  EXPECT_FALSE(m60.advance_m || m60.transfer_m || m60.time_to_90_s);
  EXPECT_FALSE(m60.tactical_diameter_m || m60.steady_diameter_m || m60.steady_speed_m_s);
  EXPECT_EQ(m60.steady_fit_basis, SteadyFitBasis::kNone);
  ASSERT_EQ(m60.warnings.size(), 2u);
  EXPECT_NE(m60.warnings[0].find("90°"), std::string::npos);

  const TurningMeasures m120 = turning_measures(c.samples(120.0 * kDeg, {}), c.te, "120");
  EXPECT_TRUE(m120.reached_90);
  EXPECT_FALSE(m120.reached_180);
  EXPECT_NEAR(*m120.advance_m, c.radius, 1e-6 * c.radius);
  EXPECT_FALSE(m120.tactical_diameter_m || m120.steady_diameter_m);
  EXPECT_EQ(m120.warnings.size(), 1u);

  // No turn at all.
  std::vector<TrackSample> straight;
  for (int k = 0; k < 10; ++k) straight.push_back(place(k, Local{8.0 * k}, {}));
  const TurningMeasures none = turning_measures(straight, 2.0, "straight");
  EXPECT_EQ(none.direction, 0);
  EXPECT_EQ(none.warnings.size(), 1u);
}

TEST(TurningMeasures, NoisyCircleGivesTheDiameterWithinItsStatisticalError) {
  // Position noise σ = 0.5 m on each axis, heading noise 0.05°. For N points spread over a
  // full circle the radius estimate has standard deviation σ/√N; with N ≈ 420 the diameter's
  // is ≈ 0.05 m and the tolerance 0.25 m is five of them.
  const unsigned seed = 20240611u;
  std::cout << "noisy circle: seed " << seed << "\n";
  std::mt19937 rng(seed);
  std::normal_distribution<double> position(0.0, 0.5), heading(0.0, 0.05 * kDeg);
  CircleRun c;
  c.v_approach = c.v_steady = 6.0;
  const double R = c.radius;
  const double t_end = c.te + c.tau_at_arc(800.0 * kDeg * R);
  std::vector<TrackSample> s;
  for (double t = 0.0; t <= t_end; t += 1.0) {
    TrackSample a = place(t, c.at(t), {0.4, 100.0, 200.0, -1});
    a.x_m += position(rng);
    a.y_m += position(rng);
    a.heading_rad += heading(rng);
    s.push_back(a);
  }
  const TurningMeasures m = turning_measures(s, c.te, "noisy");
  ASSERT_TRUE(m.steady_diameter_m);
  EXPECT_EQ(m.steady_fit_basis, SteadyFitBasis::kLast360);
  EXPECT_NEAR(*m.steady_diameter_m, 2 * R, 0.25);
  // The fit residual estimates the noise: the radial component has standard deviation σ,
  // and its rms over N points scatters by σ/√(2N) ≈ 0.017 m.
  EXPECT_NEAR(*m.steady_fit_rms_m, 0.5, 0.06);
  // Advance and transfer take one interpolated position (noise gain below 1) at a crossing
  // time perturbed by the heading noise (R δψ ≈ 0.35 m across): 3 m is ample.
  EXPECT_NEAR(*m.advance_m, R, 3.0);
  EXPECT_NEAR(*m.transfer_m, R, 3.0);
  EXPECT_NEAR(*m.tactical_diameter_m, 2 * R, 3.0);
}

TEST(TurningMeasures, ShortNoisyArcGivesAnUnbiasedDiameter) {
  // 240° of turn, so the circle is fitted over only 60° after 180°, with σ = 2 m position
  // noise: the regime where an algebraic (Kåsa) fit alone is biased toward small circles
  // (measured: -9.5 m on the diameter, eight standard errors). The geometric fit is
  // unbiased: over 100 records the mean error must lie within 3 standard errors of zero.
  const unsigned base_seed = 7000u;
  std::cout << "short noisy arcs: seeds " << base_seed << " to " << base_seed + 99 << "\n";
  CircleRun c;
  c.v_approach = c.v_steady = 6.0;
  const double R = c.radius;
  const double t_end = c.te + c.tau_at_arc(240.0 * kDeg * R);
  const int runs = 100;
  double sum = 0.0, sum2 = 0.0;
  for (int run = 0; run < runs; ++run) {
    std::mt19937 rng(base_seed + run);
    std::normal_distribution<double> noise(0.0, 2.0);
    std::vector<TrackSample> s;
    for (double t = 0.0; t <= t_end; t += 1.0) {
      TrackSample a = place(t, c.at(t), {});
      a.x_m += noise(rng);
      a.y_m += noise(rng);
      s.push_back(a);
    }
    const TurningMeasures m = turning_measures(s, c.te, "short arc");
    ASSERT_EQ(m.steady_fit_basis, SteadyFitBasis::kAfter180);
    const double e = *m.steady_diameter_m - 2 * R;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / runs;
  const double standard_error = std::sqrt((sum2 / runs - mean * mean) / runs);
  EXPECT_LT(std::fabs(mean), 3.0 * standard_error) << "mean " << mean;
  EXPECT_LT(standard_error, 2.0);  // σ_D ≈ 11 m for 60° of arc: the fit is not degenerate
}

// A steady value only where the run is steady over its window: the circle run of 720°
// (its speed settled to 3e-4 over the last 360°) keeps every steady value; the same run
// with a roll oscillation of 1° amplitude, or a drift one of 0.5°, or the speed still
// falling (the window from 180° of a 450° turn), loses that value and says why.
TEST(TurningMeasures, UnsteadyValuesAreLeftOutWithAWarning) {
  const CircleRun c;
  const auto steady = c.samples(720.0 * kDeg, {});
  const TurningMeasures m = turning_measures(steady, c.te, "steady");
  EXPECT_TRUE(m.steady_heel_rad && m.steady_drift_rad && m.steady_speed_m_s && m.steady_yaw_rate_rad_s &&
              m.steady_diameter_m);
  EXPECT_TRUE(m.warnings.empty());
  auto with = [&](double roll_amplitude, double drift_amplitude) {
    auto s = steady;
    for (auto& x : s) {
      x.roll_rad += roll_amplitude * std::sin(0.3 * x.time_s);
      x.drift_rad += drift_amplitude * std::sin(0.2 * x.time_s);
    }
    return turning_measures(s, c.te, "rolling");
  };
  const TurningMeasures rolling = with(1.0 * kDeg, 0.0);
  EXPECT_FALSE(rolling.steady_heel_rad);
  EXPECT_TRUE(rolling.steady_drift_rad && rolling.steady_diameter_m && rolling.steady_speed_m_s);
  ASSERT_EQ(rolling.warnings.size(), 1u);
  EXPECT_NE(rolling.warnings[0].find("heel swings by 2"), std::string::npos) << rolling.warnings[0];
  const TurningMeasures yawing = with(0.0, 0.5 * kDeg);
  EXPECT_FALSE(yawing.steady_drift_rad);
  EXPECT_TRUE(yawing.steady_heel_rad);
  // Inside the tolerance the value stays (a 0.2° swing on the ramp's 0.2°).
  EXPECT_TRUE(with(0.1 * kDeg, 0.0).steady_heel_rad);
  const TurningMeasures slowing = turning_measures(c.samples(450.0 * kDeg, {}), c.te, "slowing");
  EXPECT_FALSE(slowing.steady_speed_m_s || slowing.speed_loss_ratio || slowing.steady_speed_ratio);
  EXPECT_TRUE(slowing.steady_diameter_m);  // the circle is exact whatever the speed
  bool said = false;
  for (const auto& w : slowing.warnings) said = said || w.find("the speed swings") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(TurningMeasures, SpiralApproachConvergesToTheSteadyDiameter) {
  // Radius of curvature R (1 + a e^(-τ/T)) at constant speed: the heading change is
  // (V/R)(τ + T ln((1 + a e^(-τ/T)) / (1 + a))) in closed form and the position its
  // quadrature (Simpson, 40 sub-steps a sample: error far below the checks). Over the last
  // 360° the radius lies between R and R (1 + a e^(-τ_start/T)), so the fitted diameter must
  // lie in [2R, 2R (1 + a e^(-τ_start/T))] and tend to 2R as the run gets longer.
  const double R = 300.0, V = 7.0, a = 1.0, T = 150.0, te = 10.0;
  auto theta = [&](double tau) {
    return tau <= 0 ? 0.0 : V / R * (tau + T * std::log((1 + a * std::exp(-tau / T)) / (1 + a)));
  };
  double previous_error = std::numeric_limits<double>::infinity();
  for (double turns : {2.0, 3.0, 4.0, 6.0}) {
    SCOPED_TRACE("turns " + std::to_string(turns));
    std::vector<TrackSample> s;
    double xi = -V * te, eta = 0.0;
    const double dt = 1.0;
    for (double t = 0.0;; t += dt) {
      Local l;
      l.xi = xi;
      l.eta = eta;
      l.theta = theta(t - te);
      l.u = V;
      l.r = t < te ? 0.0 : V / (R * (1 + a * std::exp(-(t - te) / T)));
      s.push_back(place(t, l, {0.9, -50.0, 20.0, 1}));
      if (l.theta > turns * 2 * kPi) break;
      const int m = 40;
      const double h = dt / m;
      for (int i = 0; i < m; ++i) {
        const double t0 = t + i * h - te;
        const double f0 = theta(t0), f1 = theta(t0 + h / 2), f2 = theta(t0 + h);
        xi += V * h / 6 * (std::cos(f0) + 4 * std::cos(f1) + std::cos(f2));
        eta += V * h / 6 * (std::sin(f0) + 4 * std::sin(f1) + std::sin(f2));
      }
    }
    // A spiral is not steady by construction; the fitted diameter's bracket is the point.
    const TurningMeasures m = turning_measures(s, te, "spiral", SteadyTolerances::none());
    ASSERT_TRUE(m.steady_diameter_m);
    EXPECT_EQ(m.steady_fit_basis, SteadyFitBasis::kLast360);
    const double tau_start = *m.steady_fit_start_time_s - te;
    const double upper = 2 * R * (1 + a * std::exp(-tau_start / T));
    EXPECT_GE(*m.steady_diameter_m, 2 * R);
    EXPECT_LE(*m.steady_diameter_m, upper);
    // The mean yaw rate V/ρ is bracketed the same way.
    EXPECT_LE(*m.steady_yaw_rate_rad_s, V / R);
    EXPECT_GE(*m.steady_yaw_rate_rad_s, 2 * V / upper);
    const double error = *m.steady_diameter_m - 2 * R;
    EXPECT_LT(error, previous_error);
    previous_error = error;
    if (turns == 6.0) {
      EXPECT_LT(error / (2 * R), 1e-4);
      EXPECT_NEAR(*m.steady_yaw_rate_rad_s, V / R, 1e-4 * V / R);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Bad input.

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(TurningMeasures, BadInputNamesTheSample) {
  const CircleRun c;
  const auto good = c.samples(200.0 * kDeg, {});
  EXPECT_NE(error_of([&] { turning_measures({good[0]}, 0.0, "one"); }).find("at least 2"),
            std::string::npos);
  auto s = good;
  s[5].time_s = s[4].time_s;
  std::string what = error_of([&] { turning_measures(s, c.te, "times"); });
  EXPECT_NE(what.find("sample 5, field time_s"), std::string::npos) << what;
  s = good;
  s[3].roll_rad = std::nan("");
  what = error_of([&] { turning_measures(s, c.te, "nan"); });
  EXPECT_NE(what.find("sample 3, field roll_rad"), std::string::npos) << what;
  s = good;
  s[7].x_m = std::numeric_limits<double>::infinity();
  what = error_of([&] { zigzag_measures(s, c.te, 0.1, 0.1, "inf"); });
  EXPECT_NE(what.find("sample 7, field x_m"), std::string::npos) << what;
  s = good;
  for (std::size_t k = 40; k < s.size(); ++k) s[k].heading_rad -= 2 * kPi;  // wrapped
  what = error_of([&] { turning_measures(s, c.te, "wrapped"); });
  EXPECT_NE(what.find("sample 40, field heading_rad"), std::string::npos) << what;
  what = error_of([&] { turning_measures(good, good.back().time_s + 1.0, "late"); });
  EXPECT_NE(what.find("execute_time_s"), std::string::npos) << what;
  what = error_of([&] { initial_turning_distance(good, -1.0, 10 * kDeg, "early"); });
  EXPECT_NE(what.find("execute_time_s"), std::string::npos) << what;
  what = error_of([&] { zigzag_measures(good, c.te, 0.0, 0.1, "rudder"); });
  EXPECT_NE(what.find("rudder_rad"), std::string::npos) << what;
  what = error_of([&] { zigzag_measures(good, c.te, 0.1, -0.1, "check"); });
  EXPECT_NE(what.find("heading_check_rad"), std::string::npos) << what;
}

// ---------------------------------------------------------------------------------------
// Initial turning distance.

TEST(InitialTurningDistance, IsTheArcToTheGivenHeadingChange) {
  CircleRun c;
  c.v_approach = c.v_steady = 6.0;  // constant speed: the trapezoidal integral is exact
  const auto s = c.samples(90.0 * kDeg, {0.3, 10.0, 10.0, -1});
  const std::optional<double> d = initial_turning_distance(s, c.te, 10 * kDeg, "circle");
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d, c.radius * 10 * kDeg, 1e-9 * c.radius);
  // With the speed decaying the heading change is s/R still; the trapezoid of the
  // exponential speed carries h²/12 |V''| t ≈ 2e-3 m.
  const CircleRun decaying;
  const auto s2 = decaying.samples(90.0 * kDeg, {});
  EXPECT_NEAR(*initial_turning_distance(s2, decaying.te, 10 * kDeg, "decaying"),
              decaying.radius * 10 * kDeg, 5e-3);
  // From before the execute the straight run counts too.
  EXPECT_NEAR(*initial_turning_distance(s, c.te - 5.0, 10 * kDeg, "early"),
              c.radius * 10 * kDeg + 5.0 * c.v_approach, 1e-9 * c.radius);
  EXPECT_FALSE(initial_turning_distance(s, c.te, 95 * kDeg, "never"));
}

// ---------------------------------------------------------------------------------------
// Zigzag.

// Heading change c - A sin(ω τ + φ0) from the execute, with sin φ0 = c/A: zero at the
// execute, first to starboard (decreasing), swinging between c - A and c + A. Crossings of
// ∓ψ and the extrema are in closed form, and the two overshoots differ (A - c - ψ and
// A + c - ψ).
struct SineZigzag {
  double amplitude = 16.0 * kDeg, offset = 3.0 * kDeg, check = 10.0 * kDeg;
  double delta = 10.0 * kDeg;
  double omega = 2 * kPi / 60.0;
  double te = 20.0, psi0 = 0.7;
  double phase() const { return std::asin(offset / amplitude); }
  // Arguments x = ω τ + φ0 of the executes and extrema.
  std::vector<double> execute_args() const {
    const double up = std::asin((offset + check) / amplitude);    // reaches -ψ
    const double down = std::asin((offset - check) / amplitude);  // reaches +ψ (negative)
    return {up, kPi - down, 2 * kPi + up, 3 * kPi - down, 4 * kPi + up};
  }
  double time_of(double x) const { return te + (x - phase()) / omega; }
  std::vector<TrackSample> samples(int direction, double dt) const {
    const auto executes = execute_args();
    std::vector<TrackSample> s;
    // The record ends at x = 15 rad: after the fifth extremum (x = 4π + π/2), before the
    // sixth execute (x = 5π - asin((c - ψ)/A)).
    for (double t = 0.0; t <= time_of(15.0); t += dt) {
      TrackSample a;
      a.time_s = t;
      a.u_m_s = 7.0;
      double dpsi = 0.0, rudder = 0.0;
      if (t >= te) {
        dpsi = offset - amplitude * std::sin(omega * (t - te) + phase());
        int reversals = 0;
        for (double x : executes) reversals += t >= time_of(x) ? 1 : 0;
        rudder = reversals % 2 == 0 ? delta : -delta;  // starboard first
      }
      // Written for a starboard first turn (direction -1); direction +1 mirrors it.
      a.heading_rad = psi0 - direction * dpsi;
      a.rudder_rad = -direction * rudder;
      a.x_m = 7.0 * t;
      s.push_back(a);
    }
    return s;
  }
};

TEST(ZigzagMeasures, SinusoidGivesTheClosedFormExecutesAndOvershoots) {
  const SineZigzag z;
  for (int direction : {-1, 1}) {
    SCOPED_TRACE("first direction " + std::to_string(direction));
    // Interpolation error of the cubic: A (ω h)⁴ / 43 ≈ 5e-8 rad at h = 0.5 s; the execute
    // times follow to that over the heading rate (≈ 3e-6 s). The peak is flat, so its time
    // is ill-conditioned (an error ε in heading moves it by up to √(2ε/|ψ''|) ≈ 5e-3 s);
    // measured 3e-5 s, checked to 1e-3 s.
    const ZigzagMeasures m =
        zigzag_measures(z.samples(direction, 0.5), z.te, z.delta, z.check, "sine");
    EXPECT_EQ(m.first_direction, direction);
    const auto args = z.execute_args();
    ASSERT_EQ(m.execute_times_s.size(), args.size());
    for (std::size_t n = 0; n < args.size(); ++n) {
      EXPECT_NEAR(m.execute_times_s[n], z.time_of(args[n]), 1e-4) << "execute " << n + 1;
    }
    const double over1 = z.amplitude - z.offset - z.check;
    const double over2 = z.amplitude + z.offset - z.check;
    ASSERT_TRUE(m.first_overshoot_rad && m.second_overshoot_rad);
    EXPECT_NEAR(*m.first_overshoot_rad, over1, 1e-6);
    EXPECT_NEAR(*m.second_overshoot_rad, over2, 1e-6);
    ASSERT_EQ(m.overshoots_rad.size(), 5u);  // the record ends after the fifth extremum
    EXPECT_NEAR(m.overshoots_rad[2], over1, 1e-6);
    EXPECT_NEAR(m.overshoots_rad[3], over2, 1e-6);
    for (std::size_t n = 0; n < m.extremum_times_s.size(); ++n) {
      EXPECT_NEAR(m.extremum_times_s[n], z.time_of(kPi / 2 + n * kPi), 1e-3) << n;
      const double peak = n % 2 == 0 ? z.offset - z.amplitude : z.offset + z.amplitude;
      EXPECT_NEAR(m.extremum_heading_change_rad[n], -direction * peak, 1e-6);
    }
    EXPECT_NEAR(*m.initial_turning_time_s, z.time_of(args[0]) - z.te, 1e-4);
    EXPECT_NEAR(*m.time_to_second_execute_s, z.time_of(args[1]) - z.te, 1e-4);
    EXPECT_NEAR(*m.first_cycle_period_s, 2 * kPi / z.omega, 1e-4);
    EXPECT_TRUE(m.warnings.empty());
  }
}

// First-order (Nomoto) heading response T r' + r = -K δ to a bang-bang rudder reversed at
// ∓ψ: piecewise closed form. On piece j (from switch time t_j with rate r_j and rudder δ_j)
//   r = -K δ_j + (r_j + K δ_j) e^(-τ/T),  ψ = ψ_j - K δ_j τ + (r_j + K δ_j) T (1 - e^(-τ/T)).
// The switches are found here by bisection on that closed form (independent of the library's
// interpolation), the extremum of piece j at r = 0: τ* = T ln((r_j + K δ_j) / (K δ_j)).
struct NomotoZigzag {
  double K = 0.08, T = 12.0, delta = 10.0 * kDeg, check = 10.0 * kDeg;
  double te = 10.0, psi0 = -0.3;
  struct Piece {
    double t0, psi, r, rudder;
  };
  std::vector<Piece> pieces;
  std::vector<double> switches, extremum_psi;

  double psi_at(const Piece& p, double tau) const {
    const double kd = K * p.rudder;
    return p.psi - kd * tau + (p.r + kd) * T * (1 - std::exp(-tau / T));
  }
  double r_at(const Piece& p, double tau) const {
    const double kd = K * p.rudder;
    return -kd + (p.r + kd) * std::exp(-tau / T);
  }
  explicit NomotoZigzag(int n_switches) {
    Piece p{te, psi0, 0.0, delta};  // starboard first
    for (int j = 0; j < n_switches; ++j) {
      pieces.push_back(p);
      const double kd = K * p.rudder;
      const double tau_ext = p.r == 0.0 ? 0.0 : T * std::log((p.r + kd) / kd);
      if (j > 0) extremum_psi.push_back(psi_at(p, tau_ext) - psi0);
      const double target = p.rudder > 0 ? -check : check;  // starboard rudder: heading falls
      double lo = tau_ext, hi = tau_ext + 1.0;
      auto miss = [&](double tau) {
        return (psi_at(p, tau) - psi0 - target) * (p.rudder > 0 ? 1 : -1);
      };
      while (miss(hi) > 0) hi *= 2;
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (miss(mid) > 0 ? lo : hi) = mid;
      }
      const double tau_switch = 0.5 * (lo + hi);
      switches.push_back(p.t0 + tau_switch);
      p = Piece{p.t0 + tau_switch, psi_at(p, tau_switch), r_at(p, tau_switch), -p.rudder};
    }
    pieces.push_back(p);
    const double kd = K * p.rudder;
    extremum_psi.push_back(psi_at(p, T * std::log((p.r + kd) / kd)) - psi0);
  }
  TrackSample at(double t) const {
    TrackSample a;
    a.time_s = t;
    a.u_m_s = 6.0;
    a.heading_rad = psi0;
    if (t < te) return a;
    const Piece* p = &pieces[0];
    for (const Piece& q : pieces) {
      if (t >= q.t0) p = &q;
    }
    a.heading_rad = psi_at(*p, t - p->t0);
    a.yaw_rate_rad_s = r_at(*p, t - p->t0);
    a.rudder_rad = p->rudder;
    return a;
  }
};

TEST(ZigzagMeasures, FirstOrderResponseToBangBangRudderGivesTheKnownOvershoots) {
  const NomotoZigzag z(4);
  // The record ends a little after the extremum following the fourth switch.
  std::vector<TrackSample> s;
  const double t_end = z.switches.back() + 40.0;
  for (double t = 0.0; t <= t_end; t += 0.25) s.push_back(z.at(t));
  const ZigzagMeasures m = zigzag_measures(s, z.te, z.delta, z.check, "nomoto");
  EXPECT_EQ(m.first_direction, -1);
  ASSERT_EQ(m.execute_times_s.size(), 4u);
  // ψ'' jumps by 2Kδ/T at each switch, which is where the crossing is: the cubic spanning
  // that kink is off by O(h² · 2Kδ/T) ≈ 1e-5 rad, i.e. O(1e-3 s) over the rate Kδ
  // (measured: 2e-4 s).
  for (std::size_t n = 0; n < 4; ++n) {
    EXPECT_NEAR(m.execute_times_s[n], z.switches[n], 1e-3) << "execute " << n + 1;
  }
  ASSERT_EQ(m.overshoots_rad.size(), 4u);
  for (std::size_t n = 0; n < 4; ++n) {
    // The extrema are at r = 0, seconds away from the kinks: interpolation error ~ 1e-9.
    EXPECT_NEAR(m.overshoots_rad[n], std::fabs(z.extremum_psi[n]) - z.check, 1e-8) << n;
    EXPECT_NEAR(m.extremum_heading_change_rad[n], z.extremum_psi[n], 1e-8) << n;
  }
  // The first overshoot is smaller than the second: the first swing starts from rest.
  EXPECT_LT(*m.first_overshoot_rad, *m.second_overshoot_rad);
  EXPECT_NEAR(*m.initial_turning_time_s, z.switches[0] - z.te, 1e-3);
  EXPECT_NEAR(*m.time_to_second_execute_s, z.switches[1] - z.te, 1e-3);
  EXPECT_NEAR(*m.first_cycle_period_s, z.switches[2] - z.switches[0], 2e-3);
}

TEST(ZigzagMeasures, IncompleteRecordsReportWhatTheyReach) {
  const NomotoZigzag z(2);
  std::vector<TrackSample> s;
  // Stop before the heading turns back after the second execute.
  for (double t = 0.0; t <= z.switches[1] + 1.0; t += 0.5) s.push_back(z.at(t));
  const ZigzagMeasures m = zigzag_measures(s, z.te, z.delta, z.check, "short");
  EXPECT_EQ(m.execute_times_s.size(), 2u);
  EXPECT_TRUE(m.first_overshoot_rad);
  EXPECT_FALSE(m.second_overshoot_rad);
  EXPECT_FALSE(m.first_cycle_period_s);
  EXPECT_TRUE(m.time_to_second_execute_s);
  EXPECT_FALSE(m.warnings.empty());

  // No rudder channel: the side is taken from the heading, with a warning.
  for (TrackSample& a : s) a.rudder_rad = 0.0;
  const ZigzagMeasures no_rudder = zigzag_measures(s, z.te, z.delta, z.check, "no rudder");
  EXPECT_EQ(no_rudder.first_direction, -1);
  EXPECT_EQ(no_rudder.execute_times_s.size(), 2u);
  EXPECT_NE(no_rudder.warnings[0].find("taken from the heading"), std::string::npos);
}

// ---------------------------------------------------------------------------------------
// IMO criteria.

ImoInputs imo(double length_m, double speed_m_s) {
  ImoInputs in;
  in.length_pp_m = length_m;
  in.approach_speed_m_s = speed_m_s;
  return in;
}

const ImoCriterion* find(const ImoCheck& c, const std::string& name) {
  for (const ImoCriterion& k : c.criteria) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

TEST(ImoCheck, OvershootBandsFollowLengthOverSpeed) {
  const double L = 150.0;
  struct Case {
    double lv, first_deg, second_deg;
  };
  // Just below 10 s, between (two points), at 30 s and above: the bands are continuous.
  for (const Case k :
       {Case{9.99, 10.0, 25.0}, Case{10.0, 10.0, 25.0}, Case{20.0, 15.0, 32.5},
        Case{29.99, 19.995, 39.9925}, Case{30.0, 20.0, 40.0}, Case{45.0, 20.0, 40.0}}) {
    SCOPED_TRACE("L/V " + std::to_string(k.lv));
    ImoInputs in;
    in.length_pp_m = L;
    in.approach_speed_m_s = L / k.lv;
    in.zigzag_10_first_overshoot_rad = (k.first_deg - 1e-9) * kDeg;    // just under: passes
    in.zigzag_10_second_overshoot_rad = (k.second_deg + 0.01) * kDeg;  // just over: fails
    const ImoCheck c = imo_check(in, "imo");
    EXPECT_NEAR(c.length_over_speed_s, k.lv, 1e-12);
    ASSERT_EQ(c.criteria.size(), 2u);
    const ImoCriterion* first = find(c, "zigzag_10_10_first_overshoot");
    const ImoCriterion* second = find(c, "zigzag_10_10_second_overshoot");
    ASSERT_TRUE(first && second);
    EXPECT_NEAR(first->limit, k.first_deg * kDeg, 1e-12);
    EXPECT_NEAR(second->limit, k.second_deg * kDeg, 1e-12);
    EXPECT_EQ(first->unit, "rad");
    EXPECT_TRUE(first->pass);
    EXPECT_FALSE(second->pass);
    EXPECT_FALSE(c.all_pass);
  }
}

TEST(ImoCheck, AValueAtTheLimitPasses) {
  ImoInputs in = imo(100.0, 20.0);  // L/V = 5 s
  in.zigzag_10_first_overshoot_rad = 10.0 * kDeg;
  in.zigzag_10_second_overshoot_rad = 25.0 * kDeg;
  in.advance_m = 450.0;
  const ImoCheck c = imo_check(in, "imo");
  ASSERT_EQ(c.criteria.size(), 3u);
  for (const ImoCriterion& k : c.criteria) EXPECT_TRUE(k.pass) << k.name;
  EXPECT_TRUE(c.all_pass);
}

TEST(ImoCheck, DistanceLimitsAndSkippedCriteria) {
  ImoInputs in;
  in.length_pp_m = 200.0;
  in.approach_speed_m_s = 7.5;
  in.advance_m = 900.0;              // 4.5 L: passes
  in.tactical_diameter_m = 1000.01;  // just over 5 L
  in.zigzag_20_first_overshoot_rad = 24.0 * kDeg;
  in.initial_turning_distance_m = 480.0;  // 2.4 L
  in.stopping_track_reach_m = 3100.0;     // 15.5 L
  const ImoCheck c = imo_check(in, "imo");
  ASSERT_EQ(c.criteria.size(), 5u);  // no 10/10 overshoots given: skipped
  EXPECT_EQ(c.criteria[0].name, "advance");
  EXPECT_DOUBLE_EQ(c.criteria[0].limit, 900.0);
  EXPECT_TRUE(c.criteria[0].pass);
  EXPECT_EQ(c.criteria[1].name, "tactical_diameter");
  EXPECT_DOUBLE_EQ(c.criteria[1].limit, 1000.0);
  EXPECT_FALSE(c.criteria[1].pass);
  EXPECT_EQ(c.criteria[2].name, "zigzag_20_20_first_overshoot");
  EXPECT_NEAR(c.criteria[2].limit, 25.0 * kDeg, 1e-15);
  EXPECT_TRUE(c.criteria[2].pass);
  EXPECT_EQ(c.criteria[3].name, "initial_turning_distance");
  EXPECT_DOUBLE_EQ(c.criteria[3].limit, 500.0);
  EXPECT_TRUE(c.criteria[3].pass);
  EXPECT_EQ(c.criteria[4].name, "stopping_track_reach");
  EXPECT_DOUBLE_EQ(c.criteria[4].limit, 3000.0);
  EXPECT_FALSE(c.criteria[4].pass);
  EXPECT_FALSE(c.all_pass);
  EXPECT_EQ(c.criteria[0].unit, "m");

  const ImoCheck empty = imo_check(imo(200.0, 7.5), "none");
  EXPECT_TRUE(empty.criteria.empty());
  EXPECT_TRUE(empty.all_pass);
}

TEST(ImoCheck, BadInputIsAnInputError) {
  EXPECT_NE(error_of([] { imo_check(imo(0.0, 7.0), "imo"); }).find("length_pp_m"),
            std::string::npos);
  EXPECT_NE(error_of([] { imo_check(imo(100.0, -1.0), "imo"); }).find("approach_speed_m_s"),
            std::string::npos);
  ImoInputs in = imo(100.0, 5.0);
  in.advance_m = std::nan("");
  EXPECT_NE(error_of([&] { imo_check(in, "imo"); }).find("advance"), std::string::npos);
}

TEST(ImoCheck, MeasuresFeedTheCriteria) {
  // End to end on the analytic circle: advance R and tactical diameter 2R against 4.5 L, 5 L.
  const CircleRun c;
  const TurningMeasures m = turning_measures(c.samples(400.0 * kDeg, {}), c.te, "circle");
  ImoInputs in;
  in.length_pp_m = 100.0;
  in.approach_speed_m_s = m.approach_speed_m_s;
  in.advance_m = m.advance_m;
  in.tactical_diameter_m = m.tactical_diameter_m;
  in.initial_turning_distance_m =
      initial_turning_distance(c.samples(90.0 * kDeg, {}), c.te, 10 * kDeg, "circle");
  const ImoCheck check = imo_check(in, "circle");
  ASSERT_EQ(check.criteria.size(), 3u);
  EXPECT_TRUE(check.criteria[0].pass);   // 400 <= 450
  EXPECT_FALSE(check.criteria[1].pass);  // 800 > 500
  EXPECT_TRUE(check.criteria[2].pass);   // 69.8 <= 250
}

}  // namespace
}  // namespace dissel
