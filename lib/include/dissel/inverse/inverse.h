// The inverse (spec section 7, issue 5): the rudder-angle history that makes the ship follow
// a given track, with a 95 % band. Two methods:
//  - least squares: Ceres over the whole history, multiple shooting, exact derivatives of the
//    RK4-discretised forward model (state_derivative<T> differentiated with ceres::Jet and
//    chained through the integrator), Huber loss on the fixes, smoothness regularisation
//    with its weight from the discrepancy principle, the maximum angle as a bound, the rate
//    limit as a penalty, covariance of the knots from ceres::Covariance;
//  - quasi-steady: the spec's shortcut [23], [24] at every fix (also the initial guess).
// Design, figures and limits: docs/inverse.md.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dissel/dynamics/model.h"
#include "dissel/inverse/track.h"

namespace dissel {

struct InverseOptions {
  enum class Method { kLeastSquares, kQuasiSteady } method = Method::kLeastSquares;
  double approach_speed_m_s = 0.0;       // required, > 0
  std::optional<double> propeller_rps;   // default: self-propulsion at the approach speed
  std::optional<double> noise_m;         // position sigma per axis; estimated when absent
  std::optional<double> knot_spacing_s;  // default from the data rate and the yaw time constant
  std::optional<double> segment_s;       // multiple-shooting segment length (default 10 knots)
  std::optional<double> time_step_s;     // RK4 step bound (default from the stiffest mode)
  std::optional<double> smoothing_weight;  // fixed weight instead of the search below
  // How the smoothing weight is chosen when it is not given (docs/inverse.md): kEvidence,
  // the weight of the largest marginal likelihood of the data (empirical Bayes, Laplace's
  // approximation about the linearised fit), under which the posterior band covers the
  // truth about as often as it says in repeated trials; kDiscrepancy, Morozov's principle
  // (the fit's residual equal to the noise), which smooths more and gives a band too
  // narrow for its bias. The held prior is not Gaussian, so it always uses kDiscrepancy.
  enum class SmoothingRule { kEvidence, kDiscrepancy } smoothing_rule = SmoothingRule::kEvidence;
  // The prior on the rudder history (docs/inverse.md): kSmooth, second differences of the
  // angle (an autopilot, a smooth history); kHeld, the total variation of the angle (a
  // Huber-smoothed L1 of its first differences): holds joined by moves, as when orders are
  // held (zigzags, turning circles, a helmsman's steps), the moves kept within the gear's
  // rate by the rate penalty.
  enum class RudderPrior { kSmooth, kHeld } rudder_prior = RudderPrior::kSmooth;
  // The track starts from a steady condition (a straight approach or a steady turn): the
  // sway and yaw accelerations at the first fix are zero within a tenth of their
  // non-dimensional scale. Off for a track cut from the middle of a manoeuvre.
  bool steady_start = true;
  // The rudder angle at the first fix when it is known (a zigzag's or a turning circle's
  // approach with the rudder amidships: 0), held within 0.5 deg. A track of positions cannot
  // tell it apart from a steady crabbing approach with the rudder over (docs/inverse.md).
  std::optional<double> initial_rudder_rad;
  double heading_noise_rad = 0.0174532925199432958;  // 1 deg, when the track has headings
  double speed_noise_m_s = 0.05;                      // when the track has speeds
  double huber_threshold = 3.0;          // in standard deviations
  int max_iterations = 100;              // per Ceres solve
  // Ceres' relative function tolerance: a solve stops when an iteration lowers the cost by
  // less than this fraction.
  double function_tolerance = 1e-8;
  // The statistical stopping rule: a solve also stops when its last three successful
  // iterations together lowered chi^2 by less than this (0: off). What is then left is a
  // fraction of a standard deviation of the posterior (docs/inverse.md, Speed).
  double stall_chi2 = 1.0;
  int num_threads = 0;  // 0: all cores

