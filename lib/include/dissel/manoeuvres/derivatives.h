// Virtual captive tests reduced to manoeuvring derivatives: the steady forces of a model in
// static drift and in circular motion (drift with yaw rate), fitted by least squares with
// the MMG standard method's polynomials (Yasukawa & Yoshimura 2015), non-dimensional as MMG
// does it, about midships. This is how a towing tank turns its captive tests into the
// constants of an MMG model, so the numbers compare one to one with measured derivatives
// (../shared/data/kvlcc2/mmg_coefficients.csv; docs/validation.md).
//
// Signs: the MMG derivatives are those of odd terms in (v', r') and of even ones in X, so
// they are the same in MMG's axes (y starboard, z down) as in dissel's (y port, z up).
#pragma once

#include <string>
#include <vector>

#include "dissel/dynamics/model.h"

namespace dissel {

struct DerivativeTestOptions {
  double speed_m_s = 0;                  // towing speed at midships, U
  // The grid: every drift with every non-dimensional yaw rate r' = r Lpp / U, both signs.
  // Drift beta = atan(-v_m / u) at midships, degrees (MMG's sign; the grid is symmetric).
  std::vector<double> drift_deg = {0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20};
  std::vector<double> yaw_rate_nd = {0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  // Which forces: the hull alone (MMG's X_H, Y_H, N_H), or hull + rudders + propellers.
  bool hull_only = true;
  double rudder_rad = 0;
  std::optional<double> propeller_rps;  // default: self-propulsion at U (hull_only: any)
};

// One fitted term: its value and its standard error from the fit's residual (not a
// measurement uncertainty: the scatter of the model's own forces about the polynomial).
struct Derivative {
  std::string name;  // MMG's: "Y'v", "N'vvr", "X'vv", ...
  double value = 0, standard_error = 0;
};

struct DerivativeTestResult {
  // Y'v Y'r Y'vvv Y'vvr Y'vrr Y'rrr, N'v N'r N'vvv N'vvr N'vrr N'rrr, then
  // R'0 X'vv X'vr X'rr X'vvvv (X_H' = -R'0 + X'vv v'^2 + X'vr v' r' + X'rr r'^2 + X'vvvv v'^4).
  std::vector<Derivative> derivatives;
  // The added masses used to take MMG's inertia terms out of the measured steady force
  // (MMG: X_H = X - m_y v_m r, Y_H = Y + m_x u r), from the model's own added-mass matrix.
  double m_x_nd = 0, m_y_nd = 0, j_z_nd = 0;
  // RMS of the fits' residuals in X', Y', N' over the grid.
  double rms_x = 0, rms_y = 0, rms_n = 0;
  int runs = 0;
  double propeller_rps = 0;
};

DerivativeTestResult virtual_captive_derivatives(const SimulationModel& model,
                                                 const ModelParameters<double>& params,
                                                 const DerivativeTestOptions& options);

}  // namespace dissel
