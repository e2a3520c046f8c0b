// The panel method against closed forms: the flat-triangle influence against its own far
// field and derivatives, then the added mass of a sphere (1/2 rho V) and of a 6:1 prolate
// spheroid (Lamb's k1, k2, k'; methods.md) with the error under mesh refinement, for the
// direct (Green's identity) formulation, the default, and for Hess & Smith's source one.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>

#include "dissel/geometry/mesh.h"
#include "dissel/hydro/panel_method.h"
#include "support/test_bodies.h"
#include "support/test_meshes.h"

namespace dissel {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 1025.0;

const std::array<Eigen::Vector3d, 3> kTriangle = {Eigen::Vector3d(0.1, -0.2, 0.05),
                                                  Eigen::Vector3d(1.0, 0.1, -0.1),
                                                  Eigen::Vector3d(0.3, 0.8, 0.2)};

// The source formulation on the facets (as the double body solves it), with or without its
// self-term correction.
double solve_seconds(const TriangleMesh& mesh, PanelSolution& solution, bool corrected = true) {
  PanelOptions options;
  options.formulation = PanelFormulation::kSource;
  options.merge_coplanar_pairs = false;
  options.curvature_correction = corrected;
  const auto start = std::chrono::steady_clock::now();
  solution = solve_radiation(mesh, Eigen::Vector3d::Zero(), options);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(SourceTriangle, SelfInfluenceIsHalfOnTheNormalSide) {
  const Eigen::Vector3d c = (kTriangle[0] + kTriangle[1] + kTriangle[2]) / 3.0;
  const Eigen::Vector3d n =
      (kTriangle[1] - kTriangle[0]).cross(kTriangle[2] - kTriangle[0]).normalized();
  const SourceInfluence self = source_triangle_exact(kTriangle, c);
  EXPECT_NEAR(n.dot(self.velocity), 0.5, 1e-12);
  // Just off the plane, each side sees +-1/2 and the potential is continuous.
  const SourceInfluence above = source_triangle_exact(kTriangle, c + 1e-7 * n);
  const SourceInfluence below = source_triangle_exact(kTriangle, c - 1e-7 * n);
  EXPECT_NEAR(n.dot(above.velocity), 0.5, 1e-5);
  EXPECT_NEAR(n.dot(below.velocity), -0.5, 1e-5);
  EXPECT_NEAR(above.potential, self.potential, 1e-7);
  EXPECT_NEAR(below.potential, self.potential, 1e-7);
  EXPECT_LT(self.potential, 0.0);  // phi = -1/(4 pi) * integral of 1/r
}

TEST(SourceTriangle, VelocityIsTheGradientOfThePotential) {
  // Points near the panel (above, below, beside it in its plane, over an edge) exercise all
  // branches of the exact formula.
  const std::vector<Eigen::Vector3d> points = {
      {0.4, 0.2, 0.5}, {0.5, 0.3, -0.2}, {1.5, 1.0, 0.25}, {0.55, -0.05, 0.1}, {-0.5, 0.0, 0.1}};
  const double step = 1e-5;
  for (const auto& p : points) {
    const SourceInfluence at = source_triangle_exact(kTriangle, p);
    for (int d = 0; d < 3; ++d) {
      const Eigen::Vector3d e = step * Eigen::Vector3d::Unit(d);
      const double fd = (source_triangle_exact(kTriangle, p + e).potential -
                         source_triangle_exact(kTriangle, p - e).potential) /
                        (2.0 * step);
      EXPECT_NEAR(at.velocity[d], fd, 1e-7) << "point " << p.transpose() << " axis " << d;
    }
  }
}

TEST(SourceTriangle, FarFieldMatchesTheExactIntegral) {
  const Eigen::Vector3d c = (kTriangle[0] + kTriangle[1] + kTriangle[2]) / 3.0;
  const double diameter =
      std::max({(kTriangle[1] - kTriangle[0]).norm(), (kTriangle[2] - kTriangle[1]).norm(),
                (kTriangle[0] - kTriangle[2]).norm()});
  const double area = 0.5 * (kTriangle[1] - kTriangle[0]).cross(kTriangle[2] - kTriangle[0]).norm();
  double worst_at_switch = 0.0;
  for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.8, 0.5),
                                     Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(-1, 1, -1)}) {
    for (const double ratio : {kDefaultFarFieldRatio, 2.0 * kDefaultFarFieldRatio}) {
      const Eigen::Vector3d p = c + ratio * diameter * dir.normalized();
      const SourceInfluence exact = source_triangle_exact(kTriangle, p);
      const SourceInfluence far = source_triangle_far(kTriangle, p);
      const double dphi = std::abs(far.potential - exact.potential) / std::abs(exact.potential);
      const double du = (far.velocity - exact.velocity).norm() / exact.velocity.norm();
      if (ratio == kDefaultFarFieldRatio) worst_at_switch = std::max({worst_at_switch, dphi, du});
      EXPECT_LT(dphi, 1e-3) << "ratio " << ratio;
      EXPECT_LT(du, 1e-3) << "ratio " << ratio;
      // And the leading term is the point source of strength equal to the area.
      const double r = (p - c).norm();
      EXPECT_NEAR(exact.potential, -area / (4.0 * kPi * r), 0.02 * area / (4.0 * kPi * r));
    }
  }
  std::printf("far field vs exact at %.0f diameters: worst relative difference %.2e\n",
              kDefaultFarFieldRatio, worst_at_switch);
  EXPECT_LT(worst_at_switch, 1e-3);
}

