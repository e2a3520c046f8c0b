// The plots of `dissel report`, drawn by gnuplot (Debian's gnuplot-nox, pngcairo terminal)
// driven as a process: the script and its data go to gnuplot's standard input (inline data
// blocks), the PNG comes back as a file. No plotting is done here beyond writing the script.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dissel/core/ship.h"
#include "dissel/manoeuvres/measures.h"

namespace dissel::report {

// InputError-free check that gnuplot with the pngcairo terminal is available; throws
// std::runtime_error saying how to install it otherwise.
void require_gnuplot();
std::string gnuplot_version();

// Runs `script` (which must set its own terminal and output) through gnuplot; throws
// std::runtime_error with gnuplot's message on failure. `out` must exist afterwards.
void run_gnuplot(const std::string& script, const std::filesystem::path& out);

// A named (x, y) series, or (x, y, z) with z used by the plot in question.
struct PlotSeries {
  std::string title;
  std::vector<std::array<double, 3>> points;
};

// The hull mesh in the hull frame: a 3-D wireframe and the profile and plan views.
void plot_hull(const Ship& ship, const std::filesystem::path& out);

// Captive data set: one point per run, forces in kN and moments in kN m as in the data file,
// with the run's speed for the non-dimensional form (X', Y' on 1/2 rho U^2 L T; N', K' on
// 1/2 rho U^2 L^2 T).
struct CaptivePlotPoint {
  std::string run;
  double beta_deg = 0, delta_deg = 0, speed_kn = 0;
  std::array<double, 4> predicted{};
  std::array<std::optional<double>, 4> measured{};
};
struct CaptivePlotScale {
  double density_kg_m3 = 1025, length_m = 1, draft_m = 1;
  std::array<bool, 4> comparable{true, true, true, true};  // false: drawn grey, "not compared"
};
// Measured against predicted, one panel per component, with the line of agreement and the
// +-5 % band; non-dimensional.
void plot_captive_parity(const std::string& title, const std::vector<CaptivePlotPoint>& points,
                         const CaptivePlotScale& scale, const std::filesystem::path& out);
// The components against drift (runs with |delta| <= 1 deg) or against rudder (runs with
// |beta| <= 1 deg), one series per speed (rounded to 0.5 kn), measured and predicted;
// non-dimensional. Returns false (and writes nothing) when no run is in the sweep.
bool plot_captive_sweep(const std::string& title, const std::vector<CaptivePlotPoint>& points,
                        const CaptivePlotScale& scale, bool against_rudder, const std::filesystem::path& out);

// A manoeuvre's record, for the turning and zigzag figures: the samples up to the end of the
// run (or up to where it diverged) and the rudder order at each.
struct ManoeuvrePlotData {
  std::vector<TrackSample> track;
  std::vector<double> order_deg;
  double execute_time_s = 0;
  // Measured values of the case (the campaign's "measured" keys, e.g. advance_m,
  // tactical_diameter_m, first_overshoot_deg), drawn beside the predicted ones.
  std::map<std::string, double> measured;
};
// The turning circle: the track in the frame of the execute (along and across the approach
// heading), with advance, transfer and tactical diameter drawn at the 90 and 180 degree
// points, the fitted steady circle with its diameter, and the IMO limits (4.5 L, 5 L) when
// `imo_limits`; heading change and rudder, speed, and heel (outward positive, as the tables
// give it) against time. `t` may be null (no measures).
void plot_turning(const std::string& title, const ManoeuvrePlotData& d, const TurningMeasures* t, double length_pp_m,
                  bool imo_limits, const std::filesystem::path& out);
// The zigzag: heading change and rudder on one axis against time (both positive to
// starboard), the check angles, and each overshoot marked at its extremum and labelled; the
// track and the heel beside it.
void plot_zigzag(const std::string& title, const ManoeuvrePlotData& d, const ZigzagMeasures* z, double check_deg,
                 const std::filesystem::path& out);

// Any run (dissel simulate): the track in the earth frame, heading and rudder, speed and heel
// against time.
void plot_timeseries(const std::string& title, const ManoeuvrePlotData& d, const std::filesystem::path& out);

// An inverse case: the recovered rudder with its band against the reference, the given and
// re-simulated tracks, and the track residual against time.
struct InversePlotData {
  std::vector<double> knot_time_s, rudder_deg, lo_deg, hi_deg;
  std::vector<double> reference_time_s, reference_deg;  // empty without a reference
  std::vector<double> track_x_m, track_y_m, sim_x_m, sim_y_m;
  std::vector<double> residual_time_s, residual_m;  // |re-simulated - given| at each fix
};
void plot_inverse(const std::string& title, const InversePlotData& d, const std::filesystem::path& out);

// A calibration's time series (a free-running data set): the measured heading, rudder and
// track against the runs predicted from the series' first state under the measured rudder,
// with the constants at their start ("before") and fitted ("after"; empty without a usable
// fit). Each series is (time or x, value or y) pairs, finite values only.
struct SeriesFitPlotData {
  std::vector<double> time_s, rudder_deg;                     // measured rudder
  std::vector<double> heading_time_s, heading_deg;            // measured heading
  std::vector<double> track_x_m, track_y_m;                   // measured track
  std::vector<double> before_time_s, before_heading_deg, before_x_m, before_y_m;
  std::vector<double> after_time_s, after_heading_deg, after_x_m, after_y_m;
};
void plot_series_fit(const std::string& title, const SeriesFitPlotData& d, const std::filesystem::path& out);

}  // namespace dissel::report
