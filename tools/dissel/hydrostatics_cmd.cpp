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
#include "dissel/io/ship_file.h"

namespace dissel::cli {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

nlohmann::json hydrostatics_json(const Hydrostatics& h) {
  return {{"draft_m", h.condition.draft_m},
          {"heel_deg", h.condition.heel_rad / kDeg},
          {"trim_deg", h.condition.trim_rad / kDeg},
          {"draft_aft_m", h.draft_aft_m},
          {"draft_forward_m", h.draft_forward_m},
          {"volume_m3", h.volume_m3},
          {"displacement_t", h.displacement_kg / 1000.0},
          {"lcb_m", h.centre_of_buoyancy_m.x()},
          {"tcb_m", h.centre_of_buoyancy_m.y()},
          {"kb_m", h.centre_of_buoyancy_m.z()},
          {"wetted_area_m2", h.wetted_area_m2},
          {"waterplane_area_m2", h.waterplane_area_m2},
          {"lcf_m", h.centre_of_flotation_m.x()},
          {"tcf_m", h.centre_of_flotation_m.y()},
          {"bm_transverse_m", h.bm_transverse_m},
          {"bm_longitudinal_m", h.bm_longitudinal_m},
          {"km_transverse_m", h.km_transverse_m},
          {"km_longitudinal_m", h.km_longitudinal_m}};
}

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

void print_hydrostatics(const Hydrostatics& h, std::optional<double> kg_m) {
  std::vector<std::pair<std::string, std::string>> rows = {
      {"draft at midships", fixed(h.condition.draft_m, 3) + " m"},
      {"heel (+ starboard down)", fixed(h.condition.heel_rad / kDeg, 2) + " deg"},
      {"trim (+ bow down)", fixed(h.condition.trim_rad / kDeg, 3) + " deg"},
      {"draft at AP / FP", fixed(h.draft_aft_m, 3) + " / " + fixed(h.draft_forward_m, 3) + " m"},
      {"volume", fixed(h.volume_m3, 1) + " m3"},
      {"displacement", fixed(h.displacement_kg / 1000.0, 1) + " t"},
      {"LCB (from AP)", fixed(h.centre_of_buoyancy_m.x(), 3) + " m"},
      {"TCB (to port)", fixed(h.centre_of_buoyancy_m.y(), 3) + " m"},
      {"KB", fixed(h.centre_of_buoyancy_m.z(), 3) + " m"},
      {"wetted area", fixed(h.wetted_area_m2, 1) + " m2"},
      {"waterplane area", fixed(h.waterplane_area_m2, 1) + " m2"},
      {"LCF (from AP)", fixed(h.centre_of_flotation_m.x(), 3) + " m"},
      {"BM transverse", fixed(h.bm_transverse_m, 3) + " m"},
      {"BM longitudinal", fixed(h.bm_longitudinal_m, 2) + " m"},
      {"KM transverse", fixed(h.km_transverse_m, 3) + " m"},
      {"KM longitudinal", fixed(h.km_longitudinal_m, 2) + " m"}};
  if (kg_m) {
    rows.push_back({"KG", fixed(*kg_m, 3) + " m"});
    rows.push_back({"GM transverse", fixed(h.km_transverse_m - *kg_m, 3) + " m"});
    rows.push_back({"GM longitudinal", fixed(h.km_longitudinal_m - *kg_m, 2) + " m"});
  }
  print_rows(rows);
}

struct Loading {
  double mass_kg;
  Eigen::Vector3d cog_m;
};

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
      const double t = draft->value_or(ship.particulars.draft_m);
      const Hydrostatics h = compute_hydrostatics(
          ship.hull, ship.water, {t, *heel * kDeg, *trim * kDeg, 0.5 * ship.particulars.length_pp_m},
          ship.particulars.length_pp_m);
      const double kg_m = kg->value_or(ship.centre_of_gravity_m.z());
      if (*json) {
        nlohmann::json j = hydrostatics_json(h);
        j["ship"] = ship.name;
        j["kg_m"] = kg_m;
        j["gm_transverse_m"] = h.km_transverse_m - kg_m;
        j["gm_m"] = h.km_transverse_m - kg_m;  // the transverse GM, under its usual name
        j["gm_longitudinal_m"] = h.km_longitudinal_m - kg_m;
        j["density_kg_m3"] = ship.water.density_kg_m3;
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "Hydrostatics of " << ship.name << " (" << *ship_path << "), water density "
                  << ship.water.density_kg_m3 << " kg/m3\n";
        print_hydrostatics(h, kg_m);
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
      const Equilibrium eq = solve_equilibrium(ship.hull, ship.water, ship.mass_kg,
                                               ship.centre_of_gravity_m, 0.5 * ship.particulars.length_pp_m,
                                               ship.particulars.length_pp_m, ship.source_file);
      if (*json) {
        nlohmann::json j = hydrostatics_json(eq.hydrostatics);
        j["ship"] = ship.name;
        j["converged"] = eq.summary.converged;
        j["iterations"] = eq.summary.iterations;
        j["message"] = eq.summary.message;
        j["sinkage_draft_m"] = eq.sinkage_draft_m;
        j["mass_t"] = ship.mass_kg / 1000.0;
        j["lcg_m"] = ship.centre_of_gravity_m.x();
        j["tcg_m"] = ship.centre_of_gravity_m.y();
        j["kg_m"] = ship.centre_of_gravity_m.z();
        j["gm_transverse_m"] = eq.gm_transverse_m;
        j["gm_m"] = eq.gm_transverse_m;
        j["gm_longitudinal_m"] = eq.gm_longitudinal_m;
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "Equilibrium of " << ship.name << ": " << eq.summary.message << " ("
                  << eq.summary.iterations << " Newton iterations)\n";
        print_rows({{"mass", fixed(ship.mass_kg / 1000.0, 1) + " t"},
                    {"centre of gravity (LCG, TCG, KG)",
                     fixed(ship.centre_of_gravity_m.x(), 3) + ", " + fixed(ship.centre_of_gravity_m.y(), 3) +
                         ", " + fixed(ship.centre_of_gravity_m.z(), 3) + " m"}});
        print_hydrostatics(eq.hydrostatics, ship.centre_of_gravity_m.z());
      }
      return eq.summary.converged ? 0 : 3;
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
      double mass = ship.mass_kg;
      if (*displacement_t) {
        if (!(**displacement_t > 0.0))
          throw InputError("command line", "--displacement-t", "a positive displacement in tonnes",
                           std::to_string(**displacement_t));
        mass = **displacement_t * 1000.0;
      }
      Eigen::Vector3d cog = ship.centre_of_gravity_m;
      if (*kg) cog.z() = **kg;
      if (*lcg) cog.x() = **lcg;
      std::vector<double> heels;
      for (double a : angles_deg) heels.push_back(a * kDeg);
      const auto curve = gz_curve(ship.hull, ship.water, mass, cog, 0.5 * ship.particulars.length_pp_m,
                                  heels, ship.source_file);
      bool all_converged = true;
      for (const auto& p : curve) all_converged = all_converged && p.converged;
      if (*json) {
        nlohmann::json points = nlohmann::json::array();
        for (const auto& p : curve)
          points.push_back({{"heel_deg", p.heel_rad / kDeg}, {"gz_m", p.gz_m}, {"draft_m", p.draft_m},
                            {"trim_deg", p.trim_rad / kDeg}, {"converged", p.converged}});
        nlohmann::json j = {{"ship", ship.name}, {"displacement_t", mass / 1000.0}, {"kg_m", cog.z()},
                            {"lcg_m", cog.x()}, {"points", points}};
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "GZ curve of " << ship.name << " at " << fixed(mass / 1000.0, 1) << " t, KG "
                  << fixed(cog.z(), 3) << " m, LCG " << fixed(cog.x(), 3) << " m (free to sink and trim)\n";
        std::cout << "  heel_deg      gz_m   draft_m  trim_deg\n";
        for (const auto& p : curve)
          std::cout << std::setw(10) << fixed(p.heel_rad / kDeg, 1) << std::setw(10) << fixed(p.gz_m, 4)
                    << std::setw(10) << fixed(p.draft_m, 3) << std::setw(10) << fixed(p.trim_rad / kDeg, 3)
                    << (p.converged ? "" : "  (not converged)") << "\n";
      }
      return all_converged ? 0 : 3;
    });
  }
}

}  // namespace dissel::cli
