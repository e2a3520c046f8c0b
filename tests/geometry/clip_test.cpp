// The explicit wetted surface: consistent with the integrals, exact along the waterline,
// and the same for the calm plane written as a general surface.
#include "dissel/geometry/clip.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dissel/geometry/submerged.h"
#include "support/test_meshes.h"

namespace dissel {
namespace {

double loop_area_earth(const std::vector<Eigen::Vector3d>& loop, const Placement<double>& p) {
  double twice = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector3d a = p.to_earth(loop[i]), b = p.to_earth(loop[(i + 1) % loop.size()]);
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

double volume_from_facets(const WettedSurface& w, const Placement<double>& p) {
  // Divergence theorem with F = (0, 0, z): the cap at z = 0 contributes nothing.
  double v = 0.0;
  for (const auto& f : w.facets) {
    const Eigen::Vector3d n = p.rotation * f.normal;
    v += f.area_m2 * n.z() * p.to_earth(f.centroid_m).z();
  }
  return v;
}

TEST(Clip, UprightBoxHasOneRectangularWaterline) {
  const double L = 40.0, B = 8.0, D = 6.0, T = 2.5;
  const TriangleMesh box = test::make_box(L, B, D, 4);
  const auto p = placement_at_draft<double>(T, 0.0, 0.0, L / 2);
  const WettedSurface w = clip_below_plane(box, p);
  EXPECT_NEAR(w.wetted_area_m2(), L * B + 2 * (L + B) * T, 1e-9);
  ASSERT_EQ(w.waterline_loops.size(), 1u);
  // Counter-clockwise seen from above, enclosing the waterplane.
  EXPECT_NEAR(loop_area_earth(w.waterline_loops[0], p), L * B, 1e-9);
  for (const auto& q : w.waterline_loops[0]) EXPECT_NEAR(q.z(), T, 1e-12);
  EXPECT_NEAR(volume_from_facets(w, p), L * B * T, 1e-9);
}

TEST(Clip, InclinedBoxAgreesWithTheIntegrals) {
  const TriangleMesh box = test::make_box(30.0, 6.0, 5.0, 5);
  for (double heel : {0.1, 0.4, 0.9}) {
    const auto p = placement_at_draft<double>(2.0, heel, 0.05, 15.0);
    const WettedSurface w = clip_below_plane(box, p);
    const auto s = integrate_submerged(box, p);
    EXPECT_NEAR(w.wetted_area_m2(), s.wetted_area, 1e-9 * s.wetted_area) << "heel " << heel;
    EXPECT_NEAR(volume_from_facets(w, p), s.volume, 1e-9 * s.volume);
    ASSERT_EQ(w.waterline_loops.size(), 1u);
    EXPECT_NEAR(loop_area_earth(w.waterline_loops[0], p), s.waterplane_area,
                1e-9 * s.waterplane_area);
    for (const auto& q : w.waterline_loops[0]) EXPECT_NEAR(p.to_earth(q).z(), 0.0, 1e-9);
  }
}

TEST(Clip, ConstantElevationIsTheCalmPlaneRaised) {
  const TriangleMesh box = test::make_box(30.0, 6.0, 5.0, 3);
  const auto p = placement_at_draft<double>(2.0, 0.2, 0.02, 15.0);
  const double c = 0.7;
  const WettedSurface raised = clip_below_surface(box, p, [c](double, double) { return c; });
  Placement<double> lowered = p;
  lowered.translation.z() -= c;
  const WettedSurface plane = clip_below_plane(box, lowered);
  EXPECT_NEAR(raised.wetted_area_m2(), plane.wetted_area_m2(), 1e-8);
  ASSERT_EQ(raised.facets.size(), plane.facets.size());
}

TEST(Clip, TiltedPlaneSurfaceEqualsTheRotatedCalmPlane) {
  // eta = x tan(a) is the calm plane of an earth frame pitched by a.
  const TriangleMesh box = test::make_box(30.0, 6.0, 5.0, 3);
  const auto p = placement_at_draft<double>(2.0, 0.1, 0.0, 15.0);
  const double a = 0.03;
  const WettedSurface tilted =
      clip_below_surface(box, p, [a](double x, double) { return x * std::tan(a); });
  Placement<double> rotated;
  const Matrix3<double> q = rotation_from_euler(0.0, a, 0.0);
  rotated.rotation = q * p.rotation;
  rotated.translation = q * p.translation;
  const WettedSurface plane = clip_below_plane(box, rotated);
  EXPECT_NEAR(tilted.wetted_area_m2(), plane.wetted_area_m2(), 1e-7);
}

TEST(Clip, WaveSurfaceCrossingsLieOnTheSurface) {
  const TriangleMesh box = test::make_box(60.0, 10.0, 8.0, 24);
  const auto p = placement_at_draft<double>(4.0, 0.05, 0.0, 30.0);
  const double k = 2 * 3.14159265358979 / 25.0, amplitude = 1.2;
  const SurfaceElevation eta = [=](double x, double y) {
    return amplitude * std::cos(k * x + 0.3 * k * y);
  };
  const WettedSurface w = clip_below_surface(box, p, eta, 1e-10);
  ASSERT_FALSE(w.waterline_loops.empty());
  int points = 0;
  for (const auto& loop : w.waterline_loops)
    for (const auto& q : loop) {
      const Eigen::Vector3d e = p.to_earth(q);
      EXPECT_NEAR(e.z(), eta(e.x(), e.y()), 1e-9);
      ++points;
    }
  EXPECT_GT(points, 16);
  // Every wet facet lies below the surface (checked at its centroid), up to the sag of the
  // surface over one facet, amplitude k^2 h^2 / 8, since the cut inside a facet is straight.
  for (const auto& f : w.facets) {
    const Eigen::Vector3d c = p.to_earth(f.centroid_m);
    double h = 0.0;
    for (int i = 0; i < 3; ++i) h = std::max(h, (f.vertices[i] - f.vertices[(i + 1) % 3]).norm());
    EXPECT_LE(c.z(), eta(c.x(), c.y()) + amplitude * k * k * h * h / 8 + 1e-9);
  }
}

}  // namespace
}  // namespace dissel
