// dissel captive: the steady hydrodynamic forces of towed (captive) conditions read from a
// CSV of test conditions, given in the units and signs of the 5514 captive data and compared
// with the measured values when the file holds them. The sign conversion happens here, at
// the file boundary, and nowhere else (docs/captive.md gives the evidence for each sign).
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "commands.h"
#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/csv.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/captive_signs.h"
#include "dissel/manoeuvres/derivatives.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "dissel/manoeuvres/captive_cases.h"
#include "manoeuvre_common.h"

namespace dissel::cli {
namespace {

using Components = CaptiveComponents;
constexpr const auto& kComponents = kCaptiveComponents;

struct CaptiveRun {
  CaptiveCase input;
  Components computed{};  // file units and signs
  Components hull{}, rudders{}, propellers{};  // its parts, the same units and signs
  double propeller_rps = 0;
};

struct CaptiveOptions {
  std::string ship_path, cases_path, out_dir;
  std::optional<double> propeller_rps, max_rudder_deg;
  bool no_propeller = false, json = false;
};

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The file's signs (docs/captive.md): its beta is positive with the ship moving to
// starboard through the water, dissel's beta = atan2(v, u) is positive moving to port. The
// rudder and heel have dissel's signs (the heel is an assumption: no row can tell it).
CaptiveCondition to_dissel(const CaptiveCase& c, const CaptiveOptions& o) {
  std::optional<double> rps;
  if (o.no_propeller) {
    rps = 0.0;
  } else if (o.propeller_rps) {
    rps = *o.propeller_rps;
  }
  return captive_condition_from_file(c.beta_deg, c.delta_deg, c.heel_deg, c.speed_kn, rps,
                                     c.yaw_rate_deg_s);
}

// Surge, sway and yaw have dissel's signs; the file's roll moment is -M_x (positive heels
// the ship port side down), the hydrodynamic part only.
Components to_file(const Wrench<double>& w) { return captive_components_to_file(w); }

std::optional<double> error_pct(const std::optional<double>& measured, double computed) {
  return captive_error_pct(measured, computed);
}

bool has_measurements(const std::vector<CaptiveRun>& runs, std::size_t k) {
  return std::any_of(runs.begin(), runs.end(),
                     [k](const CaptiveRun& r) { return r.input.measured[k].has_value(); });
}

std::string propeller_description(const Ship& ship, const CaptiveOptions& o) {
  if (ship.propellers.empty()) return "no propeller on this ship";
  if (o.no_propeller) return "propeller stopped (0 rps)";
  if (o.propeller_rps) return "propeller at " + number_text(*o.propeller_rps) + " rps";
  return "propeller at self-propulsion for each speed";
}

nlohmann::json to_json(const Ship& ship, const CaptiveOptions& o,
                       const std::vector<CaptiveRun>& runs) {
  nlohmann::json list = nlohmann::json::array();
  for (const CaptiveRun& r : runs) {
    nlohmann::json j = {{"run", r.input.run},
                        {"beta_deg", r.input.beta_deg},
                        {"delta_deg", r.input.delta_deg},
                        {"heel_deg", r.input.heel_deg},
                        {"speed_kn", r.input.speed_kn},
                        {"yaw_rate_deg_s", r.input.yaw_rate_deg_s},
                        {"propeller_rps", r.propeller_rps}};
    nlohmann::json parts;
    for (const auto& [name, values] :
         {std::pair{"hull", &r.hull}, std::pair{"rudders", &r.rudders},
          std::pair{"propellers", &r.propellers}}) {
      nlohmann::json p;
      for (std::size_t k = 0; k < kComponents.size(); ++k) p[kComponents[k].column] = (*values)[k];
      parts[name] = std::move(p);
    }
    for (std::size_t k = 0; k < kComponents.size(); ++k) {
      j[kComponents[k].column] = r.computed[k];
      if (!has_measurements(runs, k)) continue;
      const auto& d = r.input.measured[k];
      j[kComponents[k].measured] = d ? nlohmann::json(*d) : nlohmann::json(nullptr);
      const auto e = error_pct(d, r.computed[k]);
      j[kComponents[k].error] = e ? nlohmann::json(*e) : nlohmann::json(nullptr);
    }
    j["components"] = std::move(parts);
    list.push_back(std::move(j));
  }
  const Eigen::Vector3d& g = ship.centre_of_gravity_m;
  return {{"ship", ship.name},
          {"ship_file", o.ship_path},
          {"cases_file", o.cases_path},
          {"propeller", propeller_description(ship, o)},
          {"conventions",
           "signs of the 5514 captive data, docs/captive.md: beta positive moving to "
           "starboard, roll = -M_x hydrodynamic only; error_pct = (measured - "
           "computed) / measured * 100; moments about the centre of gravity, where the "
           "speed, drift and yaw rate are taken; yaw_rate_deg_s positive bow to port"},
          {"moment_reference_x_m", g.x()},
          {"moment_reference_z_m", g.z()},
          {"moment_reference", "the centre of gravity: x from the AP, z above the baseline"},
          {"runs", std::move(list)}};
}

std::string to_csv(const Ship& ship, const CaptiveOptions& o, const std::vector<CaptiveRun>& runs) {
  std::ostringstream out;
  out << "# dissel captive forces: ship " << ship.name << " (" << o.ship_path << "), cases "
      << o.cases_path << "\n"
      << "# Units: beta, delta, heel in deg; speed in kn; yaw rate in deg/s (positive bow to port);"
         " surge and sway in kN; yaw and roll in kN*m, about the centre of gravity;"
         " propeller in 1/s; errors in percent.\n"
      << "# Signs of the 5514 captive data (docs/captive.md): beta positive = the ship moves to"
         " starboard through the water (dissel's beta = -beta_deg); delta positive turns to"
         " starboard; heel positive starboard down; surge forward, sway to port, yaw bow to port;"
         " roll = -M_x (positive heels port down), hydrodynamic only, no hydrostatic restoring.\n"
      << "# " << propeller_description(ship, o) << ".\n"
      << "# error_pct = (measured - computed) / measured * 100; empty where there is no"
         " measurement or it is zero.\n";
  out << "run,beta_deg,delta_deg,heel_deg,speed_kn,yaw_rate_deg_s";
  for (const auto& c : kComponents) out << "," << c.column;
  out << ",propeller_rps";
  std::vector<std::size_t> measured;
  for (std::size_t k = 0; k < kComponents.size(); ++k)
    if (has_measurements(runs, k)) measured.push_back(k);
  for (std::size_t k : measured) out << "," << kComponents[k].measured;
  for (std::size_t k : measured) out << "," << kComponents[k].error;
  out << "\n";
  auto cell = [](const std::optional<double>& v) { return v ? csv_number(*v) : std::string(); };
  for (const CaptiveRun& r : runs) {
    // A run name with a comma or quote is quoted back as the CSV reader expects it.
    std::string name = r.input.run;
    if (name.find_first_of(",\"") != std::string::npos) {
      std::string q = "\"";
      for (char ch : name) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      name = q + "\"";
    }
    out << name << "," << csv_number(r.input.beta_deg) << "," << csv_number(r.input.delta_deg)
        << "," << csv_number(r.input.heel_deg) << "," << csv_number(r.input.speed_kn) << ","
        << csv_number(r.input.yaw_rate_deg_s);
    for (double v : r.computed) out << "," << csv_number(v);
    out << "," << csv_number(r.propeller_rps);
    for (std::size_t k : measured) out << "," << cell(r.input.measured[k]);
    for (std::size_t k : measured)
      out << "," << cell(error_pct(r.input.measured[k], r.computed[k]));
    out << "\n";
  }
  return out.str();
}

std::string fixed(const std::optional<double>& v, int digits) {
  if (!v) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits)
    << (std::abs(*v) < 0.5 * std::pow(10.0, -digits) ? 0.0 : *v);
  return s.str();
}

void print_table(const Ship& ship, const CaptiveOptions& o, const std::vector<CaptiveRun>& runs) {
  std::cout
      << "Captive forces of " << ship.name << ", cases " << o.cases_path << ", "
      << propeller_description(ship, o) << ".\n"
      << "Signs of the 5514 captive data (docs/captive.md): beta + moving to starboard, sway +"
         " to port, yaw + bow to port, roll = -M_x (hydrodynamic only).\n";
  bool any_measured = false;
  for (std::size_t k = 0; k < kComponents.size(); ++k)
    any_measured = any_measured || has_measurements(runs, k);
  const int w = 12;
  std::cout << std::left << std::setw(10) << "run" << std::right << std::setw(9) << "beta_deg"
            << std::setw(10) << "delta_deg" << std::setw(9) << "heel_deg" << std::setw(9)
            << "speed_kn";
  for (const auto& c : kComponents) std::cout << std::setw(w) << c.column;
  std::cout << std::setw(9) << "prop_rps"
            << "\n";
  for (const CaptiveRun& r : runs) {
    std::cout << std::left << std::setw(10) << r.input.run << std::right << std::setw(9)
              << fixed(r.input.beta_deg, 1) << std::setw(10) << fixed(r.input.delta_deg, 1)
              << std::setw(9) << fixed(r.input.heel_deg, 1) << std::setw(9)
              << fixed(r.input.speed_kn, 2);
    for (double v : r.computed) std::cout << std::setw(w) << fixed(v, 1);
    std::cout << std::setw(9) << fixed(r.propeller_rps, 3) << "\n";
    if (!any_measured) continue;
    std::cout << std::left << std::setw(47) << "  measured" << std::right;
    for (const auto& d : r.input.measured) std::cout << std::setw(w) << fixed(d, 1);
    std::cout << "\n" << std::left << std::setw(47) << "  E% = (D - S)/D x 100" << std::right;
    for (std::size_t k = 0; k < kComponents.size(); ++k)
      std::cout << std::setw(w) << fixed(error_pct(r.input.measured[k], r.computed[k]), 2);
    std::cout << "\n";
  }
  if (any_measured && !ship.propellers.empty() && !o.propeller_rps && !o.no_propeller)
    std::cout
        << "Surge E% compares with a propeller rate the data do not give (docs/captive.md).\n";
}

struct DerivativeOptions {
  CommonOptions common;
  bool with_appendages = false;
};

void print_derivatives(const Ship& ship, const DerivativeTestOptions& t, const DerivativeTestResult& r,
                       const std::string& path) {
  std::cout << "Manoeuvring derivatives of " << ship.name << " (" << path << ") from virtual captive tests at "
            << t.speed_m_s << " m/s: " << r.runs << " runs, drift 0-" << t.drift_deg.back()
            << " deg and r' = r Lpp/U 0-" << t.yaw_rate_nd.back() << ", both signs; "
            << (t.hull_only ? "hull alone (MMG's X_H, Y_H, N_H)" : "hull, rudders and propellers") << ".\n"
            << "MMG non-dimensional (Yasukawa & Yoshimura 2015): X', Y' = F / (0.5 rho Lpp d U^2), N' = N / "
               "(0.5 rho Lpp^2 d U^2) about midships, v' = v_m / U, r' = r Lpp / U.\n"
            << "The added masses' steady terms are taken out as MMG defines its hull forces: m_x' = "
            << fixed(r.m_x_nd, 4) << ", m_y' = " << fixed(r.m_y_nd, 4) << ", J_z' = " << fixed(r.j_z_nd, 5)
            << " (the model's own).\n";
  std::cout << std::left << std::setw(10) << "term" << std::right << std::setw(11) << "value" << std::setw(13)
            << "fit s.e." << "\n";
  for (const Derivative& d : r.derivatives)
    std::cout << std::left << std::setw(10) << d.name << std::right << std::setw(11) << fixed(d.value, 4)
              << std::setw(13) << fixed(d.standard_error, 4) << "\n";
  std::cout << "RMS of the fits' residuals: X' " << fixed(r.rms_x, 5) << ", Y' " << fixed(r.rms_y, 5) << ", N' "
            << fixed(r.rms_n, 5) << "\n";
}

}  // namespace

