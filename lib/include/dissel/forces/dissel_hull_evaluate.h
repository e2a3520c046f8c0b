// The potential-flow hull's evaluation (DisselHullModel::evaluate_detailed, forces/
// dissel_hull.h): the blocking strip's widths, the pressure integral (forces/
// dissel_hull_pressure.h) at the declared lift fraction, the Kirchhoff anchor, the friction,
// the wave resistance and the cross-flow drag. Compiled for double and Jet13 in the library;
// include this header to evaluate the hull for another scalar type.
#pragma once

#include <cmath>
#include <vector>

#include "dissel/forces/cross_flow.h"
#include "dissel/forces/dissel_hull.h"
#include "dissel/forces/dissel_hull_pressure.h"

namespace dissel {

template <typename T>
Wrench<T> DisselHullModel::evaluate_detailed(const KinematicState<T>& k, const ModelParameters<T>& params,
                                             DisselHullBreakdown<T>* breakdown,
                                             std::vector<double>* pressure_pa, PressurePath path,
                                             DisselHullWorkspace<T>* workspace) const {
  using std::abs;
  using std::atan2;
  using std::sqrt;
  const DisselHullData& d = *data;
  const double rho = d.density_kg_m3;
  Vector6<T> nu;
  nu << k.velocity, k.angular_velocity;

  // Blocking theory [BK3]-[BK4]: drift (theta_m = beta [17], omega_turn = |r|) on the leeward
  // bilge; heel (theta_m = phi, omega = roll natural frequency) on the bilge heeled down.
  const T beta = atan2(k.velocity.y(), k.velocity.x());
  const T width_drift = params.hull_blocking_terms > 0
                            ? blocking_width(params.hull_blocking, params.hull_blocking_terms, beta,
                                             T(abs(k.angular_velocity.z())))
                            : T(0.0);
  const T heel = k.roll - T(d.rest_heel_rad);
  const T width_roll = params.hull_blocking_terms > 0
                           ? blocking_width(params.hull_blocking, params.hull_blocking_terms, heel,
                                            T(d.roll_natural_frequency_rad_s))
                           : T(0.0);
  const double leeward = value_of(k.velocity.y()) > 0.0 ? -1.0 : 1.0;  // flow from port: starboard
  const double heeled_down = value_of(heel) > 0.0 ? -1.0 : 1.0;        // heel > 0: starboard down
  const bool blocking = value_of(width_drift) > 0.0 || value_of(width_roll) > 0.0;

  // The pressure over the instantaneous wetted surface, and that of the effect strip.
  // The lift at the fraction of the Kutta circulation the ship declares (partial Kutta
  // condition, docs/dissel-hull.md): 1 the lattice's full lift, 0 none.
  const T& kutta = params.hull_lift_fraction;
  const detail::StripSetup<T> strip{width_drift, width_roll, leeward, heeled_down, blocking, kutta};
  detail::PressureSums<T> sums;
  DisselHullWorkspace<T> own;
  std::vector<T>& height = (workspace ? *workspace : own).vertex_height;
  if constexpr (detail::kHasFastPath<T>) {
    if (path == PressurePath::kFast && !pressure_pa && d.fast.ready)
      detail::integrate_pressure_fast(d, k, strip, sums);
    else
      detail::integrate_pressure_reference(d, k, strip, sums, pressure_pa, height);
  } else {
    detail::integrate_pressure_reference(d, k, strip, sums, pressure_pa, height);
  }
  const Wrench<T>& pressure = sums.pressure;
  const Wrench<T>& blocked = sums.blocked;
  const T& wetted_area = sums.wetted_area;
  const T& effect_area = sums.effect_area;

  Wrench<T> out;
  out.force = pressure.force - blocked.force;  // [BK2], [11a]: the effect strip feels nothing
  out.moment = pressure.moment - blocked.moment;
  if (d.anchored) {
    // Kirchhoff's steady force of the unit solutions in place of their rest pressure integral,
    // for the motions in which the double body and its image above the rigid lid move as one
    // rigid body: surge, sway and yaw (nu_h = (u, v, 0, 0, 0, r), rotation r e_z). Kirchhoff's
    // momentum theorem holds for those. In heave, roll and pitch the image moves the other
    // way, the double body is not rigid, and the theorem does not hold. Of the rest integral's
    // pairs nu_a nu_b: those of two in-plane motions are replaced by Kirchhoff's; those of an
    // in-plane and a vertical motion (u w, u q, v p, ...: the hull's forward-speed forces on
    // its heave, roll and pitch) keep the pressure integral; those of two vertical motions
    // (w^2, w p, ...: quadratic in the oscillation, a rigid-lid flow whose steady pressure does
    // work at zero speed) are left out. The rigid-wall double body's heave and pitch couplings
    // (A13, A15, A35, ...) stand for the zero-frequency vertical response, which in steady
    // motion belongs to the free surface and its waves, not to a rigid lid: they stay in the
    // mass matrix and out of the steady terms (docs/dissel-hull.md, "Kirchhoff anchor").
    Vector6<T> planar = nu;
    planar[2] = planar[3] = planar[4] = T(0.0);
    const Vector3<T> planar_velocity(nu[0], nu[1], T(0.0));
    const Vector3<T> planar_rotation(T(0.0), T(0.0), nu[5]);
    const Vector6<T> an = d.steady_added_mass.cast<T>() * planar;
    const Vector3<T> momentum = an.template head<3>(), angular = an.template tail<3>();
    out.force -= planar_rotation.cross(momentum);
    Vector3<T> munk = planar_velocity.cross(momentum);
    // With the lifting surface the lateral flow and its yaw moment come from the lattice,
    // which holds the thin hull's own Munk-type moment; the thickness solution's Munk yaw
    // moment is then not added a second time (docs/dissel-hull.md, "Lift").
    // With a fraction kappa of the Kutta circulation, the flow is kappa of the lifting one and
    // 1 - kappa of the one without circulation, whose yaw moment is this Munk moment.
    if (d.options.lift) munk.z() *= T(1.0) - kutta;
    out.moment -= planar_rotation.cross(angular) + munk;
    // The rest integral's pairs that the anchor takes out (rest_quadratic holds only those).
    int pair = 0;
    for (int a = 0; a < 6; ++a) {
      for (int b = a; b < 6; ++b, ++pair) {
        const T product = nu[a] * nu[b];
        for (int i = 0; i < 3; ++i) {
          out.force[i] -= T(d.rest_quadratic(i, pair)) * product;
          out.moment[i] -= T(d.rest_quadratic(i + 3, pair)) * product;
        }
      }
    }
  }

  // Explicit surge resistance: friction over the instantaneous wetted area, and waves.
  Wrench<T> resistance;
  const T u = k.velocity.x();
  const T speed = sqrt(u * u + k.velocity.y() * k.velocity.y() + T(1e-12));
  if (d.options.friction) {
    const T cf = detail::ittc57_cf(speed * T(d.length_m / d.kinematic_viscosity_m2_s));
    resistance.force.x() -= T(0.5 * rho * (1.0 + d.options.form_factor)) * cf * wetted_area * u * speed;
  }
  if (!d.wave_froude.empty()) {
    const T froude = speed / T(std::sqrt(d.gravity_m_s2 * d.length_m));
    const T cw = interpolate_extended(d.wave_froude, d.wave_cw, froude);
    resistance.force.x() -= T(0.5 * rho * d.rest_wetted_area_m2) * cw * u * speed;
  }
  out += resistance;
  const Wrench<T> cross_flow =
      cross_flow_drag(d.cross_flow_stations, k, d.cog_hull_m, params.hull_cross_flow_drag, rho);
  out += cross_flow;
  if (breakdown) {
    breakdown->pressure = out;
    breakdown->pressure.force -= resistance.force;
    breakdown->pressure.moment -= resistance.moment;
    breakdown->pressure.force -= cross_flow.force;
    breakdown->pressure.moment -= cross_flow.moment;
    breakdown->cross_flow = cross_flow;
    breakdown->blocked = blocked;
    breakdown->resistance = resistance;
    breakdown->wetted_area_m2 = wetted_area;
    breakdown->effect_area_m2 = effect_area;
  }
  return out;
}

}  // namespace dissel
