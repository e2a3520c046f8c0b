// Frames and attitudes. The hull frame is x forward from the aft perpendicular, y to port,
// z up from the baseline; the earth frame has z up with the calm free surface at z = 0.
// Attitude is (roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll), so positive roll puts
// the starboard side down and positive pitch puts the bow down (docs/frames.md).
#pragma once

#include <cmath>

#include "dissel/core/scalar.h"

namespace dissel {

// `angle_rad` moved by whole turns to within half a turn of `reference_rad`: a heading that a
// file wraps into (-pi, pi] made continuous with the one before it.
inline double nearest_turn(double angle_rad, double reference_rad) {
  constexpr double kTurn = 2.0 * 3.14159265358979323846;
  return angle_rad + kTurn * std::round((reference_rad - angle_rad) / kTurn);
}

template <typename T>
Matrix3<T> rotation_from_euler(const T& roll, const T& pitch, const T& yaw) {
  using std::cos;
  using std::sin;
  const T cr = cos(roll), sr = sin(roll);
  const T cp = cos(pitch), sp = sin(pitch);
  const T cy = cos(yaw), sy = sin(yaw);
  Matrix3<T> r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

// Rigid placement of the hull frame in the earth frame: p_earth = rotation * p_hull + translation.
template <typename T>
struct Placement {
  Matrix3<T> rotation = Matrix3<T>::Identity();
  Vector3<T> translation = Vector3<T>::Zero();

  Vector3<T> to_earth(const Vector3<T>& p_hull) const { return rotation * p_hull + translation; }
};

// The placement for a hydrostatic query: the hull at `heel` and `trim`, with the hull point
// (x_ref, 0, draft) on the calm free surface z = 0.
template <typename T>
Placement<T> placement_at_draft(const T& draft_m, const T& heel_rad, const T& trim_rad,
                                double x_ref_m) {
  Placement<T> p;
  p.rotation = rotation_from_euler<T>(heel_rad, trim_rad, T(0.0));
  const Vector3<T> ref(T(x_ref_m), T(0.0), draft_m);
  p.translation = -(p.rotation * ref);
  return p;
}

}  // namespace dissel
