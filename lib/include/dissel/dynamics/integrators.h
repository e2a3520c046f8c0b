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

// One Dormand-Prince 5(4) attempt from (t, x) with step h; on acceptance x_out holds the
// fifth-order solution. Error norm: RMS of err_i / (atol + rtol max(|x_i|, |x_out_i|)).
template <typename Vector, typename F>
AdaptiveStepResult dopri5_step(const F& f, double t, const Vector& x, double h, double rtol,
                               double atol, Vector& x_out) {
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
  const Vector k1 = f(t, x);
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
  return r;
}

}  // namespace dissel
