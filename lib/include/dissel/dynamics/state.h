// The simulation state and the model it runs on. The state is 13 numbers: the centre of
// gravity in the earth frame, the attitude, the ship-frame linear and angular velocity
// about the centre of gravity (spec section 1 and [8], [9]), and the actual rudder angle
// behind the steering gear. Everything is templated on the scalar so that the inverse and
// calibration get exact derivatives through ceres::Jet.
#pragma once

#include <Eigen/Core>
#include <array>

#include "dissel/core/scalar.h"

namespace dissel {

enum StateIndex : int {
  kX = 0, kY, kZ,          // centre of gravity, earth frame [m]
  kRoll, kPitch, kYaw,     // attitude [rad] (docs/frames.md)
  kU, kV, kW,              // ship-frame velocity of the centre of gravity [m/s]
  kP, kQ, kR,              // ship-frame angular velocity [rad/s]
  kRudder,                 // actual rudder angle [rad], positive turns the ship to starboard
  kStateSize
};

template <typename T>
using StateVector = Eigen::Matrix<T, kStateSize, 1>;
template <typename T>
using Vector6 = Eigen::Matrix<T, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// A force and moment in the ship frame, the moment about the centre of gravity.
template <typename T>
struct Wrench {
  Vector3<T> force = Vector3<T>::Zero();
  Vector3<T> moment = Vector3<T>::Zero();

  Wrench& operator+=(const Wrench& o) {
    force += o.force;
    moment += o.moment;
    return *this;
  }
  Vector6<T> stacked() const {
    Vector6<T> v;
    v << force, moment;
    return v;
  }
};

// The constants that calibration may fit (spec section 4, 5), as the scalar type so that
// their derivatives are exact. Blocking series: W_block = sum_k c_{2k+1} |theta omega|^{2k+1}.
template <typename T>
struct ModelParameters {
  static constexpr int kMaxBlockingTerms = 4;
  std::array<T, kMaxBlockingTerms> hull_blocking{};
  std::array<T, kMaxBlockingTerms> rudder_blocking{};
  int hull_blocking_terms = 0;
  int rudder_blocking_terms = 0;
  T slipstream_factor = T(1.6);
  T hull_cross_flow_drag = T(0.0);  // C_D of the DiSSEL hull's cross-flow drag (0: none)
  // The DiSSEL hull's fraction of the Kutta circulation (partial Kutta condition): 1 the
  // lattice's full lift, 0 none (the double body's Munk moment instead); docs/dissel-hull.md.
  T hull_lift_fraction = T(1.0);
};

// The same constants as another scalar type (a Jet with zero derivatives).
template <typename T>
ModelParameters<T> parameters_as(const ModelParameters<double>& p) {
  ModelParameters<T> q;
  for (int i = 0; i < ModelParameters<double>::kMaxBlockingTerms; ++i) {
    q.hull_blocking[i] = T(p.hull_blocking[i]);
    q.rudder_blocking[i] = T(p.rudder_blocking[i]);
  }
  q.hull_blocking_terms = p.hull_blocking_terms;
  q.rudder_blocking_terms = p.rudder_blocking_terms;
  q.slipstream_factor = T(p.slipstream_factor);
  q.hull_cross_flow_drag = T(p.hull_cross_flow_drag);
  q.hull_lift_fraction = T(p.hull_lift_fraction);
  return q;
}

// What the ship is told to do at an instant.
template <typename T>
struct Commands {
  T rudder_order_rad = T(0.0);
  T propeller_rps = T(0.0);
  // When true the rudder angle is the order itself (the inverse prescribes the angle);
  // otherwise the steering gear moves the rudder towards the order at its rate limit.
  bool rudder_angle_prescribed = false;
};

}  // namespace dissel
