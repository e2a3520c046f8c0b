// Hull force models behind one interface. A model gives the hull's force and moment (ship
// frame, about the centre of gravity) from the state, and its added-mass matrix. Models are
// registered by name (make_hull_model) and chosen in the ship file ("forces"/"hull"/"model").
// Each model is a plain type with a templated evaluate(), held in a std::variant, so that
// every model works with every scalar type (double, ceres::Jet) without virtual templates.
//
// Contract: evaluate() returns everything the hull contributes except hydrostatics and the
// rigid-body inertia, including any Coriolis and centripetal terms of its own added mass.
#pragma once

#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "dissel/core/ship.h"
#include "dissel/dynamics/state.h"
#include "dissel/forces/dissel_hull.h"
#include "dissel/forces/dissel_hull_evaluate.h"  // evaluate_hull<T> for any T
#include "dissel/forces/kinematics.h"

namespace dissel {

// What a hull model sees: the ship, the kinematics, and the centre of gravity.
struct HullContext {
  const Ship& ship;
  const Eigen::Vector3d& cog_hull_m;
};

// No hull force at all: for hydrostatic and free-decay tests.
struct NoHullModel {
  static constexpr const char* kName = "none";
  Matrix6d added_mass() const { return Matrix6d::Zero(); }
  template <typename T>
  Wrench<T> evaluate(const HullContext&, const KinematicState<T>&, const ModelParameters<T>&) const {
    return {};
  }
};

// The MMG standard hull model (Yasukawa & Yoshimura 2015), extended to heel by the lever
// of the side force about the centre of gravity. MMG works in y-starboard, z-down axes at
// midships; the conversion happens here and nowhere else: v, r, Y and N change sign.
struct MmgHullModel {
  static constexpr const char* kName = "mmg";
  MmgHullCoefficients c;
  double length_pp_m = 0, density_kg_m3 = 0;
  double midship_from_cog_m = 0;   // x of midships relative to the centre of gravity
  double side_force_z_from_cog_m = 0;

  // MMG's non-dimensional mass unit, 0.5 rho Lpp^2 d.
  double q_mass() const { return 0.5 * density_kg_m3 * length_pp_m * length_pp_m * c.draft_m; }

  // MMG's added masses are diagonal at midships, in (u, v_m, r). About the centre of
  // gravity, with v_m = v_G + d r (d = midship_from_cog_m), the kinetic energy
  // m_x u^2 + m_y (v_G + d r)^2 + J_z r^2 gives A26 = A62 = m_y d and A66 = J_z + m_y d^2.
  Matrix6d added_mass() const {
    const double q = q_mass();
    const double d = midship_from_cog_m;
    Matrix6d a = Matrix6d::Zero();
    a(0, 0) = c.m_x * q;
    a(1, 1) = c.m_y * q;
    a(1, 5) = a(5, 1) = c.m_y * q * d;
    a(5, 5) = c.j_z * q * length_pp_m * length_pp_m + c.m_y * q * d * d;
    return a;
  }

  template <typename T>
  Wrench<T> evaluate(const HullContext&, const KinematicState<T>& k, const ModelParameters<T>&) const {
    const T u = k.velocity.x();
    const T v_mid = k.velocity.y() + k.angular_velocity.z() * T(midship_from_cog_m);  // dissel axes
    const T r = k.angular_velocity.z();
    using std::sqrt;
    const T speed = sqrt(u * u + v_mid * v_mid + T(1e-12));
    // MMG axes: v and r change sign.
    const T vp = -v_mid / speed;
    const T rp = -r * T(length_pp_m) / speed;
    const T x_nd = T(-c.r0) + T(c.x_vv) * vp * vp + T(c.x_vr) * vp * rp + T(c.x_rr) * rp * rp +
                   T(c.x_vvvv) * vp * vp * vp * vp;
    const T y_nd = T(c.y_v) * vp + T(c.y_r) * rp + T(c.y_vvv) * vp * vp * vp +
                   T(c.y_vvr) * vp * vp * rp + T(c.y_vrr) * vp * rp * rp + T(c.y_rrr) * rp * rp * rp;
    const T n_nd = T(c.n_v) * vp + T(c.n_r) * rp + T(c.n_vvv) * vp * vp * vp +
                   T(c.n_vvr) * vp * vp * rp + T(c.n_vrr) * vp * rp * rp + T(c.n_rrr) * rp * rp * rp;
    const T q = T(0.5 * density_kg_m3 * length_pp_m * c.draft_m) * speed * speed;
    Wrench<T> w;
    const T y_force = -y_nd * q;                               // back to y to port
    const T n_midship = -n_nd * q * T(length_pp_m);            // back to z up
    // Added-mass Coriolis terms of the MMG equations of motion, in dissel axes: MMG's
    // (m + m_y) v_m r and (m + m_x) u r, with m_y the added mass at midships, so its term
    // takes the sway velocity there (the rigid-body part, m v_G r, is the simulator's).
    const double m_x = c.m_x * q_mass(), m_y = c.m_y * q_mass();
    w.force.x() = x_nd * q + T(m_y) * v_mid * r;
    w.force.y() = y_force - T(m_x) * u * r;
    // Moment about the centre of gravity: the side force, the added mass's -m_x u r with it,
    // acts at midships (MMG's moment equation is about midships and has no m_x u r term), and
    // at the side force height (below the centre of gravity, so it heels the ship outward).
    w.moment.x() = -T(side_force_z_from_cog_m) * y_force;
    w.moment.z() = n_midship + T(midship_from_cog_m) * w.force.y();
    return w;
  }
};

using HullModel = std::variant<NoHullModel, MmgHullModel, DisselHullModel>;

// The names of the registered hull models, for messages and docs.
std::vector<std::string> hull_model_names();

// Builds the model the ship file names, for the ship at rest at `rest` (the placement of the
// hull frame in calm water); InputError for an unknown name.
HullModel make_hull_model(const Ship& ship, const Eigen::Vector3d& cog_hull_m, const Placement<double>& rest);

template <typename T>
Wrench<T> evaluate_hull(const HullModel& model, const HullContext& context, const KinematicState<T>& k,
                        const ModelParameters<T>& params, DisselHullWorkspace<T>* workspace = nullptr) {
  return std::visit(
      [&](const auto& m) {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, DisselHullModel>) {
          return m.template evaluate_detailed<T>(k, params, nullptr, nullptr, DisselHullModel::PressurePath::kFast, workspace);
        } else {
          return m.evaluate(context, k, params);
        }
      },
      model);
}

inline Matrix6d hull_added_mass(const HullModel& model) {
  return std::visit([](const auto& m) { return m.added_mass(); }, model);
}

}  // namespace dissel
