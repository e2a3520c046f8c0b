// Hydrostatics against closed forms: box barge (exact, including the wall-sided GZ formula
// and the heel from an off-centre weight), invariance under rigid motion, exact derivatives.
#include "dissel/geometry/hydrostatics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dissel/core/error.h"
#include "support/test_meshes.h"
#include "support/test_util.h"

namespace dissel {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Water kWater{1025.0, 1.19e-6, 9.81};

TEST(Hydrostatics, BoxBargeUprightIsExact) {
  const double L = 80.0, B = 12.0, D = 8.0, T = 3.5;
  const TriangleMesh box = test::make_box(L, B, D, 3);
  const Hydrostatics h = compute_hydrostatics(box, kWater, {T, 0.0, 0.0, L / 2}, L);
  EXPECT_NEAR(h.volume_m3, L * B * T, 1e-9 * L * B * T);
  EXPECT_NEAR(h.displacement_kg, kWater.density_kg_m3 * L * B * T, 1e-6);
  EXPECT_NEAR(h.waterplane_area_m2, L * B, 1e-9);
  EXPECT_NEAR(h.wetted_area_m2, L * B + 2 * (L + B) * T, 1e-9);
  EXPECT_NEAR(h.centre_of_buoyancy_m.x(), L / 2, 1e-9);
  EXPECT_NEAR(h.centre_of_buoyancy_m.y(), 0.0, 1e-9);
  EXPECT_NEAR(h.centre_of_buoyancy_m.z(), T / 2, 1e-9);
  EXPECT_NEAR(h.centre_of_flotation_m.x(), L / 2, 1e-9);
  EXPECT_NEAR(h.bm_transverse_m, B * B / (12 * T), 1e-9);
  EXPECT_NEAR(h.bm_longitudinal_m, L * L / (12 * T), 1e-7);
  EXPECT_NEAR(h.km_transverse_m, T / 2 + B * B / (12 * T), 1e-9);
  EXPECT_NEAR(h.draft_aft_m, T, 1e-12);
  EXPECT_NEAR(h.draft_forward_m, T, 1e-12);
}

TEST(Hydrostatics, BoxBargeHeeledKeepsVolumeAndMovesBuoyancyExactly) {
  // Heeled about the waterline centre, a wall-sided box keeps its volume, and B moves by the
  // wedge transfer: in the hull frame, TCB = -(B^2 tan(phi))/(12 T) (to starboard).
  const double L = 50.0, B = 10.0, D = 10.0, T = 4.0, phi = 0.2;
  const TriangleMesh box = test::make_box(L, B, D, 2);
  const Hydrostatics h = compute_hydrostatics(box, kWater, {T, phi, 0.0, L / 2}, L);
  const double tan_phi = std::tan(phi);
  EXPECT_NEAR(h.volume_m3, L * B * T, 1e-8);
  EXPECT_NEAR(h.centre_of_buoyancy_m.y(), -B * B * tan_phi / (12 * T), 1e-9);
  EXPECT_NEAR(h.centre_of_buoyancy_m.z(), T / 2 + B * B * tan_phi * tan_phi / (24 * T), 1e-9);
}

TEST(Hydrostatics, BoxBargeGzFollowsTheWallSidedFormula) {
  const double L = 60.0, B = 12.0, D = 9.0, T = 4.0, KG = 4.2;
  const TriangleMesh box = test::make_box(L, B, D, 2);
  const double mass = kWater.density_kg_m3 * L * B * T;
  const double bm = B * B / (12 * T), gm = T / 2 + bm - KG;
  // Wall-sided while neither the deck edge nor the bilge reaches the water.
  const double phi_max = std::atan(std::min(2 * (D - T), 2 * T) / B);
  std::vector<double> heels;
  for (double deg = -30; deg <= 30; deg += 5) heels.push_back(deg * kPi / 180);
  const auto curve = gz_curve(box, kWater, mass, {L / 2, 0.0, KG}, L / 2, heels, "box");
  ASSERT_EQ(curve.size(), heels.size());
  for (const GzPoint& p : curve) {
    ASSERT_LT(std::abs(p.heel_rad), phi_max);
    ASSERT_TRUE(p.converged) << "heel " << p.heel_rad;
    const double t = std::tan(p.heel_rad);
    const double exact = std::sin(p.heel_rad) * (gm + 0.5 * bm * t * t);
    EXPECT_NEAR(p.gz_m, exact, 1e-7) << "heel " << p.heel_rad * 180 / kPi << " deg";
    EXPECT_NEAR(p.trim_rad, 0.0, 1e-9);
  }
}

TEST(Hydrostatics, OffCentreWeightHeelsTheBoxAsTheWallSidedCubicSays) {
  // With the centre of gravity moved t_G to port, the box heels to port until
  // tan(phi) (GM + BM tan^2(phi) / 2) = -t_G.
  const double L = 40.0, B = 10.0, D = 8.0, T = 3.0, KG = 3.5, tG = 0.4;
  const TriangleMesh box = test::make_box(L, B, D, 2);
  const double mass = kWater.density_kg_m3 * L * B * T;
  const Equilibrium eq = solve_equilibrium(box, kWater, mass, {L / 2, tG, KG}, L / 2, L, "box");
  ASSERT_TRUE(eq.summary.converged) << eq.summary.message;
  const double bm = B * B / (12 * T), gm = T / 2 + bm - KG;
  double t = -tG / gm;  // Newton on the cubic for tan(phi)
  for (int i = 0; i < 50; ++i) t -= (t * (gm + 0.5 * bm * t * t) + tG) / (gm + 1.5 * bm * t * t);
  EXPECT_NEAR(eq.heel_rad, std::atan(t), 1e-9);
  EXPECT_NEAR(eq.trim_rad, 0.0, 1e-9);
  EXPECT_NEAR(eq.hydrostatics.volume_m3, L * B * T, 1e-6);
}

TEST(Hydrostatics, LongitudinalCgOffsetTrimsTheBoxAsTheTrapezoidSays) {
  // A trimmed box floats on a trapezoid profile. For drafts Ta, Tf the hull-frame LCB is
  // L (Ta + 2 Tf) / (3 (Ta + Tf)) and the vertical through B must pass through G.
  const double L = 40.0, B = 8.0, D = 10.0, T = 4.0, KG = 4.0;
  const TriangleMesh box = test::make_box(L, B, D, 2);
  const double mass = kWater.density_kg_m3 * L * B * T;
  const Eigen::Vector3d cog(L / 2 + 0.8, 0.0, KG);
  const Equilibrium eq = solve_equilibrium(box, kWater, mass, cog, L / 2, L, "box");
  ASSERT_TRUE(eq.summary.converged) << eq.summary.message;
  EXPECT_GT(eq.trim_rad, 0.0);  // bow down for a forward centre of gravity
  const double ta = eq.hydrostatics.draft_aft_m, tf = eq.hydrostatics.draft_forward_m;
  EXPECT_NEAR(0.5 * (ta + tf) * L * B, L * B * T, 1e-6);
  const Eigen::Vector3d b = eq.hydrostatics.centre_of_buoyancy_m;
  EXPECT_NEAR(b.x(), L * (ta + 2 * tf) / (3 * (ta + tf)), 1e-8);
  // G - B is vertical in the earth frame: its earth x component, cos(trim) x + sin(trim) z,
  // vanishes.
  const Eigen::Vector3d gb = cog - b;
  EXPECT_NEAR(gb.x() * std::cos(eq.trim_rad) + gb.z() * std::sin(eq.trim_rad), 0.0, 1e-8);
}

TEST(Hydrostatics, RigidMotionOfTheMeshLeavesTheIntegralsUnchanged) {
  // Moving the mesh by Q and the placement by Q^-1 is the same physical configuration.
  const TriangleMesh box = test::make_box(30.0, 7.0, 5.0, 4);
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> angle(-0.4, 0.4), offset(-20.0, 20.0);
  SCOPED_TRACE("seed 20261213");
  for (int trial = 0; trial < 10; ++trial) {
    const Matrix3<double> q_rot = rotation_from_euler(angle(rng), angle(rng), 3 * angle(rng));
    const Eigen::Vector3d q_shift(offset(rng), offset(rng), offset(rng));
    TriangleMesh moved = box;
    for (auto& v : moved.vertices) v = q_rot * v + q_shift;
    const Placement<double> p = placement_at_draft<double>(2.0 + 0.1 * trial, angle(rng),
                                                           0.2 * angle(rng), 15.0);
    Placement<double> p_moved;
    p_moved.rotation = p.rotation * q_rot.transpose();
    p_moved.translation = p.translation - p_moved.rotation * q_shift;
    const auto a = integrate_submerged(box, p);
    const auto b = integrate_submerged(moved, p_moved);
    EXPECT_NEAR(a.volume, b.volume, 1e-9 * a.volume);
    EXPECT_NEAR(a.wetted_area, b.wetted_area, 1e-9 * a.wetted_area);
    EXPECT_NEAR(a.waterplane_area, b.waterplane_area, 1e-9 * a.waterplane_area);
    EXPECT_NEAR((a.centre_of_buoyancy() - b.centre_of_buoyancy()).norm(), 0.0, 1e-9);
  }
}

TEST(Hydrostatics, JetDerivativesMatchTheClosedFormsAndFiniteDifferences) {
  // The draft moves the hull along its own z axis, whose earth-vertical component is
  // cos(heel) cos(trim): dV/d(draft) is that times the waterplane area, exactly. The other
  // derivatives are checked against central differences.
  const TriangleMesh box = test::make_box(30.0, 7.0, 5.0, 3);
  using J = ceres::Jet<double, 3>;
  const double draft = 2.2, heel = 0.15, trim = 0.03;
  const auto pj = placement_at_draft<J>(J(draft, 0), J(heel, 1), J(trim, 2), 15.0);
  const auto sj = integrate_submerged(box, pj);
  const auto s = integrate_submerged(box, placement_at_draft<double>(draft, heel, trim, 15.0));
  EXPECT_NEAR(sj.volume.v[0], s.waterplane_area * std::cos(heel) * std::cos(trim),
              1e-9 * s.waterplane_area);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    double x[3] = {draft, heel, trim}, y[3] = {draft, heel, trim};
    x[k] += h, y[k] -= h;
    const auto sp = integrate_submerged(box, placement_at_draft<double>(x[0], x[1], x[2], 15.0));
    const auto sm = integrate_submerged(box, placement_at_draft<double>(y[0], y[1], y[2], 15.0));
    EXPECT_NEAR(sj.volume.v[k], (sp.volume - sm.volume) / (2 * h), 1e-4) << "variable " << k;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(sj.volume_moment(c).v[k],
                  (sp.volume_moment(c) - sm.volume_moment(c)) / (2 * h), 1e-3)
          << "moment " << c << " variable " << k;
  }
}

TEST(Hydrostatics, DraftForVolumeInvertsTheVolumeCurve) {
  const TriangleMesh box = test::make_box(20.0, 5.0, 4.0);
  EXPECT_NEAR(draft_for_volume(box, 20.0 * 5.0 * 1.7, 10.0, "box"), 1.7, 1e-10);
  EXPECT_THROW(draft_for_volume(box, 20.0 * 5.0 * 4.1, 10.0, "box"), InputError);
}

}  // namespace
}  // namespace dissel
