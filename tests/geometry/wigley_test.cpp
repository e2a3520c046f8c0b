#include "dissel/geometry/wigley.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dissel/core/error.h"
#include "dissel/geometry/mesh.h"

namespace dissel {
namespace {

constexpr double kL = 100.0, kB = 10.0, kT = 6.25, kD = 10.0;

// The exact closed volume: (4/9) L B T below the waterline (C_B = 4/9) plus the
// wall-sided part above it, whose waterplane area is (2/3) L B.
double exact_volume(double L, double B, double T, double D) {
  return 4.0 / 9.0 * L * B * T + 2.0 / 3.0 * L * B * (D - T);
}

double half_breadth(double x, double z) {
  const double u = 2.0 * (x - kL / 2) / kL;
  const double v = (std::fmin(z, kT) - kT) / kT;
  return kB / 2 * (1 - u * u) * (1 - v * v);
}

TEST(Wigley, VolumeErrorFallsLikeTheSquareOfTheSpacing) {
  const double exact = exact_volume(kL, kB, kT, kD);
  // Halving both the station and the waterline spacing.
  const TriangleMesh coarse = make_wigley({kL, kB, kT, kD, 21, 8});
  const TriangleMesh fine = make_wigley({kL, kB, kT, kD, 41, 16});
  const TriangleMesh finer = make_wigley({kL, kB, kT, kD, 81, 32});
  const double e1 = exact - signed_volume(coarse);
  const double e2 = exact - signed_volume(fine);
  const double e3 = exact - signed_volume(finer);
  // Inscribed facets: the mesh is always a little smaller than the hull.
  EXPECT_GT(e1, 0.0);
  EXPECT_GT(e2, 0.0);
  EXPECT_GT(e3, 0.0);
  // Measured: relative errors 4.5e-3, 1.1e-3, 2.8e-4; ratios 3.9 and 4.0.
  EXPECT_LT(e1 / exact, 5e-3);
  EXPECT_NEAR(e1 / e2, 4.0, 0.3);
  EXPECT_NEAR(e2 / e3, 4.0, 0.2);
}

TEST(Wigley, DefaultResolutionIsWithinAFewPartsPerThousand) {
  const TriangleMesh mesh = make_wigley({kL, kB, kT, kD});
  const double exact = exact_volume(kL, kB, kT, kD);
  EXPECT_NEAR(signed_volume(mesh), exact, 1.2e-3 * exact);
}

TEST(Wigley, DeckAtTheWaterlineLeavesTheBareWigleyVolume) {
  const double exact = 4.0 / 9.0 * kL * kB * kT;
  const TriangleMesh mesh = make_wigley({kL, kB, kT, kT, 81, 32});
  EXPECT_NEAR(signed_volume(mesh), exact, 5e-4 * exact);
  EXPECT_DOUBLE_EQ(bounding_box(mesh).max.z(), kT);
}

TEST(Wigley, VerticesLieOnTheHullAndTheWaterlineIsAGridLevel) {
  const int stations = 21, waterlines = 9;
  const TriangleMesh mesh = make_wigley({kL, kB, kT, kD, stations, waterlines});
  int on_waterline = 0;
  int on_deck_centre_line = 0;
  for (const auto& p : mesh.vertices) {
    if (p.z() == kT) ++on_waterline;
    // Every vertex is on the side surface but the deck's centre-line points (the deck is
    // split on y = 0 so that starboard mirrors port), one at each interior station.
    if (p.y() == 0.0 && p.z() == kD && half_breadth(p.x(), p.z()) > 0.0) {
      ++on_deck_centre_line;
      continue;
    }
    EXPECT_NEAR(std::fabs(p.y()), half_breadth(p.x(), p.z()), 1e-12);
  }
  EXPECT_EQ(on_deck_centre_line, stations - 2);
  // Port and starboard at every interior station, one point at each knife edge.
  EXPECT_EQ(on_waterline, 2 * (stations - 2) + 2);
  const BoundingBox box = bounding_box(mesh);
  EXPECT_EQ(box.min, Eigen::Vector3d(0.0, -kB / 2, 0.0));
  EXPECT_EQ(box.max, Eigen::Vector3d(kL, kB / 2, kD));
}

TEST(Wigley, EndsAreKnifeEdges) {
  const TriangleMesh mesh = make_wigley({kL, kB, kT, kD, 11, 4});
  for (const auto& p : mesh.vertices) {
    if (p.x() == 0.0 || p.x() == kL) {
      EXPECT_EQ(p.y(), 0.0);
    }
  }
}

TEST(Wigley, RejectsInvalidParameters) {
  struct Case {
    WigleyParameters p;
    const char* field;
  };
  const Case cases[] = {
      {{-100.0, kB, kT, kD}, "length_m"},       {{0.0, kB, kT, kD}, "length_m"},
      {{std::nan(""), kB, kT, kD}, "length_m"}, {{kL, 0.0, kT, kD}, "beam_m"},
      {{kL, kB, -1.0, kD}, "draft_m"},          {{kL, kB, kT, INFINITY}, "depth_m"},
      {{kL, kB, kT, 5.0}, "depth_m"},           {{kL, kB, kT, kD, 2, 17}, "stations"},
      {{kL, kB, kT, kD, 41, 0}, "waterlines"},  {{kL, kB, kT, kD, 41, 1'000'000}, "waterlines"},
  };
  for (const Case& c : cases) {
    try {
      make_wigley(c.p);
      ADD_FAILURE() << c.field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "Wigley parameters");
      EXPECT_EQ(e.location(), c.field);
    }
  }
  try {
    make_wigley({kL, kB, kT, kD, 100'000, 100});  // every count allowed, the grid too large
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(e.expected().find("grid points"), std::string::npos);
  }
  try {
    make_wigley({-100.0, kB, kT, kD});
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "Wigley parameters: length_m: expected a positive length, found -100");
  }
}

}  // namespace
}  // namespace dissel