TEST(TestBodies, MeshesAreClosedAndOutward) {
  for (TriangleMesh mesh :
       {test::make_icosphere(1.0, 2), test::make_prolate_spheroid(6.0, 1.0, 12, 8)}) {
    const double before = signed_volume(mesh);
    EXPECT_GT(before, 0.0);
    EXPECT_NO_THROW(validate_and_orient(mesh, "test body"));
    EXPECT_DOUBLE_EQ(signed_volume(mesh), before);  // not flipped
  }
  EXPECT_EQ(test::make_icosphere(1.0, 3).triangles.size(), 1280u);
  EXPECT_EQ(test::make_prolate_spheroid(6.0, 1.0, 40, 24).triangles.size(), 2u * 24u * 39u);
}

TEST(PanelMeanCurvature, SphereIsOneOverRadiusAndABoxIsFlat) {
  const double radius = 2.0;
  const TriangleMesh sphere = test::make_icosphere(radius, 3);
  const Eigen::VectorXd h = panel_mean_curvature(sphere, PanelOptions{}.feature_angle_rad);
  // Panel by panel within the irregularity of the icosphere; the total, Steiner's
  // (1/2) sum theta l, within the polyhedron's approximation of 4 pi R.
  EXPECT_NEAR(h.minCoeff() * radius, 1.0, 0.15);
  EXPECT_NEAR(h.maxCoeff() * radius, 1.0, 0.15);
  double total = 0.0;
  for (std::size_t k = 0; k < sphere.triangles.size(); ++k) {
    const auto& t = sphere.triangles[k];
    const Eigen::Vector3d& v0 = sphere.vertices[t[0]];
    total += h[k] * 0.5 * (sphere.vertices[t[1]] - v0).cross(sphere.vertices[t[2]] - v0).norm();
  }
  EXPECT_NEAR(total / (4.0 * kPi * radius), 1.0, 0.01);
  // The box's edges are corners (90 degrees), its face diagonals are flat: no correction.
  const TriangleMesh box = test::make_box(3.0, 1.0, 0.5, 4);
  EXPECT_LT(panel_mean_curvature(box, PanelOptions{}.feature_angle_rad).cwiseAbs().maxCoeff(),
            1e-12);
}