void register_derivative_command(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  auto* sub = app.add_subcommand(
      "derivatives", "Manoeuvring derivatives (MMG form) from virtual static-drift and circular-motion tests");
  auto o = std::make_shared<DerivativeOptions>();
  sub->add_option("SHIP", o->common.ship_path, "Ship file (JSON)")->required();
  add_speed_options(sub, o->common, true);
  sub->add_flag("--with-appendages", o->with_appendages,
                "Fit the forces of hull, rudders and propellers (self-propelled at the speed), not the hull's alone");
  sub->add_flag("--json", o->common.json, "Machine-readable output");
  actions.emplace_back(sub, [o]() {
    DerivativeTestOptions t;
    t.speed_m_s = speed_m_s(o->common);
    t.hull_only = !o->with_appendages;
    const Ship ship = load_ship(o->common.ship_path);
    const SimulationModel model = build_simulation_model(ship);
    const DerivativeTestResult r = virtual_captive_derivatives(model, model.parameters, t);
    for (const Derivative& d : r.derivatives)
      if (!std::isfinite(d.value)) throw std::runtime_error("non-finite derivative " + d.name);
    if (o->common.json) {
      nlohmann::json terms = nlohmann::json::object();
      for (const Derivative& d : r.derivatives) terms[d.name] = {{"value", d.value}, {"standard_error", d.standard_error}};
      std::cout << nlohmann::json{{"ship", ship.name},
                                  {"ship_file", o->common.ship_path},
                                  {"speed_m_s", t.speed_m_s},
                                  {"forces", t.hull_only ? "hull" : "hull, rudders and propellers"},
                                  {"runs", r.runs},
                                  {"drift_deg", t.drift_deg},
                                  {"yaw_rate_nd", t.yaw_rate_nd},
                                  {"conventions",
                                   "MMG (Yasukawa & Yoshimura 2015): X', Y' = F / (0.5 rho Lpp d U^2), N' = N / "
                                   "(0.5 rho Lpp^2 d U^2) about midships, v' = v_m / U, r' = r Lpp / U; X_H = X - "
                                   "m_y v_m r, Y_H = Y + m_x u r"},
                                  {"m_x_nd", r.m_x_nd},
                                  {"m_y_nd", r.m_y_nd},
                                  {"j_z_nd", r.j_z_nd},
                                  {"propeller_rps", r.propeller_rps},
                                  {"derivatives", terms},
                                  {"rms_residual", {{"x", r.rms_x}, {"y", r.rms_y}, {"n", r.rms_n}}}}
                       .dump(2)
                << "\n";
    } else {
      print_derivatives(ship, t, r, o->common.ship_path);
    }
    return 0;
  });
}

