// dissel hydrostatics | equilibrium | gz: hydrostatic particulars at a given attitude, the
// free-floating equilibrium, and the GZ curve.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "dissel/core/error.h"
#include "dissel/geometry/hydrostatics.h"
#include "dissel/geometry/hydrostatics_results.h"
#include "dissel/io/ship_file.h"

namespace dissel::cli {
namespace {

void print_rows(const std::vector<std::pair<std::string, std::string>>& rows) {
  std::size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.first.size());
  for (const auto& [k, v] : rows) std::cout << "  " << std::left << std::setw(int(width) + 2) << k << v << "\n";
}

std::string fixed(double v, int digits) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -digits)) v = 0.0;  // no "-0.00"
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// The particulars of a hydrostatics_result or equilibrium_result (its keys), with GM when the
// result has a KG.
void print_hydrostatics(const nlohmann::json& j) {
  auto v = [&](const char* key) { return j.at(key).get<double>(); };
  std::vector<std::pair<std::string, std::string>> rows = {
      {"draft at midships", fixed(v("draft_m"), 3) + " m"},
      {"heel (+ starboard down)", fixed(v("heel_deg"), 2) + " deg"},
      {"trim (+ bow down)", fixed(v("trim_deg"), 3) + " deg"},
      {"draft at AP / FP", fixed(v("draft_aft_m"), 3) + " / " + fixed(v("draft_forward_m"), 3) + " m"},
      {"volume", fixed(v("volume_m3"), 1) + " m3"},
      {"displacement", fixed(v("displacement_t"), 1) + " t"},
      {"LCB (from AP)", fixed(v("lcb_m"), 3) + " m"},
      {"TCB (to port)", fixed(v("tcb_m"), 3) + " m"},
      {"KB", fixed(v("kb_m"), 3) + " m"},
      {"wetted area", fixed(v("wetted_area_m2"), 1) + " m2"},
      {"waterplane area", fixed(v("waterplane_area_m2"), 1) + " m2"},
      {"LCF (from AP)", fixed(v("lcf_m"), 3) + " m"},
      {"BM transverse", fixed(v("bm_transverse_m"), 3) + " m"},
      {"BM longitudinal", fixed(v("bm_longitudinal_m"), 2) + " m"},
      {"KM transverse", fixed(v("km_transverse_m"), 3) + " m"},
      {"KM longitudinal", fixed(v("km_longitudinal_m"), 2) + " m"}};
  if (j.contains("kg_m")) {
    const double kg = v("kg_m");
    rows.push_back({"KG", fixed(kg, 3) + " m"});
    rows.push_back({"GM transverse", fixed(v("km_transverse_m") - kg, 3) + " m"});
    rows.push_back({"GM longitudinal", fixed(v("km_longitudinal_m") - kg, 2) + " m"});
  }
  print_rows(rows);
}

}  // namespace

std::vector<double> parse_angle_list(const std::string& spec, const std::string& option_name) {
  auto fail = [&](const std::string& found) -> std::vector<double> {
    throw InputError("command line", option_name,
                     "START:STEP:STOP (inclusive, degrees) or a comma-separated list", found);
  };
  std::vector<double> values;
  auto to_number = [&](const std::string& s) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      fail("'" + spec + "'");
    }
    if (used != s.size() || !std::isfinite(v)) fail("'" + spec + "'");
    return v;
  };
  if (spec.find(':') != std::string::npos) {
    std::vector<double> parts;
    std::stringstream ss(spec);
    std::string item;
    while (std::getline(ss, item, ':')) parts.push_back(to_number(item));
    if (parts.size() != 3 || !(parts[1] > 0) || parts[2] < parts[0]) fail("'" + spec + "'");
    const int n = int(std::floor((parts[2] - parts[0]) / parts[1] + 1e-9));
    if (n > 100000) fail("'" + spec + "' (too many angles)");
    for (int i = 0; i <= n; ++i) values.push_back(parts[0] + i * parts[1]);
  } else {
    std::stringstream ss(spec);
    std::string item;
    while (std::getline(ss, item, ',')) values.push_back(to_number(item));
  }
  if (values.empty()) fail("an empty list");
  return values;
}