TEST(PanelAddedMass, SourceFormulationOnASphereConvergesToHalfTheDisplacedMass) {
  const double radius = 1.0;
  const double exact = 0.5 * kRho * 4.0 / 3.0 * kPi * radius * radius * radius;
  std::printf(
      "sphere, a = 1 m: panels | A11/(rho V/2) - 1 | spread of A11,A22,A33 | max |A_rot|"
      "/(m_a a^2) | max off-diag/m_a | asymmetry | solve s | plain Hess-Smith error\n");
  double previous_error = 1.0;
  for (int level = 1; level <= 3; ++level) {
    const TriangleMesh mesh = test::make_icosphere(radius, level);
    PanelSolution solution;
    const double seconds = solve_seconds(mesh, solution);
    const Eigen::Matrix<double, 6, 6> a = added_mass(mesh, solution, kRho);
    const double mean = a.diagonal().head<3>().mean();
    const double error = mean / exact - 1.0;
    const double spread =
        (a.diagonal().head<3>().maxCoeff() - a.diagonal().head<3>().minCoeff()) / exact;
    const double rotational = a.block<3, 3>(3, 3).cwiseAbs().maxCoeff() / (exact * radius * radius);
    Eigen::Matrix<double, 6, 6> off = a;
    for (int i = 0; i < 3; ++i) off(i, i) = 0.0;
    off.block<3, 3>(3, 3).setZero();  // judged separately above
    const double off_diagonal = off.cwiseAbs().maxCoeff() / exact;
    const double asymmetry = added_mass_asymmetry(mesh, solution);
    // The same mesh without the curvature correction, to show what it buys.
    PanelSolution plain;
    solve_seconds(mesh, plain, false);
    const double plain_error = added_mass(mesh, plain, kRho)(0, 0) / exact - 1.0;
    std::printf("  %5zu | %+.4f | %.1e | %.1e | %.1e | %.1e | %.3f | %+.4f\n",
                mesh.triangles.size(), error, spread, rotational, off_diagonal, asymmetry, seconds,
                plain_error);
    if (level == 3) {
      EXPECT_GT(std::abs(plain_error), 2.0 * std::abs(error));
    }
    EXPECT_LT(std::abs(error), previous_error) << "level " << level;
    previous_error = std::abs(error);
    EXPECT_LT(spread, 1e-3);
    EXPECT_LT(rotational, 1e-3);
    EXPECT_LT(off_diagonal, 1e-3);
    const Eigen::Matrix3d translational = a.topLeftCorner<3, 3>();
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(translational).eigenvalues()[0], 0.0);
  }
  EXPECT_LT(previous_error, 0.01);
}

TEST(PanelAddedMass, MovingTheReferencePointTransformsAsARigidBody) {
  // The velocity of the origin is u' + x0 x omega for motion (u', omega) about x0, so
  // kinetic-energy invariance gives A(x0) = P^T A(0) P with P = [[I, [x0]x], [0, I]]. The
  // discrete problem is linear in the right-hand sides, so this holds to round-off and
  // checks the rotational normals (x - x0) x n and the row/column layout.
  const TriangleMesh mesh = test::make_prolate_spheroid(3.0, 1.0, 12, 10);
  const Eigen::Vector3d x0(1.0, 0.2, -0.3);
  const Eigen::Matrix<double, 6, 6> a0 =
      added_mass(mesh, solve_radiation(mesh, Eigen::Vector3d::Zero()), kRho);
  const Eigen::Matrix<double, 6, 6> a1 = added_mass(mesh, solve_radiation(mesh, x0), kRho);
  Eigen::Matrix<double, 6, 6> p = Eigen::Matrix<double, 6, 6>::Identity();
  p.block<3, 3>(0, 3) << 0, -x0.z(), x0.y(), x0.z(), 0, -x0.x(), -x0.y(), x0.x(), 0;
  const Eigen::Matrix<double, 6, 6> expected = p.transpose() * a0 * p;
  EXPECT_LT((a1 - expected).norm(), 1e-9 * expected.norm());
  // Pitching (+y, bow down with z up) about a point x0 forward of the centre lifts the
  // centre at x0 * omega, so heave and pitch couple with A35 = +x0 A33 for a body that is
  // symmetric fore and aft.
  EXPECT_NEAR(a1(2, 4), x0.x() * a0(2, 2), 1e-6 * a0(2, 2));
}

