#include "dissel/hydro/michell.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dissel/core/error.h"

namespace dissel {
namespace {

// The standard Wigley hull (B/L = 0.1, T/L = 0.0625) at L = 100 m.
constexpr double kL = 100.0, kB = 10.0, kT = 6.25, kG = 9.81, kRho = 1000.0;

double wigley_half_breadth(double x, double z) {
  const double xi = 2.0 * x / kL, zeta = z / kT;
  return 0.5 * kB * (1.0 - xi * xi) * (1.0 - zeta * zeta);
}

// C_w of the general quadrature path on the Wigley's half-breadth.
double quadrature_cw(double froude, const MichellOptions& options = {}) {
  const double u = froude * std::sqrt(kG * kL);
  const double r = michell_wave_resistance_n(wigley_half_breadth, kL, kT, u, kG, kRho, options);
  return r / (0.5 * kRho * u * u * kWigleyWettedAreaOverLengthSquared * kL * kL);
}

double closed_form_cw(double froude, const MichellOptions& options = {}) {
  return michell_wigley_cw(froude, kB / kL, kT / kL, kWigleyWettedAreaOverLengthSquared, options);
}

TEST(MichellWigley, ClosedFormMatchesDoctorsAndBeckAtFn035) {
  // Doctors & Beck (1987): 10^3 C_w = 1.2486 at Fn = 0.35 by Michell's integral.
  const double cw = closed_form_cw(0.35);
  std::printf("closed-form 10^3 C_w(0.35) = %.5f (Doctors & Beck 1.2486)\n", 1e3 * cw);
  EXPECT_NEAR(cw, 1.2486e-3, 0.01 * 1.2486e-3);
}

TEST(MichellWigley, ClosedFormConvergesInLambdaMaxAndPoints) {
  for (double fn : {0.2, 0.35, 0.5}) {
    const double base = closed_form_cw(fn);
    MichellOptions longer;
    longer.lambda_max = 160.0;
    longer.lambda_points = 32000;
    MichellOptions finer;
    finer.lambda_points = 16000;
    const double c_long = closed_form_cw(fn, longer);
    const double c_fine = closed_form_cw(fn, finer);
    std::printf("Fn %.2f: default %.7e, lambda_max 160 %.7e, 4x points %.7e\n", fn, base, c_long,
                c_fine);
    EXPECT_NEAR(base, c_long, 1e-4 * c_long);
    EXPECT_NEAR(base, c_fine, 1e-6 * c_fine);
  }
}

TEST(MichellWigley, QuadratureAgreesWithClosedForm) {
  std::printf("   Fn   10^3 Cw closed   10^3 Cw quadrature   rel. diff\n");
  for (int i = 0; i <= 12; ++i) {  // Fn = 0.200, 0.225, ..., 0.500
    const double fn = 0.2 + 0.025 * i;
    const double closed = closed_form_cw(fn);
    const double quad = quadrature_cw(fn);
    std::printf("%6.3f   %14.5f   %18.5f   %9.2e\n", fn, 1e3 * closed, 1e3 * quad,
                (quad - closed) / closed);
    EXPECT_NEAR(quad, closed, 0.01 * closed) << "Fn = " << fn;
  }
}

TEST(MichellWigley, QuadratureConvergesLikeTheSquareOfTheSpacing) {
  // The bilinear interpolant of Y has an O(h^2) error: halving both spacings should cut the
  // difference to the closed form by about 4.
  const double fn = 0.3;
  const double exact = closed_form_cw(fn);
  MichellOptions coarse;
  coarse.x_points = 51;
  coarse.z_points = 21;
  MichellOptions fine;
  fine.x_points = 101;
  fine.z_points = 41;
  const double e1 = std::fabs(quadrature_cw(fn, coarse) - exact);
  const double e2 = std::fabs(quadrature_cw(fn, fine) - exact);
  std::printf("errors %.3e %.3e ratio %.2f\n", e1, e2, e1 / e2);
  EXPECT_GT(e1 / e2, 3.5);
  EXPECT_LT(e1 / e2, 4.5);
}

TEST(MichellWigley, ResistanceScalesWithTheSquareOfTheBeam) {
  // A is linear in Y, so R_w is exactly quadratic in B at fixed L, T and U.
  const double u = 0.3 * std::sqrt(kG * kL);
  const auto scaled = [](double factor) {
    return [factor](double x, double z) { return factor * wigley_half_breadth(x, z); };
  };
  const double r1 = michell_wave_resistance_n(scaled(1.0), kL, kT, u, kG, kRho);
  const double r2 = michell_wave_resistance_n(scaled(2.0), kL, kT, u, kG, kRho);
  const double r3 = michell_wave_resistance_n(scaled(0.3), kL, kT, u, kG, kRho);
  EXPECT_NEAR(r2 / r1, 4.0, 1e-12);
  EXPECT_NEAR(r3 / r1, 0.09, 1e-12);
  const double c1 = michell_wigley_cw(0.3, 0.1, 0.0625, 0.14879);
  const double c2 = michell_wigley_cw(0.3, 0.2, 0.0625, 0.14879);
  EXPECT_NEAR(c2 / c1, 4.0, 1e-12);
}

TEST(MichellWigley, ResistanceScalesWithDensityAndIsFroudeScaled) {
  // At a fixed Froude number, R_w / (rho g L^3) (geometric similarity) is independent of L.
  const double fn = 0.35;
  const auto r_at = [fn](double scale) {
    const double l = kL * scale;
    const auto y = [scale](double x, double z) {
      return scale * wigley_half_breadth(x / scale, z / scale);
    };
    return michell_wave_resistance_n(y, l, kT * scale, fn * std::sqrt(kG * l), kG, kRho);
  };
  const double r1 = r_at(1.0), r2 = r_at(0.05);
  EXPECT_NEAR(r2 / r1, std::pow(0.05, 3), 1e-9 * std::pow(0.05, 3));
  const double u = fn * std::sqrt(kG * kL);
  EXPECT_NEAR(michell_wave_resistance_n(wigley_half_breadth, kL, kT, u, kG, 1025.0) / r1, 1.025,
              1e-12);
}

TEST(MichellWigley, BadInputThrows) {
  EXPECT_THROW(michell_wigley_cw(0.0, 0.1, 0.0625, 0.14879), InputError);
  EXPECT_THROW(michell_wigley_cw(0.3, -0.1, 0.0625, 0.14879), InputError);
  EXPECT_THROW(michell_wigley_cw(0.3, 0.1, 0.0625, NAN), InputError);
  MichellOptions bad;
  bad.lambda_max = 1.0;
  EXPECT_THROW(michell_wigley_cw(0.3, 0.1, 0.0625, 0.14879, bad), InputError);
  bad = {};
  bad.x_points = 1;
  EXPECT_THROW(michell_wave_resistance_n(wigley_half_breadth, kL, kT, 5.0, kG, kRho, bad),
               InputError);
  EXPECT_THROW(michell_wave_resistance_n(wigley_half_breadth, kL, kT, 0.0, kG, kRho), InputError);
  try {
    michell_wave_resistance_n([](double, double) { return NAN; }, kL, kT, 5.0, kG, kRho);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "Michell wave resistance");
    EXPECT_EQ(e.expected(), "a finite half-breadth");
  }
}

}  // namespace
}  // namespace dissel
