#include "dissel/dynamics/stability.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "dissel/core/error.h"
#include "dissel/core/scalar.h"
#include "dissel/dynamics/rhs.h"
#include "dissel/manoeuvres/manoeuvres.h"

namespace dissel {
namespace {

constexpr int kN = 9;
using Vec9 = Eigen::Matrix<double, kN, 1>;
using Mat9 = Eigen::Matrix<double, kN, kN>;

}  // namespace

StabilityAnalysis analyse_stability(const SimulationModel& model, const ModelParameters<double>& params,
                                    double speed_m_s, double rudder_rad, std::optional<double> propeller_rps,
                                    const StabilityOptions& options) {
  if (!(speed_m_s > 0.0) || !std::isfinite(speed_m_s))
    throw InputError("stability", "speed_m_s", "a positive, finite approach speed", std::to_string(speed_m_s));
  if (!std::isfinite(rudder_rad))
    throw InputError("stability", "rudder_rad", "a finite rudder angle", std::to_string(rudder_rad));
  if (!model.ship.rudders.empty() && std::abs(rudder_rad) > model.ship.rudders.front().max_angle_rad + 1e-12)
    throw InputError(model.ship.source_file, "/rudders/0/max_angle_deg",
                     "a rudder angle within the stop of " +
                         std::to_string(model.ship.rudders.front().max_angle_rad * 180 / std::numbers::pi) + " deg",
                     std::to_string(rudder_rad * 180 / std::numbers::pi) + " deg");

  StabilityAnalysis out;
  // Settle: the manoeuvre itself, then the mean of its last third as Newton's start.
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = speed_m_s;
  setup.propeller_rps = propeller_rps;
  setup.duration_s = options.settle_s;
  setup.output_interval_s = 0.5;
  setup.integrator.time_step_s = options.time_step_s;
  const ManoeuvreRun run = run_turning(model, params, setup, rudder_rad);
  out.propeller_rps = run.propeller_rps;
  out.propeller_rps_solved = run.propeller_rps_solved;
  StateVector<double> x = rest_state(model, speed_m_s, 0.0);
  if (run.result.completed && !run.result.records.empty()) {
    const double t_end = run.result.records.back().time_s;
    StateVector<double> mean = StateVector<double>::Zero();
    int n = 0;
    for (const auto& rec : run.result.records) {
      if (rec.time_s < t_end - options.settle_s / 3.0) continue;
      mean += rec.state;
      ++n;
    }
    if (n > 0) {
      for (int i : kStabilityStates) x(i) = mean(i) / n;
    }
  }
  x(kX) = x(kY) = x(kYaw) = 0.0;
  x(kRudder) = rudder_rad;

  Commands<Jet13> cj;
  cj.rudder_order_rad = Jet13(rudder_rad);
  cj.propeller_rps = Jet13(out.propeller_rps);
  cj.rudder_angle_prescribed = true;
  const ModelParameters<Jet13> params_jet = parameters_as<Jet13>(params);
  RhsWorkspace<Jet13> ws;
  // The residual, scaled: 1 m, 1 rad, the speed and the speed per length per second.
  const double lpp = model.ship.particulars.length_pp_m;
  Vec9 scale;
  scale << 1.0, 1.0, 1.0, speed_m_s, speed_m_s, speed_m_s, speed_m_s / lpp, speed_m_s / lpp, speed_m_s / lpp;
  auto evaluate = [&](const StateVector<double>& at, Vec9& f, Mat9& j) {
    StateVector<Jet13> xj;
    for (int i = 0; i < kStateSize; ++i) xj(i) = Jet13(at(i), i);
    const StateVector<Jet13> d = state_derivative(model, params_jet, xj, cj, ws);
    for (int a = 0; a < kN; ++a) {
      f(a) = d(kStabilityStates[a]).a;
      for (int b = 0; b < kN; ++b) j(a, b) = d(kStabilityStates[a]).v(kStabilityStates[b]);
    }
  };
  Vec9 f;
  Mat9 j;
  for (out.newton_iterations = 0;; ++out.newton_iterations) {
    evaluate(x, f, j);
    out.residual = f.cwiseQuotient(scale).cwiseAbs().maxCoeff();
    if (!std::isfinite(out.residual)) {
      out.message = "the right-hand side is not finite at the iterate";
      break;
    }
    if (out.residual <= options.tolerance) {
      out.converged = true;
      break;
    }
    if (out.newton_iterations >= options.max_newton_iterations) {
      out.message = "no steady condition within " + std::to_string(options.max_newton_iterations) +
                    " Newton iterations (largest scaled residual " + std::to_string(out.residual) + ")";
      break;
    }
    const Vec9 step = j.fullPivLu().solve(-f);
    // A damped step: at most 0.2 rad in an angle and 20 % of the speed per iteration.
    double limit = 1.0;
    for (int a = 0; a < kN; ++a) {
      const double cap = a < 3 ? 0.2 : 0.2 * speed_m_s * (a < 6 ? 1.0 : 1.0 / lpp);
      if (std::abs(step(a)) > cap) limit = std::min(limit, cap / std::abs(step(a)));
    }
    for (int a = 0; a < kN; ++a) x(kStabilityStates[a]) += limit * step(a);
  }
  out.state = x;
  out.jacobian = j;

  const Eigen::EigenSolver<Mat9> es(j);
  const Matrix6d mass = model.rigid_body_mass + model.added_mass;
  for (int i = 0; i < kN; ++i) {
    const std::complex<double> l = es.eigenvalues()(i);
    if (l.imag() < 0.0) continue;
    LinearMode mode;
    mode.eigenvalue = l;
    mode.period_s = l.imag() > 0.0 ? 2.0 * std::numbers::pi / l.imag() : 0.0;
    mode.damping_ratio = std::abs(l) > 0.0 ? -l.real() / std::abs(l) : 0.0;
    double total = 0.0;
    for (int k = 0; k < 6; ++k) {
      mode.kinetic_energy_share[std::size_t(k)] = 0.5 * mass(k, k) * std::norm(es.eigenvectors()(3 + k, i));
      total += mode.kinetic_energy_share[std::size_t(k)];
    }
    if (total > 0.0)
      for (double& s : mode.kinetic_energy_share) s /= total;
    out.modes.push_back(mode);
  }
  std::sort(out.modes.begin(), out.modes.end(),
            [](const LinearMode& a, const LinearMode& b) { return a.eigenvalue.real() > b.eigenvalue.real(); });
  return out;
}

}  // namespace dissel
