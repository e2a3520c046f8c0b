// dissel turning | zigzag: the forward model on the standard manoeuvres.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "manoeuvre_common.h"
#include "dissel/calibration/campaign.h"
#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/csv.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "dissel/manoeuvres/results_json.h"

namespace dissel::cli {
namespace {

std::string show(const std::optional<double>& v, double scale, int digits, const std::string& unit) {
  if (!v) return "not reached";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << *v * scale << " " << unit;
  return s.str();
}

// The constants' uncertainty, when --calibration names a calibration's summary.json: the
// measures' 95 % intervals (calibration::measure_standard_deviations), value +- 1.96 sigma.
struct Intervals {
  std::optional<calibration::ConstantsUncertainty> u;
  std::vector<std::optional<double>> sigma;
  nlohmann::json json(const std::vector<std::string>& keys, const std::vector<std::optional<double>>& values,
                      const std::vector<double>& scale) const {
    nlohmann::json j = nlohmann::json::object();
    for (std::size_t i = 0; i < keys.size(); ++i)
      j[keys[i]] = values[i] && i < sigma.size() && sigma[i]
                       ? nlohmann::json::array({(*values[i] - 1.96 * *sigma[i]) * scale[i], (*values[i] + 1.96 * *sigma[i]) * scale[i]})
                       : nlohmann::json(nullptr);
    return j;
  }
  std::string text(std::size_t i, const std::optional<double>& v, double scale, int digits) const {
    if (!u || !v || i >= sigma.size() || !sigma[i]) return "";
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << "  [" << (*v - 1.96 * *sigma[i]) * scale << ", "
      << (*v + 1.96 * *sigma[i]) * scale << "]";
    return s.str();
  }
};

constexpr const char* kIntervalBasis =
    "95 %: value +- 1.96 sigma, sigma linearised from the calibration's covariance of the constants (central differences "
    "at +-1 standard error); the constants' uncertainty only, not model error";

// Beside timeseries.csv (--out), the measures as --json prints them, with what `dissel plot`
// needs to draw the manoeuvre: its kind, the execute time and the ship's length.
void write_manoeuvre_json(const std::string& out_dir, nlohmann::json j, const std::string& kind, double execute_time_s,
                          double length_pp_m) {
  if (out_dir.empty()) return;
  j["kind"] = kind;
  j["execute_time_s"] = execute_time_s;
  j["length_pp_m"] = length_pp_m;
  j["timeseries_csv"] = "timeseries.csv";
  write_file_atomic(out_dir + "/manoeuvre.json", j.dump(2) + "\n");
}

}  // namespace

void register_manoeuvre_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  // --- turning
  {
    auto* sub = app.add_subcommand("turning", "Turning circle: advance, transfer, tactical and steady diameter");
    auto o = std::make_shared<CommonOptions>();
    auto rudder_deg = std::make_shared<double>(35.0);
    auto calibration_path = std::make_shared<std::string>();
    add_common(sub, *o, true);
    sub->add_option("--rudder-deg", *rudder_deg, "Rudder angle [deg], positive turns to starboard")->required();
    sub->add_option("--calibration", *calibration_path,
                    "summary.json of the calibration that made SHIP: the measures with 95 % intervals from its "
                    "constants' covariance");
    actions.emplace_back(sub, [=]() {
      const Ship ship = load_ship(o->ship_path);
      check_rudder_order(ship, *rudder_deg, "command line", "--rudder-deg");
      const ManoeuvreSetup setup = setup_from(*o, 600.0);
      Intervals iv;
      if (!calibration_path->empty()) iv.u = calibration::read_constants_uncertainty(*calibration_path, o->ship_path);
      const SimulationModel model = build_simulation_model(ship);
      const ManoeuvreRun run = run_turning(model, model.parameters, setup, *rudder_deg * kDeg);
      require_completed(run);
      const TurningMeasures m = turning_measures(track_samples(run.result), run.execute_time_s, o->ship_path);
      auto values = [](const TurningMeasures& t) {
        return std::vector<std::optional<double>>{t.advance_m, t.transfer_m, t.tactical_diameter_m, t.steady_diameter_m};
      };
      if (iv.u)
        iv.sigma = calibration::measure_standard_deviations(
            *iv.u, model, [&](const SimulationModel& mm, const ModelParameters<double>& pp) {
              const ManoeuvreRun r = run_turning(mm, pp, setup, *rudder_deg * kDeg);
              if (!r.result.completed) return std::vector<std::optional<double>>(4);
              return values(turning_measures(track_samples(r.result), r.execute_time_s, o->ship_path));
            });
      write_outputs(*o, model, run);
      const double lpp = ship.particulars.length_pp_m;
      {
        nlohmann::json j = turning_result_json(ship, *rudder_deg, setup, run, m);
        if (iv.u) {
          j["intervals_95"] = iv.json({"advance_lpp", "transfer_lpp", "tactical_diameter_lpp", "steady_turning_diameter_lpp"},
                                      values(m), {1 / lpp, 1 / lpp, 1 / lpp, 1 / lpp});
          j["interval_basis"] = kIntervalBasis;
          j["calibration"] = *calibration_path;
        }
        write_manoeuvre_json(o->out_dir, j, "turning", run.execute_time_s, lpp);
        if (o->json) std::cout << j.dump(2) << "\n";
      }
      if (!o->json) {
        std::cout << "Turning circle of " << ship.name << ", rudder " << *rudder_deg << " deg at "
                  << setup.approach_speed_m_s << " m/s, propeller " << std::setprecision(4) << run.propeller_rps
                  << " rps" << (run.propeller_rps_solved ? " (self-propulsion)" : "") << "\n";
        const std::vector<std::pair<std::string, std::string>> rows = {
            {"advance", show(m.advance_m, 1, 1, "m") + " = " + show(m.advance_m, 1 / lpp, 2, "Lpp") + iv.text(0, m.advance_m, 1 / lpp, 2)},
            {"transfer", show(m.transfer_m, 1, 1, "m") + iv.text(1, m.transfer_m, 1, 1)},
            {"tactical diameter", show(m.tactical_diameter_m, 1, 1, "m") + " = " + show(m.tactical_diameter_m, 1 / lpp, 2, "Lpp") +
                                      iv.text(2, m.tactical_diameter_m, 1 / lpp, 2)},
            {"steady turning diameter", show(m.steady_diameter_m, 1, 1, "m") + " = " + show(m.steady_diameter_m, 1 / lpp, 2, "Lpp") +
                                            iv.text(3, m.steady_diameter_m, 1 / lpp, 2)},
            {"speed loss (1 - V/V0)", show(m.speed_loss_ratio, 1, 3, "")},
            {"steady heel (outward +)", show(m.steady_heel_rad, 1 / kDeg, 2, "deg")},
            {"steady drift", show(m.steady_drift_rad, 1 / kDeg, 2, "deg")},
            {"steady yaw rate", show(m.steady_yaw_rate_rad_s, 1 / kDeg, 3, "deg/s")}};
        for (const auto& [k, v] : rows) std::cout << "  " << std::left << std::setw(26) << k << v << "\n";
        if (iv.u) std::cout << "  [...]: " << kIntervalBasis << " (" << *calibration_path << ")\n";
        for (const auto& w : m.warnings) std::cout << "  warning: " << w << "\n";
      }
      return 0;
    });
  }
  // --- zigzag
  {
    auto* sub = app.add_subcommand("zigzag", "Zigzag manoeuvre: overshoot angles");
    auto o = std::make_shared<CommonOptions>();
    auto rudder_deg = std::make_shared<double>(10.0);
    auto heading_deg = std::make_shared<double>(10.0);
    auto calibration_path = std::make_shared<std::string>();
    add_common(sub, *o, true);
    sub->add_option("--rudder-deg", *rudder_deg, "Rudder angle [deg]; positive: first turn to starboard")->required();
    sub->add_option("--heading-deg", *heading_deg, "Heading change that reverses the rudder [deg]")->required();
    sub->add_option("--calibration", *calibration_path,
                    "summary.json of the calibration that made SHIP: the overshoots with 95 % intervals from its "
                    "constants' covariance");
    actions.emplace_back(sub, [=]() {
      if (!(std::abs(*heading_deg) > 0.0))
        throw InputError("command line", "--heading-deg", "a non-zero check angle", std::to_string(*heading_deg));
      const Ship ship = load_ship(o->ship_path);
      check_rudder_order(ship, *rudder_deg, "command line", "--rudder-deg");
      const ManoeuvreSetup setup = setup_from(*o, 300.0);
      Intervals iv;
      if (!calibration_path->empty()) iv.u = calibration::read_constants_uncertainty(*calibration_path, o->ship_path);
      const SimulationModel model = build_simulation_model(ship);
      const ManoeuvreRun run = run_zigzag(model, model.parameters, setup, *rudder_deg * kDeg, *heading_deg * kDeg);
      require_completed(run);
      auto measures_of = [&](const ManoeuvreRun& r) {
        return zigzag_measures(track_samples(r.result), r.execute_time_s, std::abs(*rudder_deg) * kDeg,
                               std::abs(*heading_deg) * kDeg, o->ship_path);
      };
      const ZigzagMeasures m = measures_of(run);
      auto values = [](const ZigzagMeasures& z) {
        return std::vector<std::optional<double>>{z.first_overshoot_rad, z.second_overshoot_rad};
      };
      if (iv.u)
        iv.sigma = calibration::measure_standard_deviations(
            *iv.u, model, [&](const SimulationModel& mm, const ModelParameters<double>& pp) {
              const ManoeuvreRun r = run_zigzag(mm, pp, setup, *rudder_deg * kDeg, *heading_deg * kDeg);
              if (!r.result.completed) return std::vector<std::optional<double>>(2);
              return values(measures_of(r));
            });
      write_outputs(*o, model, run);
      {
        nlohmann::json j = zigzag_result_json(ship, *rudder_deg, *heading_deg, setup, run, m);
        if (iv.u) {
          j["intervals_95"] = iv.json({"first_overshoot_deg", "second_overshoot_deg"}, values(m), {1 / kDeg, 1 / kDeg});
          j["interval_basis"] = kIntervalBasis;
          j["calibration"] = *calibration_path;
        }
        write_manoeuvre_json(o->out_dir, j, "zigzag", run.execute_time_s, ship.particulars.length_pp_m);
        if (o->json) std::cout << j.dump(2) << "\n";
      }
      if (!o->json) {
        std::cout << "Zigzag " << *rudder_deg << "/" << *heading_deg << " of " << ship.name << " at "
                  << setup.approach_speed_m_s << " m/s\n"
                  << "  first overshoot          " << show(m.first_overshoot_rad, 1 / kDeg, 2, "deg")
                  << iv.text(0, m.first_overshoot_rad, 1 / kDeg, 2) << "\n"
                  << "  second overshoot         " << show(m.second_overshoot_rad, 1 / kDeg, 2, "deg")
                  << iv.text(1, m.second_overshoot_rad, 1 / kDeg, 2) << "\n"
                  << "  time to second execute   " << show(m.time_to_second_execute_s, 1, 1, "s") << "\n";
        if (iv.u) std::cout << "  [...]: " << kIntervalBasis << " (" << *calibration_path << ")\n";
        for (const auto& w : m.warnings) std::cout << "  warning: " << w << "\n";
      }
      return 0;
    });
  }
}

}  // namespace dissel::cli
