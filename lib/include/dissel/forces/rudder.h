// Rudder forces (spec section 5). Three models share one inflow: the spec's blocking-theory
// rudder ([10]-[12], A0' = A0 - A0e with [BK3]-[BK4]), the paper's empirical low-aspect-ratio
// lift, and the MMG standard rudder. The effective angle of attack includes the drift and
// yaw (and roll) rate at the rudder: alpha = delta - atan2(v_R, u_R). The blocking and MMG
// models give a normal force, along the blade normal (-sin delta, cos delta); the lift-curve
// model gives lift normal to the inflow and induced drag along it.
// Positive delta turns the ship to starboard: it pushes the stern to port (+y), as in the
// captive data (run 1100: delta = +39.7 deg, sway +417.5 kN, yaw -25338 kN m).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "dissel/core/ship.h"
#include "dissel/dynamics/state.h"
#include "dissel/forces/kinematics.h"
#include "dissel/forces/propeller.h"

namespace dissel {

// The effect-area width of [BK4]: W = sum_k c_{2k+1} |theta omega|^{2k+1}. The magnitude
// makes the blocked area the same for either side, as an area must be.
template <typename T, std::size_t N>
T blocking_width(const std::array<T, N>& c, int terms, const T& theta, const T& omega) {
  using std::abs;
  const T x = abs(theta * omega);
  const T x2 = x * x;
  T power = x, w = T(0.0);
  for (int k = 0; k < terms; ++k) {
    w += c[k] * power;
    power *= x2;
  }
  return w;
}

// The slope C_N of the blocking rudder's normal force N = q A0' C_N sin(alpha), per rad:
// 1 for the spec's flat plate ([10]), Helmbold's lifting-surface slope of the blade's
// geometric aspect ratio for "aspect_ratio" (a rudder of aspect ratio 2.2 has 2.78).
inline double rudder_normal_force_slope(const RudderModelSpec& spec, const Rudder& rudder) {
  if (spec.normal_force_slope != NormalForceSlope::kAspectRatio) return 1.0;
  const double a = rudder.span_m * rudder.span_m / rudder.area_m2;
  return 2.0 * M_PI * a / (2.0 + std::sqrt(a * a + 4.0));
}

template <typename T>
struct RudderOutput {
  Wrench<T> wrench;
  T effective_area_m2 = T(0.0);   // A0' summed over the rudders
  T angle_of_attack = T(0.0);     // of the first rudder [rad]
};

template <typename T>
RudderOutput<T> rudder_forces(const Ship& ship, const Eigen::Vector3d& cog_hull_m,
                              const ModelParameters<T>& params, const KinematicState<T>& k,
                              const T& delta, const PropellerOutput<T>& prop,
                              const std::vector<double>* trailing_edge_x_m = nullptr) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  using std::abs;
  RudderOutput<T> out;
  const RudderModelSpec& spec = ship.forces.rudder;
  const double rho = ship.water.density_kg_m3;
  const double lpp = ship.particulars.length_pp_m;
  const double midship_from_cog = 0.5 * lpp - cog_hull_m.x();
  for (std::size_t i = 0; i < ship.rudders.size(); ++i) {
    const Rudder& rudder = ship.rudders[i];
    const Vector3<T> r = (rudder.position_m - cog_hull_m).cast<T>();
    const Vector3<T> v_local = k.point_velocity(r);
    // The propeller ahead of this rudder: same index if the counts match, else the first.
    const std::size_t ip = ship.propellers.size() == ship.rudders.size() ? i : 0;
    const bool has_prop = ip < prop.thrust_loading.size();
    const T loading = has_prop ? prop.thrust_loading[ip] : T(0.0);
    Vector3<T> f = Vector3<T>::Zero();
    if (spec.model == RudderModel::kMmg) {
      const MmgRudderConstants& c = spec.mmg;
      const T u = k.velocity.x();
      const T v_mid = k.velocity.y() + k.angular_velocity.z() * T(midship_from_cog);
      const T beta = atan2(v_mid, u);  // MMG beta = atan(-v_m / u) with v_m to starboard
      const T r_nd = -k.angular_velocity.z() * T(lpp) / k.speed;
      const T beta_r = beta - T(c.l_r_nd) * r_nd;
      const double gamma = value_of(beta_r) < 0.0 ? c.gamma_r_minus : c.gamma_r_plus;
      const T eta = T(ship.propellers.empty() ? 0.0 : ship.propellers[ip].diameter_m / rudder.span_m);
      const T slip = T(1.0) + T(c.kappa) * (sqrt(T(1.0) + loading) - T(1.0));
      const T u_r = T(c.epsilon) * prop.wake_factor * u * sqrt(eta * slip * slip + (T(1.0) - eta));
      const T v_r = k.speed * T(gamma) * beta_r;       // MMG axes
      const T alpha = delta - atan2(v_r, u_r);
      const T f_n = T(0.5 * rho * rudder.area_m2 * c.f_alpha) * (u_r * u_r + v_r * v_r) * sin(alpha);
      // MMG: X_R = -(1 - t_R) F_N sin(delta), Y_R = -(1 + a_H) F_N cos(delta) (y starboard),
      // N_R = -(x_R + a_H x_H) F_N cos(delta) about midships.
      const T y_force = T(1.0 + c.a_h) * f_n * cos(delta);  // to port
      const double x_r_mid = rudder.position_m.x() - 0.5 * lpp;
      const double x_h_mid = c.x_h_nd * lpp;
      f << -T(1.0 - c.t_r) * f_n * sin(delta), y_force, T(0.0);
      out.wrench.force += f;
      out.wrench.moment.x() += -r.z() * y_force;
      out.wrench.moment.z() += (T(x_r_mid) + T(c.a_h * x_h_mid)) * f_n * cos(delta) +
                               T(midship_from_cog) * y_force;
      out.effective_area_m2 += T(rudder.area_m2);
      if (i == 0) out.angle_of_attack = alpha;
      continue;
    }
    // Inflow: slipstream factor [spec 5] or actuator-disk momentum theory.
    T u_r;
    if (spec.inflow == RudderInflow::kActuatorDisk && has_prop) {
      // Momentum theory: the race, u_a (1 + kappa (sqrt(1 + C_T) - 1)), covers the part
      // eta = D / span of the blade (all of it for a blade no taller than the disk); the rest
      // sees u_a. The normal force goes with u^2 over the span: u_R^2 = eta u_race^2 +
      // (1 - eta) u_a^2 (as MMG's standard rudder inflow, whose eta is the same ratio).
      const T ua = prop.advance_speed[ip];
      const T race = ua * (T(1.0) + T(spec.actuator_disk_kappa) * (sqrt(T(1.0) + loading) - T(1.0)));
      const double eta = std::min(1.0, ship.propellers[ip].diameter_m / rudder.span_m);
      u_r = eta >= 1.0 ? race : sqrt(T(eta) * race * race + T(1.0 - eta) * ua * ua);
    } else {
      u_r = params.slipstream_factor * v_local.x();
    }
    // The blade's lateral velocity through the water; with the hull's flow ("inflow_angle":
    // "hull_flow") less that of the flow leaving the stern profile at the blade's depth
    // (along the centreplane, by the Kutta condition), at the hull's lift fraction: the flow
    // straightening of the hull ahead of the blade.
    T v_r = v_local.y();
    if (trailing_edge_x_m && i < trailing_edge_x_m->size()) {
      // The lattice's onset (forces/dissel_hull.h) is the sway, yaw and roll of the hull:
      // at the blade's depth the stern profile moves sideways at v + r (x_TE - x_G) - p z_R,
      // z_R the blade's height over G in the ship frame (the y part of v + omega x r).
      const T te_sway = k.velocity.y() + k.angular_velocity.z() * T((*trailing_edge_x_m)[i] - cog_hull_m.x()) -
                        k.angular_velocity.x() * r.z();
      v_r -= params.hull_lift_fraction * te_sway;
    }
    const T beta_r = atan2(v_r, u_r);
    const T alpha = delta - beta_r;
    const T dynamic_pressure = T(0.5 * rho) * (u_r * u_r + v_r * v_r);
    T area = T(rudder.area_m2);
    if (spec.model == RudderModel::kLowAspectLift) {
      // Spec section 5: c_l = 5.7 theta_attack pi/180 (theta in degrees), lift normal to the
      // inflow. With it, the induced drag of lifting-line theory, c_di = c_l^2 / (pi AR) with
      // the blade's geometric aspect ratio AR = span^2 / area (elliptic loading), along the
      // inflow: the rudder moves through the water at (u_R, v_R), so the water meets it
      // from -(cos beta_R, sin beta_R) and the lift is +-(-sin beta_R, cos beta_R).
      const T c_l = T(5.7) * alpha;
      const double aspect = rudder.span_m * rudder.span_m / rudder.area_m2;
      const T c_d = c_l * c_l / T(M_PI * aspect);
      const T lift = dynamic_pressure * area * c_l;
      const T drag = dynamic_pressure * area * c_d;
      f << -lift * sin(beta_r) - drag * cos(beta_r), lift * cos(beta_r) - drag * sin(beta_r), T(0.0);
    } else {
      // [BK3]-[BK4]: A0e = L_object W_block, with L_object the span, theta_m the angle of
      // attack and omega_turn = |r| (= V/R in a steady turn, spec section 4).
      const T omega = abs(k.angular_velocity.z());
      const T width = blocking_width(params.rudder_blocking, params.rudder_blocking_terms, alpha, omega);
      T blocked = T(rudder.span_m) * width;
      if (value_of(blocked) < 0.0) blocked = T(0.0);
      if (value_of(blocked) > rudder.area_m2) blocked = T(rudder.area_m2);
      area = T(rudder.area_m2) - blocked;
      // [10], spec section 5: the pressure over a flat blade is normal to the blade, a
      // normal force N = q A0' sin(alpha) along the blade normal (-sin delta, cos delta):
      // Fx = -N sin(delta), Fy = N cos(delta). Straight ahead (alpha = delta) these are
      // [15], [16]: -q A0' sin^2(delta), q A0' sin(delta) cos(delta).
      // "aspect_ratio": the lift slope of the blade as a wing, Helmbold's
      // C_La = 2 pi A / (2 + sqrt(A^2 + 4)) with A = span^2 / area (rudder.h; 1 = the spec's).
      const T normal = dynamic_pressure * area * T(rudder_normal_force_slope(spec, rudder)) * sin(alpha);
      f << -normal * sin(delta), normal * cos(delta), T(0.0);
    }
    if (spec.hull_interaction.declared()) {
      // The declared hull interaction (RudderModelSpec::HullInteraction, as MMG's
      // X_R = -(1 - t_R) F_N sin(delta) and Y_H,R = a_H F_N cos(delta) at x_H): the hull's
      // share of the blade's side force acts on the centreplane at x'_H, the blade's depth.
      const RudderModelSpec::HullInteraction& hi = spec.hull_interaction;
      const Vector3<T> f_hull(T(0.0), T(hi.a_h) * f.y(), T(0.0));
      const Vector3<T> r_hull(T(0.5 * lpp + hi.x_h_nd * lpp - cog_hull_m.x()), T(0.0), r.z());
      f.x() *= T(1.0 - hi.t_r);
      out.wrench.force += f_hull;
      out.wrench.moment += r_hull.cross(f_hull);
    }
    out.wrench.force += f;
    out.wrench.moment += r.cross(f);  // [12]: C3 = Fy R3 with R3 = x_r - x_c; roll from the depth
    out.effective_area_m2 += area;
    if (i == 0) out.angle_of_attack = alpha;
  }
  return out;
}

}  // namespace dissel
