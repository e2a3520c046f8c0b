// Manoeuvre measures from a simulated or measured time series: the turning circle (advance,
// transfer, tactical and steady diameters), the δ/ψ zigzag (executes, overshoots, period) and
// the IMO MSC.137(76) criteria on them. Definitions, sign conventions and the reasons for each
// choice are in docs/manoeuvres.md; SI units throughout (metres, seconds, radians).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace dissel {

// One instant of a manoeuvre record. Frames as in docs/frames.md: earth z up, heading from
// earth x to ship x positive anticlockwise seen from above (to port), ship y to port.
struct TrackSample {
  double time_s = 0.0;
  double x_m = 0.0, y_m = 0.0;      // centre of gravity, earth frame
  double heading_rad = 0.0;         // unwrapped (continuous), positive to port
  double drift_rad = 0.0;           // atan2(v, u) in the ship frame; stored as given, only averaged
  double roll_rad = 0.0;            // positive starboard down
  double u_m_s = 0.0, v_m_s = 0.0;  // ship-frame velocity of the centre of gravity
  double yaw_rate_rad_s = 0.0;      // r
  double rudder_rad = 0.0;  // actual angle (mean of the rudders); positive turns to starboard
};

// What "steady" means for the steady values of a turn (turning_measures): over the window
// the steady circle is fitted to, the swing (max - min of the samples) of the speed at most
// 1 % of its mean, of the yaw rate at most 2 % of its mean, of the drift and of the heel at
// most 0.5 deg each, and the track's rms distance from the fitted circle at most 1 % of its
// radius. A value that fails its test is left out, with a warning that gives the swing.
struct SteadyTolerances {
  double speed_swing_ratio = 0.01;
  double yaw_rate_swing_ratio = 0.02;
  double angle_swing_rad = 0.5 * 3.14159265358979323846 / 180.0;  // drift and heel
  double circle_rms_ratio = 0.01;                                  // of the radius
  // No test: every steady value is the mean over the window, steady or not (for checking
  // the means themselves on records that are not steady by construction).
  static SteadyTolerances none() {
    const double inf = 1e300;
    return {inf, inf, inf, inf};
  }
};

// Which part of the record the steady circle was fitted to.
enum class SteadyFitBasis {
  kNone,      // 180° of heading change never reached: no steady measures
  kLast360,   // the last full 360° of heading change (the run turned at least 540°)
  kAfter180,  // everything after 180° (the run turned less than 540°)
};

// Turning-circle measures. Distances and times are from the execute (the rudder order);
// every measure is positive for a normal turn in either direction. A measure the record
// does not reach is empty, with a line in `warnings` saying why.
struct TurningMeasures {
  int direction = 0;  // +1 port turn (heading increasing), -1 starboard, 0 no turn
  double execute_time_s = 0.0;
  double approach_speed_m_s = 0.0;  // |(u, v)| at the execute

  bool reached_90 = false;
  bool reached_180 = false;
  std::optional<double> time_to_90_s, time_to_180_s;  // from the execute
  std::optional<double> advance_m;   // along the original heading, at 90° of heading change
  std::optional<double> transfer_m;  // across it, toward the turn side, at 90°
  std::optional<double> tactical_diameter_m;  // across it, toward the turn side, at 180°

  SteadyFitBasis steady_fit_basis = SteadyFitBasis::kNone;
  std::optional<double> steady_fit_span_rad;      // heading change covered by the fit
  std::optional<double> steady_fit_start_time_s;  // the fit and the means run from here to the end
  std::optional<double> steady_diameter_m;        // least-squares circle through the CG track
  std::optional<double> steady_centre_x_m, steady_centre_y_m;  // earth frame
  std::optional<double> steady_fit_rms_m;       // rms distance of the fitted points from the circle
  std::optional<double> steady_speed_m_s;       // time means over the fit span
  std::optional<double> steady_yaw_rate_rad_s;  // positive in the direction of the turn
  std::optional<double> steady_drift_rad;       // positive with the bow inside the circle (normal)
  std::optional<double> steady_heel_rad;        // positive outward, away from the turn centre
  std::optional<double> speed_loss_ratio;       // 1 - V_steady / V_approach
  std::optional<double> steady_speed_ratio;     // V_steady / V_approach

