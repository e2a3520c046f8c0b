// What the manoeuvre subcommands (turning, zigzag, simulate) share: the simulation options
// and the setup built from them, and the time-series output. The time series is written
// atomically and from a finished run only, so a diverged run never leaves a file behind.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "dissel/io/case_file.h"
#include "dissel/core/units.h"

#include "dissel/manoeuvres/manoeuvres.h"
#include "dissel/manoeuvres/results_json.h"  // check_rudder_order
#include "dissel/manoeuvres/timeseries_csv.h"

namespace dissel::cli {


struct CommonOptions {
  std::string ship_path;
  std::optional<double> speed_kn, speed_m_s, propeller_rps, duration_s;
  double heading_deg = 0.0, output_interval_s = 0.5, time_step_s = kDefaultCaseTimeStepS;
  // dopri5 at its default tolerances: every printed measure within 0.05 deg and 0.1 % of L of
  // the converged RK4 (tests/manoeuvres/step_convergence_test.cpp; docs/manoeuvres.md).
  std::string integrator = "dopri5";
  std::optional<double> tolerance;  // dopri5's relative and absolute tolerance; unset: the library's
  std::string out_dir;
  bool json = false;
};

// Adds the positional file and the common flags. `file_name` and `file_help` name the
// positional argument (simulate takes a ship or a case file there).
void add_common(CLI::App* sub, CommonOptions& o, bool speed_required,
                const std::string& file_name = "SHIP",
                const std::string& file_help = "Ship file (JSON)");

// --speed-kn and --speed-m-s, one excluding the other; with `required`, one of them is.
void add_speed_options(CLI::App* sub, CommonOptions& o, bool required);

// The approach speed from --speed-m-s or --speed-kn, in m/s; InputError unless positive.
double speed_m_s(const CommonOptions& o);

// The manoeuvre setup from the flags; `default_duration` [s] applies without --duration-s.
ManoeuvreSetup setup_from(const CommonOptions& o, double default_duration);

// The longest run a command takes, after the execute [s]: a day of simulated time. Longer
// runs are not manoeuvres, and an unbounded duration would only exhaust memory.
inline constexpr double kMaxDurationS = 86400.0;

// Stops on an unfinished run (its message carries the time and state); writes nothing then.
void require_completed(const ManoeuvreRun& run);

// Writes OUT_DIR/timeseries.csv atomically (creating the folder); nothing when out_dir is empty.
void write_timeseries(const std::string& out_dir, const SimulationModel& model,
                      const ManoeuvreRun& run);
void write_outputs(const CommonOptions& o, const SimulationModel& model, const ManoeuvreRun& run);

}  // namespace dissel::cli
