// Design sweeps: one manoeuvre (a turning circle, a zigzag, or a whole report campaign) over
// the product of several axes (approach speed, rudder angle, check angle, propeller rate, and
// any value of the ship file named by a JSON pointer), each case written to its own file so
// that a stopped sweep resumes where it was, then gathered into one table (docs/sweep.md).
//
// The work splits in three, so that a process may run any share of the cases (a thread pool
// here, MPI ranks in the dissel program): read_sweep checks the whole sweep file and every
// case's ship before anything runs; run_sweep_cases runs the cases that a shared counter
// hands out, skipping those whose stored file is valid; write_sweep_tables reads every
// case file back into sweep.csv and sweep.json. A case's result depends only on the case,
// never on which process or thread ran it, so the tables are the same for any split.
//
// A stored case is used only when its key matches: a hash of the program (core/
// content_hash.h), the manoeuvre and its settings (for a report campaign: the bytes of every
// file the campaign reads), the case's ship file as patched and the bytes of its hull file,
// and the case's own values. A stale, corrupt or foreign file is
// recomputed and overwritten, never used; files are written atomically (io/atomic_file.h).
#pragma once

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dissel/core/ship.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "dissel/report/campaign.h"

namespace dissel {

// One axis: a manoeuvre setting (speed_kn, speed_m_s, rudder_deg, check_deg, propeller_rps)
// or, for a name that starts with "/", a JSON pointer into the ship file, with its values in
// the order given.
struct SweepAxis {
  std::string name;
  bool ship_pointer = false;
  std::vector<nlohmann::json> values;
};

struct SweepCase {
  std::size_t index = 0;
  std::vector<std::size_t> value_index;  // per axis, into SweepAxis::values
  std::size_t ship_variant = 0;          // into SweepPlan::ships
  double approach_speed_m_s = 0.0;
  double rudder_deg = 0.0;
  double check_deg = 0.0;  // zigzag only
  std::optional<double> propeller_rps;  // unset: self-propulsion at the approach speed
  std::string key;  // the content key of its stored file; empty: never reuse (no program identity)
};

struct SweepPlan {
  std::string source;     // the sweep file
  std::string ship_path;  // the base ship file, as resolved (a report campaign's: report_ship_file)
  std::string manoeuvre;  // "turning" | "zigzag" | "report"
  // A report sweep's campaign (report/report.h), each case run as `dissel report` would on
  // the case's ship, into out_dir/reports/NNNNN/ (without the PDF).
  std::optional<report::ReportCampaign> campaign;
  std::vector<SweepAxis> axes;
  // Keys of the manoeuvre's result JSON; for a report, JSON pointers into report.json.
  std::vector<std::string> outputs;
  ManoeuvreSetup setup;  // the settings common to every case (speed, rudder and rate per case)
  std::vector<Ship> ships;  // one per distinct value of the ship-file axes; [0] alone without them
  // Per ship: the ship-file axes' pointers and values that make it from the base ship.
  std::vector<std::vector<std::pair<std::string, nlohmann::json>>> ship_patches;
  std::vector<SweepCase> cases;
  // The order cases are handed out in: grouped by ship, so that a process holds the
  // model of about one ship at a time.
  std::vector<std::size_t> dispatch_order;
};

// The most cases a sweep may have.
inline constexpr std::size_t kMaxSweepCases = 100000;

// Reads and checks the sweep file and every case's ship (hull files included). Throws
// InputError naming the file, the JSON pointer, what was expected and what was found.
SweepPlan read_sweep(const std::string& path);

// The keys of a manoeuvre's result JSON that a sweep may output (every scalar key of
// turning_result_json or zigzag_result_json).
std::vector<std::string> sweep_output_keys(const std::string& manoeuvre);

// out_dir/cases/NNNNN.json (five digits or more).
std::string sweep_case_path(const std::string& out_dir, std::size_t index);
// A report sweep's case folder: out_dir/reports/NNNNN.
std::string sweep_report_path(const std::string& out_dir, std::size_t index);

// The stored file of a case, when it exists, parses and carries the case's number and key;
// otherwise nullopt and, in `why`, what was wrong ("" for no file).
std::optional<nlohmann::json> read_sweep_case(const SweepPlan& plan, const std::string& out_dir,
                                              std::size_t index, std::string* why = nullptr);

struct SweepRunOptions {
  int threads = 1;
  // The next position in plan.dispatch_order to work on, a value >= plan.cases.size() when
  // there is none; called by every worker thread (serialised by a mutex here), and shared by
  // every process of a sweep. Unset: a counter of this process from 0.
  std::function<std::size_t()> next;
  // One line per case as it ends ("case 3/40 ..."); called under a mutex. May be unset.
  std::function<void(const std::string&)> progress;
};

struct SweepCounts {
  std::size_t computed = 0, reused = 0, failed = 0;
};

// Runs the cases handed out by options.next, skipping those with a valid stored file, and
// writes each to its case file atomically (status "ok" with the result, or "failed" with
// the error: a failed case does not stop the others). Creates out_dir/cases.
SweepCounts run_sweep_cases(const SweepPlan& plan, const std::string& out_dir, const SweepRunOptions& options);

// Reads every case file (each must be valid: run_sweep_cases has run them all) and writes
// out_dir/sweep.csv (one row per case: the axes, then the outputs, the status and the
// message) and out_dir/sweep.json, atomically. `failed` of the result counts failed cases.
SweepCounts write_sweep_tables(const SweepPlan& plan, const std::string& out_dir);

}  // namespace dissel
