// core/interpolation.h against hand-computed values of a three-point table: inside each
// segment, on the knots, beyond both ends (extended along the end segments' slopes, or held),
// and the derivative through a Jet.
#include "dissel/core/interpolation.h"
#include "dissel/core/local_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dissel {
namespace {

const std::vector<double> kX = {0.0, 1.0, 3.0}, kY = {0.0, 2.0, 3.0};  // slopes 2 and 0.5

TEST(Interpolation, InsideTheTableAndOnItsKnots) {
  EXPECT_DOUBLE_EQ(interpolate_extended(kX, kY, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(interpolate_extended(kX, kY, 2.0), 2.5);
  EXPECT_DOUBLE_EQ(interpolate_held(kX, kY, 2.0), 2.5);
  for (std::size_t i = 0; i < kX.size(); ++i) {
    EXPECT_DOUBLE_EQ(interpolate_extended(kX, kY, kX[i]), kY[i]);
    EXPECT_DOUBLE_EQ(interpolate_held(kX, kY, kX[i]), kY[i]);
  }
}

TEST(Interpolation, BeyondTheEndsExtendedOrHeld) {
  EXPECT_DOUBLE_EQ(interpolate_extended(kX, kY, -1.0), -2.0);
  EXPECT_DOUBLE_EQ(interpolate_extended(kX, kY, 5.0), 4.0);
  EXPECT_DOUBLE_EQ(interpolate_held(kX, kY, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(interpolate_held(kX, kY, 5.0), 3.0);
}

TEST(Interpolation, TheJetDerivativeIsTheSegmentsSlope) {
  using J = ceres::Jet<double, 1>;
  EXPECT_DOUBLE_EQ(interpolate_extended(kX, kY, J(0.5, 0)).v[0], 2.0);
  EXPECT_DOUBLE_EQ(interpolate_extended(kX, kY, J(2.0, 0)).v[0], 0.5);
  EXPECT_DOUBLE_EQ(interpolate_extended(kX, kY, J(7.0, 0)).v[0], 0.5);
}

// core/local_fit.h: a cubic is reproduced exactly, value, rate and second derivative, in the
// middle of an uneven record and at both ends (one-sided windows); the noise of a fitted rate
// falls as the closed form of an unweighted fit would have it (within the tricube's factor).
TEST(LocalFit, ReproducesACubicExactlyInsideAndAtTheEnds) {
  std::vector<double> t, v;
  auto f = [](double x) { return 1.5 - 0.7 * x + 0.3 * x * x - 0.02 * x * x * x; };
  for (int i = 0; i <= 40; ++i) {
    const double x = 0.25 * i + 0.03 * std::sin(7.0 * i);  // uneven steps
    t.push_back(x);
    v.push_back(f(x));
  }
  for (std::size_t i : {std::size_t(0), std::size_t(17), std::size_t(40)}) {
    const Eigen::Vector3d c = local_fit(t, v, i, 1.2);
    const double x = t[i];
    EXPECT_NEAR(c(0), f(x), 1e-10) << i;
    EXPECT_NEAR(c(1), -0.7 + 0.6 * x - 0.06 * x * x, 1e-9) << i;
    EXPECT_NEAR(c(2), 0.6 - 0.12 * x, 1e-8) << i;
  }
}

TEST(LocalFit, TheRateOfANoisySignalHasTheScatterOfItsWeightedLeastSquares) {
  // White noise sigma on samples 0.05 s apart, half-window 1 s (41 samples): the slope of a
  // least-squares cubic with weights w has the variance sigma^2 [(A'WA)^-1 A'W^2A (A'WA)^-1]_11
  // (the sandwich), here with the tricube weights over the 41 samples. 400 noise draws.
  std::mt19937 gen(7);
  const double sigma = 0.01;
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> t;
  for (int i = 0; i <= 400; ++i) t.push_back(0.05 * i);
  Eigen::Matrix4d awa = Eigen::Matrix4d::Zero(), aw2a = Eigen::Matrix4d::Zero();
  const double span = 1.0 * 1.0001 + 1e-12;
  for (int j = -20; j <= 20; ++j) {
    const double dt = 0.05 * j, q = 1.0 - std::pow(std::abs(dt) / span, 3.0), w = q * q * q;
    const Eigen::Vector4d phi(1.0, dt, dt * dt, dt * dt * dt);
    awa += w * phi * phi.transpose();
    aw2a += w * w * phi * phi.transpose();
  }
  const Eigen::Matrix4d inv = awa.inverse();
  const double expected = sigma * std::sqrt((inv * aw2a * inv)(1, 1));
  double sum2 = 0;
  const int trials = 400;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> v;
    for (double x : t) v.push_back(0.4 * x + noise(gen));
    const double slope = local_fit(t, v, 200, 1.0)(1);
    sum2 += (slope - 0.4) * (slope - 0.4);
  }
  const double observed = std::sqrt(sum2 / trials);
  EXPECT_NEAR(observed / expected, 1.0, 0.12) << observed << " against " << expected;  // 400 draws: 3.5 % sd
  // and 2.5-3 times the noise of a plain local line over the window, the price of the cubic.
  const double line = sigma / std::sqrt(2.0 * (20 * 21 * 41 / 6.0) * 0.05 * 0.05);
  EXPECT_GT(observed, 2.0 * line);
}

}  // namespace
}  // namespace dissel
