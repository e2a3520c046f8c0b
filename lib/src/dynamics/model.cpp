#include "dissel/dynamics/model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

#include "dissel/core/error.h"
#include "dissel/geometry/hydrostatics.h"
#include "dissel/hydro/radiation_damping.h"

namespace dissel {

SimulationModel build_simulation_model(const Ship& ship) {
  SimulationModel m;
  m.ship = ship;
  m.cog_hull_m = ship.centre_of_gravity_m;
  m.mass_kg = ship.mass_kg;
  const Eigen::Vector3d k = ship.radii_of_gyration_m;
  m.inertia_kg_m2 = ship.mass_kg * k.cwiseProduct(k);
  m.rigid_body_mass = Matrix6d::Zero();
  m.rigid_body_mass.diagonal() << m.mass_kg, m.mass_kg, m.mass_kg, m.inertia_kg_m2;


  const auto& c = ship.constants;
  auto copy = [&](const BlockingConstants& from, std::array<double, 4>& to, int& terms, const char* path) {
    if (from.c.size() > to.size())
      throw InputError(ship.source_file, path, "at most 4 blocking coefficients",
                       std::to_string(from.c.size()));
    terms = int(from.c.size());
    for (std::size_t i = 0; i < from.c.size(); ++i) to[i] = from.c[i];
  };
  copy(c.hull_blocking, m.parameters.hull_blocking, m.parameters.hull_blocking_terms,
       "/model_constants/hull_blocking/c");
  copy(c.rudder_blocking, m.parameters.rudder_blocking, m.parameters.rudder_blocking_terms,
       "/model_constants/rudder_blocking/c");
  m.parameters.slipstream_factor = c.slipstream_factor;
  if (ship.forces.hull.model == "dissel") {
    m.parameters.hull_cross_flow_drag = ship.forces.hull.dissel.cross_flow_drag;
    m.parameters.hull_lift_fraction = ship.forces.hull.dissel.lift_fraction;
  }

  const double x_ref = 0.5 * ship.particulars.length_pp_m;
  Placement<double> rest = placement_at_draft<double>(ship.particulars.draft_m, 0.0, 0.0, x_ref);
  // Rest hydrostatic stiffness in heave, roll and pitch, for the declared damping ratios.
  const double rho_g = ship.water.density_kg_m3 * ship.water.gravity_m_s2;
  double waterplane_m2 = 0.0, gm_t = 0.0, gm_l = 0.0;
  if (ship.forces.hydrostatics.model == HydrostaticsModel::kLinear) {
    m.rest_cog_z_m = ship.centre_of_gravity_m.z() - ship.particulars.draft_m;
    m.rest_volume_m3 = ship.mass_kg / ship.water.density_kg_m3;
    const HydrostaticsSpec& h = ship.forces.hydrostatics;
    waterplane_m2 = h.waterplane_area_m2, gm_t = h.gm_transverse_m, gm_l = h.gm_longitudinal_m;
  } else {
    if (ship.hull.triangles.empty())
      throw InputError(ship.source_file, "/hull", "a hull mesh for body-exact hydrostatics",
                       "none (use forces.hydrostatics.model = \"linear\" for a ship without one)");
    const Equilibrium eq = solve_equilibrium(ship.hull, ship.water, ship.mass_kg, m.cog_hull_m, x_ref,
                                             ship.particulars.length_pp_m, ship.source_file);
    if (!eq.summary.converged)
      throw InputError(ship.source_file, "/mass", "a loading that floats", eq.summary.message);
    const Placement<double> p =
        placement_at_draft<double>(eq.sinkage_draft_m, eq.heel_rad, eq.trim_rad, x_ref);
    m.rest_cog_z_m = p.to_earth(m.cog_hull_m).z();
    m.rest_heel_rad = eq.heel_rad;
    m.rest_trim_rad = eq.trim_rad;
    m.rest_volume_m3 = eq.hydrostatics.volume_m3;
    waterplane_m2 = eq.hydrostatics.waterplane_area_m2, gm_t = eq.gm_transverse_m, gm_l = eq.gm_longitudinal_m;
    rest = p;
  }

  m.hull_model = make_hull_model(ship, m.cog_hull_m, rest);
  if (ship.forces.rudder.model != RudderModel::kMmg && ship.forces.rudder.inflow_angle == RudderInflowAngle::kHullFlow) {
    const auto* hull = std::get_if<DisselHullModel>(&m.hull_model);
    if (!hull || !hull->data->options.lift)
      throw InputError(ship.source_file, "/forces/rudder/inflow_angle",
                       "\"geometric\" for this hull (\"hull_flow\" takes the flow of the potential-flow hull's lift "
                       "sheet: forces.hull.model \"dissel\" with \"lift\": true)",
                       "\"hull_flow\"");
    m.rudder_trailing_edge_x_m = hull->data->rudder_trailing_edge_x_m;
  }
  const AddedMassSpec& a = ship.forces.added_mass;
  m.added_mass = hull_added_mass(m.hull_model);
  Eigen::Matrix<double, 6, 1> declared;
  declared << a.surge_kg, a.sway_kg, a.heave_kg, a.roll_kg_m2, a.pitch_kg_m2, a.yaw_kg_m2;
  m.added_mass.diagonal() += declared;
  m.mass_matrix_inverse = (m.rigid_body_mass + m.added_mass).inverse();

  // Fractions of critical damping, 2 zeta sqrt(C (M + A)); a negative stiffness (an
  // unstable loading) gets none from the ratio.
  const Matrix6d total_mass = m.rigid_body_mass + m.added_mass;
  auto critical = [](double stiffness, double mass) { return stiffness > 0.0 ? 2.0 * std::sqrt(stiffness * mass) : 0.0; };
  const double weight = ship.mass_kg * ship.water.gravity_m_s2;
  m.linear_damping.diagonal() << ship.forces.vertical_damping.heave_damping_ratio *
                                      critical(rho_g * waterplane_m2, total_mass(2, 2)),
      ship.forces.roll_damping.linear_n_m_s +
          ship.forces.roll_damping.linear_damping_ratio * critical(weight * gm_t, total_mass(3, 3)),
      ship.forces.vertical_damping.pitch_damping_ratio * critical(weight * gm_l, total_mass(4, 4));

  // Natural frequencies (spec methods.md), and the wave-radiation damping at them.
  const std::array<double, 3> stiffness = {rho_g * waterplane_m2, weight * gm_t, weight * gm_l};
  for (int i = 0; i < 3; ++i) {
    const double mass = total_mass(2 + i, 2 + i);
    m.natural_frequency_rad_s[i] = stiffness[i] > 0.0 ? std::sqrt(stiffness[i] / mass) : 0.0;
  }
  if (ship.forces.radiation_damping.model == RadiationDampingModel::kFroudeKrylov) {
    // Term (i, j) at sqrt(omega_i omega_j); an off-diagonal term is held within
    // sqrt(B_ii B_jj), which it meets at a common frequency (Cauchy-Schwarz), so that the
    // matrix stays positive semi-definite and the damping never feeds energy in.
    for (int i = 0; i < 3; ++i) {
      for (int j = i; j < 3; ++j) {
        const double wi = m.natural_frequency_rad_s[i], wj = m.natural_frequency_rad_s[j];
        if (!(wi > 0.0 && wj > 0.0)) continue;
        m.radiation_damping(i, j) =
            radiation_damping_froude_krylov(ship.hull, rest, m.cog_hull_m, ship.water, std::sqrt(wi * wj))(i, j);
      }
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = i + 1; j < 3; ++j) {
        const double bound = 0.999 * std::sqrt(std::max(0.0, m.radiation_damping(i, i) * m.radiation_damping(j, j)));
        m.radiation_damping(i, j) = std::clamp(m.radiation_damping(i, j), -bound, bound);
        m.radiation_damping(j, i) = m.radiation_damping(i, j);
      }
    }
    m.linear_damping += m.radiation_damping;
  }
  return m;
}

Placement<double> rest_placement(const SimulationModel& model) {
  Placement<double> p;
  p.rotation = rotation_from_euler<double>(model.rest_heel_rad, model.rest_trim_rad, 0.0);
  p.translation = Eigen::Vector3d(0.0, 0.0, model.rest_cog_z_m) - p.rotation * model.cog_hull_m;
  return p;
}

StateVector<double> rest_state(const SimulationModel& model, double speed_m_s, double heading_rad) {
  StateVector<double> x = StateVector<double>::Zero();
  x(kZ) = model.rest_cog_z_m;
  x(kRoll) = model.rest_heel_rad;
  x(kPitch) = model.rest_trim_rad;
  x(kYaw) = heading_rad;
  x(kU) = speed_m_s;
  return x;
}

}  // namespace dissel