void register_hydrostatics_commands(CLI::App& app,
                                    std::vector<std::pair<CLI::App*, Action>>& actions) {
  // --- hydrostatics
  {
    auto* sub = app.add_subcommand("hydrostatics", "Hydrostatic particulars at a draft, heel and trim");
    auto ship_path = std::make_shared<std::string>();
    auto draft = std::make_shared<std::optional<double>>();
    auto heel = std::make_shared<double>(0.0);
    auto trim = std::make_shared<double>(0.0);
    auto kg = std::make_shared<std::optional<double>>();
    auto json = std::make_shared<bool>(false);
    sub->add_option("SHIP", *ship_path, "Ship file (JSON)")->required();
    sub->add_option("--draft-m", *draft, "Draft at midships above the baseline [m] (default: the ship's draft)");
    sub->add_option("--heel-deg", *heel, "Heel [deg], positive starboard down");
    sub->add_option("--trim-deg", *trim, "Trim [deg], positive bow down");
    sub->add_option("--kg-m", *kg, "KG above the baseline for GM [m] (default: the ship's)");
    sub->add_flag("--json", *json, "Machine-readable output");
    actions.emplace_back(sub, [=]() {
      const Ship ship = load_ship(*ship_path);
      const nlohmann::json j = hydrostatics_result(ship, {*draft, *heel, *trim, *kg});
      if (*json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "Hydrostatics of " << ship.name << " (" << *ship_path << "), water density "
                  << ship.water.density_kg_m3 << " kg/m3\n";
        print_hydrostatics(j);
      }
      return 0;
    });
  }
  // --- equilibrium
  {
    auto* sub = app.add_subcommand("equilibrium", "Free-floating sinkage, heel and trim at the ship's mass and CG");
    auto ship_path = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    sub->add_option("SHIP", *ship_path, "Ship file (JSON)")->required();
    sub->add_flag("--json", *json, "Machine-readable output");
    actions.emplace_back(sub, [=]() {
      const Ship ship = load_ship(*ship_path);
      const nlohmann::json j = equilibrium_result(ship);
      if (*json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "Equilibrium of " << ship.name << ": " << j["message"].get<std::string>() << " ("
                  << j["iterations"].get<int>() << " Newton iterations)\n";
        print_rows({{"mass", fixed(ship.mass_kg / 1000.0, 1) + " t"},
                    {"centre of gravity (LCG, TCG, KG)",
                     fixed(ship.centre_of_gravity_m.x(), 3) + ", " + fixed(ship.centre_of_gravity_m.y(), 3) +
                         ", " + fixed(ship.centre_of_gravity_m.z(), 3) + " m"}});
        print_hydrostatics(j);
      }
      return j["converged"].get<bool>() ? 0 : 3;
    });
  }
  // --- gz
  {
    auto* sub = app.add_subcommand("gz", "GZ curve at constant displacement, free to sink and trim");
    auto ship_path = std::make_shared<std::string>();
    auto displacement_t = std::make_shared<std::optional<double>>();
    auto kg = std::make_shared<std::optional<double>>();
    auto lcg = std::make_shared<std::optional<double>>();
    auto angles = std::make_shared<std::string>("0:5:60");
    auto json = std::make_shared<bool>(false);
    sub->add_option("SHIP", *ship_path, "Ship file (JSON)")->required();
    sub->add_option("--displacement-t", *displacement_t, "Displacement [t] (default: the ship's mass)");
    sub->add_option("--kg-m", *kg, "KG above the baseline [m] (default: the ship's)");
    sub->add_option("--lcg-m", *lcg, "LCG forward of the AP [m] (default: the ship's)");
    sub->add_option("--angles-deg", *angles, "Heel angles [deg]: START:STEP:STOP or a list (default 0:5:60)");
    sub->add_flag("--json", *json, "Machine-readable output");
    actions.emplace_back(sub, [=]() {
      const std::vector<double> angles_deg = parse_angle_list(*angles, "--angles-deg");
      const Ship ship = load_ship(*ship_path);
      const nlohmann::json j = gz_result(ship, {angles_deg, *displacement_t, *kg, *lcg});
      bool all_converged = true;
      for (const auto& p : j["points"]) all_converged = all_converged && p["converged"].get<bool>();
      if (*json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "GZ curve of " << ship.name << " at " << fixed(j["displacement_t"].get<double>(), 1) << " t, KG "
                  << fixed(j["kg_m"].get<double>(), 3) << " m, LCG " << fixed(j["lcg_m"].get<double>(), 3)
                  << " m (free to sink and trim)\n";
        std::cout << "  heel_deg      gz_m   draft_m  trim_deg\n";
        for (const auto& p : j["points"])
          std::cout << std::setw(10) << fixed(p["heel_deg"].get<double>(), 1) << std::setw(10)
                    << fixed(p["gz_m"].get<double>(), 4) << std::setw(10) << fixed(p["draft_m"].get<double>(), 3)
                    << std::setw(10) << fixed(p["trim_deg"].get<double>(), 3)
                    << (p["converged"].get<bool>() ? "" : "  (not converged)") << "\n";
      }
      return all_converged ? 0 : 3;
    });
  }
}

}  // namespace dissel::cli
