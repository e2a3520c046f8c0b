// dissel wave-resistance: the steady wave resistance of a ship at a Froude number from the
// Kochin function of its source distribution (Havelock's formula, docs/far-field.md), and
// optionally the Kelvin wave pattern on an FFT grid written as a VTK image.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "dissel/core/error.h"
#include "dissel/geometry/hydrostatics.h"
#include "dissel/hydro/double_body.h"
#include "dissel/hydro/double_body_cache.h"
#include "dissel/hydro/kelvin.h"
#include "dissel/io/ship_file.h"
#include "dissel/io/text.h"
#include "dissel/io/vtk.h"

namespace dissel::cli {

// The Kelvin pattern around the ship: 8 L by 6 L (wide enough for the wedge at the aft
// edge, so that the periodic images stay out), from 6.5 L aft of the AP to 1.5 L ahead of
// it, 512 x 384 points (L / 64), written as the VTK image "elevation_m".
void write_kelvin_elevation_vtk(const std::string& path, const SourceDistribution& sources,
                                const KelvinFlow& flow, double length_m, bool binary) {
  KelvinGrid grid;
  grid.nx = 512;
  grid.ny = 384;
  grid.dx_m = grid.dy_m = length_m / 64.0;
  grid.x_min_m = -6.5 * length_m;
  grid.y_min_m = -3.0 * length_m;
  KelvinOptions options;
  options.tolerance = 1e-6;
  KelvinFarField field(grid, flow, options);
  std::vector<double> eta;
  field.elevation(field.spectrum(sources), eta);
  VtkImage image;
  image.nx = grid.nx;
  image.ny = grid.ny;
  image.origin_m = {grid.x_min_m, grid.y_min_m, 0.0};
  image.spacing_m = {grid.dx_m, grid.dy_m, 1.0};
  image.scalar_name = "elevation_m";
  image.values = std::move(eta);
  write_vtk_image(path, image, binary ? VtkFormat::kBinary : VtkFormat::kAscii,
                  "dissel Kelvin wave elevation, hull frame x, y; z = 0 the calm free surface");
}

void register_wave_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  auto* sub = app.add_subcommand(
      "wave-resistance", "Steady wave resistance (Havelock/Kochin) and the Kelvin wave pattern");
  auto ship_path = std::make_shared<std::string>();
  auto froude = std::make_shared<double>(0.0);
  auto method = std::make_shared<std::string>("michell");
  auto vtk_path = std::make_shared<std::string>();
  auto binary = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  sub->add_option("SHIP", *ship_path, "Ship file (JSON)")->required();
  sub->add_option("--froude", *froude, "Froude number U / sqrt(g Lpp)")->required();
  sub->add_option("--method", *method,
                  "Source distribution: michell (thin ship, centre-plane sources from the hull "
                  "mesh at rest) or panel (double-body panel sources)")
      ->check(CLI::IsMember({"michell", "panel"}));
  sub->add_option("--elevation-vtk", *vtk_path,
                  "Also write the Kelvin wave elevation (8 L x 6 L around the ship) to this "
                  "legacy VTK file");
  sub->add_flag("--binary", *binary, "Write the VTK file in binary (default ASCII)");
  sub->add_flag("--json", *json, "Machine-readable output");
  actions.emplace_back(sub, [=]() {
    if (!(std::isfinite(*froude) && *froude > 0.0 && *froude <= 2.0))
      throw InputError("command line", "--froude", "a Froude number in (0, 2]",
                       format_number(*froude));
    const Ship ship = load_ship(*ship_path);
    if (ship.hull.triangles.empty())
      throw InputError(ship.source_file, "/hull", "a hull mesh (wave resistance needs one)",
                       "no hull");
    const double length = ship.particulars.length_pp_m, draft = ship.particulars.draft_m;
    const Water& water = ship.water;
    const KelvinFlow flow{*froude * std::sqrt(water.gravity_m_s2 * length), water.gravity_m_s2,
                          water.density_kg_m3};
    // michell: thin-ship centre-plane sources; panel: the double-body panel sources of the
    // surge solution at the level design draft (docs/far-field.md).
    const SourceDistribution sources =
        *method == "panel"
            ? double_body_wave_sources(
                  solve_double_body_cached(ship.hull, placement_at_draft<double>(draft, 0.0, 0.0, 0.5 * length),
                                    Eigen::Vector3d(0.5 * length, 0.0, draft), water.density_kg_m3),
                  flow.speed_m_s)
            : thin_ship_sources(ship.hull, draft, flow.speed_m_s);
    const double rw = wave_resistance_direct_n(sources, flow);
    const Hydrostatics h =
        compute_hydrostatics(ship.hull, water, {draft, 0.0, 0.0, 0.5 * length}, length);
    const double q = 0.5 * water.density_kg_m3 * flow.speed_m_s * flow.speed_m_s;
    const double cw = rw / (q * h.wetted_area_m2);
    if (!vtk_path->empty()) write_kelvin_elevation_vtk(*vtk_path, sources, flow, length, *binary);
    if (*json) {
      nlohmann::json j = {{"ship", ship.name},
                          {"method", *method},
                          {"froude", *froude},
                          {"speed_m_s", flow.speed_m_s},
                          {"length_pp_m", length},
                          {"draft_m", draft},
                          {"wetted_area_m2", h.wetted_area_m2},
                          {"density_kg_m3", water.density_kg_m3},
                          {"source_count", sources.points_m.size()},
                          {"cw", cw},
                          {"rw_N", rw}};
      if (!vtk_path->empty()) j["elevation_vtk"] = *vtk_path;
      std::cout << j.dump(2) << "\n";
    } else {
      std::ostringstream s;
      s << std::setprecision(5);
      s << "Wave resistance of " << ship.name << " (" << *method << " sources, "
        << sources.points_m.size() << " points)\n"
        << "  Froude number        " << *froude << "\n"
        << "  speed                " << flow.speed_m_s << " m/s\n"
        << "  wetted area at rest  " << h.wetted_area_m2 << " m2\n"
        << "  C_w                  " << cw << "\n"
        << "  R_w                  " << rw / 1000.0 << " kN\n";
      if (!vtk_path->empty()) s << "  elevation written to " << *vtk_path << "\n";
      std::cout << s.str();
    }
    return 0;
  });
}

}  // namespace dissel::cli
