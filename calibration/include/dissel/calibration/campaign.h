// Calibration campaigns (issue 6): the file that names a ship, the constants to fit with
// their bounds and starts, and the data sets (captive tests, turning circles, zigzags,
// time series) with their uncertainties and weights; the calibration problem built from
// it, whose cases run in parallel; and the outputs (summary JSON, residual table, the
// calibrated ship file). The file format is in docs/calibration.md.
//
// Constants are named
//   k_s (or slipstream_factor)                 ModelParameters::slipstream_factor
//   cross_flow_drag                            ModelParameters::hull_cross_flow_drag (DiSSEL hull)
//   lift_fraction (bounds within 0 to 1)       ModelParameters::hull_lift_fraction (DiSSEL hull)
//   rudder_blocking.c1, .c3, .c5, .c7          ModelParameters::rudder_blocking [BK4]
//   hull_blocking.c1, .c3, .c5, .c7            ModelParameters::hull_blocking [BK4]
//   a JSON pointer into the ship file          any other number the ship file declares,
//     such as /forces/rudder/mmg/f_alpha       set in the file and the model rebuilt
#pragma once

#include <filesystem>
#include <functional>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dissel/calibration/fit.h"
#include "dissel/core/ship.h"
#include "dissel/dynamics/model.h"
#include "dissel/dynamics/simulation.h"
#include "dissel/manoeuvres/manoeuvres.h"

