// Integrators against the harmonic oscillator x'' = -w^2 x, whose solution is exact:
// RK4 converges at fourth order, Dormand-Prince 5(4) meets its tolerance.
#include "dissel/dynamics/integrators.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

namespace dissel {
namespace {

using Vec = Eigen::Vector2d;
constexpr double kOmega = 1.7;

Vec oscillator(double, const Vec& x) { return Vec(x(1), -kOmega * kOmega * x(0)); }

double rk4_error(double h, double t_end) {
  Vec x(1.0, 0.0);
  const int n = int(std::lround(t_end / h));
  for (int i = 0; i < n; ++i) x = rk4_step(oscillator, i * h, x, h);
  return std::abs(x(0) - std::cos(kOmega * t_end));
}

TEST(Integrators, Rk4ConvergesAtFourthOrder) {
  const double e1 = rk4_error(0.1, 10.0), e2 = rk4_error(0.05, 10.0);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.15) << e1 << " " << e2;
}

TEST(Integrators, DormandPrinceMeetsItsTolerance) {
  for (double tol : {1e-6, 1e-9}) {
    Vec x(1.0, 0.0), x_new;
    double t = 0.0, h = 0.1;
    int rejected = 0, accepted = 0;
    while (t < 10.0) {
      const double step = std::min(h, 10.0 - t);
      const AdaptiveStepResult r = dopri5_step(oscillator, t, x, step, tol, tol, x_new);
      h = r.next_step;
      if (!r.accepted) {
        ++rejected;
        continue;
      }
      ++accepted;
      x = x_new;
      t += step;
    }
    // Global error grows with the number of steps; a few hundred local tolerances is honest.
    EXPECT_LT(std::abs(x(0) - std::cos(kOmega * 10.0)), 300 * tol) << "tol " << tol;
    EXPECT_GT(accepted, 5);
  }
}

}  // namespace
}  // namespace dissel
