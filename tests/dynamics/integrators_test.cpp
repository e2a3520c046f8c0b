// Integrators against the harmonic oscillator x'' = -w^2 x, whose solution is exact:
// RK4 converges at fourth order, Dormand-Prince 5(4) meets its tolerance, and its dense
// output is of fourth order inside a step.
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

// One step of the oscillator from its exact state at t = 0.3: the continuous extension
// inside the step is within O(h^5) of the exact solution (local error of a 4th-order
// interpolant), so halving h divides the worst error over theta by about 32; it is exact at
// both ends; and the first-same-as-last stage, passed in, gives the same step.
TEST(Integrators, DormandPrinceDenseOutputIsOfFourthOrderInsideTheStep) {
  auto exact = [](double t) { return Vec(std::cos(kOmega * t), -kOmega * std::sin(kOmega * t)); };
  auto worst = [&](double h) {
    const double t0 = 0.3;
    const Vec x0 = exact(t0);
    Vec x1;
    Dopri5Stages<Vec> k;
    dopri5_step(oscillator, t0, x0, h, 1.0, 1.0, x1, &k);
    EXPECT_LT((dopri5_dense_output(x0, x1, h, k, 0.0) - x0).norm(), 1e-15);
    EXPECT_LT((dopri5_dense_output(x0, x1, h, k, 1.0) - x1).norm(), 1e-15);
    // The next step with k7 as its first stage is the step that evaluates it.
    Vec a, b;
    const Vec k7 = k.k7;
    dopri5_step(oscillator, t0 + h, x1, h, 1.0, 1.0, a);
    dopri5_step(oscillator, t0 + h, x1, h, 1.0, 1.0, b, static_cast<Dopri5Stages<Vec>*>(nullptr), &k7);
    EXPECT_LT((a - b).norm(), 1e-15);
    double e = 0.0;
    for (int i = 1; i < 10; ++i) {
      const double theta = i / 10.0;
      e = std::max(e, (dopri5_dense_output(x0, x1, h, k, theta) - exact(t0 + theta * h)).norm());
    }
    return e;
  };
  const double e1 = worst(0.4), e2 = worst(0.2);
  EXPECT_GT(std::log2(e1 / e2), 4.5) << e1 << " " << e2;
  EXPECT_LT(e2, 1e-5);
}

}  // namespace
}  // namespace dissel
