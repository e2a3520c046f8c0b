// Round-trip cases for the inverse tests and benchmark: the KVLCC2 L7 ship file Froude-scaled
// to full scale (the MMG constants are non-dimensional, so the scaled ship is the same
// model), a known rudder history simulated through the steering gear, and the track with
// Gaussian position noise and outliers from a fixed seed.
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "dissel/inverse/inverse.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/manoeuvres.h"

namespace dissel::test {

inline constexpr double kInvDeg = 3.14159265358979323846 / 180.0;

// Froude scaling by the length ratio `s`: lengths s, areas s^2, masses s^3, times sqrt(s).
inline Ship froude_scaled(Ship ship, double s) {
  const double s2 = s * s, s3 = s2 * s, st = std::sqrt(s);
  ship.name += " (Froude-scaled by " + std::to_string(s) + ")";
  ship.particulars.length_pp_m *= s, ship.particulars.beam_m *= s;
  ship.particulars.draft_m *= s, ship.particulars.depth_m *= s;
  ship.mass_kg *= s3;
  ship.centre_of_gravity_m *= s;
  ship.radii_of_gyration_m *= s;
  for (Rudder& r : ship.rudders) {
    r.area_m2 *= s2, r.position_m *= s, r.span_m *= s, r.root_chord_m *= s, r.tip_chord_m *= s;
    r.max_rate_rad_s /= st;
  }
  for (Propeller& p : ship.propellers) p.diameter_m *= s, p.position_m *= s;
  ForcesSpec& f = ship.forces;
  f.hull.mmg.draft_m *= s;
  f.hull.mmg.side_force_height_m *= s;
  f.roll_damping.linear_n_m_s *= s3 * s * st;   // moment s^4 over rate s^-1/2
  f.roll_damping.quadratic_n_m_s2 *= s3 * s2;   // moment s^4 over rate^2 s^-1
  f.roll_damping.turning_roll_lever_m *= s;
  f.hydrostatics.gm_transverse_m *= s, f.hydrostatics.gm_longitudinal_m *= s;
  f.hydrostatics.waterplane_area_m2 *= s2;
  AddedMassSpec& a = f.added_mass;
  a.surge_kg *= s3, a.sway_kg *= s3, a.heave_kg *= s3;
  a.roll_kg_m2 *= s3 * s2, a.pitch_kg_m2 *= s3 * s2, a.yaw_kg_m2 *= s3 * s2;
  return ship;
}

inline constexpr double kKvlcc2Scale = 45.714;
// 15.5 kn full scale (the SIMMAN approach speed), 1.179 m/s at the L7's scale.
inline constexpr double kKvlcc2SpeedMs = 15.5 * 1852.0 / 3600.0;

inline Ship kvlcc2_full_scale() {
  return froude_scaled(load_ship(std::string(DISSEL_SOURCE_DIR) + "/data/ships/kvlcc2-l7.json"), kKvlcc2Scale);
}

struct RoundTripCase {
  Track track;                      // noisy fixes
  std::vector<double> true_rudder;  // actual rudder angle at each fix [rad]
  double propeller_rps = 0;
};

// Samples a finished run at every record (output interval = the fix interval) from `skip`
// on, times shifted to start at zero, with noise and `outliers` fixes moved by
// `outlier_m` in random directions.
inline RoundTripCase sample_track(const ManoeuvreRun& run, double noise_m, int outliers, double outlier_m,
                                  unsigned seed, std::size_t skip = 0) {
  RoundTripCase c;
  c.propeller_rps = run.propeller_rps;
  std::mt19937 gen(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const auto& rec = run.result.records;
  const double t0 = rec[skip].time_s;
  for (std::size_t i = skip; i < rec.size(); ++i) {
    c.track.time_s.push_back(rec[i].time_s - t0);
    c.track.x_m.push_back(rec[i].state(kX) + noise_m * noise(gen));
    c.track.y_m.push_back(rec[i].state(kY) + noise_m * noise(gen));
    c.true_rudder.push_back(rec[i].state(kRudder));
  }
  std::uniform_int_distribution<std::size_t> pick(5, c.track.size() - 5);
  std::uniform_real_distribution<double> angle(0.0, 6.283185307179586);
  for (int k = 0; k < outliers; ++k) {
    const std::size_t i = pick(gen);
    const double a = angle(gen);
    c.track.x_m[i] += outlier_m * std::cos(a);
    c.track.y_m[i] += outlier_m * std::sin(a);
  }
  c.track.source = "round-trip track";
  return c;
}

// A zigzag delta/psi from a straight approach, fixes every `dt` for `duration` after a
// `lead` s straight run.
inline ManoeuvreRun zigzag_run(const SimulationModel& model, double speed, double rudder_deg, double check_deg,
                               double duration, double dt, double lead) {
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = speed;
  setup.approach_time_s = lead;
  setup.duration_s = duration - lead;
  setup.output_interval_s = dt;
  setup.integrator.time_step_s = dt / 4;
  return run_zigzag(model, model.parameters, setup, rudder_deg * kInvDeg, check_deg * kInvDeg);
}

// A smooth random order history (three sinusoids, random phases, fixed seed) through the
// steering gear.
inline ManoeuvreRun smooth_random_run(const SimulationModel& model, double speed, double amplitude_deg,
                                      double duration, double dt, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> phase(0.0, 6.283185307179586);
  const double periods[3] = {150.0, 90.0, 55.0}, weights[3] = {0.5, 0.3, 0.2};
  double ph[3];
  for (double& p : ph) p = phase(gen);
  std::vector<double> t, a;
  for (double s = 0; s <= duration + 1e-9; s += 1.0) {
    double v = 0;
    for (int k = 0; k < 3; ++k) v += weights[k] * std::sin(6.283185307179586 * s / periods[k] + ph[k]);
    // Fade in from amidships over the first 20 s so that the run starts straight.
    const double fade = std::min(1.0, s / 20.0);
    t.push_back(s);
    a.push_back(amplitude_deg * kInvDeg * fade * v);
  }
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = speed;
  setup.duration_s = duration;
  setup.output_interval_s = dt;
  setup.integrator.time_step_s = dt / 4;
  return run_rudder_history(model, model.parameters, setup, t, a);
}

// The solve ended by Ceres' tolerance (converged) or by the declared stall rule (not
// converged, and saying so): the two ways a least-squares inverse may end well.
inline bool ended_well(const InverseResult& r) {
  return (r.stopping == "tolerance" && r.converged) || (r.stopping == "stall_rule" && !r.converged);
}

inline double rms_rudder_error(const InverseResult& r, const RoundTripCase& c, std::size_t skip_end = 0) {
  double sum = 0;
  std::size_t n = 0;
  RudderKnots k;
  k.t0 = r.knot_time_s.front();
  k.spacing = r.knot_time_s.size() > 1 ? r.knot_time_s[1] - r.knot_time_s[0] : 1.0;
  k.angle_rad = r.rudder_rad;
  for (std::size_t i = 0; i + skip_end < c.track.size(); ++i) {
    const double e = k.at(c.track.time_s[i]) - c.true_rudder[i];
    sum += e * e;
    ++n;
  }
  return std::sqrt(sum / double(n));
}

}  // namespace dissel::test
