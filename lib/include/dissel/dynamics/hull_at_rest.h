// The hull seen at the ship's rest placement (docs/dissel-hull.md): its double body, whose
// added mass `dissel added-mass` prints, and the potential-flow pressure of a steady
// condition (speed, drift, yaw rate) on every hull triangle, which `dissel pressure` writes.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "dissel/core/frames.h"
#include "dissel/dynamics/model.h"
#include "dissel/hydro/double_body.h"

namespace dissel {

// The double body of the ship's wetted hull at its rest waterline (rigid free surface), in
// water of `density_kg_m3`, about the hull-frame origin; through the process's and, where it
// is on, the disk's cache (hydro/double_body_cache.h). InputError without a hull mesh.
DoubleBody rest_double_body(const Ship& ship, double density_kg_m3);

struct SteadyHullPressure {
  Wrench<double> wrench;  // the hull model's force and moment, ship frame, about G [N, N m]
  double wetted_area_m2 = 0.0;
  // Per hull triangle (Ship::hull order): the dynamic pressure [Pa] (0 where dry), its
  // coefficient p / (rho U^2 / 2), whether its centroid is below the rest waterline, and the
  // centroid in the hull frame [m].
  std::vector<double> pressure_pa, pressure_coefficient;
  std::vector<bool> wetted_at_rest;
  std::vector<Eigen::Vector3d> centroid_hull_m;
};

// The ship at its rest placement moving steadily at `speed_m_s` through the water with drift
// `drift_rad` (atan2(v, u), positive moving to port) and yaw rate `yaw_rate_rad_s` (positive
// to port): the potential-flow hull's pressure. InputError (naming /forces/hull/model) unless
// the model's hull is the potential-flow one.
SteadyHullPressure steady_hull_pressure(const SimulationModel& model, double speed_m_s, double drift_rad,
                                        double yaw_rate_rad_s);

}  // namespace dissel