TEST(PanelAddedMass, LambCoefficientsOfTheSixToOneSpheroid) {
  const test::SpheroidCoefficients k = test::lamb_coefficients(6.0, 1.0);
  EXPECT_NEAR(k.k1, 0.0452, 5e-5);
  EXPECT_NEAR(k.k2, 0.9171, 5e-5);
  EXPECT_NEAR(k.k_prime, 0.7623, 5e-5);
}

TEST(PanelAddedMass, SourceFormulationOnAProlateSpheroidMatchesLamb) {
  const double a = 6.0, b = 1.0;
  const test::SpheroidCoefficients k = test::lamb_coefficients(a, b);
  const double volume = 4.0 / 3.0 * kPi * a * b * b;
  const double inertia = volume * (a * a + b * b) / 5.0;
  struct Mesh {
    int stations, sectors;
  };
  std::printf(
      "spheroid a/b = 6: panels (stations x sectors) | k1 err | k2 err | k' err | "
      "Munk (A22-A11) err | asymmetry | solve s | plain k1, k2, k' err\n");
  double previous_worst = 1.0, worst = 1.0;
  for (const Mesh m : {Mesh{16, 12}, Mesh{24, 16}, Mesh{32, 20}, Mesh{40, 24}}) {
    const TriangleMesh mesh = test::make_prolate_spheroid(a, b, m.stations, m.sectors);
    PanelSolution solution;
    const double seconds = solve_seconds(mesh, solution);
    const Eigen::Matrix<double, 6, 6> am = added_mass(mesh, solution, kRho);
    const double k1 = am(0, 0) / (kRho * volume);
    const double k2 = am(1, 1) / (kRho * volume);
    const double k3 = am(2, 2) / (kRho * volume);
    const double k_yaw = am(5, 5) / (kRho * inertia);
    const double k_pitch = am(4, 4) / (kRho * inertia);
    const double munk = (am(1, 1) - am(0, 0)) / (kRho * volume * (k.k2 - k.k1)) - 1.0;
    const double e1 = k1 / k.k1 - 1.0, e2 = k2 / k.k2 - 1.0, e6 = k_yaw / k.k_prime - 1.0;
    PanelSolution plain;
    solve_seconds(mesh, plain, false);
    const Eigen::Matrix<double, 6, 6> ap = added_mass(mesh, plain, kRho);
    std::printf(
        "  %5zu (%2d x %2d) | %+.4f | %+.4f | %+.4f | %+.4f | %.1e | %.3f | %+.4f %+.4f %+.4f\n",
        mesh.triangles.size(), m.stations, m.sectors, e1, e2, e6, munk,
        added_mass_asymmetry(mesh, solution), seconds, ap(0, 0) / (kRho * volume) / k.k1 - 1.0,
        ap(1, 1) / (kRho * volume) / k.k2 - 1.0, ap(5, 5) / (kRho * inertia) / k.k_prime - 1.0);
    worst = std::max({std::abs(e1), std::abs(e2), std::abs(e6)});
    EXPECT_LT(worst, previous_worst) << mesh.triangles.size() << " panels";
    previous_worst = worst;
    // Axisymmetry: sway = heave, pitch = yaw, roll adds nothing.
    EXPECT_NEAR(k3, k2, 2e-3 * k.k2);
    EXPECT_NEAR(k_pitch, k_yaw, 2e-3 * k.k_prime);
    EXPECT_LT(std::abs(am(3, 3)), 1e-3 * kRho * inertia);
    if (mesh.triangles.size() <= 2000u && m.stations == 40) {
      EXPECT_LT(std::abs(e1), 0.02);
      EXPECT_LT(std::abs(e2), 0.02);
      EXPECT_LT(std::abs(e6), 0.02);
      EXPECT_LT(std::abs(munk), 0.02);
    }
  }
  EXPECT_LT(worst, 0.02);
}

