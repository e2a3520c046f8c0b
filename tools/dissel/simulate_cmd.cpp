// dissel simulate: the forward model under a rudder order history, from command-line flags
// and a rudder CSV, or from a case file (docs/case-file.md) that holds the whole run. Both
// write OUT/timeseries.csv, and only after the run has finished. The case file and the
// rudder CSV are read by the library (dissel/io/case_file.h); this file parses the flags,
// loads, runs and reports.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "dissel/core/error.h"
#include "dissel/io/case_file.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "dissel/manoeuvres/results_json.h"
#include "manoeuvre_common.h"

namespace dissel::cli {
namespace {

using Json = nlohmann::json;

// Every order of a rudder history within the stop (check_rudder_order), named by its line
// or pointer.
void check_history_within_stop(const Ship& ship, const RudderHistory& h) {
  for (std::size_t i = 0; i < h.angle_rad.size(); ++i)
    check_rudder_order(ship, h.angle_rad[i] / kDeg, h.source, i < h.angle_where.size() ? h.angle_where[i] : "");
}

std::string number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

// ---------------------------------------------------------------------------------------
// Running and reporting.

struct Outcome {
  std::string ship_file, case_file, rudder_kind;
  std::optional<TurningMeasures> turning;
  std::optional<ZigzagMeasures> zigzag;
};

Json optional_json(const std::optional<double>& v, double scale = 1.0) {
  return v ? Json(*v * scale) : Json(nullptr);
}

std::string shown(const std::optional<double>& v, double scale, const std::string& unit) {
  if (!v) return "not reached";
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << *v * scale << " " << unit;
  return s.str();
}

void report(const Ship& ship, const ManoeuvreSetup& setup, const ManoeuvreRun& run,
            const Outcome& what, const std::string& out_dir, bool json) {
  const SimulationRecord& last = run.result.records.back();
  const auto& x = last.state;
  const std::string csv = out_dir + "/timeseries.csv";
  if (json) {
    Json j = simulation_result_json(ship, setup, run);
    j["ship_file"] = what.ship_file;
    j["case_file"] = what.case_file.empty() ? Json(nullptr) : Json(what.case_file);
    j["rudder"] = what.rudder_kind;
    j["timeseries_csv"] = csv;
    if (what.turning) {
      const TurningMeasures& m = *what.turning;
      j["turning"] = {{"advance_m", optional_json(m.advance_m)},
                      {"transfer_m", optional_json(m.transfer_m)},
                      {"tactical_diameter_m", optional_json(m.tactical_diameter_m)},
                      {"steady_turning_diameter_m", optional_json(m.steady_diameter_m)},
                      {"steady_heel_deg", optional_json(m.steady_heel_rad, 1 / kDeg)},
                      {"warnings", m.warnings}};
    }
    if (what.zigzag) {
      const ZigzagMeasures& m = *what.zigzag;
      j["zigzag"] = {{"first_overshoot_deg", optional_json(m.first_overshoot_rad, 1 / kDeg)},
                     {"second_overshoot_deg", optional_json(m.second_overshoot_rad, 1 / kDeg)},
                     {"warnings", m.warnings}};
    }
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "Simulated " << ship.name << " (" << what.rudder_kind << " rudder orders) for "
            << last.time_s << " s at " << setup.approach_speed_m_s << " m/s, propeller "
            << std::setprecision(4) << run.propeller_rps << " rps"
            << (ship.propellers.empty()    ? " (no propeller)"
                : run.propeller_rps_solved ? " (self-propulsion)"
                                           : "")
            << ", " << name_of(setup.integrator.method) << ": " << run.result.steps << " steps, "
            << run.result.records.size() << " samples\n"
            << std::setprecision(6) << "  final: x = " << x(kX) << " m, y = " << x(kY)
            << " m, heading = " << x(kYaw) / kDeg << " deg, u = " << x(kU) << " m/s, v = " << x(kV)
            << " m/s, roll = " << x(kRoll) / kDeg << " deg\n";
  if (what.turning) {
    const auto& m = *what.turning;
    std::cout << "  advance " << shown(m.advance_m, 1, "m") << ", tactical diameter "
              << shown(m.tactical_diameter_m, 1, "m") << ", steady turning diameter "
              << shown(m.steady_diameter_m, 1, "m") << "\n";
    for (const auto& w : m.warnings) std::cout << "  warning: " << w << "\n";
  }
  if (what.zigzag) {
    const auto& m = *what.zigzag;
    std::cout << "  first overshoot " << shown(m.first_overshoot_rad, 1 / kDeg, "deg")
              << ", second overshoot " << shown(m.second_overshoot_rad, 1 / kDeg, "deg") << "\n";
    for (const auto& w : m.warnings) std::cout << "  warning: " << w << "\n";
  }
  std::cout << "  wrote " << csv << "\n";
}

int run_case(const std::string& path, const std::string& out_dir, bool as_json) {
  const SimulationCase c = load_case(path);
  const Ship ship = load_ship(c.ship_path);
  if (c.rudder == SimulationCase::Rudder::kTurning || c.rudder == SimulationCase::Rudder::kZigzag) {
    check_rudder_order(ship, c.angle_rad / kDeg, c.path,
                       c.rudder == SimulationCase::Rudder::kTurning ? "/rudder/turning" : "/rudder/zigzag");
  } else {
    check_history_within_stop(ship, c.history);
  }
  if (!(c.duration_s <= kMaxDurationS))
    throw InputError(c.path, "/duration_s", "at most " + csv_number(kMaxDurationS) + " s (a day)",
                     csv_number(c.duration_s) + " s");
  const SimulationModel model = build_simulation_model(ship);
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = c.speed_m_s;
  setup.propeller_rps = c.propeller_rps;
  setup.initial_heading_rad = c.heading_rad;
  setup.output_interval_s = c.output_interval_s;
  setup.integrator = c.integrator;
  Outcome what{c.ship_path, c.path, rudder_name(c.rudder), {}, {}};
  ManoeuvreRun run;
  switch (c.rudder) {
    case SimulationCase::Rudder::kCsv:
    case SimulationCase::Rudder::kTable:
      setup.duration_s = c.duration_s;
      run =
          run_rudder_history(model, model.parameters, setup, c.history.time_s, c.history.angle_rad);
      break;
    case SimulationCase::Rudder::kTurning:
    case SimulationCase::Rudder::kZigzag:
      // The case's times run from t = 0; the manoeuvre's duration is counted from the execute.
      setup.approach_time_s = c.execute_s;
      setup.duration_s = c.duration_s - c.execute_s;
      run = c.rudder == SimulationCase::Rudder::kTurning
                ? run_turning(model, model.parameters, setup, c.angle_rad)
                : run_zigzag(model, model.parameters, setup, c.angle_rad, c.check_rad);
      break;
  }
  require_completed(run);
  if (c.rudder == SimulationCase::Rudder::kTurning)
    what.turning = turning_measures(track_samples(run.result), run.execute_time_s, c.path);
  if (c.rudder == SimulationCase::Rudder::kZigzag)
    what.zigzag = zigzag_measures(track_samples(run.result), run.execute_time_s,
                                  std::abs(c.angle_rad), c.check_rad, c.path);
  write_timeseries(out_dir, model, run);
  report(ship, setup, run, what, out_dir, as_json);
  return 0;
}

}  // namespace

void register_simulate_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  auto* sub = app.add_subcommand(
      "simulate",
      "Time-domain run under a rudder order history (ship file and flags, or a case file)");
  auto o = std::make_shared<CommonOptions>();
  auto rudder_csv = std::make_shared<std::string>();
  add_common(
      sub, *o, false, "FILE",
      "Ship file (JSON), or a case file (JSON with a top-level \"ship\"; docs/case-file.md)");
  sub->get_option("--duration-s")
      ->description("Duration from t = 0 [s] (default: the last time of the rudder CSV)");
  sub->get_option("--out")->required();
  sub->add_option(
      "--rudder-csv", *rudder_csv,
      "Rudder orders to the steering gear: CSV time_s,rudder_deg, times strictly increasing");
  // Flags that a case file sets itself; with one they would be ambiguous.
  const std::vector<std::string> run_flags = {
      "--speed-kn",    "--speed-m-s",           "--propeller-rps",
      "--duration-s",  "--initial-heading-deg", "--output-interval-s",
      "--time-step-s", "--integrator",          "--tolerance",
      "--rudder-csv"};
  actions.emplace_back(sub, [=]() {
    if (is_case_file(o->ship_path)) {
      for (const std::string& flag : run_flags)
        if (sub->get_option(flag)->count() > 0)
          throw InputError("command line", flag,
                           "only --out and --json with a case file (it sets the run)",
                           flag + " as well");
      return run_case(o->ship_path, o->out_dir, o->json);
    }
    if (o->speed_kn.has_value() == o->speed_m_s.has_value())
      throw InputError("command line", "--speed-kn", "--speed-kn or --speed-m-s with a ship file",
                       "neither");
    if (rudder_csv->empty())
      throw InputError("command line", "--rudder-csv",
                       "a rudder CSV (time_s,rudder_deg) with a ship file", "none");
    const RudderHistory h = read_rudder_csv(*rudder_csv);
    const ManoeuvreSetup setup = setup_from(*o, h.time_s.back());
    if (setup.duration_s / setup.output_interval_s > kMaxOutputSamples)
      throw InputError("command line", "--output-interval-s", "at most 1e6 output samples",
                       number_text(setup.duration_s / setup.output_interval_s));
    const Ship ship = load_ship(o->ship_path);
    check_history_within_stop(ship, h);
    const SimulationModel model = build_simulation_model(ship);
    const ManoeuvreRun run =
        run_rudder_history(model, model.parameters, setup, h.time_s, h.angle_rad);
    require_completed(run);
    write_outputs(*o, model, run);
    report(ship, setup, run, Outcome{o->ship_path, "", "csv", {}, {}}, o->out_dir, o->json);
    return 0;
  });
}

}  // namespace dissel::cli
