// dissel added-mass and dissel pressure: the potential-flow hull model's outputs that a naval
// architect looks at directly. added-mass prints the 6 x 6 matrix (infinite fluid for a closed
// mesh, double body at the rest waterline for a ship); pressure writes the hull pressure of a
// steady condition and the Kelvin wave field as VTK files, and a PNG of the pressure through
// gnuplot (docs/dissel-hull.md).
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "dissel/core/error.h"
#include "dissel/core/units.h"
#include "dissel/dynamics/hull_at_rest.h"
#include "dissel/dynamics/model.h"
#include "dissel/hydro/kelvin.h"
#include "dissel/hydro/panel_method.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/ship_file.h"
#include "dissel/io/stl.h"
#include "dissel/io/text.h"
#include "dissel/io/vtk.h"

namespace dissel::cli {
namespace {


bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// gnuplot's PNG of the wetted-hull pressure coefficient: a side view and a bottom view of
// the triangle centroids coloured by C_p. Returns false (and says why) if gnuplot is absent.
bool write_pressure_png(const std::filesystem::path& dir, const std::vector<std::array<double, 4>>& points,
                        const std::string& title) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return false;
  const std::filesystem::path data = dir / ".pressure-points.tmp", script = dir / ".pressure.gp.tmp";
  {
    std::ofstream out(data);
    for (const auto& p : points) out << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << p[3] << '\n';
    std::ofstream gp(script);
    gp << "set terminal pngcairo size 1400,900 font ',11' noenhanced\n"
       << "set output '" << (dir / "pressure.png.tmp").string() << "'\n"
       << "set multiplot layout 2,1 title '" << title << "'\n"
       << "set palette defined (-1 'blue', 0 'white', 1 'red')\nset cbrange [-0.5:0.5]\n"
       << "set cblabel 'C_p = p / (rho U^2 / 2)'\nset size ratio -1\n"
       << "set xlabel 'x from AP (m)'\nset ylabel 'z from baseline (m)'\n"
       << "set title 'port side (y > 0), seen from port'\n"
       << "plot '" << data.string() << "' using ($2 > 0 ? $1 : 1/0):3:4 with points pt 7 ps 0.6 palette notitle\n"
       << "set ylabel 'y to port (m)'\nset title 'bottom, seen from below (z < 1 m)'\n"
       << "plot '" << data.string() << "' using ($3 < 1.0 ? $1 : 1/0):2:4 with points pt 7 ps 0.6 palette notitle\n"
       << "unset multiplot\n";
  }
  const int rc = std::system(("gnuplot '" + script.string() + "' 2>/dev/null").c_str());
  std::filesystem::remove(data);
  std::filesystem::remove(script);
  if (rc != 0) {
    std::filesystem::remove(dir / "pressure.png.tmp");
    return false;
  }
  std::filesystem::rename(dir / "pressure.png.tmp", dir / "pressure.png");
  return true;
}

}  // namespace

