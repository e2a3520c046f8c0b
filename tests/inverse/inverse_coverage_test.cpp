// The inverse's 95 % band in repeated trials (issue 16): a 120 s track of the KVLCC2 L7 (MMG
// model, model scale) under a smooth rudder history, Gaussian noise of 0.05 m on each
// position, inverted many times with fresh noise; the band must hold the true rudder at
// 90-98 % of the times 10-100 s pooled over the draws.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "dissel/inverse/inverse.h"
#include "inverse/inverse_cases.h"

namespace dissel {
namespace {

using test::kInvDeg;

constexpr double kSpeed = 1.1725;  // m/s, the SIMMAN L7 approach
constexpr double kNoise = 0.05;    // m per axis

struct Truth {
  SimulationModel model = build_simulation_model(load_ship(std::string(DISSEL_SOURCE_DIR) + "/data/ships/kvlcc2-l7.json"));
  ManoeuvreRun run;
  Truth() {
    // Three sinusoids at the model's time scale (periods 30, 18, 11 s), faded in from
    // amidships over 5 s, through the steering gear.
    const double periods[3] = {30.0, 18.0, 11.0}, weights[3] = {0.5, 0.3, 0.2}, ph[3] = {0.4, 2.1, 4.4};
    std::vector<double> t, a;
    for (double s = 0; s <= 120.0 + 1e-9; s += 0.25) {
      double v = 0;
      for (int k = 0; k < 3; ++k) v += weights[k] * std::sin(6.283185307179586 * s / periods[k] + ph[k]);
      t.push_back(s);
      a.push_back(15.0 * kInvDeg * std::min(1.0, s / 5.0) * v);
    }
    ManoeuvreSetup setup;
    setup.approach_speed_m_s = kSpeed;
    setup.duration_s = 120.0;
    setup.output_interval_s = 0.5;
    setup.integrator.time_step_s = 0.05;
    run = run_rudder_history(model, model.parameters, setup, t, a);
  }
};
const Truth& truth() {
  static const Truth t;
  return t;
}

struct Tally {
  int inside = 0, total = 0;
  double width_deg = 0, rms_deg = 0;
};

void one_draw(unsigned seed, const InverseOptions& o, Tally& tally) {
  const Truth& tr = truth();
  const test::RoundTripCase c = test::sample_track(tr.run, kNoise, 0, 0.0, seed);
  const InverseResult r = invert_track(tr.model, tr.model.parameters, c.track, o);
  RudderKnots mid, lo, hi;
  mid.t0 = lo.t0 = hi.t0 = r.knot_time_s.front();
  mid.spacing = lo.spacing = hi.spacing = r.knot_spacing_s;
  mid.angle_rad = r.rudder_rad, lo.angle_rad = r.rudder_lo_rad, hi.angle_rad = r.rudder_hi_rad;
  for (std::size_t i = 0; i < c.track.size(); ++i) {
    const double t = c.track.time_s[i];
    if (t < 10.0 || t > 100.0) continue;
    const double d = c.true_rudder[i];
    tally.inside += (d >= lo.at(t) && d <= hi.at(t)) ? 1 : 0;
    ++tally.total;
    tally.width_deg += (hi.at(t) - lo.at(t)) / kInvDeg;
    tally.rms_deg += std::pow((mid.at(t) - d) / kInvDeg, 2);
  }
}

TEST(InverseCoverage, NinetyFivePercentBandInRepeatedTrials) {
  InverseOptions o;
  o.approach_speed_m_s = kSpeed;
  o.noise_m = kNoise;
  o.num_threads = 1;
  constexpr int draws = 50;
  Tally tally;
  for (int d = 0; d < draws; ++d) one_draw(1000u + unsigned(d), o, tally);
  const double coverage = double(tally.inside) / tally.total;
  std::cout << "coverage " << 100 * coverage << " % over " << draws << " draws (" << tally.total
            << " times), mean band width " << tally.width_deg / tally.total << " deg, rudder RMS error "
            << std::sqrt(tally.rms_deg / tally.total) << " deg\n";
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.98);
}

}  // namespace
}  // namespace dissel
