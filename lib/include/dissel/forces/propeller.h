// Propeller thrust from an open-water curve (or a constant K_T) with the MMG wake model,
// and the thrust loading that the actuator-disk rudder inflow needs.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "dissel/core/interpolation.h"
#include "dissel/core/ship.h"
#include "dissel/forces/kinematics.h"

namespace dissel {

// One value per propeller, held inline for up to kInline propellers so that the right-hand
// side allocates nothing on the common ships (more propellers spill into a vector).
template <typename T>
class PerPropeller {
 public:
  static constexpr std::size_t kInline = 4;
  void push_back(const T& v) {
    if (n_ < kInline) {
      inline_[n_] = v;
    } else {
      spill_.push_back(v);
    }
    ++n_;
  }
  std::size_t size() const { return n_; }
  const T& operator[](std::size_t i) const { return i < kInline ? inline_[i] : spill_[i - kInline]; }

 private:
  std::array<T, kInline> inline_{};
  std::vector<T> spill_;
  std::size_t n_ = 0;
};

template <typename T>
struct PropellerOutput {
  Wrench<T> wrench;
  PerPropeller<T> thrust_loading;  // C_T = 8 K_T / (pi J^2) per propeller (0 when n = 0)
  PerPropeller<T> advance_speed;   // u_a = (1 - w_P) u at each propeller [m/s]
  T wake_factor = T(1.0);          // 1 - w_P
};

template <typename T>
T thrust_coefficient(const Propeller& p, const T& advance_ratio) {
  if (p.open_water) return interpolate_extended(p.open_water->advance_ratio, p.open_water->thrust_coefficient, advance_ratio);
  return T(p.thrust_coefficient.value_or(0.0));
}

// 1 - w_P with the MMG standard drift correction (spec of PropulsionSpec).
template <typename T>
T wake_factor(const PropulsionSpec& s, double length_pp_m, const KinematicState<T>& k,
              double midship_from_cog_m) {
  using std::atan2;
  using std::exp;
  using std::abs;
  const T base = T(1.0 - s.wake_fraction);
  if (s.wake_c1 == 0.0) return base;
  const T v_mid = k.velocity.y() + k.angular_velocity.z() * T(midship_from_cog_m);
  const T beta = atan2(v_mid, k.velocity.x());                   // MMG beta = atan(-v_m/u), y starboard
  const T r_nd = -k.angular_velocity.z() * T(length_pp_m) / k.speed;  // MMG r'
  const T beta_p = beta - T(s.propeller_x_nd) * r_nd;
  const double c2 = value_of(beta_p) > 0.0 ? s.wake_c2_plus : s.wake_c2_minus;
  return base * (T(1.0) + (T(1.0) - exp(-T(s.wake_c1) * abs(beta_p))) * T(c2 - 1.0));
}

template <typename T>
PropellerOutput<T> propeller_forces(const Ship& ship, const Eigen::Vector3d& cog_hull_m,
                                    const KinematicState<T>& k, const T& rps) {
  PropellerOutput<T> out;
  const double midship_from_cog = 0.5 * ship.particulars.length_pp_m - cog_hull_m.x();
  out.wake_factor = wake_factor(ship.forces.propulsion, ship.particulars.length_pp_m, k, midship_from_cog);
  const double rho = ship.water.density_kg_m3;
  const T one_minus_t = T(1.0 - ship.forces.propulsion.thrust_deduction);
  for (const Propeller& p : ship.propellers) {
    const Vector3<T> r = (p.position_m - cog_hull_m).cast<T>();
    const T ua = out.wake_factor * k.point_velocity(r).x();
    out.advance_speed.push_back(ua);
    if (value_of(rps) <= 1e-9) {
      out.thrust_loading.push_back(T(0.0));
      continue;
    }
    const T d = T(p.diameter_m);
    const T j = ua / (rps * d);
    const T kt = thrust_coefficient(p, j);
    const T thrust = T(rho) * rps * rps * d * d * d * d * kt;
    const Vector3<T> f(one_minus_t * thrust, T(0.0), T(0.0));
    out.wrench.force += f;
    out.wrench.moment += r.cross(f);
    const T j_safe = value_of(j) > 1e-3 ? j : T(1e-3);
    out.thrust_loading.push_back(T(8.0) * kt / (T(M_PI) * j_safe * j_safe));
  }
  return out;
}

}  // namespace dissel