  bool compute_covariance = true;
};

// The rudder priors' names in campaign files and on the command line ("smooth", "held").
inline constexpr std::array<const char*, 2> kRudderPriorNames = {"smooth", "held"};
// The prior of a name of kRudderPriorNames; std::invalid_argument for any other.
InverseOptions::RudderPrior rudder_prior_from_name(const std::string& name);

// An interval where a steering-gear limit is active.
struct ActiveLimit {
  std::string kind;  // "max_angle" or "max_rate"
  double start_s = 0, end_s = 0;
  double value = 0;  // the extreme angle [rad] or rate [rad/s] reached in the interval
};

struct InverseResult {
  std::string method;  // "least-squares" | "quasi-steady"
  // The rudder history at its knots (piecewise linear between them) with the 95 % band:
  // +-1.96 sqrt(sigma^2 + bias^2), sigma the posterior standard deviation (the noise's
  // share), bias the estimated smoothing bias (least squares; docs/inverse.md, The band).
  // Neither includes model error.
  std::vector<double> knot_time_s, rudder_rad, rudder_lo_rad, rudder_hi_rad, rudder_sigma_rad, rudder_bias_rad;
  // The re-simulated track at the fix times under the fitted rudder history: least squares,
  // each multiple-shooting segment from its fitted initial state (joined within
  // max_continuity_defect_m); quasi-steady, one shooting from the track's first state.
  std::vector<double> sim_x_m, sim_y_m, sim_heading_rad, sim_u_m_s, sim_v_m_s, sim_r_rad_s,
      sim_roll_rad, sim_rudder_rad;
  std::vector<double> residual_x_m, residual_y_m;  // re-simulated minus given
  std::vector<bool> outlier;                       // |residual| > 5 sigma
  double rms_track_error_m = 0;    // re-simulated, over the fixes that are not outliers
  double rms_all_fixes_m = 0;      // re-simulated, every fix
  double max_track_error_m = 0;
  // One shooting over the whole track from the fitted initial state, RMS over the fixes within
  // 5 sigma: on a course-unstable ship it grows with the track's length (a warning says so).
  double rms_single_shooting_m = 0;
  int outliers = 0;
  double noise_m = 0;
  bool noise_estimated = false;
  double smoothing_weight = 0;     // of the second differences [1/rad]
  std::string smoothing_choice;    // "discrepancy principle", "given", ...
  int solves = 0, iterations = 0;
  // Work done by the least squares (the solves and the covariance): evaluations of the
  // multiple-shooting segments, residuals only and with their Jacobians, and the
  // right-hand-side evaluations inside them (double; ceres::Jet with 13 derivatives).
  long long segment_evaluations = 0, segment_jacobian_evaluations = 0;
  long long rhs_evaluations = 0, rhs_jet_evaluations = 0;
  std::string termination;         // Ceres' termination of the last solve, or the rule that stopped it
  // True only where Ceres met its function tolerance in the chosen solve. `stopping` says
  // what ended it: "tolerance" (converged), "stall_rule" (InverseOptions::stall_chi2, a
  // declared statistical rule: the answer is used, but it is not "converged"),
  // "iteration_limit" or "failed" (status "not_converged"), "closed_form" (quasi-steady:
  // no iterative solve; converged is false).
  bool converged = false;
  std::string stopping;
  double propeller_rps = 0;
  bool propeller_rps_solved = false;
  double knot_spacing_s = 0, segment_s = 0, time_step_s = 0, yaw_time_constant_s = 0;
  int segments = 0;
  double max_continuity_defect_m = 0;  // position jump between segments at the solution
  std::vector<ActiveLimit> active_limits;
  bool covariance_ok = false;
  bool well_determined = false;
  // "ok" | "poor_fit" (the ship does not follow the track within the noise) |
  // "poorly_determined" (rank deficiency or huge variance) | "not_converged".
  std::string status;
  std::vector<std::string> warnings;
};

// Runs the chosen method. Throws InputError for input that cannot be inverted (a track far
// off the ship's speed, a ship without a rudder, bad options); solver outcomes, poor fits
// included, are returned with `status` and `warnings` saying why.
InverseResult invert_track(const SimulationModel& model, const ModelParameters<double>& params,
                           const Track& track, const InverseOptions& options);

// ---- Pieces exposed for tests and the benchmark.

// The piecewise-linear rudder history on uniform knots.
struct RudderKnots {
  double t0 = 0, spacing = 1;
  std::vector<double> angle_rad;
  // The angle at t and the interval index k and weight w: delta = (1-w) a_k + w a_{k+1}.
  double at(double t, int* k = nullptr, double* w = nullptr) const;
};

// Ship time scales from the model linearised at the approach condition (double RHS
// Jacobian by Jets): the fastest mode's rate |lambda|max [1/s] and the yaw time constant,
// the slower time constant of the sway-yaw block [s].
struct LinearisedScales {
  double fastest_rate_1_s = 0;
  double yaw_time_constant_s = 0;  // the slower sway-yaw time constant (bounded, see .cpp)
  double fast_time_constant_s = 0; // the faster one
  double unstable_rate_1_s = 0;    // the largest real part of a root right of zero (unstable), or 0
};
LinearisedScales linearised_scales(const SimulationModel& model, const ModelParameters<double>& params,
                                   double speed_m_s, double propeller_rps);

// One multiple-shooting segment propagated with RK4 under a prescribed rudder history, with
// the sensitivities of the state at each fix to the segment's initial state (12 states:
// kX..kR) and to the knots first_knot..first_knot+knots-1. `fix_times` are the times at which
// the state is reported; the segment starts at fix_times.front(). Returns false if the state
// stops being finite.
struct SegmentPropagation {
  std::vector<StateVector<double>> states;  // at each fix time
  std::vector<Eigen::MatrixXd> sensitivity; // 12 x (12 + knots) at each fix (when asked)
};
bool propagate_segment(const SimulationModel& model, const ModelParameters<double>& params,
                       double propeller_rps, const std::vector<double>& fix_times,
                       double max_step_s, const StateVector<double>& x0, const RudderKnots& rudder,
                       int first_knot, int knots, bool with_sensitivity, SegmentPropagation& out);

}  // namespace dissel
