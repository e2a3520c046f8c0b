// The Wigley hull at its design draft against the analytic hydrostatics (methods.md):
// volume (4/9) L B T, waterplane area (2/3) L B, KB = (5/8) T above the keel,
// BM_T = I_T / V with I_T = (2/3)(8/105) L (B/2)^3... written out below; the mesh values
// converge to them as h^2.
#include <gtest/gtest.h>

#include <cmath>

#include "dissel/geometry/hydrostatics.h"
#include "dissel/geometry/wigley.h"

namespace dissel {
namespace {

struct Errors {
  double volume, waterplane, kb, bm;
};

Errors wigley_errors(int stations, int waterlines) {
  const double L = 100, B = 10, T = 6.25, D = 10;
  const TriangleMesh mesh = make_wigley({L, B, T, D, stations, waterlines});
  const Hydrostatics h = compute_hydrostatics(mesh, Water{}, {T, 0, 0, L / 2}, L);
  const double volume = 4.0 / 9.0 * L * B * T;
  const double waterplane = 2.0 / 3.0 * L * B;
  // KB: integral of z over the section area of y = (B/2)(1 - x^2)(1 - zeta^2) gives a
  // centroid at zeta = -3/8 T below the waterline, the same at every station.
  const double kb = T - 3.0 / 8.0 * T;
  // I_T = integral of (2/3) y_wl^3 dx with y_wl = (B/2)(1 - (2x/L)^2): (2/3)(B/2)^3 L (16/35).
  const double bm = 2.0 / 3.0 * std::pow(B / 2, 3) * L * 16.0 / 35.0 / volume;
  return {h.volume_m3 / volume - 1, h.waterplane_area_m2 / waterplane - 1,
          h.centre_of_buoyancy_m.z() / kb - 1, h.bm_transverse_m / bm - 1};
}

TEST(WigleyHydrostatics, ConvergesToTheAnalyticValuesAsHSquared) {
  const Errors coarse = wigley_errors(41, 17), fine = wigley_errors(81, 34);
  // The default mesh is already close.
  EXPECT_LT(std::abs(coarse.volume), 3e-3) << coarse.volume;
  EXPECT_LT(std::abs(coarse.waterplane), 1e-3) << coarse.waterplane;
  EXPECT_LT(std::abs(coarse.kb), 2e-3) << coarse.kb;
  EXPECT_LT(std::abs(coarse.bm), 3e-3) << coarse.bm;
  // Halving the spacing divides the error by about four.
  EXPECT_NEAR(coarse.volume / fine.volume, 4.0, 0.4);
  EXPECT_NEAR(coarse.waterplane / fine.waterplane, 4.0, 0.4);
  EXPECT_LT(std::abs(fine.bm), std::abs(coarse.bm) / 3.0);
}

}  // namespace
}  // namespace dissel