void register_hull_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  {
    auto* sub = app.add_subcommand(
        "added-mass", "6x6 added-mass matrix: infinite fluid for a closed STL mesh, double body for a ship");
    auto input = std::make_shared<std::string>();
    auto rho = std::make_shared<double>(0.0);
    auto json = std::make_shared<bool>(false);
    sub->add_option("INPUT", *input, "Closed hull mesh (.stl) or ship file (.json)")->required();
    sub->add_option("--rho-kg-m3", *rho, "Water density [kg/m^3] (default: the ship's, or 1025 for a mesh)");
    sub->add_flag("--json", *json, "Machine-readable output");
    actions.emplace_back(sub, [=]() {
      Eigen::Matrix<double, 6, 6> a;
      std::string what;
      int panels = 0;
      double density = *rho;
      if (density != 0.0 && !(std::isfinite(density) && density > 0.0))
        throw InputError("command line", "--rho-kg-m3", "a positive density in kg/m^3", format_number(density));
      if (ends_with(*input, ".json")) {
        const Ship ship = load_ship(*input);
        if (density == 0.0) density = ship.water.density_kg_m3;
        const DoubleBody body = rest_double_body(ship, density);
        a = body.added_mass;
        panels = int(body.panels.size());
        what = "double body at the rest waterline (rigid free surface), wetted hull";
      } else {
        const TriangleMesh mesh = load_stl_mesh(*input);
        if (density == 0.0) density = 1025.0;
        const PanelSolution solution = solve_radiation(mesh, Eigen::Vector3d::Zero());
        a = added_mass(mesh, solution, density);
        panels = solution.unknowns;  // the facets, less one per coplanar pair solved as a quadrilateral
        what = "closed body in infinite fluid (direct formulation, " + std::to_string(mesh.triangles.size()) +
               " facets)";
      }
      if (*json) {
        nlohmann::json rows = nlohmann::json::array();
        for (int i = 0; i < 6; ++i) {
          nlohmann::json row = nlohmann::json::array();
          for (int j = 0; j < 6; ++j) row.push_back(a(i, j));
          rows.push_back(row);
        }
        nlohmann::json j = {{"input", *input},
                            {"condition", what},
                            {"density_kg_m3", density},
                            {"panels", panels},
                            {"reference_point", "the mesh origin (hull frame), axes x forward, y port, z up"},
                            {"units", "kg for rows/columns 1-3 together, kg m for the couplings, kg m^2 for 4-6 together"},
                            {"modes", {"surge", "sway", "heave", "roll", "pitch", "yaw"}},
                            {"added_mass", rows}};
        std::cout << j.dump(2) << "\n";
      } else {
        std::ostringstream s;
        s << "Added mass, " << what << ", " << panels << " panels, rho = " << density << " kg/m^3\n"
          << "about the mesh origin, modes surge sway heave roll pitch yaw (kg, kg m, kg m^2)\n";
        s << std::scientific << std::setprecision(4);
        for (int i = 0; i < 6; ++i) {
          for (int j = 0; j < 6; ++j) s << std::setw(12) << a(i, j);
          s << "\n";
        }
        std::cout << s.str();
      }
      return 0;
    });
  }
  {
    auto* sub = app.add_subcommand("pressure",
                                   "Hull pressure (potential flow) and Kelvin wave field: VTK files and a PNG");
    auto ship_path = std::make_shared<std::string>();
    auto speed_kn = std::make_shared<double>(0.0);
    auto drift_deg = std::make_shared<double>(0.0);
    auto yaw_rate = std::make_shared<double>(0.0);
    auto out_dir = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    sub->add_option("SHIP", *ship_path, "Ship file (JSON) with forces.hull.model \"dissel\"")->required();
    sub->add_option("--speed-kn", *speed_kn, "Speed through the water [kn]")->required();
    sub->add_option("--drift-deg", *drift_deg, "Drift angle [deg], positive moving to port (v > 0)");
    sub->add_option("--yaw-rate-deg-s", *yaw_rate, "Yaw rate [deg/s], positive to port");
    sub->add_option("--out", *out_dir, "Folder for hull_pressure.vtk, waves.vtk, pressure.png")->required();
    sub->add_flag("--json", *json, "Machine-readable output");
    actions.emplace_back(sub, [=]() {
      if (!(std::isfinite(*speed_kn) && *speed_kn > 0.0))
        throw InputError("command line", "--speed-kn", "a positive speed in kn", format_number(*speed_kn));
      if (!(std::isfinite(*drift_deg) && std::abs(*drift_deg) < 90.0))
        throw InputError("command line", "--drift-deg", "a drift angle between -90 and 90 deg", format_number(*drift_deg));
      if (!std::isfinite(*yaw_rate))
        throw InputError("command line", "--yaw-rate-deg-s", "a finite yaw rate", format_number(*yaw_rate));
      const Ship ship = load_ship(*ship_path);
      const SimulationModel model = build_simulation_model(ship);
      const double u_total = *speed_kn * kKnot;
      const SteadyHullPressure field = steady_hull_pressure(model, u_total, *drift_deg * kDeg, *yaw_rate * kDeg);
      const Wrench<double>& w = field.wrench;
      const Placement<double> rest = rest_placement(model);

      std::filesystem::create_directories(*out_dir);
      const std::filesystem::path dir(*out_dir);
      VtkSurface surface;
      surface.points_m = ship.hull.vertices;
      surface.triangles = ship.hull.triangles;
      std::vector<double> wet(field.pressure_pa.size());
      std::vector<std::array<double, 4>> points;
      for (std::size_t t = 0; t < wet.size(); ++t) {
        wet[t] = field.wetted_at_rest[t] ? 1.0 : 0.0;
        const Eigen::Vector3d& c = field.centroid_hull_m[t];
        if (field.wetted_at_rest[t]) points.push_back({c.x(), c.y(), c.z(), field.pressure_coefficient[t]});
      }
      surface.cell_scalars = {{"pressure_pa", field.pressure_pa}, {"pressure_coefficient", field.pressure_coefficient},
                              {"wetted_at_rest", wet}};
      write_vtk_surface((dir / "hull_pressure.vtk").string(), surface, VtkFormat::kBinary,
                        "dissel hull pressure (dynamic, potential flow), hull frame m, Pa");
      const KelvinFlow flow{u_total, ship.water.gravity_m_s2, ship.water.density_kg_m3};
      const double draft = -(rest.translation.z());
      write_kelvin_elevation_vtk((dir / "waves.vtk").string(), thin_ship_sources(ship.hull, draft, u_total), flow,
                                 ship.particulars.length_pp_m, true);
      std::ostringstream title;
      title << ship.name << ", " << *speed_kn << " kn, drift " << *drift_deg << " deg";
      const bool png = write_pressure_png(dir, points, title.str());
      if (*json) {
        nlohmann::json j = {{"ship", ship.name},
                            {"speed_kn", *speed_kn},
                            {"drift_deg", *drift_deg},
                            {"yaw_rate_deg_s", *yaw_rate},
                            {"hull_force_kN", {w.force.x() / 1e3, w.force.y() / 1e3, w.force.z() / 1e3}},
                            {"hull_moment_kNm", {w.moment.x() / 1e3, w.moment.y() / 1e3, w.moment.z() / 1e3}},
                            {"wetted_area_m2", field.wetted_area_m2},
                            {"files", {"hull_pressure.vtk", "waves.vtk"}},
                            {"png", png ? nlohmann::json("pressure.png") : nlohmann::json(nullptr)}};
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << "Hull pressure of " << ship.name << " at " << *speed_kn << " kn, drift " << *drift_deg
                  << " deg: force " << w.force.transpose() / 1e3 << " kN, moment " << w.moment.transpose() / 1e3
                  << " kN m (ship frame, about G)\n  wrote " << (dir / "hull_pressure.vtk").string() << ", "
                  << (dir / "waves.vtk").string()
                  << (png ? ", " + (dir / "pressure.png").string() : std::string(" (no PNG: gnuplot not found)"))
                  << "\n";
      }
      return 0;
    });
  }
}

}  // namespace dissel::cli
