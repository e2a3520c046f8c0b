// The calibration engine (issue 6), independent of ships: a least-squares problem given as
// measurements with uncertainties and a prediction function of the constants, fitted with
// NLopt (a global stage, then a local polish from several starts), followed by the
// statistics of the fit: the Jacobian at the optimum, 95 % intervals and correlations,
// collinearity diagnostics (condition number, VIF, Belsley's variance decomposition) and
// leave-one-out cross-validation. docs/calibration.md describes the method and its choices.
//
// The objective is chi2(theta, beta) = sum_i r_i^2 with
//   r_i = w_i (S_i(theta) + sum_k a_ik beta_k - D_i) / sigma_i,
// D the measurement, S the prediction, sigma its uncertainty and w its weight; beta are the
// optional offsets (Problem::offsets: parameters of the data, such as the Y0, N0, K0 of a
// captive test), which enter linearly with the fixed coefficients a_ik. The optimiser sees
// only theta: at every evaluation the offsets are eliminated exactly by weighted linear
// least squares (variable projection, Golub & Pereyra 1973), and the statistics at the
// optimum (intervals, correlations, identifiability, leave-one-out) treat theta and beta
// together, with the offsets' columns in the Jacobian.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace dissel::calibration {

// One constant to fit, with its box and its start (lower < start < upper is not required:
// lower <= start <= upper is).
struct ConstantSpec {
  std::string name;
  double lower = 0.0, upper = 0.0, start = 0.0;
};

// One measured number.
struct Measurement {
  std::string dataset;   // the data set's name in the campaign
  std::string case_name; // the run (captive run, turning circle, ...) it belongs to
  std::string quantity;  // with its unit: "sway_kN", "advance_m", "first_overshoot_deg"
  double measured = 0.0;
  double uncertainty = 1.0;  // one standard deviation, in the quantity's unit, > 0
  double weight = 1.0;       // multiplies the normalised residual, > 0
  int group = 0;             // index into Problem::groups: what leave-one-out leaves out
  // Measurements of one cluster (>= 0) may have correlated errors (the samples of one
  // time-series segment: the rudder's measurement noise and the model's error carry along
  // the run); clusters are independent of each other, and -1 is a cluster of its own. When
  // any measurement has a cluster, the covariance is the cluster-robust sandwich (fit()).
  int cluster = -1;
};

// The predictions of every measurement at one set of constants. A failed prediction (a run
// that diverged, a measure the run never reached, a non-finite value) has ok = false and a
// message; values then hold NaN where no prediction exists.
struct Prediction {
  std::vector<double> values;
  bool ok = false;
  std::string message;
};

// An offset: a parameter of the data, not of the model, that adds coefficients[i] * beta to
// the prediction of measurement i (zero for the measurements it does not touch). It has no
// bounds and no start (it starts at 0: "before the fit" means without offsets).
struct OffsetSpec {
  std::string name;  // "captive sway_kN offset"
  std::string unit;  // of beta: "kN", "kN m"
  std::vector<double> coefficients;  // one per measurement
  std::string where;  // where the input declares it ("/data/0/fit_offsets/1"); errors name it
};

struct Problem {
  std::vector<ConstantSpec> constants;
  std::vector<OffsetSpec> offsets;  // optional
  std::vector<Measurement> measurements;
  std::vector<std::string> groups;  // names of the cases (leave-one-out units)
  // Must be safe to call from several threads at once, and deterministic.
  std::function<Prediction(const std::vector<double>& theta)> predict;
  // Identifies the problem in a checkpoint file (any text that changes with the data, the
  // constants and the model); a checkpoint with another fingerprint is refused.
  std::string fingerprint;
  // What the problem chose that a reader of the results should know (e.g. how each time
  // series is cut into segments); written to the summary.
  std::vector<std::string> notes;
  // Parameters that predict fits by itself at every evaluation (profiled out, as the offsets
  // are, e.g. the start position and heading of each time-series segment): they take degrees
  // of freedom, dof = n - constants - offsets - nuisance_parameters.
  int nuisance_parameters = 0;
};

