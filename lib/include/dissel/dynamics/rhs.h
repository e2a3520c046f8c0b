// The right-hand side of the 6-DOF equations of motion in the ship frame about the centre
// of gravity ([8], [9]; [15]-[20] are their surge, sway, yaw and roll rows), templated on
// the scalar. Every force model is evaluated here, once per call, and reported in
// ForceBreakdown so that the simulator can write the forces it integrated.
#pragma once

#include <cmath>
#include <memory>

#include "dissel/dynamics/model.h"
#include "dissel/forces/hull_models.h"
#include "dissel/forces/propeller.h"
#include "dissel/forces/rudder.h"
#include "dissel/geometry/submerged.h"
#include "dissel/geometry/submerged_body.h"

namespace dissel {

template <typename T>
struct ForceBreakdown {
  Wrench<T> hydrostatic, hull, rudder, propeller, damping;
  T rudder_effective_area_m2 = T(0.0);
  T rudder_angle_of_attack = T(0.0);
  T submerged_volume_m3 = T(0.0);
};

template <typename T>
struct RhsWorkspace {
  // The hull's submerged-body tables (geometry/submerged_body.h) for the model last served,
  // taken from the process-wide cache (which compares the mesh by content) when the mesh or
  // the centre of gravity it is called with changes. The check per call is by address, sizes
  // and a few vertices, so a workspace serves models that outlive it (as every caller's
  // local workspace does); it may serve several of them in turn.
  std::shared_ptr<const SubmergedBodyTables> hull_tables;
  const TriangleMesh* hull_tables_mesh = nullptr;
  // The reference path, for scalars other than double and ceres::Jet<double, N>.
  SubmergedWorkspace<T> submerged;
  // The potential-flow hull's scratch space (forces/dissel_hull.h).
  DisselHullWorkspace<T> dissel_hull;
};

// The tables for `model` held by `ws`, fetched again when the model's hull is not theirs.
template <typename T>
const SubmergedBodyTables& hull_submerged_tables(const SimulationModel& model, RhsWorkspace<T>& ws) {
  const TriangleMesh& mesh = model.ship.hull;
  const SubmergedBodyTables* t = ws.hull_tables.get();
  const auto& v = mesh.vertices;
  const bool same = t && ws.hull_tables_mesh == &mesh && t->origin == model.cog_hull_m &&
                    t->mesh_vertices.size() == v.size() && t->mesh_triangles.size() == mesh.triangles.size() &&
                    (v.empty() || (t->mesh_vertices.front() == v.front() && t->mesh_vertices.back() == v.back() &&
                                   t->mesh_vertices[v.size() / 2] == v[v.size() / 2]));
  if (!same) {
    ws.hull_tables = submerged_body_tables(mesh, model.cog_hull_m);
    ws.hull_tables_mesh = &mesh;
  }
  return *ws.hull_tables;
}

// Gravity plus buoyancy from the hull clipped in earth coordinates, T carried through every
// vertex (integrate_submerged): the reference for hydrostatic_wrench's fast path (the tests
// compare them) and the path for scalars that the fast one does not serve.
template <typename T>
Wrench<T> hydrostatic_wrench_reference(const SimulationModel& model, const StateVector<T>& x,
                                       const Matrix3<T>& rotation, SubmergedWorkspace<T>& ws, T* volume_out) {
  const double g = model.ship.water.gravity_m_s2, rho = model.ship.water.density_kg_m3;
  const Vector3<T> down_in_ship = rotation.transpose() * Vector3<T>(T(0.0), T(0.0), T(-1.0));
  Wrench<T> w;
  w.force = T(model.mass_kg * g) * down_in_ship;
  Placement<T> placement;
  placement.rotation = rotation;
  const Vector3<T> cog_earth(x(kX), x(kY), x(kZ));
  placement.translation = cog_earth - rotation * model.cog_hull_m.cast<T>();
  const SubmergedIntegrals<T> s = integrate_submerged(model.ship.hull, placement, ws);
  if (volume_out) *volume_out = s.volume;
  if (value_of(s.volume) <= 0.0) return w;
  const Vector3<T> buoyancy = -T(rho * g) * s.volume * down_in_ship;
  const Vector3<T> lever = rotation.transpose() * (s.centre_of_buoyancy() - cog_earth);
  w.force += buoyancy;
  w.moment = lever.cross(buoyancy);
  return w;
}

// Gravity plus buoyancy, body-exact: the hull mesh is clipped at the calm free surface in
// its current attitude and position ("mesh"), or linear restoring from declared GM
// ("linear", for ships without a mesh).
template <typename T>
Wrench<T> hydrostatic_wrench(const SimulationModel& model, const StateVector<T>& x,
                             const Matrix3<T>& rotation, RhsWorkspace<T>& ws, T* volume_out) {
  const Ship& ship = model.ship;
  const double g = ship.water.gravity_m_s2, rho = ship.water.density_kg_m3;
  if (ship.forces.hydrostatics.model == HydrostaticsModel::kLinear) {
    const Vector3<T> down_in_ship = rotation.transpose() * Vector3<T>(T(0.0), T(0.0), T(-1.0));
    Wrench<T> w;
    const HydrostaticsSpec& h = ship.forces.hydrostatics;
    using std::sin;
    const double weight = model.mass_kg * g;
    // Buoyancy balances weight at rest; heave, roll and pitch restore linearly about it.
    const T heave_force = -T(rho * g * h.waterplane_area_m2) * (x(kZ) - T(model.rest_cog_z_m));
    w.force = -down_in_ship * heave_force;
    w.moment.x() = -T(weight * h.gm_transverse_m) * sin(x(kRoll) - T(model.rest_heel_rad));
    w.moment.y() = -T(weight * h.gm_longitudinal_m) * sin(x(kPitch) - T(model.rest_trim_rad));
    if (volume_out) *volume_out = T(model.rest_volume_m3);
    return w;
  }
  if constexpr (kHasSubmergedBodyPath<T>) {
    // The submerged body relative to the hull depends on the earth's up in the ship frame
    // (the vertical row of the rotation) and the height of G only: its volume and first
    // moment about G, in the hull frame, with their derivatives in those four numbers
    // (geometry/submerged_body.h). Weight along -up; buoyancy rho g V up at the centroid
    // M / V, so its moment about G is (M / V) x (rho g V up).
    const Vector3<T> up(rotation(2, 0), rotation(2, 1), rotation(2, 2));
    Wrench<T> w;
    w.force = -T(model.mass_kg * g) * up;
    const SubmergedBody<T> s = submerged_body(hull_submerged_tables(model, ws), up, x(kZ));
    if (volume_out) *volume_out = s.volume;
    if (value_of(s.volume) <= 0.0) return w;
    w.force += T(rho * g) * s.volume * up;
    w.moment = T(rho * g) * s.moment.cross(up);
    return w;
  } else {
    return hydrostatic_wrench_reference(model, x, rotation, ws.submerged, volume_out);
  }
}

// dx/dt at state x under the commands. `breakdown`, when given, receives each force.
template <typename T>
StateVector<T> state_derivative(const SimulationModel& model, const ModelParameters<T>& params,
                                const StateVector<T>& x, const Commands<T>& commands,
                                RhsWorkspace<T>& ws, ForceBreakdown<T>* breakdown = nullptr) {
  using std::abs;
  using std::cos;
  using std::sin;
  using std::tan;
  using std::tanh;
  const Ship& ship = model.ship;
  const KinematicState<T> k = kinematic_state(x);
  const T delta = commands.rudder_angle_prescribed ? commands.rudder_order_rad : x(kRudder);

  T volume = T(0.0);
  const Wrench<T> hydrostatic = hydrostatic_wrench(model, x, k.rotation, ws, &volume);
  const HullContext context{ship, model.cog_hull_m};
  const Wrench<T> hull = evaluate_hull(model.hull_model, context, k, params, &ws.dissel_hull);
  const PropellerOutput<T> prop = propeller_forces(ship, model.cog_hull_m, k, commands.propeller_rps);
  const RudderOutput<T> rudder = rudder_forces(ship, model.cog_hull_m, params, k, delta, prop,
                                               model.rudder_trailing_edge_x_m.empty() ? nullptr : &model.rudder_trailing_edge_x_m);

  Wrench<T> damping;
  const RollDampingSpec& rd = ship.forces.roll_damping;
  const T p = x(kP);
  // Linear in (heave, roll, pitch) about G, declared and computed (model.h), and quadratic in roll.
  const Eigen::Matrix3d& b = model.linear_damping;
  const Vector3<T> vertical(x(kW), p, x(kQ));
  for (int j = 0; j < 3; ++j) {
    damping.force.z() -= T(b(0, j)) * vertical[j];
    damping.moment.x() -= T(b(1, j)) * vertical[j];
    damping.moment.y() -= T(b(2, j)) * vertical[j];
  }
  damping.moment.x() -= T(rd.quadratic_n_m_s2) * p * abs(p);
  if (rd.turning_roll_moment) {
    // [25] C_c1 = m R1 V dtheta*/dt, with dtheta*/dt taken as the yaw rate (steady turn).
    damping.moment.x() += T(model.mass_kg * rd.turning_roll_lever_m) * k.speed * x(kR);
  }

  Wrench<T> total = hydrostatic;
  total += hull;
  total += rudder.wrench;
  total += prop.wrench;
  total += damping;

  // Rigid-body Coriolis and centripetal terms about the centre of gravity.
  const Vector3<T>& v = k.velocity;
  const Vector3<T>& w = k.angular_velocity;
  const Vector3<T> inertia = model.inertia_kg_m2.cast<T>();
  const Vector3<T> iw(inertia.x() * w.x(), inertia.y() * w.y(), inertia.z() * w.z());
  Vector6<T> rhs;
  rhs << total.force - T(model.mass_kg) * w.cross(v), total.moment - w.cross(iw);
  const Vector6<T> acceleration = model.mass_matrix_inverse.cast<T>() * rhs;

  StateVector<T> dx;
  const Vector3<T> position_rate = k.rotation * v;
  dx(kX) = position_rate.x();
  dx(kY) = position_rate.y();
  dx(kZ) = position_rate.z();
  const T phi = x(kRoll), theta = x(kPitch);
  dx(kRoll) = w.x() + (w.y() * sin(phi) + w.z() * cos(phi)) * tan(theta);
  dx(kPitch) = w.y() * cos(phi) - w.z() * sin(phi);
  dx(kYaw) = (w.y() * sin(phi) + w.z() * cos(phi)) / cos(theta);
  for (int i = 0; i < 6; ++i) dx(kU + i) = acceleration(i);

  // Steering gear: towards the order at the rate limit (smoothly, time constant 0.2 s).
  if (commands.rudder_angle_prescribed || ship.rudders.empty()) {
    dx(kRudder) = T(0.0);
  } else {
    const Rudder& gear = ship.rudders.front();
    T order = commands.rudder_order_rad;
    if (value_of(order) > gear.max_angle_rad) order = T(gear.max_angle_rad);
    if (value_of(order) < -gear.max_angle_rad) order = T(-gear.max_angle_rad);
    const double rate = gear.max_rate_rad_s > 0 ? gear.max_rate_rad_s : 1e3;
    constexpr double kGearTimeConstant = 0.2;
    dx(kRudder) = T(rate) * tanh((order - x(kRudder)) / T(rate * kGearTimeConstant));
  }

  if (breakdown) {
    breakdown->hydrostatic = hydrostatic;
    breakdown->hull = hull;
    breakdown->rudder = rudder.wrench;
    breakdown->propeller = prop.wrench;
    breakdown->damping = damping;
    breakdown->rudder_effective_area_m2 = rudder.effective_area_m2;
    breakdown->rudder_angle_of_attack = rudder.angle_of_attack;
    breakdown->submerged_volume_m3 = volume;
  }
  return dx;
}

// Compiled once, in the library (lib/src/dynamics/rhs_double.cpp, rhs_jet13.cpp), for double
// and for the inverse's Jet13; other scalars instantiate the templates above where they are
// used. The whole model is instantiated under these calls, so each user of the right-hand
// side would otherwise compile its own copy (CI time, docs/performance.md).
#define DISSEL_RHS_INSTANCES(PREFIX, T)                                                               \
  PREFIX template Wrench<T> hydrostatic_wrench<T>(const SimulationModel&, const StateVector<T>&,       \
                                                  const Matrix3<T>&, RhsWorkspace<T>&, T*);            \
  PREFIX template StateVector<T> state_derivative<T>(const SimulationModel&, const ModelParameters<T>&, \
                                                     const StateVector<T>&, const Commands<T>&,        \
                                                     RhsWorkspace<T>&, ForceBreakdown<T>*);
DISSEL_RHS_INSTANCES(extern, double)
DISSEL_RHS_INSTANCES(extern, Jet13)

}  // namespace dissel
