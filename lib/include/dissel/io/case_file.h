// Reading the case file of `dissel simulate CASE.json` (docs/case-file.md): one JSON object
// that holds a whole time-domain run (the ship file, the approach condition, the rudder
// order programme, the duration, the integrator and the output interval), and the rudder
// order CSV (time_s,rudder_deg) that the case file or the --rudder-csv flag names. The
// reader is as strict as the ship file's (dissel/io/json_reader.h): anything unknown,
// missing, mistyped or out of range stops with an InputError that names the file and the
// JSON pointer (or, in a CSV, the line and column) of the value. Values are converted to SI
// once, here; file names are resolved against the case file's folder.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dissel/dynamics/simulation.h"

namespace dissel {

// A rudder order beyond 90 deg is no rudder angle at all (radians typed as degrees, or a
// typo); orders between the rudder's stop and 90 deg are held at the stop by the gear.
inline constexpr double kMaxRudderOrderDeg = 90.0;
// The time series is held in memory: more samples than this is a mistyped interval.
inline constexpr double kMaxOutputSamples = 1e6;
// The integrator step of a case file without "integrator.time_step_s" [s]; the same as the
// default of `dissel simulate --time-step-s`.
inline constexpr double kDefaultCaseTimeStepS = 0.05;

// Rudder orders to the steering gear against time: at least 2 points, the first time >= 0,
// times strictly increasing, |order| <= kMaxRudderOrderDeg.
struct RudderHistory {
  std::vector<double> time_s;     // from the start of the run
  std::vector<double> angle_rad;  // positive turns the ship to starboard
  // Where each angle came from, for messages: the file, and "line 5, column rudder_deg" or
  // "/rudder/table/angle_deg/3" per point.
  std::string source;
  std::vector<std::string> angle_where;
};

// Reads a rudder order CSV (columns time_s and rudder_deg; dissel/io/csv.h). Throws
// InputError(path, "line L, column time_s", ...) for a value that breaks the rules above.
RudderHistory read_rudder_csv(const std::string& path);

// The same checks on a history given as two lists (the Python module's arrays): InputError
// (source, "time_name[i]" or "angle_name[i]", ...) naming the point from 0, and for lists of
// different lengths.
RudderHistory checked_rudder_history(const std::string& source, const std::vector<double>& time_s,
                                     const std::vector<double>& angle_deg, const std::string& time_name,
                                     const std::string& angle_name);

// A case file, read and checked.
struct SimulationCase {
  std::string path;       // the case file
  std::string ship_path;  // the ship file, resolved against the case file's folder
  double speed_m_s = 0.0, heading_rad = 0.0;  // the approach condition at t = 0
  std::optional<double> propeller_rps;        // absent: the self-propulsion rate
  // The rudder programme: the case file's key under "rudder".
  enum class Rudder { kCsv, kTable, kTurning, kZigzag } rudder = Rudder::kTable;
  std::string rudder_csv;                                    // kCsv: resolved like ship_path
  RudderHistory history;                                     // kCsv, kTable
  double angle_rad = 0.0, check_rad = 0.0, execute_s = 0.0;  // kTurning (no check), kZigzag
  double duration_s = 0.0;  // from t = 0 (for kTurning and kZigzag too, not from the execute)
  double output_interval_s = 0.5;
  IntegratorOptions integrator;  // time_step_s defaults to kDefaultCaseTimeStepS
};

// The case file's name of a rudder programme: "csv", "table", "turning" or "zigzag".
const char* rudder_name(SimulationCase::Rudder rudder);

// Whether the JSON file is a case file rather than a ship file: an object with one of the
// top-level keys "ship", "initial" or "rudder" (a ship file has none of them). Throws
// InputError for an unreadable file or a syntax error, the JSON syntax checked as for a
// case file whichever of the two the file turns out to be.
bool is_case_file(const std::string& path);

// Reads and checks a case file, and the rudder CSV it names (not the ship file).
SimulationCase load_case(const std::string& path);

// The same for case file text held in memory; `path` names it in messages and is the file
// against whose folder the ship and CSV names are resolved.
SimulationCase parse_case(std::string_view text, const std::string& path);

}  // namespace dissel