// The observed order of convergence between two meshes of spacings h1 > h2.
double observed_order(double e1, double e2, double h1, double h2) {
  return std::log(std::abs(e1 / e2)) / std::log(h1 / h2);
}

Eigen::Matrix<double, 6, 6> direct_added_mass(const TriangleMesh& mesh, int* unknowns = nullptr,
                                              bool merge = true) {
  PanelOptions options;
  options.merge_coplanar_pairs = merge;
  const PanelSolution solution = solve_radiation(mesh, Eigen::Vector3d::Zero(), options);
  if (unknowns) *unknowns = solution.unknowns;
  return added_mass(mesh, solution, kRho);
}

// Green's identity with constant-strength flat panels converges at second order to the exact
// added mass: on the icosphere (h halves per level) the error falls four times per level,
// where the source formulation stalls at +0.5 % (docs/convergence.md).
TEST(PanelAddedMass, DirectFormulationOnTheIcosphereConvergesAtSecondOrder) {
  const double exact = 0.5 * kRho * 4.0 / 3.0 * kPi;
  std::vector<double> errors;
  for (int level = 1; level <= 3; ++level) {
    const TriangleMesh mesh = test::make_icosphere(1.0, level);
    int unknowns = 0;
    const Eigen::Matrix<double, 6, 6> a = direct_added_mass(mesh, &unknowns);
    EXPECT_EQ(unknowns, int(mesh.triangles.size()));  // no two facets of an icosphere are coplanar
    const double error = a(0, 0) / exact - 1.0;
    errors.push_back(error);
    std::printf("icosphere level %d, %zu panels: A11/(rho V/2) - 1 = %+.5f\n", level, mesh.triangles.size(), error);
    EXPECT_LT(error, 0.0);  // the inscribed mesh is a smaller body
    EXPECT_LT((a.diagonal().head<3>().maxCoeff() - a.diagonal().head<3>().minCoeff()), 1e-9 * exact);
    const double rotational = a.block<3, 3>(3, 3).cwiseAbs().maxCoeff();
    EXPECT_LT(rotational, 1e-3 * exact);
  }
  EXPECT_GT(observed_order(errors[0], errors[1], 2.0, 1.0), 1.9);
  EXPECT_GT(observed_order(errors[1], errors[2], 2.0, 1.0), 1.9);
  EXPECT_LT(std::abs(errors[2]), 0.006);
}

