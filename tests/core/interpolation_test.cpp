// core/interpolation.h against hand-computed values of a three-point table: inside each
// segment, on the knots, beyond both ends (extended along the end segments' slopes, or held),
// and the derivative through a Jet.
#include "dissel/core/interpolation.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace dissel
