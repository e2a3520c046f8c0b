// Linear stability of a steady condition (docs/stability.md): the straight run, or the
// steady turn at a fixed rudder angle, at a fixed propeller rate. The condition is found by
// settling (a simulation of the manoeuvre) and Newton on the right-hand side; its linear
// modes are the eigenvalues of the right-hand side's Jacobian (exact, through ceres::Jet) in
// the nine states that feed back: z, roll, pitch, u, v, w, p, q, r. Earth x, y and the
// heading feed back into nothing in calm water, so they add only zero roots.
//
// A mode with a positive real part grows: the steady condition is unstable, and a simulation
// started near it leaves it (a course-unstable ship's slow divergence in sway and yaw, or an
// oscillation that grows into a limit cycle). The damping ratio of a complex pair is
// -Re(lambda) / |lambda|; its kinetic-energy shares say which motions it is made of.
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "dissel/dynamics/model.h"
#include "dissel/dynamics/state.h"

namespace dissel {

struct StabilityOptions {
  double settle_s = 300.0;      // simulated time of the settling run after the execute
  double time_step_s = 0.1;     // its RK4 step
  int max_newton_iterations = 40;
  // Newton stops when every residual (the nine state derivatives) is below this, in units of
  // the state's scale per second (1 m, 1 rad, the approach speed, the approach speed / L).
  double tolerance = 1e-10;
};

struct LinearMode {
  std::complex<double> eigenvalue;  // [1/s]; of a complex pair, the one with Im > 0
  double period_s = 0.0;            // 2 pi / Im(lambda); 0 for a real root
  double damping_ratio = 0.0;       // -Re(lambda) / |lambda|: 1 a decaying real root, -1 a growing one
  // The shares of surge, sway, heave, roll, pitch and yaw in the mode's kinetic energy,
  // 1/2 M_ii |nu_i|^2 with the diagonal of M_RB + A (sum 1).
  std::array<double, 6> kinetic_energy_share{};
  bool unstable() const { return eigenvalue.real() > 0.0; }
};

struct StabilityAnalysis {
  bool converged = false;  // Newton met StabilityOptions::tolerance
  int newton_iterations = 0;
  double residual = 0.0;   // the largest scaled residual at the end
  std::string message;     // why Newton stopped, when it did not converge
  StateVector<double> state = StateVector<double>::Zero();  // the steady condition (heading 0)
  double propeller_rps = 0.0;
  bool propeller_rps_solved = false;
  Eigen::Matrix<double, 9, 9> jacobian = Eigen::Matrix<double, 9, 9>::Zero();
  // One per real root and per complex pair, the largest real part (least stable) first.
  std::vector<LinearMode> modes;
};

// The nine states of the analysis, in the order of its Jacobian.
inline constexpr std::array<int, 9> kStabilityStates = {kZ, kRoll, kPitch, kU, kV, kW, kP, kQ, kR};

// Throws InputError for a speed that is not positive and finite or a rudder angle beyond
// the stop; a condition that Newton cannot find is returned with converged = false (and the
// modes of the last iterate).
StabilityAnalysis analyse_stability(const SimulationModel& model, const ModelParameters<double>& params,
                                    double speed_m_s, double rudder_rad, std::optional<double> propeller_rps,
                                    const StabilityOptions& options = {});

}  // namespace dissel