namespace dissel::calibration {

// Where a constant lives.
struct ConstantTarget {
  enum class Kind { kSlipstream, kHullBlocking, kRudderBlocking, kCrossFlow, kLiftFraction, kShipPointer } kind = Kind::kSlipstream;
  int index = 0;        // blocking term: c1 -> 0, c3 -> 1, ...
  std::string pointer;  // kShipPointer: the JSON pointer into the ship file, as named (may hold "*")
  // kShipPointer: the numbers it sets. One, or with "*" in place of an array index, that
  // index's every element ("/rudders/*/position_m/2": each rudder's height, fitted as one).
  std::vector<std::string> pointers;
};

// Parses a constant's name; InputError(source, location, ...) listing the accepted forms
// for an unknown one, for a pointer that names no number in `ship_json`, and for a "*"
// pattern that matches nothing or numbers of different values.
ConstantTarget parse_constant_name(const std::string& name, const nlohmann::json& ship_json,
                                   const std::string& source, const std::string& location);

// A measured quantity of a case, in the campaign's (the user's) units.
struct QuantitySpec {
  std::string key;  // "advance_lpp", "sway_kN", "first_overshoot_deg", "heading_deg@12.5"
  double measured = 0, uncertainty = 1, weight = 1;
};

// One run that the model must reproduce.
struct CaseSpec {
  enum class Type { kCaptive, kTurning, kZigzag, kTimeSeries } type = Type::kCaptive;
  std::string dataset, name;
  // Captive: the condition in dissel's frame (converted from the data file's signs).
  CaptiveCondition captive;
  // Free-running runs.
  ManoeuvreSetup setup;
  double rudder_rad = 0, check_rad = 0;
  std::vector<double> history_time_s, history_rudder_rad;  // time series: the rudder
  // Time series: the times of the samples, and the offsets of the first row (position,
  // heading) that the simulated track is placed at.
  std::vector<double> sample_time_s;
  double x0_m = 0, y0_m = 0;
  std::string file;  // time series: the CSV it was read from (errors name it)
  std::vector<QuantitySpec> quantities;
  // Time series: the measured track, one value per row (NaN for an empty cell; an empty
  // vector for a column the file lacks), from which each segment's start state is taken;
  // and the segments asked for: "segment_s" a length [s], "whole" one shooting from the
  // first row, or neither (the default: segments of kSegmentYawTimeConstants of the ship's
  // yaw time constant where the file has x_m, y_m and heading_deg, else one shooting).
  struct Track {
    std::vector<double> x_m, y_m, heading_rad, u_m_s, v_m_s, r_rad_s, roll_rad;
    // The measured propeller rate [1/s] (column propeller_rps): each segment runs at its mean
    // over the segment's rows, a whole series at its mean over the series.
    std::vector<double> propeller_rps;
  } track;
  std::optional<double> segment_s;
  bool one_shooting = false;
};

// A data-set offset (docs/calibration.md, "Data-set offsets"): the Y0, N0, K0 (or X0) of a
// captive-test regression, one fitted number per component of a captive data set that
// declares it in "fit_offsets". It belongs to the data (a dynamometer zero, or an asymmetry
// of the model or its appendages), not to the ship: it is fitted and reported, never
// written into the calibrated ship. Prediction of run i: S_i + a_i beta, with a_i = 1
// ("constant": a dynamometer zero) or a_i = (U_i / U_ref)^2 ("dynamic": a hydrodynamic
// asymmetry, a force scaling like every other one with the dynamic pressure, beta given at
// the reference speed U_ref).
struct DatasetOffset {
  enum class Scaling { kConstant, kDynamic } scaling = Scaling::kDynamic;
  std::string dataset;    // the data set's name
  std::string component;  // "sway_kN", "yaw_kNm", "roll_kNm", "surge_kN"
  std::string unit;       // of the offset: "kN" or "kN m"
  double reference_speed_m_s = 0.0;  // dynamic only
  std::string pointer;    // where the campaign declares it: "/data/0/fit_offsets/1"
  std::string name() const { return dataset + " " + component + " offset"; }
};

struct Campaign {
  std::string source;     // the campaign file
  std::string name;
  std::vector<std::string> notes;
  std::string ship_path;  // absolute
  nlohmann::json ship_json;  // the ship file with the campaign's ship_overrides applied
  Ship ship;                 // parsed from ship_json, hull built
  std::vector<ConstantSpec> constants;
  std::vector<ConstantTarget> targets;
  std::vector<CaseSpec> cases;
  std::vector<DatasetOffset> offsets;  // in the order of the data sets and their fit_offsets
  FitOptions fit;
  int threads = 0;  // 0: every core
  std::string fingerprint;  // of the campaign text, the ship text and the overrides
};

// Reads a campaign file (paths inside it are relative to its folder). Throws InputError
// naming the campaign file and the JSON pointer, or the data file and its line, for every
// fault: unknown keys or constants, bounds that exclude the start, empty or inconsistent
// data sets, uncertainties that are missing or not positive, offsets on a component that is
// not fitted, on a data set that is not captive, or on fewer than two runs.
Campaign load_campaign(const std::string& path);
Campaign parse_campaign_text(const std::string& text, const std::string& source,
                             const std::filesystem::path& base_dir);

// Values set in the campaign's ship after its ship_overrides (a design sweep's variant:
// docs/sweep.md): each a JSON pointer whose parent the ship file has, and its value. The
// patched ship is then checked as any ship; `source` names the patches in messages.
struct ShipPatches {
  std::vector<std::pair<std::string, nlohmann::json>> values;
  std::string source;
};
Campaign load_campaign(const std::string& path, const ShipPatches& patches);
Campaign parse_campaign_text(const std::string& text, const std::string& source,
                             const std::filesystem::path& base_dir, const ShipPatches& patches);

// The calibration problem of the campaign: its cases run on `campaign.threads` threads;
// its offsets are the campaign's data-set offsets, with their coefficients a_i.
// The campaign must outlive the problem.
Problem make_problem(const Campaign& campaign);

// The ship with the constants theta in place (ship.constants and the pointer targets).
Ship ship_with_constants(const Campaign& campaign, const std::vector<double>& theta);

// The calibrated ship of a converged fit: calibrated_theta(result) in place, and notes that
// say how it was made (`made_by`, e.g. "dissel calibrate calibration/5514.json"), where the
// intervals are (`summary_file`, e.g. "summary.json"), which constants the data did not reach
// (they keep their start) and which data-set offsets were fitted beside the constants (they
// belong to the data and stay in the summary).
Ship calibrated_ship(const Campaign& campaign, const FitResult& result, const std::string& made_by,
                     const std::string& summary_file);

// E% = (D - S)/D is given only where |D| is at least this many uncertainties: near zero it
// says nothing (summary_json's rms_error_pct and cross-validation; dissel report's captive
// comparison, against the data set's uncertainty floor).
inline constexpr double kErrorPctMinUncertainties = 5.0;

// The outputs of `dissel calibrate`.
nlohmann::json summary_json(const Campaign& campaign, const Problem& problem, const FitResult& result);

// ---- Predictions with intervals (issue 16) ------------------------------------------

// The constants of a finished calibration and their covariance, read back from its
// summary.json, on the calibrated ship: what a prediction needs to carry the constants'
// uncertainty into its measures. Throws InputError naming the file and the field for a
// summary that is not of a usable fit (status other than "converged", or an exhausted budget
// it did not accept), or whose constants the ship does not have.
struct ConstantsUncertainty {
  Campaign campaign;  // the ship (the calibrated one, as given) and the constants' targets
  std::vector<std::string> names;
  std::vector<double> theta;           // the calibrated values
  std::vector<double> standard_error;  // 0 for a constant without an interval (not fitted)
  Eigen::MatrixXd covariance;          // of theta (the constants' block of the fit's)
  std::string source;                  // the summary file
};
ConstantsUncertainty read_constants_uncertainty(const std::string& summary_path, const std::string& ship_path);
// The same from a fit in memory: the campaign's ship with the calibrated constants, and the
// constants' block of the fit's covariance.
ConstantsUncertainty constants_uncertainty(const Campaign& campaign, const FitResult& result);

// The model parameters with the constants theta in place, for the constants that are model
// parameters (k_s, the cross-flow drag, the lift fraction, the blocking constants).
ModelParameters<double> parameters_with_constants(const Campaign& campaign, const ModelParameters<double>& base,
                                                  const std::vector<double>& theta);

// Linearised standard deviations of measures from the constants' covariance: each measure
// differentiated by central differences at +-1 standard error of each constant, then
// sigma^2 = g^T C g. `measures` runs the manoeuvre on a model and returns its measures (an
// empty optional where one is not reached: its sigma is empty too, as it is where any
// perturbed run fails to reach it). Pointer constants rebuild the model per perturbation.
std::vector<std::optional<double>> measure_standard_deviations(
    const ConstantsUncertainty& u, const SimulationModel& model,
    const std::function<std::vector<std::optional<double>>(const SimulationModel&, const ModelParameters<double>&)>& measures);
std::string residuals_csv(const Campaign& campaign, const Problem& problem, const FitResult& result);

}  // namespace dissel::calibration
