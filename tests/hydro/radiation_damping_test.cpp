// The wave-radiation damping of hydro/radiation_damping.h (Haskind relation with the
// Froude-Krylov exciting force) against closed forms:
// - a box barge in heave at a finite frequency: on its flat bottom (the only face with a
//   vertical normal) the Froude-Krylov force of a wave from heading beta is
//   rho g e^{-kT} L B sinc(k L cos(beta) / 2) sinc(k B sin(beta) / 2), so the damping is a
//   one-dimensional integral over the heading, done here by its own quadrature;
// - the long-wave limit of any hull, B33 -> rho omega^3 A_wp^2 / (2 g): the energy radiated
//   by a pulsating surface source of strength A_wp w (docs/radiation-damping.md derives it
//   without the Haskind relation);
// - the symmetry of a hull that is symmetric about its centreplane: roll radiates waves that
//   are odd about it, heave and pitch even ones, so B_34 = B_45 = 0.
#include "dissel/hydro/radiation_damping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dissel/core/error.h"
#include "dissel/io/ship_file.h"
#include "support/hull_test_ships.h"
#include "support/test_meshes.h"

namespace dissel {
namespace {

constexpr double kPi = std::numbers::pi;

double sinc(double x) { return std::abs(x) < 1e-12 ? 1.0 : std::sin(x) / x; }

struct Barge {
  double length = 100, beam = 20, depth = 10, draft = 5;
  TriangleMesh mesh = test::make_box(100, 20, 10, 100, 20, 10);
  Placement<double> rest = placement_at_draft<double>(5.0, 0.0, 0.0, 50.0);
  Eigen::Vector3d centre{50.0, 0.0, 5.0};  // the centre of the waterplane
};

// B33 of the box from the closed-form bottom force, integrated over the heading by the
// midpoint rule on 20000 nodes.
double box_heave_damping(const Barge& b, const Water& w, double omega) {
  const double g = w.gravity_m_s2, rho = w.density_kg_m3, k = omega * omega / g;
  const int n = 20000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double beta = 2 * kPi * (i + 0.5) / n;
    const double x = rho * g * std::exp(-k * b.draft) * b.length * b.beam * sinc(0.5 * k * b.length * std::cos(beta)) *
                     sinc(0.5 * k * b.beam * std::sin(beta));
    sum += x * x;
  }
  return k * omega / (4 * kPi * rho * g * g) * sum * (2 * kPi / n);
}

TEST(RadiationDamping, BoxBargeHeaveMatchesTheClosedFormFroudeKrylovForce) {
  const Barge b;
  const Water w;
  // kL = 4 and kB = 0.8: the order of a ship at its heave natural period.
  for (double kl : {1.0, 4.0, 8.0}) {
    const double omega = std::sqrt(kl / b.length * w.gravity_m_s2);
    const Eigen::Matrix3d m = radiation_damping_froude_krylov(b.mesh, b.rest, b.centre, w, omega);
    const double expected = box_heave_damping(b, w, omega);
    EXPECT_NEAR(m(0, 0) / expected, 1.0, 1e-3) << "kL " << kl << ": " << m(0, 0) << " against " << expected;
    // The box is symmetric fore and aft about the centre: heave and pitch do not couple.
    EXPECT_LT(std::abs(m(0, 2)), 1e-9 * std::sqrt(m(0, 0) * m(2, 2)));
  }
}

TEST(RadiationDamping, HeaveTendsToThePulsatingSourceInLongWaves) {
  const Barge b;
  const Water w;
  const double area = b.length * b.beam, g = w.gravity_m_s2;
  for (double kl : {1e-3, 1e-2}) {
    const double omega = std::sqrt(kl / b.length * g);
    const Eigen::Matrix3d m = radiation_damping_froude_krylov(b.mesh, b.rest, b.centre, w, omega);
    const double source = w.density_kg_m3 * std::pow(omega, 3) * area * area / (2 * g);
    // The finite wavelength lowers it by O((kL)^2) and e^{-2kT}.
    EXPECT_NEAR(m(0, 0) / source, 1.0, 2.0 * kl) << "kL " << kl;
  }
}

TEST(RadiationDamping, RollDoesNotCoupleWithHeaveOrPitchOnTheSymmetric5514) {
  const Ship ship = test::load_hull_test_ship("5514.json");
  const double lpp = ship.particulars.length_pp_m;
  const Placement<double> rest = placement_at_draft<double>(ship.particulars.draft_m, 0.0, 0.0, 0.5 * lpp);
  const Eigen::Matrix3d m =
      radiation_damping_froude_krylov(ship.hull, rest, ship.centre_of_gravity_m, ship.water, 0.7);
  ASSERT_GT(m(0, 0), 0.0);
  ASSERT_GT(m(1, 1), 0.0);
  ASSERT_GT(m(2, 2), 0.0);
  EXPECT_LT(std::abs(m(0, 1)), 1e-9 * std::sqrt(m(0, 0) * m(1, 1)));
  EXPECT_LT(std::abs(m(1, 2)), 1e-9 * std::sqrt(m(1, 1) * m(2, 2)));
  // Heave and pitch do couple: the hull is not symmetric fore and aft.
  EXPECT_GT(std::abs(m(0, 2)), 1e-3 * std::sqrt(m(0, 0) * m(2, 2)));
}

// The automatic heading count (ceil(2 k R) + 32) is converged: 1024 headings give the same
// matrix to round-off, up to three times the 5514's heave natural frequency.
TEST(RadiationDamping, TheAutomaticHeadingRuleIsConverged) {
  const Ship ship = test::load_hull_test_ship("5514.json");
  const double lpp = ship.particulars.length_pp_m;
  const Placement<double> rest = placement_at_draft<double>(ship.particulars.draft_m, 0.0, 0.0, 0.5 * lpp);
  RadiationDampingOptions fine;
  fine.headings = 1024;
  for (double omega : {0.4, 0.7, 2.1}) {
    const Eigen::Matrix3d a = radiation_damping_froude_krylov(ship.hull, rest, ship.centre_of_gravity_m, ship.water, omega);
    const Eigen::Matrix3d b =
        radiation_damping_froude_krylov(ship.hull, rest, ship.centre_of_gravity_m, ship.water, omega, fine);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_LE(std::abs(a(i, j) - b(i, j)), 1e-9 * std::sqrt(b(i, i) * b(j, j)))
            << "omega " << omega << ", term " << i << j;
  }
}

TEST(RadiationDamping, RefusesAFrequencyThatIsNotPositive) {
  const Barge b;
  for (double omega : {0.0, -1.0, std::nan("")}) {
    EXPECT_THROW(radiation_damping_froude_krylov(b.mesh, b.rest, b.centre, Water{}, omega), InputError);
  }
}

}  // namespace
}  // namespace dissel