  std::vector<std::string> warnings;
};

// The turning measures of the record `s`, with the rudder order given at `execute_time_s`.
// Throws InputError (naming the sample index) for fewer than 2 samples, times not strictly
// increasing, non-finite fields, a heading step of π or more between samples (a wrapped
// heading) or an execute time outside the record. `source` names the record in errors.
// The steady values are given only where the record is steady by `steady`.
TurningMeasures turning_measures(const std::vector<TrackSample>& s, double execute_time_s,
                                 const std::string& source, const SteadyTolerances& steady = {});

// δ/ψ zigzag measures (ITTC 7.5-04-02-01). The executes are the instants the heading change
// from the heading at the execute reaches the check angle on alternating sides, starting on
// the side the first rudder deflection turns the ship to; the record's rudder channel is used
// only to find that side.
struct ZigzagMeasures {
  int first_direction = 0;  // heading sign of the first turn: +1 port, -1 starboard
  double execute_time_s = 0.0;
  double rudder_rad = 0.0;         // δ as given
  double heading_check_rad = 0.0;  // ψ as given

  // All executes (rudder reversals), absolute times, alternating sides starting with
  // first_direction.
  std::vector<double> execute_times_s;
  // The heading extremum after each execute (the first k executes that have one): absolute
  // time, heading change from the execute heading (signed), and the overshoot beyond the
  // check angle (positive).
  std::vector<double> extremum_times_s;
  std::vector<double> extremum_heading_change_rad;
  std::vector<double> overshoots_rad;

  std::optional<double> first_overshoot_rad, second_overshoot_rad;
  std::optional<double> initial_turning_time_s;    // execute to the first reversal
  std::optional<double> time_to_second_execute_s;  // execute to the second reversal
  std::optional<double> first_cycle_period_s;      // first to third reversal

  std::vector<std::string> warnings;
};

// Zigzag measures of the record `s` for rudder angle `rudder_rad` (> 0) and heading check
// angle `heading_check_rad` (> 0), the first rudder order given at `execute_time_s`. Throws
// InputError as turning_measures does, and for non-positive angles.
ZigzagMeasures zigzag_measures(const std::vector<TrackSample>& s, double execute_time_s,
                               double rudder_rad, double heading_check_rad,
                               const std::string& source);

// Track reach (distance run along the CG track, the integral of |(u, v)| dt) from the execute
// until the heading change first reaches `heading_change_rad` in either direction; empty if
// it never does. IMO's initial turning criterion uses 10° of heading change with 10° rudder.
std::optional<double> initial_turning_distance(const std::vector<TrackSample>& s,
                                               double execute_time_s, double heading_change_rad,
                                               const std::string& source);

// The measures the IMO criteria apply to; any may be absent (that criterion is skipped).
struct ImoInputs {
  double length_pp_m = 0.0;         // L
  double approach_speed_m_s = 0.0;  // V
  std::optional<double> advance_m;
  std::optional<double> tactical_diameter_m;
  std::optional<double> zigzag_10_first_overshoot_rad;
  std::optional<double> zigzag_10_second_overshoot_rad;
  std::optional<double> zigzag_20_first_overshoot_rad;
  std::optional<double> initial_turning_distance_m;  // 10° rudder, 10° of heading change
  std::optional<double> stopping_track_reach_m;
};

struct ImoCriterion {
  std::string name;  // "advance", "tactical_diameter", "zigzag_10_10_first_overshoot", ...
  double value = 0.0;
  double limit = 0.0;  // pass when value <= limit
  std::string unit;    // "m" or "rad" (value and limit are SI)
  std::string rule;    // the limit as MSC.137(76) states it, for reports
  bool pass = false;
};

struct ImoCheck {
  double length_over_speed_s = 0.0;    // L / V, which selects the overshoot bands
  std::vector<ImoCriterion> criteria;  // in the order of ImoInputs, absent ones skipped
  bool all_pass = true;                // true also when no criterion applies
};

// The MSC.137(76) criteria on the given measures (limits in docs/manoeuvres.md). Throws
// InputError for a non-positive or non-finite L or V, or a non-finite measure.
ImoCheck imo_check(const ImoInputs& in, const std::string& source);

}  // namespace dissel