struct FitOptions {
  // "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", or "none" (local polish from the starts only).
  std::string global_algorithm = "GN_DIRECT_L";
  int global_evaluations = 200;
  // "LN_BOBYQA", "LN_SBPLX", "LN_NELDERMEAD", "LN_COBYLA", or gradient-based "LD_SLSQP",
  // "LD_LBFGS" (central-difference gradients: the simulator runs in double precision).
  std::string local_algorithm = "LN_BOBYQA";
  int local_evaluations = 1000;
  // Local polishes from: the global optimum, the campaign's start, and multistart - 1
  // points drawn uniformly in the box from the seed.
  int multistart = 1;
  std::uint64_t seed = 1;
  double xtol_rel = 1e-6;
  double ftol_rel = 1e-12;
  // Central-difference step of the Jacobian, as a fraction of each constant's box.
  double jacobian_step = 1e-4;
  // "stated": the uncertainties are standard deviations (intervals from them, normal
  // quantile); "residual": they are relative only (scaled by chi2 / dof, Student's t);
  // "auto": "residual" when there are more measurements than constants, else "stated".
  std::string interval_basis = "auto";
  // "refit" (each case left out, local polish from the optimum), "linearized" (one
  // Gauss-Newton step from the optimum with the case's rows removed: no new runs), "none".
  std::string cross_validation = "refit";
  int cross_validation_evaluations = 1000;
  // An evaluation budget that ran out before a local stage or a refit met its tolerance
  // leaves the fit "budget_exhausted" (fit()); a campaign that accepts that says so here,
  // and the CLI then writes the calibrated ship and exits 0, with the warning.
  bool accept_budget_exhausted = false;
  // Evaluation cache on disk: every evaluation is kept, and a rerun with the same problem
  // replays the cached ones, so that an interrupted run resumes where it stopped (the
  // optimisers are deterministic for a seed, so they retrace the same path).
  std::string checkpoint_path;
  double checkpoint_interval_s = 2.0;
  std::ostream* progress = nullptr;  // progress lines (the CLI gives std::cerr)
  double progress_interval_s = 2.0;
  // Thresholds of the identifiability report.
  double condition_index_limit = 30.0;  // Belsley, Kuh & Welsch (1980)
  double vif_limit = 10.0;
};

// A fitted constant, or a fitted offset (start 0, bounds -inf and +inf, never at a bound).
struct ConstantResult {
  std::string name;
  double start = 0, value = 0, lower = 0, upper = 0;
  bool at_bound = false;      // within 1e-6 of its box's size from a bound
  bool identifiable = true;   // false: the data leave it (or a combination with it) free
  // Its Jacobian column is zero: the data do not depend on it at all, so `value` is
  // wherever the optimiser left it and means nothing; calibrated_theta() keeps the start.
  bool no_effect = false;
  std::optional<double> standard_error, interval_low, interval_high;  // 95 %
};

struct Identifiability {
  std::optional<double> condition_number;           // of the column-normalised Jacobian
  std::vector<std::optional<double>> vif;           // per constant; empty where undefined
  std::vector<double> singular_values;              // of the column-normalised Jacobian
  std::vector<double> condition_indices;            // s_max / s_k
  std::vector<std::string> no_effect;               // constants with a zero Jacobian column
  std::vector<std::vector<std::string>> inseparable;  // groups the data cannot separate
  std::vector<std::string> warnings;
};

struct StageResult {
  std::string stage;      // "global", "local", "cross-validation"
  std::string label;      // "global", "local 2/3", "leave out captive/1029"
  std::string algorithm;
  std::vector<double> start, theta;
  double objective = 0.0;
  int evaluations = 0;
  std::string outcome;    // NLopt's result code, or the reason it stopped
  // The stage met its tolerance (NLopt's success, ftol, xtol or stopval): never for a
  // global stage, which has no tolerance and always spends its budget.
  bool converged = false;
};

struct CrossValidationCase {
  std::string group;
  std::vector<std::size_t> measurements;  // indices into Problem::measurements
  std::vector<double> theta;              // fitted without the case
  std::vector<double> offsets;            // the offsets fitted without the case
  std::vector<double> predicted;          // of the left-out measurements, at theta (offsets included)
  bool ok = false;
  std::string message;
};