// The latitude-longitude sphere solved on its quadrilaterals (the coplanar pairs merged):
// second order, A11 within 0.11 % at 2048 panels (32 x 64; 45 x 90 = 4050 panels give
// -0.053 %, docs/convergence.md), and more accurate than the same facets solved as triangles.
TEST(PanelAddedMass, DirectFormulationOnSphereQuadsIsWithinATenthOfAPercent) {
  const double exact = 0.5 * kRho * 4.0 / 3.0 * kPi;
  const TriangleMesh coarse = test::make_uv_sphere(1.0, 16, 32);
  const TriangleMesh fine = test::make_uv_sphere(1.0, 32, 64);
  int coarse_unknowns = 0, fine_unknowns = 0, triangle_unknowns = 0;
  const double e_coarse = direct_added_mass(coarse, &coarse_unknowns)(0, 0) / exact - 1.0;
  const Eigen::Matrix<double, 6, 6> a = direct_added_mass(fine, &fine_unknowns);
  const double e_fine = a(0, 0) / exact - 1.0;
  const double e_triangles = direct_added_mass(fine, &triangle_unknowns, false)(0, 0) / exact - 1.0;
  std::printf("UV sphere: 512 quads %+.5f, 2048 quads %+.5f, the 3968 triangles of the latter %+.5f\n", e_coarse,
              e_fine, e_triangles);
  EXPECT_EQ(coarse_unknowns, 16 * 32);
  EXPECT_EQ(fine_unknowns, 32 * 64);
  EXPECT_EQ(triangle_unknowns, int(fine.triangles.size()));
  EXPECT_GT(observed_order(e_coarse, e_fine, 2.0, 1.0), 1.9);
  EXPECT_LT(std::abs(e_fine), 0.0011);
  EXPECT_LT(std::abs(e_fine), std::abs(e_triangles));
  // Axisymmetric about z: A11 = A22; A33 differs only by the mesh (poles on z).
  EXPECT_NEAR(a(1, 1), a(0, 0), 1e-9 * exact);
  EXPECT_NEAR(a(2, 2), a(0, 0), 2e-3 * exact);
}

// Lamb's coefficients of the 6:1 spheroid on the cosine-spaced quads: every error falls at
// second order, and k2 and k' are within 0.1 % at 2160 panels (60 x 36). k1, the surge of a
// slender body, follows the inscribed sections' missing volume (docs/convergence.md).
TEST(PanelAddedMass, DirectFormulationOnAProlateSpheroidConvergesToLamb) {
  const double a = 6.0, b = 1.0;
  const test::SpheroidCoefficients k = test::lamb_coefficients(a, b);
  const double volume = 4.0 / 3.0 * kPi * a * b * b;
  const double inertia = volume * (a * a + b * b) / 5.0;
  std::array<std::array<double, 3>, 2> e{};
  int m = 0;
  for (const int sectors : {18, 36}) {
    const TriangleMesh mesh = test::make_prolate_spheroid(a, b, 5 * sectors / 3, sectors);
    int unknowns = 0;
    const Eigen::Matrix<double, 6, 6> am = direct_added_mass(mesh, &unknowns);
    EXPECT_EQ(unknowns, (5 * sectors / 3) * sectors);
    e[m] = {am(0, 0) / (kRho * volume) / k.k1 - 1.0, am(1, 1) / (kRho * volume) / k.k2 - 1.0,
            am(5, 5) / (kRho * inertia) / k.k_prime - 1.0};
    std::printf("spheroid, %d panels: k1 %+.5f k2 %+.5f k' %+.5f\n", unknowns, e[m][0], e[m][1], e[m][2]);
    EXPECT_NEAR(am(2, 2), am(1, 1), 1e-3 * am(1, 1));
    ++m;
  }
  for (int c = 0; c < 3; ++c) EXPECT_GT(observed_order(e[0][c], e[1][c], 2.0, 1.0), 1.8) << "coefficient " << c;
  EXPECT_LT(std::abs(e[1][0]), 0.01);
  EXPECT_LT(std::abs(e[1][1]), 0.001);
  EXPECT_LT(std::abs(e[1][2]), 0.001);
}

// A box's twelve facets are its six faces: merged into six panels, not diagonal-crossing pairs.
TEST(PanelAddedMass, CoplanarPairsOfABoxMergeIntoItsFaces) {
  const TriangleMesh box = test::make_box(2.0, 1.0, 0.5);
  int unknowns = 0;
  const Eigen::Matrix<double, 6, 6> a = direct_added_mass(box, &unknowns);
  EXPECT_EQ(unknowns, 6);
  EXPECT_GT(a(0, 0), 0.0);
  // Thinner in z than in x: the box moving along its short side carries more fluid.
  EXPECT_GT(a(2, 2), a(1, 1));
  EXPECT_GT(a(1, 1), a(0, 0));
}

}  // namespace
}  // namespace dissel
