// Velocities that several force models need, computed once per evaluation: the ship-frame
// velocity of any point, the speed, and the drift angle [17].
#pragma once

#include <cmath>
#include <vector>

#include "dissel/core/frames.h"
#include "dissel/dynamics/state.h"

namespace dissel {

template <typename T>
struct KinematicState {
  Vector3<T> velocity;          // ship frame, of the centre of gravity
  Vector3<T> angular_velocity;  // ship frame
  Matrix3<T> rotation;          // ship to earth
  T speed;                      // horizontal speed sqrt(u^2 + v^2)
  Vector3<T> cog_earth;         // position of the centre of gravity, earth frame
  T roll;                       // heel angle [rad]

  // Ship-frame velocity of a point at `r` from the centre of gravity (ship frame).
  Vector3<T> point_velocity(const Vector3<T>& r) const { return velocity + angular_velocity.cross(r); }
};

template <typename T>
KinematicState<T> kinematic_state(const StateVector<T>& x) {
  using std::sqrt;
  KinematicState<T> k;
  k.velocity << x(kU), x(kV), x(kW);
  k.angular_velocity << x(kP), x(kQ), x(kR);
  k.rotation = rotation_from_euler<T>(x(kRoll), x(kPitch), x(kYaw));
  k.speed = sqrt(x(kU) * x(kU) + x(kV) * x(kV) + T(1e-12));
  k.cog_earth << x(kX), x(kY), x(kZ);
  k.roll = x(kRoll);
  return k;
}

}  // namespace dissel
