// dissel stability: the linear modes of a steady straight run or steady turn
// (dynamics/stability.h, docs/stability.md).
#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "manoeuvre_common.h"
#include "dissel/core/error.h"
#include "dissel/dynamics/stability.h"
#include "dissel/io/ship_file.h"

namespace dissel::cli {
namespace {

const char* const kMotions[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

}  // namespace

void register_stability_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  auto* sub = app.add_subcommand(
      "stability", "Linear modes of the steady straight run or steady turn: eigenvalues, periods, damping ratios");
  auto o = std::make_shared<CommonOptions>();
  auto rudder_deg = std::make_shared<double>(0.0);
  auto settle_s = std::make_shared<double>(StabilityOptions{}.settle_s);
  sub->add_option("SHIP", o->ship_path, "Ship file (JSON)")->required();
  add_speed_options(sub, *o, true);
  sub->add_option("--rudder-deg", *rudder_deg, "Rudder angle held [deg], positive turns to starboard (default 0)");
  sub->add_option("--propeller-rps", o->propeller_rps,
                  "Propeller rate [1/s] (default: self-propulsion at the approach speed)");
  sub->add_option("--settle-s", *settle_s,
                  "Simulated time of the settling run that starts Newton's search [s] (default 300)");
  sub->add_flag("--json", o->json, "Machine-readable output");
  actions.emplace_back(sub, [=]() {
    const double v = speed_m_s(*o);
    if (!(*settle_s > 0.0 && *settle_s <= kMaxDurationS))
      throw InputError("command line", "--settle-s",
                       "a positive time of at most " + csv_number(kMaxDurationS) + " s (a day)", csv_number(*settle_s));
    if (o->propeller_rps && !(*o->propeller_rps > 0.0))
      throw InputError("command line", "--propeller-rps", "a positive propeller rate", csv_number(*o->propeller_rps));
    const Ship ship = load_ship(o->ship_path);
    check_rudder_order(ship, *rudder_deg, "command line", "--rudder-deg");
    const SimulationModel model = build_simulation_model(ship);
    StabilityOptions so;
    so.settle_s = *settle_s;
    const StabilityAnalysis a = analyse_stability(model, model.parameters, v, *rudder_deg * kDeg, o->propeller_rps, so);
    const StateVector<double>& x = a.state;
    // The uncoupled natural frequencies at rest and the computed wave-radiation damping as
    // fractions of critical, 2 sqrt(C (M + A)) = 2 (M + A) omega.
    const Matrix6d mass = model.rigid_body_mass + model.added_mass;
    std::array<double, 3> period{}, ratio{};
    for (int i = 0; i < 3; ++i) {
      const double w = model.natural_frequency_rad_s[i];
      period[std::size_t(i)] = w > 0.0 ? 2.0 * 3.14159265358979323846 / w : 0.0;
      ratio[std::size_t(i)] = w > 0.0 ? model.radiation_damping(i, i) / (2.0 * mass(2 + i, 2 + i) * w) : 0.0;
    }
    int growing = 0;
    for (const LinearMode& m : a.modes) growing += m.unstable() ? 1 : 0;
    std::vector<std::string> warnings;
    if (ship.propellers.empty())
      warnings.push_back("the ship has no propeller: its speed decays from the approach speed, and the steady "
                         "condition found is the one it decays to");
    if (!a.converged) warnings.push_back("no steady condition found: " + a.message + "; the modes are those of the last iterate");
    if (growing > 0)
      warnings.push_back(std::to_string(growing) + (growing == 1 ? " mode grows" : " modes grow") +
                         ": the steady condition is unstable, and a run started near it leaves it");
    if (o->json) {
      nlohmann::json modes = nlohmann::json::array();
      for (const LinearMode& m : a.modes) {
        nlohmann::json share;
        for (int k = 0; k < 6; ++k) share[kMotions[k]] = m.kinetic_energy_share[std::size_t(k)];
        modes.push_back({{"eigenvalue_real_1_s", m.eigenvalue.real()},
                         {"eigenvalue_imag_1_s", m.eigenvalue.imag()},
                         {"period_s", m.period_s},
                         {"damping_ratio", m.damping_ratio},
                         {"unstable", m.unstable()},
                         {"kinetic_energy_share", share}});
      }
      const nlohmann::json j = {
          {"ship", ship.name},
          {"rudder_deg", *rudder_deg},
          {"approach_speed_m_s", v},
          {"propeller_rps", a.propeller_rps},
          {"propeller_rps_solved", a.propeller_rps_solved},
          {"converged", a.converged},
          {"newton_iterations", a.newton_iterations},
          {"largest_scaled_residual", a.residual},
          {"steady",
           {{"u_m_s", x(kU)},
            {"v_m_s", x(kV)},
            {"yaw_rate_deg_s", x(kR) / kDeg},
            {"drift_deg", drift_angle(x) / kDeg},
            {"roll_deg", x(kRoll) / kDeg},
            {"pitch_deg", x(kPitch) / kDeg},
            {"sinkage_m", model.rest_cog_z_m - x(kZ)}}},
          {"natural_period_s", {{"heave", period[0]}, {"roll", period[1]}, {"pitch", period[2]}}},
          {"radiation_damping_model", name_of(ship.forces.radiation_damping.model)},
          {"radiation_damping_ratio", {{"heave", ratio[0]}, {"roll", ratio[1]}, {"pitch", ratio[2]}}},
          {"radiation_damping",
           {{"order", {"heave", "roll", "pitch"}},
            {"units", "N s/m, N s, N m s (heave-heave, heave-roll or heave-pitch, roll-roll, ...), about G"},
            {"matrix", {{model.radiation_damping(0, 0), model.radiation_damping(0, 1), model.radiation_damping(0, 2)},
                        {model.radiation_damping(1, 0), model.radiation_damping(1, 1), model.radiation_damping(1, 2)},
                        {model.radiation_damping(2, 0), model.radiation_damping(2, 1), model.radiation_damping(2, 2)}}}}},
          {"modes", modes},
          {"warnings", warnings}};
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << "Linear stability of " << ship.name << ", rudder " << *rudder_deg << " deg held, approach "
                << v << " m/s, propeller " << std::setprecision(4) << a.propeller_rps << " rps"
                << (a.propeller_rps_solved && !ship.propellers.empty() ? " (self-propulsion)" : "") << "\n";
      std::cout << std::fixed << std::setprecision(3) << "  steady condition: u " << x(kU) << " m/s, v " << x(kV)
                << " m/s, yaw rate " << x(kR) / kDeg << " deg/s, drift " << drift_angle(x) / kDeg << " deg, roll "
                << x(kRoll) / kDeg << " deg (starboard down +), pitch " << x(kPitch) / kDeg
                << " deg (bow down +), sinkage " << model.rest_cog_z_m - x(kZ) << " m\n";
      std::cout << std::defaultfloat << std::setprecision(3) << "  (Newton: " << a.newton_iterations
                << " iterations, largest scaled residual " << a.residual << ")\n";
      std::cout << std::fixed << std::setprecision(2) << "  uncoupled natural periods at rest: heave " << period[0]
                << " s, roll " << period[1] << " s, pitch " << period[2] << " s; wave-radiation damping ("
                << name_of(ship.forces.radiation_damping.model) << "), fraction of critical: heave " << std::setprecision(4)
                << ratio[0] << ", roll " << ratio[1] << ", pitch " << ratio[2] << "\n";
      std::cout << "  mode  eigenvalue [1/s]           period [s]  damping ratio   kinetic energy [%]: surge sway heave roll pitch yaw\n";
      int i = 0;
      for (const LinearMode& m : a.modes) {
        std::ostringstream ev;
        ev << std::showpos << std::fixed << std::setprecision(5) << m.eigenvalue.real();
        if (m.eigenvalue.imag() > 0.0) ev << std::noshowpos << " +- " << m.eigenvalue.imag() << "i";
        std::cout << "  " << std::setw(4) << ++i << "  " << std::left << std::setw(26) << ev.str() << std::right
                  << std::setw(10) << std::fixed << std::setprecision(2);
        if (m.period_s > 0.0) std::cout << m.period_s; else std::cout << "-";
        std::cout << std::setw(15) << std::setprecision(4) << m.damping_ratio << "   ";
        for (int k = 0; k < 6; ++k) std::cout << " " << std::setw(5) << std::setprecision(0) << 100 * m.kinetic_energy_share[std::size_t(k)];
        std::cout << (m.unstable() ? "   grows" : "") << "\n";
      }
      for (const auto& w : warnings) std::cout << "  warning: " << w << "\n";
    }
    if (!a.converged) {
      std::cerr << "dissel: no steady condition found (" << a.message << ")\n";
      return 3;
    }
    return 0;
  });
}

}  // namespace dissel::cli