struct FitResult {
  // "converged": the local stage that gave the optimum met its tolerance, and so did every
  // leave-one-out refit, and the statistics at the optimum are finite;
  // "budget_exhausted": one of them stopped on its evaluation budget instead (message and
  // warnings name which); "not_converged": one stopped for another reason (round-off, an
  // exception); "failed": no evaluation succeeded, or the optimum could not be evaluated.
  // The statistics are computed in every case but "failed", at the best point found.
  std::string status = "failed";
  std::vector<std::string> warnings;  // about the optimisation (the identifiability's are there)
  std::string message;
  std::vector<ConstantResult> constants;
  std::vector<ConstantResult> offsets;  // one per Problem::offsets, in its order
  std::vector<double> theta;  // the optimum
  // The model's predictions (without offsets) at the start and at the optimum.
  Prediction start_prediction, fit_prediction;
  // Per measurement: sum_k a_ik beta_k at the optimum (0 without offsets). The fitted value
  // of measurement i is fit_prediction.values[i] + fit_offset[i].
  std::vector<double> fit_offset;
  // chi2 at the start without offsets (the model as declared), at the start with the
  // offsets fitted (what the offsets alone explain), and at the optimum.
  double objective_start = 0, objective_start_offsets = 0, objective_fit = 0;
  int measurements = 0, degrees_of_freedom = 0;  // dof = n - constants - offsets
  double reduced_chi2 = 0;
  // "stated", "residual", or "clustered": where measurements have clusters, the covariance
  // is the cluster-robust sandwich B^-1 (sum_c g_c g_c^T) B^-1 (B = J^T J, g_c = J_c^T r_c
  // over cluster c's normalised residuals), with the small-sample factor
  // G / (G - 1) (n - 1) / (n - k) (G clusters, k parameters fitted, nuisance ones included),
  // and the quantile Student's t with G - 1 degrees of freedom.
  std::string interval_basis;
  double interval_quantile = 0;  // z or t multiplying the standard errors
  int clusters = 0;  // G, for the "clustered" basis; 0 otherwise
  // Of the normalised residuals at the optimum, n x (p + q): the p constants, then the q
  // offsets (their columns are w_i a_ik / sigma_i, exact).
  Eigen::MatrixXd jacobian;
  // Of the constants and the offsets ((p + q) x (p + q), same order), zero rows for the
  // non-identifiable ones; correlation likewise.
  Eigen::MatrixXd covariance;
  std::vector<std::vector<std::optional<double>>> correlation;
  Identifiability identifiability;  // over the constants and the offsets (names as given)
  std::vector<StageResult> stages;
  std::string cross_validation_method;
  std::vector<CrossValidationCase> cross_validation;
  int evaluations = 0, cached_evaluations = 0, failed_evaluations = 0;
  double wall_time_s = 0;
};

// Checks the problem (bounds, starts, uncertainties, sizes) and throws InputError(source,
// ...) for a fault, then fits. Never throws for a failing model: that is a result.
FitResult fit(const Problem& problem, const FitOptions& options, const std::string& source);

// Whether a fit's constants may be used (written into a ship, carried into a prediction's
// intervals): its status is "converged", or "budget_exhausted" with the campaign accepting
// that (FitOptions::accept_budget_exhausted).
inline bool constants_usable(const std::string& status, bool accept_budget_exhausted) {
  return status == "converged" || (status == "budget_exhausted" && accept_budget_exhausted);
}

// The constants to write into a calibrated model: the optimum, except that a constant with
// no effect on any measurement (ConstantResult::no_effect) keeps its start, since the
// optimiser's value of it means nothing. Offsets are not among them: they belong to the data.
std::vector<double> calibrated_theta(const FitResult& result);

// The two-sided 97.5 % quantile of Student's t with `dof` degrees of freedom (the normal
// quantile 1.959964 for dof = 0, meaning infinity).
double student_t_975(int dof);

}  // namespace dissel::calibration
