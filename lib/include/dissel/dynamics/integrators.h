// Time integrators for dx/dt = f(t, x): fixed-step classical Runge-Kutta 4 (templated, the
// one the inverse differentiates through) and adaptive Dormand-Prince 5(4) with error control
// (Hairer, Norsett & Wanner, Solving ODEs I, II.4-II.5).
#pragma once

#include <algorithm>
#include <cmath>

namespace dissel {

template <typename Vector, typename F>
Vector rk4_step(const F& f, double t, const Vector& x, double h) {
  const Vector k1 = f(t, x);
  const Vector k2 = f(t + 0.5 * h, Vector(x + (0.5 * h) * k1));
  const Vector k3 = f(t + 0.5 * h, Vector(x + (0.5 * h) * k2));
  const Vector k4 = f(t + h, Vector(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

struct AdaptiveStepResult {
  bool accepted = false;
  double error_norm = 0.0;   // <= 1 when accepted
  double next_step = 0.0;    // proposed size of the next step
};

// The stages of a Dormand-Prince step that its dense output needs; k7 = f(t + h, x_out) is
// also the next step's first stage ("first same as last").
template <typename Vector>
struct Dopri5Stages {
  Vector k1, k3, k4, k5, k6, k7;
};

// One Dormand-Prince 5(4) attempt from (t, x) with step h; on acceptance x_out holds the
// fifth-order solution. Error norm: RMS of err_i / (atol + rtol max(|x_i|, |x_out_i|)).
// `first_stage`, when given, is f(t, x) already evaluated (the previous accepted step's k7):
// six evaluations instead of seven. `stages`, when given, receives the stages for
// dopri5_dense_output.
template <typename Vector, typename F>
AdaptiveStepResult dopri5_step(const F& f, double t, const Vector& x, double h, double rtol,
                               double atol, Vector& x_out, Dopri5Stages<Vector>* stages = nullptr,
                               const Vector* first_stage = nullptr) {
  static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  static constexpr double a21 = 1.0 / 5;
  static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                          a54 = -212.0 / 729;
  static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                          a64 = 49.0 / 176, a65 = -5103.0 / 18656;
  static constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192,
                          b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  // Differences between the fifth- and fourth-order weights (e_i = b_i - b*_i).
  static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                          e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
  const Vector k1 = first_stage ? *first_stage : f(t, x);
  const Vector k2 = f(t + c2 * h, Vector(x + h * (a21 * k1)));
  const Vector k3 = f(t + c3 * h, Vector(x + h * (a31 * k1 + a32 * k2)));
  const Vector k4 = f(t + c4 * h, Vector(x + h * (a41 * k1 + a42 * k2 + a43 * k3)));
  const Vector k5 = f(t + c5 * h, Vector(x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)));
  const Vector k6 = f(t + h, Vector(x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)));
  x_out = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
  const Vector k7 = f(t + h, x_out);
  const Vector err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
  double sum = 0.0;
  for (int i = 0; i < int(x.size()); ++i) {
    const double scale = atol + rtol * std::max(std::abs(x(i)), std::abs(x_out(i)));
    const double e = err(i) / scale;
    sum += e * e;
  }
  AdaptiveStepResult r;
  r.error_norm = std::sqrt(sum / double(x.size()));
  r.accepted = r.error_norm <= 1.0;
  // Standard controller: safety 0.9, exponent 1/5, growth limited to [0.2, 5].
  const double factor = r.error_norm > 0 ? 0.9 * std::pow(r.error_norm, -0.2) : 5.0;
  r.next_step = h * std::clamp(factor, 0.2, 5.0);
  if (stages) *stages = {k1, k3, k4, k5, k6, k7};
  return r;
}

// The solution at t + theta h (0 <= theta <= 1) inside an accepted step from (t, x0) to x1,
// from its stages: Dormand & Prince's continuous extension of order 4 (Hairer, Norsett &
// Wanner, Solving ODEs I, II.6, and their DOPRI5 code, CONTD5). It equals x0 at theta = 0 and
// x1 at theta = 1, and the step's error control covers it, so outputs need not bound the steps.
template <typename Vector>
Vector dopri5_dense_output(const Vector& x0, const Vector& x1, double h, const Dopri5Stages<Vector>& k,
                           double theta) {
  static constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                          d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                          d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
  const Vector r2 = x1 - x0;
  const Vector r3 = h * k.k1 - r2;
  const Vector r4 = r2 - h * k.k7 - r3;
  const Vector r5 = h * (d1 * k.k1 + d3 * k.k3 + d4 * k.k4 + d5 * k.k5 + d6 * k.k6 + d7 * k.k7);
  const double u = 1.0 - theta;
  return x0 + theta * (r2 + u * (r3 + theta * (r4 + u * r5)));
}

}  // namespace dissel
