#include "dissel/hydro/friction.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dissel/core/error.h"

namespace dissel {
namespace {

TEST(Ittc57, CoefficientAtPowersOfTen) {
  // log10 Re - 2 is an integer there: C_F = 0.075 / 5^2 and 0.075 / 7^2.
  EXPECT_NEAR(ittc57_friction_coefficient(1e7), 0.075 / 25.0, 1e-15);
  EXPECT_NEAR(ittc57_friction_coefficient(1e7), 3.0e-3, 1e-15);
  EXPECT_NEAR(ittc57_friction_coefficient(1e9), 0.075 / 49.0, 1e-15);
  EXPECT_NEAR(ittc57_friction_coefficient(1e9), 1.5306122449e-3, 1e-13);
}

TEST(Ittc57, CoefficientFallsWithReynolds) {
  double previous = ittc57_friction_coefficient(1e5);
  for (double re = 2e5; re < 1e10; re *= 2.0) {
    const double cf = ittc57_friction_coefficient(re);
    EXPECT_LT(cf, previous) << re;
    previous = cf;
  }
}

TEST(Ittc57, BadReynoldsThrows) {
  EXPECT_THROW(ittc57_friction_coefficient(100.0), InputError);
  EXPECT_THROW(ittc57_friction_coefficient(-1e6), InputError);
  EXPECT_THROW(ittc57_friction_coefficient(NAN), InputError);
  EXPECT_THROW(ittc57_friction_coefficient(INFINITY), InputError);
  try {
    ittc57_friction_coefficient(50.0);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "ITTC-1957 friction line");
    EXPECT_EQ(e.location(), "reynolds");
    EXPECT_EQ(e.found(), "50");
  }
}

TEST(Ittc57, ResistanceAtReynolds1e7) {
  // U = 2 m/s, L = 5 m, nu = 1e-6 m^2/s: Re = 1e7, C_F = 0.003. With rho = 1000, S = 3 m^2,
  // k = 0.2: R = 1.2 * 0.003 * 0.5 * 1000 * 4 * 3 = 21.6 N.
  Water water;
  water.density_kg_m3 = 1000.0;
  water.kinematic_viscosity_m2_s = 1e-6;
  EXPECT_NEAR(friction_resistance_n(water, 2.0, 5.0, 3.0, 0.2), 21.6, 1e-12);
  EXPECT_NEAR(friction_resistance_n(water, 2.0, 5.0, 3.0, 0.0), 18.0, 1e-12);
}

TEST(Ittc57, ResistanceAtReynolds1e9InSeaWater) {
  // Sea water at 15 degC (ITTC): nu = 1.1883e-6, rho = 1026. U L = 1188.3 m^2/s gives
  // Re = 1e9 exactly (U = 7.5 m/s, L = 158.44 m), C_F = 0.075 / 49.
  const Water sea;  // the defaults are ITTC sea water at 15 degC
  const double u = 7.5, l = 1188.3 / 7.5, s = 5000.0, k = 0.15;
  const double expected = 1.15 * (0.075 / 49.0) * 0.5 * 1026.0 * u * u * s;
  EXPECT_NEAR(friction_resistance_n(sea, u, l, s, k), expected, 1e-9 * expected);
}

TEST(Ittc57, ResistanceScaling) {
  const Water sea;
  const double r = friction_resistance_n(sea, 5.0, 100.0, 2000.0, 0.1);
  // Linear in S, in (1 + k) and in rho at fixed nu.
  EXPECT_NEAR(friction_resistance_n(sea, 5.0, 100.0, 6000.0, 0.1) / r, 3.0, 1e-12);
  EXPECT_NEAR(friction_resistance_n(sea, 5.0, 100.0, 2000.0, 1.2) / r, 2.2 / 1.1, 1e-12);
  Water heavy = sea;
  heavy.density_kg_m3 *= 1.5;
  EXPECT_NEAR(friction_resistance_n(heavy, 5.0, 100.0, 2000.0, 0.1) / r, 1.5, 1e-12);
  // Doubling U doubles Re: R grows by 4 C_F(2 Re) / C_F(Re), a little less than 4.
  const double re = 5.0 * 100.0 / sea.kinematic_viscosity_m2_s;
  const double ratio =
      4.0 * ittc57_friction_coefficient(2.0 * re) / ittc57_friction_coefficient(re);
  EXPECT_NEAR(friction_resistance_n(sea, 10.0, 100.0, 2000.0, 0.1) / r, ratio, 1e-12);
  EXPECT_LT(ratio, 4.0);
  // Depends on U and nu only through Re and on U^2: halving nu is doubling L.
  Water thin = sea;
  thin.kinematic_viscosity_m2_s *= 0.5;
  EXPECT_NEAR(friction_resistance_n(thin, 5.0, 100.0, 2000.0, 0.1),
              friction_resistance_n(sea, 5.0, 200.0, 2000.0, 0.1), 1e-9 * r);
}

TEST(Ittc57, BadResistanceInputThrows) {
  const Water sea;
  EXPECT_THROW(friction_resistance_n(sea, 0.0, 100.0, 2000.0, 0.1), InputError);
  EXPECT_THROW(friction_resistance_n(sea, 5.0, -1.0, 2000.0, 0.1), InputError);
  EXPECT_THROW(friction_resistance_n(sea, 5.0, 100.0, -1.0, 0.1), InputError);
  EXPECT_THROW(friction_resistance_n(sea, 5.0, 100.0, 2000.0, -1.0), InputError);
  Water no_viscosity = sea;
  no_viscosity.kinematic_viscosity_m2_s = 0.0;
  EXPECT_THROW(friction_resistance_n(no_viscosity, 5.0, 100.0, 2000.0, 0.1), InputError);
  // Re = 1e-3 * 1e-2 / 1.1883e-6, about 8.4: below the line's range.
  EXPECT_THROW(friction_resistance_n(sea, 1e-3, 1e-2, 1.0, 0.0), InputError);
  try {
    friction_resistance_n(sea, 5.0, 100.0, 2000.0, -2.0);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "ITTC-1957 friction resistance");
    EXPECT_EQ(e.location(), "form_factor");
  }
}

}  // namespace
}  // namespace dissel
