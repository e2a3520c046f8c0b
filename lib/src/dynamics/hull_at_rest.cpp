#include "dissel/dynamics/hull_at_rest.h"

#include <cmath>
#include <variant>

#include "dissel/core/error.h"
#include "dissel/forces/dissel_hull.h"
#include "dissel/hydro/double_body_cache.h"

namespace dissel {

DoubleBody rest_double_body(const Ship& ship, double density_kg_m3) {
  if (ship.hull.triangles.empty()) throw InputError(ship.source_file, "/hull", "a hull mesh for the added mass", "no hull");
  Ship plain = ship;
  plain.forces.hull.model = "none";  // only the rest condition is needed
  const SimulationModel model = build_simulation_model(plain);
  return solve_double_body_cached(ship.hull, rest_placement(model), Eigen::Vector3d::Zero(), density_kg_m3);
}

SteadyHullPressure steady_hull_pressure(const SimulationModel& model, double speed_m_s, double drift_rad,
                                        double yaw_rate_rad_s) {
  const Ship& ship = model.ship;
  const DisselHullModel* hull = std::get_if<DisselHullModel>(&model.hull_model);
  if (!hull)
    throw InputError(ship.source_file, "/forces/hull/model",
                     "\"dissel\" (the pressure comes from the potential-flow hull model)", "'" + ship.forces.hull.model + "'");
  const Placement<double> rest = rest_placement(model);
  KinematicState<double> k;
  k.velocity = Eigen::Vector3d(speed_m_s * std::cos(drift_rad), speed_m_s * std::sin(drift_rad), 0.0);
  k.angular_velocity = Eigen::Vector3d(0.0, 0.0, yaw_rate_rad_s);
  k.rotation = rest.rotation;
  k.cog_earth = rest.to_earth(model.cog_hull_m);
  k.roll = model.rest_heel_rad;
  k.speed = speed_m_s;
  SteadyHullPressure out;
  DisselHullBreakdown<double> breakdown;
  out.wrench = hull->evaluate_detailed(k, model.parameters, &breakdown, &out.pressure_pa);
  out.wetted_area_m2 = breakdown.wetted_area_m2;
  const double q = 0.5 * ship.water.density_kg_m3 * speed_m_s * speed_m_s;
  const std::size_t n = out.pressure_pa.size();
  out.pressure_coefficient.resize(n);
  out.wetted_at_rest.resize(n);
  out.centroid_hull_m.resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = ship.hull.triangles[t];
    const Eigen::Vector3d c = (ship.hull.vertices[tri[0]] + ship.hull.vertices[tri[1]] + ship.hull.vertices[tri[2]]) / 3.0;
    out.pressure_coefficient[t] = out.pressure_pa[t] / q;
    out.wetted_at_rest[t] = rest.to_earth(c).z() < 0.0;
    out.centroid_hull_m[t] = c;
  }
  return out;
}

}  // namespace dissel
