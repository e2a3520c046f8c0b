// The units and signs of the 5514 captive data file (../shared/data/5514_captive.csv), at
// the file boundary only (docs/captive.md gives the evidence for each sign). The file's
// drift is positive with the ship moving to starboard through the water, dissel's
// beta = atan2(v, u) is positive moving to port; rudder and heel have dissel's signs (the
// heel is an assumption: no row can tell it). Surge, sway and yaw have dissel's signs; the
// file's roll moment is -M_x (positive heels the ship port side down), hydrodynamic only.
// Used by `dissel captive` and by the calibration's captive data sets.
#pragma once

#include <array>
#include <optional>

#include "dissel/dynamics/state.h"
#include "dissel/manoeuvres/manoeuvres.h"

namespace dissel {

inline constexpr double kCaptiveFileDegree = 3.14159265358979323846 / 180.0;
inline constexpr double kCaptiveFileKnot = 1852.0 / 3600.0;

// The steady condition of one row of the file, in dissel's frame and SI units.
// The yaw rate (a circular-motion test) is positive bow to port, as dissel's and as the
// file's yaw moment.
inline CaptiveCondition captive_condition_from_file(double beta_deg, double delta_deg,
                                                    double heel_deg, double speed_kn,
                                                    std::optional<double> propeller_rps = {},
                                                    double yaw_rate_deg_s = 0.0) {
  CaptiveCondition condition;
  condition.yaw_rate_rad_s = yaw_rate_deg_s * kCaptiveFileDegree;
  condition.drift_rad = -beta_deg * kCaptiveFileDegree;
  condition.rudder_rad = delta_deg * kCaptiveFileDegree;
  condition.heel_rad = heel_deg * kCaptiveFileDegree;
  condition.speed_m_s = speed_kn * kCaptiveFileKnot;
  condition.propeller_rps = propeller_rps;
  return condition;
}

// The file's four components of a hydrodynamic wrench: surge and sway [kN], yaw and roll
// [kN m], in the file's order and signs.
inline std::array<double, 4> captive_components_to_file(const Wrench<double>& w) {
  return {w.force.x() / 1e3, w.force.y() / 1e3, w.moment.z() / 1e3, -w.moment.x() / 1e3};
}

}  // namespace dissel