void register_captive_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  auto* sub =
      app.add_subcommand("captive", "Steady captive (towed) forces for a table of conditions");
  auto o = std::make_shared<CaptiveOptions>();
  sub->add_option("SHIP", o->ship_path, "Ship file (JSON)")->required();
  sub->add_option("--cases", o->cases_path,
                  "CSV of conditions: run,beta_deg,delta_deg,heel_deg,speed_kn [, yaw_rate_deg_s] [, measured "
                  "surge_kN,sway_kN,yaw_kNm,roll_kNm]")
      ->required();
  auto* rps = sub->add_option(
      "--propeller-rps", o->propeller_rps,
      "Propeller rate [1/s] for every run (default: self-propulsion at each speed)");
  auto* none = sub->add_flag("--no-propeller", o->no_propeller, "Propeller stopped (0 rps)");
  rps->excludes(none);
  none->excludes(rps);
  sub->add_option("--max-rudder-deg", o->max_rudder_deg,
                  "Largest |delta| accepted [deg] (default: the ship's rudder stop)");
  sub->add_option("--out", o->out_dir, "Folder for captive.csv");
  register_derivative_command(app, actions);
  sub->add_flag("--json", o->json, "Machine-readable output");
  actions.emplace_back(sub, [o]() {
    if (o->propeller_rps && !(*o->propeller_rps >= 0.0 && std::isfinite(*o->propeller_rps)))
      throw InputError("command line", "--propeller-rps", "a finite rate >= 0 in 1/s",
                       number_text(*o->propeller_rps));
    const Ship ship = load_ship(o->ship_path);
    const std::vector<CaptiveCase> cases = read_captive_cases(
        o->cases_path, captive_rudder_limit_deg(ship, o->max_rudder_deg, "command line", "--max-rudder-deg"),
        ship.particulars.length_pp_m);
    const SimulationModel model = build_simulation_model(ship);
    std::vector<CaptiveRun> runs;
    for (const CaptiveCase& c : cases) {
      const CaptiveForces f = captive_forces(model, model.parameters, to_dissel(c, *o));
      CaptiveRun r{c, to_file(f.hydrodynamic), to_file(f.hull), to_file(f.rudders),
                   to_file(f.propellers), f.propeller_rps};
      for (double v : r.computed)
        if (!std::isfinite(v))
          throw std::runtime_error("non-finite captive force for run " + c.run + " (line " +
                                   std::to_string(c.line) + ")");
      runs.push_back(std::move(r));
    }
    if (!o->out_dir.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(o->out_dir, ec);
      if (ec) throw InputError(o->out_dir, "", "a folder that can be created", ec.message());
      write_file_atomic(o->out_dir + "/captive.csv", to_csv(ship, *o, runs));
      // What `dissel plot` needs beside the forces: the scales of the non-dimensional form and
      // whether the surge can be compared (only with the tests' propeller rate given).
      nlohmann::json j = to_json(ship, *o, runs);
      j["kind"] = "captive";
      j["density_kg_m3"] = ship.water.density_kg_m3;
      j["length_pp_m"] = ship.particulars.length_pp_m;
      j["draft_m"] = ship.particulars.draft_m;
      j["propeller_rps_given"] = o->propeller_rps.has_value();
      write_file_atomic(o->out_dir + "/captive.json", j.dump(2) + "\n");
    }
    if (o->json) {
      std::cout << to_json(ship, *o, runs).dump(2) << "\n";
    } else {
      print_table(ship, *o, runs);
    }
    return 0;
  });
}

}  // namespace dissel::cli
