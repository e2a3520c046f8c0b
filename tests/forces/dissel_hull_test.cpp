// The DiSSEL hull force (pressure integrated over the instantaneous wetted surface) against
// the closed forms that potential flow must reproduce: on a half-immersed 6:1 spheroid (its
// double body is the spheroid in unbounded fluid) steady translation gives no force
// (d'Alembert) and the Munk moment -(A22 - A11) u v; a turn adds the added-mass Coriolis
// force -A11 u r; and every term scales with the square of the speed. Then the parts that
// are ours: blocking-theory strip, friction, and derivatives through ceres::Jet.
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dissel/dynamics/model.h"
#include "dissel/forces/dissel_hull.h"
#include "dissel/io/ship_file.h"
#include "support/hull_test_ships.h"
#include "support/test_bodies.h"
#include "support/test_meshes.h"

namespace dissel {
namespace {

constexpr double kRho = 1025.0;

Ship spheroid_ship(double a, double b, int stations, int sectors) {
  Ship ship;
  ship.name = "spheroid";
  ship.source_file = "test spheroid";
  ship.water.density_kg_m3 = kRho;
  ship.hull = test::make_prolate_spheroid(a, b, stations, sectors);
  ship.particulars.length_pp_m = 2 * a;
  ship.mass_kg = kRho * 2.0 / 3.0 * std::numbers::pi * a * b * b;
  ship.radii_of_gyration_m = Eigen::Vector3d(0.4 * b, 0.25 * 2 * a, 0.25 * 2 * a);
  ship.forces.hull.model = "dissel";
  ship.forces.hull.dissel.lift = false;
  ship.forces.hull.dissel.friction = false;
  return ship;
}

template <typename T = double>
KinematicState<T> moving(double u, double v, double r) {
  KinematicState<T> k;
  k.velocity = Vector3<T>(T(u), T(v), T(0.0));
  k.angular_velocity = Vector3<T>(T(0.0), T(0.0), T(r));
  k.rotation = Matrix3<T>::Identity();
  k.speed = T(std::hypot(u, v));
  k.cog_earth = Vector3<T>::Zero();  // the spheroid's axis in the waterplane
  k.roll = T(0.0);
  return k;
}

class SpheroidHull : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ship_ = new Ship(spheroid_ship(6.0, 1.0, 32, 20));
    model_ = new DisselHullModel{build_dissel_hull(*ship_, Eigen::Vector3d::Zero(), Placement<double>{})};
    Ship raw = *ship_;
    raw.forces.hull.dissel.kirchhoff_anchor = false;
    raw_ = new DisselHullModel{build_dissel_hull(raw, Eigen::Vector3d::Zero(), Placement<double>{})};
  }
  static void TearDownTestSuite() {
    delete raw_;
    delete model_;
    delete ship_;
  }
  static Ship* ship_;
  static DisselHullModel* model_;  // Kirchhoff-anchored (the default)
  static DisselHullModel* raw_;    // the plain pressure integral
};
Ship* SpheroidHull::ship_ = nullptr;
DisselHullModel* SpheroidHull::model_ = nullptr;
DisselHullModel* SpheroidHull::raw_ = nullptr;

TEST_F(SpheroidHull, SteadyDriftGivesNoForceAndTheMunkMoment) {
  const Matrix6d a = model_->added_mass();
  const ModelParameters<double> params;
  const double speed = 5.0, scale = 0.5 * kRho * speed * speed * std::numbers::pi * 1.0 * 1.0;
  std::printf("drift deg | X/(q A) | Y/(q A) | N / Munk -(A22-A11) u v\n");
  for (double beta_deg : {2.0, 5.0, 10.0, 20.0}) {
    const double beta = beta_deg * std::numbers::pi / 180.0;
    const double u = speed * std::cos(beta), v = speed * std::sin(beta);
    const Wrench<double> w = raw_->evaluate_detailed(moving(u, v, 0.0), params);
    const double munk = -(a(1, 1) - a(0, 0)) * u * v;
    std::printf("  %5.1f | %+.4f | %+.4f | %.4f\n", beta_deg, w.force.x() / scale, w.force.y() / scale,
                w.moment.z() / munk);
    // d'Alembert: no horizontal force on the double body (q A with A the midship section).
    EXPECT_LT(std::abs(w.force.x()), 0.02 * scale);
    EXPECT_LT(std::abs(w.force.y()), 0.02 * scale);
    EXPECT_NEAR(w.moment.z() / munk, 1.0, 0.03);
  }
}

TEST_F(SpheroidHull, TurningGivesTheAddedMassCoriolisForce) {
  // Kirchhoff: F = -Omega x P, M = -Omega x L - V x P with (P, L) = A nu for steady motion.
  // About the centre of a fore-and-aft symmetric body: nu = (u, 0, 0, 0, 0, r) gives
  // Y = -A11 u r, and nu = (0, v, 0, 0, 0, r) gives X = A22 v r. The plain pressure integral
  // gets the second within 10 %; the first is a small difference of large terms on a slender
  // body, where the first-order panel error shows (docs/dissel-hull.md); the anchored model
  // gives both, and the two differ by the same wrench at any attitude.
  const Matrix6d a = model_->added_mass();
  const ModelParameters<double> params;
  const double u = 4.0, v = 4.0, r = 0.05;
  const Wrench<double> ur = model_->evaluate_detailed(moving(u, 0.0, r), params);
  const Wrench<double> vr = model_->evaluate_detailed(moving(0.0, v, r), params);
  const Wrench<double> vr_raw = raw_->evaluate_detailed(moving(0.0, v, r), params);
  const Wrench<double> ur_raw = raw_->evaluate_detailed(moving(u, 0.0, r), params);
  std::printf("turning, pressure integral: Y(u r) = %.1f N, X(v r) = %.1f N; Kirchhoff %.1f N, %.1f N\n",
              ur_raw.force.y(), vr_raw.force.x(), -a(0, 0) * u * r, a(1, 1) * v * r);
  EXPECT_NEAR(ur.force.y() / (-a(0, 0) * u * r), 1.0, 1e-9);
  EXPECT_NEAR(vr.force.x() / (a(1, 1) * v * r), 1.0, 1e-9);
  EXPECT_NEAR(vr_raw.force.x() / (a(1, 1) * v * r), 1.0, 0.10);
  // Heeled 10 degrees and sunk 0.1 m: the anchor moves the wrench by the same amount.
  auto heeled = [](KinematicState<double> k) {
    k.rotation = rotation_from_euler<double>(0.17, 0.0, 0.0);
    k.cog_earth = Eigen::Vector3d(0.0, 0.0, -0.1);
    k.roll = 0.17;
    return k;
  };
  const Vector6<double> shift_rest = ur.stacked() - ur_raw.stacked();
  const Vector6<double> shift_heeled = model_->evaluate_detailed(heeled(moving(u, 0.0, r)), params).stacked() -
                                       raw_->evaluate_detailed(heeled(moving(u, 0.0, r)), params).stacked();
  EXPECT_LT((shift_rest - shift_heeled).norm(), 1e-9 * shift_rest.norm() + 1e-9);
  EXPECT_GT((raw_->evaluate_detailed(heeled(moving(u, 0.0, r)), params).stacked() - ur_raw.stacked()).norm(),
            0.01 * ur_raw.stacked().norm());
}

TEST_F(SpheroidHull, TheAnchorReplacesThePressureIntegralOfTheRigidMotionsOfTheDoubleBodyOnly) {
  // Kirchhoff's momentum theorem holds for the motions in which the hull and its image above
  // the rigid lid move as one rigid body: surge, sway and yaw. In heave, roll and pitch the
  // image moves the other way. So (docs/dissel-hull.md, "Kirchhoff anchor"): the terms of the
  // steady wrench that mix an in-plane motion (u, v, r) with a vertical one (w, p, q) are the
  // pressure integral's own, the same with and without the anchor; the terms of two vertical
  // motions are left out (at the rest attitude the anchored wrench of (w, p, q) alone is
  // nothing); the in-plane ones are Kirchhoff's. Before, the anchor's Munk roll moment
  // w A22 v acted on a heeled, drifting hull as a restoring moment of the order of the
  // hydrostatic one and drove a roll-heave oscillation in fast turns (docs/forward-model.md).
  const ModelParameters<double> params;
  auto state = [](double u, double v, double w, double p, double q, double r) {
    KinematicState<double> k = moving(u, v, r);
    k.velocity.z() = w;
    k.angular_velocity = Eigen::Vector3d(p, q, r);
    return k;
  };
  // The wrench is a quadratic form in nu (no lift, no friction): its in-plane x vertical
  // cross terms are W(nu) - W(nu_h) - W(nu_v).
  auto cross_terms = [&](const DisselHullModel& m) {
    return Vector6<double>(m.evaluate_detailed(state(4.0, 1.0, 0.3, 0.02, 0.01, 0.05), params).stacked() -
                           m.evaluate_detailed(state(4.0, 1.0, 0.0, 0.0, 0.0, 0.05), params).stacked() -
                           m.evaluate_detailed(state(0.0, 0.0, 0.3, 0.02, 0.01, 0.0), params).stacked());
  };
  const Vector6<double> anchored = cross_terms(*model_), plain = cross_terms(*raw_);
  std::printf("in-plane x vertical terms: |anchored - plain| %.3g of |plain| %.3g N\n", (anchored - plain).norm(),
              plain.norm());
  EXPECT_GT(plain.norm(), 1.0);  // there are such terms (u w, v p, ...)
  EXPECT_LT((anchored - plain).norm(), 1e-9 * plain.norm());
  const Vector6<double> vertical = model_->evaluate_detailed(state(0.0, 0.0, 0.3, 0.02, 0.01, 0.0), params).stacked();
  const Vector6<double> vertical_plain = raw_->evaluate_detailed(state(0.0, 0.0, 0.3, 0.02, 0.01, 0.0), params).stacked();
  EXPECT_GT(vertical_plain.norm(), 1.0);
  EXPECT_LT(vertical.norm(), 1e-9 * vertical_plain.norm());
}

TEST_F(SpheroidHull, ForcesScaleWithTheSquareOfTheSpeed) {
  const ModelParameters<double> params;
  const Wrench<double> w1 = model_->evaluate_detailed(moving(2.0, 0.3, 0.02), params);
  const Wrench<double> w2 = model_->evaluate_detailed(moving(6.0, 0.9, 0.06), params);
  EXPECT_LT((w2.stacked() - 9.0 * w1.stacked()).norm(), 1e-9 * w2.stacked().norm());
}

TEST_F(SpheroidHull, BlockingStripRemovesTheLeewardBilgePressure) {
  // [BK3]-[BK4]: with c1 set, drift and a yaw rate give an effect strip of width
  // W = c1 |beta omega_turn| along the leeward bilge, of area about L W; its pressure force
  // is removed from the total.
  ModelParameters<double> params;
  params.hull_blocking_terms = 1;
  params.hull_blocking[0] = 40.0;  // m per rad^2/s
  const double beta = 0.15, r = 0.02, speed = 5.0;
  DisselHullBreakdown<double> bd;
  model_->evaluate_detailed(moving(speed * std::cos(beta), speed * std::sin(beta), r), params, &bd);
  const double width = 40.0 * std::abs(std::atan2(std::sin(beta), std::cos(beta)) * r);
  const double expected_area = model_->data->strip_length_m * width;
  std::printf("effect strip: width %.3f m, area %.3f m2 (L W = %.3f m2)\n", width, bd.effect_area_m2, expected_area);
  EXPECT_NEAR(bd.effect_area_m2 / expected_area, 1.0, 0.25);
  EXPECT_GT(bd.blocked.force.norm(), 0.0);
  // Without blocking constants nothing is removed.
  DisselHullBreakdown<double> none;
  model_->evaluate_detailed(moving(speed, 0.5, r), ModelParameters<double>{}, &none);
  EXPECT_EQ(none.effect_area_m2, 0.0);
}

TEST_F(SpheroidHull, JetDerivativesMatchFiniteDifferences) {
  using J = ceres::Jet<double, 3>;
  ModelParameters<J> params;
  params.hull_blocking_terms = 1;
  params.hull_blocking[0] = J(30.0, 2);
  KinematicState<J> k = moving<J>(4.0, 0.4, 0.03);
  k.velocity.x() = J(4.0, 0);
  k.velocity.y() = J(0.4, 1);
  const Wrench<J> w = model_->evaluate_detailed(k, params);
  auto value = [&](double u, double v, double c1) {
    ModelParameters<double> p;
    p.hull_blocking_terms = 1;
    p.hull_blocking[0] = c1;
    return model_->evaluate_detailed(moving(u, v, 0.03), p).stacked();
  };
  const double h = 1e-6;
  const Vector6<double> du = (value(4.0 + h, 0.4, 30.0) - value(4.0 - h, 0.4, 30.0)) / (2 * h);
  const Vector6<double> dv = (value(4.0, 0.4 + h, 30.0) - value(4.0, 0.4 - h, 30.0)) / (2 * h);
  const Vector6<double> dc = (value(4.0, 0.4, 30.0 + h) - value(4.0, 0.4, 30.0 - h)) / (2 * h);
  const Vector6<J> s = w.stacked();
  for (int i = 0; i < 6; ++i) {
    const double tol = 1e-5 * (std::abs(du[i]) + std::abs(dv[i]) + std::abs(dc[i])) + 1e-3;
    EXPECT_NEAR(s[i].v[0], du[i], tol) << "component " << i;
    EXPECT_NEAR(s[i].v[1], dv[i], tol) << "component " << i;
    EXPECT_NEAR(s[i].v[2], dc[i], tol) << "component " << i;
  }
}

// The half-immersed 6:1 spheroid of semi-axes 6 m and 1 m, with and without the lifting surface.
std::pair<DisselHullModel, DisselHullModel> spheroid_with_and_without_lift() {
  Ship ship = spheroid_ship(6.0, 1.0, 32, 20);
  ship.forces.hull.dissel.lift = true;
  DisselHullModel lifting{build_dissel_hull(ship, Eigen::Vector3d::Zero(), Placement<double>{})};
  ship.forces.hull.dissel.lift = false;
  DisselHullModel plain{build_dissel_hull(ship, Eigen::Vector3d::Zero(), Placement<double>{})};
  return {lifting, plain};
}

// Slender-wing lift (R. T. Jones 1946) on that spheroid's wetted half at speed u and sway v:
// the double-body planform is the ellipse of semi-axes 6 m and 1 m, A = 4b / (pi a).
double jones_spheroid_lift(double u, double v) {
  const double planform = std::numbers::pi * 6.0 * 1.0, aspect = 4.0 / planform;
  return -0.5 * (std::numbers::pi * aspect / 2.0) * 0.5 * kRho * u * u * planform * (v / u);
}

TEST(DisselHull, CentreplaneLiftInDriftIsJonesSlenderWingLift) {
  // With the lifting surface, a half-immersed spheroid in drift gets a side force against its
  // sway velocity. Its double-body planform is the ellipse of semi-axes a and b (span 2b),
  // of aspect ratio A = 4b / (pi a), small, so slender-wing theory (R. T. Jones 1946) gives
  // C_L = (pi A / 2) beta on the planform area; the wetted half carries half of it.
  const auto [lifting, plain] = spheroid_with_and_without_lift();
  const ModelParameters<double> params;
  const double u = 4.0, v = 0.2, jones = jones_spheroid_lift(u, v);
  const double lift = lifting.evaluate_detailed(moving(u, v, 0.0), params).force.y() -
                      plain.evaluate_detailed(moving(u, v, 0.0), params).force.y();
  std::printf("spheroid drift lift %.1f N, slender-wing theory %.1f N\n", lift, jones);
  EXPECT_NEAR(lift / jones, 1.0, 0.05);
  // No incidence, no lift: straight ahead the two agree, to the round-off of the discrete
  // added mass's tiny surge-sway coupling (the lifting model leaves out its Munk yaw term).
  EXPECT_LT((lifting.evaluate_detailed(moving(u, 0.0, 0.0), params).stacked() -
             plain.evaluate_detailed(moving(u, 0.0, 0.0), params).stacked()).norm(),
            1e-3 * plain.added_mass()(1, 1) * u * u);
}

TEST(DisselHull, CentreplaneLiftInRollIsSlenderBodyRollDamping) {
  // A roll rate p about the spheroid's axis (G on the waterplane) moves a centreplane point
  // at depth s laterally at p s: the sheet's onset is w = -p |s| over the double body's span
  // 2b (the image half mirrors the wetted one). Slender-body theory (Munk, Jones) puts the
  // load of a station where the span stops growing, at b; there the 2-D cross-flow plate of
  // half-span b with normal velocity w(s) has the potential jump dphi(s). With dphi =
  // b sum B_n sin(n theta), s = b cos(theta), the normal velocity is (1/2) sum n B_n
  // sin(n theta) / sin(theta); for w = |s| the odd B_n = (8 b / pi) (-1)^((n-1)/2) / (n (4 - n^2)),
  // which gives over the wetted half (0 < s < b)
  //   integral dphi ds = (2/3) b^3,   integral dphi s ds = (8 b^4 / pi) sum 1/(n (n^2 - 4)^2) = b^4 / pi,
  // so the side force Y = -(2/3) rho U b^3 p, the roll moment K = -rho U b^4 p / pi (it opposes
  // p: roll damping at forward speed) and its lever, the centre of pressure depth, 3 b / (2 pi).
  // The same theory gives the drift lift of CentreplaneLiftInDriftIsJonesSlenderWingLift.
  // (Named references, not a structured binding: the lambda below captures them.)
  const std::pair<DisselHullModel, DisselHullModel> models = spheroid_with_and_without_lift();
  const DisselHullModel& lifting = models.first;
  const DisselHullModel& plain = models.second;
  const ModelParameters<double> params;
  const double u = 4.0, p = 0.02, b = 1.0;
  auto lift_share = [&](double roll_rate) {
    KinematicState<double> k = moving(u, 0.0, 0.0);
    k.angular_velocity.x() = roll_rate;
    return Vector6<double>(lifting.evaluate_detailed(k, params).stacked() - plain.evaluate_detailed(k, params).stacked());
  };
  // The part linear in p (the lift's own |l|^2 is even in p).
  const Vector6<double> w = 0.5 * (lift_share(p) - lift_share(-p));
  const double y_theory = -(2.0 / 3.0) * kRho * u * b * b * b * p;
  const double k_theory = -kRho * u * std::pow(b, 4) * p / std::numbers::pi;
  std::printf("spheroid roll-rate lift: Y %.3f N (theory %.3f), K %.3f N m (theory %.3f), lever %.3f m (theory %.3f)\n",
              w[1], y_theory, w[3], k_theory, w[3] / w[1], 3.0 * b / (2.0 * std::numbers::pi));
  EXPECT_NEAR(w[1] / y_theory, 1.0, 0.03);  // measured 0.2 %
  EXPECT_NEAR(w[3] / k_theory, 1.0, 0.03);  // measured 0.9 %
  EXPECT_NEAR((w[3] / w[1]) / (3.0 * b / (2.0 * std::numbers::pi)), 1.0, 0.02);  // measured 0.8 %
}

TEST(DisselHull, FrictionIsTheIttcLineOverTheWettedArea) {
  Ship ship = spheroid_ship(6.0, 1.0, 16, 12);
  ship.forces.hull.dissel.friction = true;
  ship.forces.hull.dissel.form_factor = 0.1;
  const DisselHullModel model{build_dissel_hull(ship, Eigen::Vector3d::Zero(), Placement<double>{})};
  DisselHullBreakdown<double> bd;
  const double u = 3.0;
  model.evaluate_detailed(moving(u, 0.0, 0.0), ModelParameters<double>{}, &bd);
  const double re = u * 12.0 / ship.water.kinematic_viscosity_m2_s;
  const double cf = 0.075 / std::pow(std::log10(re) - 2.0, 2);
  const double expected = -1.1 * cf * 0.5 * kRho * u * u * bd.wetted_area_m2;
  EXPECT_NEAR(bd.resistance.force.x() / expected, 1.0, 1e-9);
  // The wetted area is half the spheroid's surface (inscribed mesh: slightly less).
  const double e = std::sqrt(1.0 - 1.0 / 36.0);
  const double surface = 2 * std::numbers::pi * 1.0 * (1.0 + 6.0 * std::asin(e) / e);
  EXPECT_NEAR(bd.wetted_area_m2 / (0.5 * surface), 1.0, 0.02);
}


// ---- lift and the heel in a turn (docs/dissel-hull.md, "Lift and the heel in a turn") ----
// Wall-sided box barges in pure yaw: the centreplane lattice depends on the length and the
// draught only, so two barges of 5 m and 30 m beam share it. The lift's share of the wrench
// (the model less the same data with the sheet zeroed) acts on the sides only: no heave
// force, no pitch moment, and a roll moment whose lever is the lattice's own centre of
// pressure depth, for any beam.

struct Barge {
  Ship ship;
  Eigen::Vector3d cog;
  Placement<double> rest;
  std::shared_ptr<const DisselHullData> data, no_lift;
};

// nx divisions along the length, 12 over the depth (6 wet), ny across.
Barge make_barge(double length, double beam, double draught, double cog_above_waterline, int nx, int ny) {
  Barge b;
  Ship& ship = b.ship;
  ship.name = "box barge";
  ship.source_file = "test barge";
  ship.water.density_kg_m3 = kRho;
  ship.hull = test::make_box(length, beam, 2.0 * draught, nx, ny, 12);  // keel at z = 0
  ship.particulars.length_pp_m = length;
  ship.mass_kg = kRho * length * beam * draught;
  ship.radii_of_gyration_m = Eigen::Vector3d(0.35 * beam, 0.25 * length, 0.25 * length);
  ship.forces.hull.model = "dissel";
  ship.forces.hull.dissel.lift = true;
  ship.forces.hull.dissel.friction = false;
  b.cog = Eigen::Vector3d(0.5 * length, 0.0, draught + cog_above_waterline);
  b.rest.translation = Eigen::Vector3d(0.0, 0.0, -draught);
  b.data = build_dissel_hull(ship, b.cog, b.rest);
  auto copy = std::make_shared<DisselHullData>(*b.data);
  std::fill(copy->lift_per_sway.begin(), copy->lift_per_sway.end(), 0.0);
  std::fill(copy->lift_per_roll_rate.begin(), copy->lift_per_roll_rate.end(), 0.0);
  std::fill(copy->lift_per_yaw_rate.begin(), copy->lift_per_yaw_rate.end(), 0.0);
  build_pressure_tables(*copy, b.rest);
  b.no_lift = copy;
  return b;
}

TEST(DisselHull, LiftFractionBlendsTheLiftingFlowWithTheCirculationFree) {
  // A partial Kutta condition (forces.hull.dissel.lift_fraction = kappa): the flow is kappa of
  // the lifting one and 1 - kappa of the one without circulation. At kappa = 0 the lifting
  // hull is the plain double body (no lift, the Munk yaw moment), on both pressure paths;
  // between, every component is the linear blend; and the side force of drift is kappa times
  // the slender-wing lift.
  const auto [lifting, plain] = spheroid_with_and_without_lift();
  auto with = [](double kappa) {
    ModelParameters<double> p;
    p.hull_lift_fraction = kappa;
    return p;
  };
  KinematicState<double> k = moving(4.0, 0.3, 0.05);
  k.roll = 0.1;
  k.rotation = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (const auto path : {DisselHullModel::PressurePath::kFast, DisselHullModel::PressurePath::kReference}) {
    auto eval = [&](const DisselHullModel& m, double kappa) {
      return m.evaluate_detailed<double>(k, with(kappa), nullptr, nullptr, path).stacked();
    };
    const Vector6<double> w0 = eval(lifting, 0.0), w1 = eval(lifting, 1.0), w04 = eval(lifting, 0.4);
    const Vector6<double> none = eval(plain, 1.0);
    const double scale = w1.cwiseAbs().maxCoeff();
    EXPECT_LT((w0 - none).cwiseAbs().maxCoeff(), 1e-9 * scale) << "kappa 0: " << w0.transpose() << " / " << none.transpose();
    EXPECT_LT((w04 - (0.4 * w1 + 0.6 * w0)).cwiseAbs().maxCoeff(), 1e-9 * scale) << w04.transpose();
    EXPECT_GT(std::abs(w1[1] - w0[1]), 0.1 * std::abs(w1[1])) << "the lift must matter in this case";
    EXPECT_GT(std::abs(w1[5] - w0[5]), 0.1 * std::abs(w1[5])) << "the Munk moment must matter in this case";
  }
  // Drift only: kappa times the slender-wing lift (CentreplaneLiftInDriftIsJonesSlenderWingLift).
  const double u = 4.0, v = 0.2, jones = jones_spheroid_lift(u, v);
  const double lift = lifting.evaluate_detailed(moving(u, v, 0.0), with(0.7)).force.y() -
                      plain.evaluate_detailed(moving(u, v, 0.0), with(0.7)).force.y();
  EXPECT_NEAR(lift / (0.7 * jones), 1.0, 0.05);
}

// The lift's share of the pressure wrench at (u, v, r), about G (fast or reference path).
Vector6<double> lift_share(const Barge& b, double u, double v, double r, bool reference) {
  KinematicState<double> k = moving(u, v, r);
  k.cog_earth = b.rest.to_earth(b.cog);
  const ModelParameters<double> params;
  auto eval = [&](const std::shared_ptr<const DisselHullData>& d) {
    const DisselHullModel m{d};
    DisselHullBreakdown<double> bd;
    if (reference)
      m.evaluate_reference(k, params, &bd);
    else
      m.evaluate_detailed(k, params, &bd);
    return bd.pressure.stacked();
  };
  return eval(b.data) - eval(b.no_lift);
}

TEST(DisselHullLift, TheSheetLoadsTheSidesWithTheLatticeLeverForAnyBeam) {
  constexpr double kLength = 100.0, kDraught = 6.0, u = 8.0, r = -0.02;
  const Barge narrow = make_barge(kLength, 5.0, kDraught, 0.0, 32, 4);
  const Barge wide = make_barge(kLength, 30.0, kDraught, 0.0, 32, 8);

  // The lattice the model builds (same geometry and options as build_dissel_hull), and the
  // wetted half's load in yaw from its panels: dF_j = rho U gamma_j A_j at depth s_j.
  LiftingSurfaceGeometry g;
  g.chord_axis = Eigen::Vector3d::UnitX();
  g.span_axis = -Eigen::Vector3d::UnitZ();
  g.origin = Eigen::Vector3d(0.0, 0.0, kDraught);
  g.stream = StreamDirection::kMinusChord;
  g.stations = narrow.data->lift_planform;
  LatticeOptions lo;
  lo.chordwise_panels = 16;
  lo.spanwise_panels = 16;
  const LiftingSurface surface(g, lo);
  SheetSolution sheet = surface.solve_linear(narrow.cog.x());
  sheet.sheet_strength *= -r;  // the unit solution is per -r
  const SheetLoads loads = surface.loads(sheet, kRho, u, narrow.cog);
  double force = 0.0, depth_moment = 0.0, yaw_moment = 0.0;
  for (int j = 0; j < surface.panel_count(); ++j) {
    const double s = surface.lattice().collocation_s_m[j];
    if (s <= 0.0) continue;  // the image half above the waterplane
    const double df = loads.pressure_jump_pa[j] * surface.lattice().panel_area_m2[j];
    force += df;
    depth_moment += s * df;
    yaw_moment += (surface.lattice().collocation_x_m[j] - narrow.cog.x()) * df;
  }
  const double lattice_lever = depth_moment / force;  // centre of pressure depth, m
  std::printf("lattice, wetted half: |Y| %.4g N, |N| %.4g N m, centre of pressure %.3f m deep\n", std::abs(force),
              std::abs(yaw_moment), lattice_lever);

  for (const Barge* b : {&narrow, &wide}) {
    const Vector6<double> w = lift_share(*b, u, 0.0, r, false);
    const Vector6<double> w_ref = lift_share(*b, u, 0.0, r, true);
    const double lever = w[3] / w[1];  // K = -(z - z_G) Y with G on the waterplane: depth
    std::printf("beam %4.1f m: lift Y %.4g N, K %.4g N m (lever %.3f m), N %.4g N m, Z %.3g N, M %.3g N m\n",
                b == &narrow ? 5.0 : 30.0, w[1], w[3], lever,
                w[5], w[2], w[4]);
    EXPECT_LE((w - w_ref).norm(), 1e-9 * w.norm());  // the fast path's separate forms
    EXPECT_LE(std::abs(w[2]), 1e-9 * std::abs(w[1]));  // nothing on the bottom
    EXPECT_LE(std::abs(w[4]), 1e-9 * std::abs(w[1]) * kLength);
    EXPECT_NEAR(lever / lattice_lever, 1.0, 0.03);  // measured 0.8 % and 1.1 %
  }
  // The thin barge carries about the lattice's load: measured Y 15 % low, N 16 % high. A yaw
  // sheet's net side force is the small difference of its bow and stern parts, and the hull
  // samples the sheet at its triangles' centroids (panel values) and multiplies it by the
  // local relative flow, which the box's bluff ends change: the figure moves between 2 % and
  // 15 % with the side mesh (20, 24, 32, 40 divisions along). The wide barge differs from the
  // narrow one by its thickness flow only (measured: Y 5 %, K 4 %, N 8 %); the old full-normal
  // load gave it a roll couple growing with the square of the beam.
  const Vector6<double> wn = lift_share(narrow, u, 0.0, r, false), ww = lift_share(wide, u, 0.0, r, false);
  EXPECT_NEAR(std::abs(wn[1]) / std::abs(force), 1.0, 0.25);
  EXPECT_NEAR(std::abs(wn[5]) / std::abs(yaw_moment), 1.0, 0.25);
  EXPECT_NEAR(ww[1] / wn[1], 1.0, 0.08);
  EXPECT_NEAR(ww[3] / wn[3], 1.0, 0.08);
  EXPECT_NEAR(ww[5] / wn[5], 1.0, 0.15);
}

TEST(DisselHullLift, KirchhoffRollMomentInATurnActsAtTheWaterplane) {
  // Without lift, at the rest attitude the anchored pressure is Kirchhoff's steady force.
  // The double body's surge added mass acts in its plane of symmetry, so with G h above the
  // waterplane a turn (u, r) gives Y = -A11 u r (to the mesh's small A16 r) and, acting h
  // below G, the roll moment K = h Y.
  constexpr double h = 1.5, u = 8.0, r = 0.02;
  Barge b = make_barge(100.0, 12.0, 6.0, h, 16, 6);
  b.ship.forces.hull.dissel.lift = false;
  const DisselHullModel model{build_dissel_hull(b.ship, b.cog, b.rest)};
  KinematicState<double> k = moving(u, 0.0, r);
  k.cog_earth = b.rest.to_earth(b.cog);
  DisselHullBreakdown<double> bd;
  model.evaluate_detailed(k, ModelParameters<double>{}, &bd);
  const double a11 = model.added_mass()(0, 0);
  std::printf("turn: Y %.4g N (-A11 u r %.4g), K %.4g N m (h Y %.4g)\n", bd.pressure.force.y(), -a11 * u * r,
              bd.pressure.moment.x(), h * bd.pressure.force.y());
  EXPECT_NEAR(bd.pressure.force.y() / (-a11 * u * r), 1.0, 1e-3);
  EXPECT_NEAR(bd.pressure.moment.x() / (-h * a11 * u * r), 1.0, 1e-6);
}

// ---- the fast pressure integration against the reference full loop ----------------------
// (docs/dissel-hull.md, "Speed"): the 5514 offsets hull (5892 triangles; under the sanitizers
// the same hull at 9 girth points) at attitudes that keep, break and rebuild the precomputed
// deep sum, in double and with 13-wide Jets.

class FastPressure5514 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Under the sanitizers on the coarser mesh of the same hull (support/hull_test_ships.h).
    model_ = new SimulationModel(build_simulation_model(test::load_hull_test_ship("5514.json")));
  }
  static void TearDownTestSuite() { delete model_; }
  static const DisselHullModel& hull() { return std::get<DisselHullModel>(model_->hull_model); }

  struct Case {
    const char* name;
    double heave_m, heel_rad, trim_rad, u, v, w, p, q, r;
  };
  static std::vector<Case> cases() {
    return {
        {"rest attitude, straight", 0.0, 0.0, 0.0, 9.0, 0.0, 0.0, 0.0, 0.0, 0.0},
        {"drift and yaw", 0.0, 0.0, 0.0, 8.5, 1.5, 0.0, 0.0, 0.0, -0.012},
        {"heel 10 deg, drift, yaw", 0.0, 0.1745, 0.0, 8.5, 1.2, 0.0, 0.0, 0.0, 0.01},
        {"heel -10 deg, roll and yaw rate", 0.0, -0.1745, 0.0, 8.0, -1.0, 0.0, 0.03, 0.0, -0.015},
        {"trim 1 deg by the bow, sunk 0.4 m", -0.4, 0.0, 0.0175, 7.0, 0.6, 0.05, 0.0, 0.004, 0.005},
        {"trim 0.8 deg by the stern, risen 0.5 m, heel 6 deg", 0.5, 0.105, -0.014, 9.0, 0.8, -0.1, -0.02,
         -0.003, 0.008},
        {"heel 25 deg, sunk 1 m", -1.0, 0.436, 0.01, 6.0, 2.0, 0.0, 0.05, 0.0, 0.02},
    };
  }
  template <typename T>
  static StateVector<T> state(const Case& c) {
    StateVector<double> x = rest_state(*model_, c.u, 0.0);
    x(kZ) += c.heave_m;
    x(kRoll) += c.heel_rad;
    x(kPitch) += c.trim_rad;
    x(kV) = c.v, x(kW) = c.w, x(kP) = c.p, x(kQ) = c.q, x(kR) = c.r;
    StateVector<T> xt;
    for (int i = 0; i < kStateSize; ++i) xt(i) = T(x(i));
    return xt;
  }
  // Variants: 0 no blocking; 1 blocking; 2 blocking and 0.6 of the Kutta circulation; 3 blocking
  // and the full circulation (with Jets, d/d kappa at kappa = 1, where a fit starts).
  template <typename T>
  static ModelParameters<T> blocking_params(int variant) {
    ModelParameters<T> params;
    if (variant > 0) {
      params.hull_blocking_terms = 2;
      params.hull_blocking[0] = T(25.0);
      params.hull_blocking[1] = T(3000.0);
    }
    if (variant == 2) params.hull_lift_fraction = T(0.6);
    return params;
  }
  static std::string variant_name(int variant) {
    return variant == 0 ? "" : variant == 1 ? ", blocking" : variant == 2 ? ", blocking, lift fraction 0.6" : ", blocking, d/d lift fraction at 1";
  }
  // |a - b| <= tol |b| for the force and the moment separately, with a floor.
  static void expect_close(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double floor, const std::string& what) {
    EXPECT_LE((a - b).norm(), 1e-9 * std::max(b.norm(), floor)) << what << ": fast " << a.transpose()
                                                                 << ", reference " << b.transpose();
  }
  static SimulationModel* model_;
};
SimulationModel* FastPressure5514::model_ = nullptr;

TEST_F(FastPressure5514, DoubleMatchesTheReferenceLoop) {
  const DisselHullModel& model = hull();
  ASSERT_TRUE(model.data->fast.ready);
  int broken_deep = 0;
  for (const Case& c : cases()) {
    for (int variant : {0, 1, 2}) {
      const bool blocking = variant > 0;
      const KinematicState<double> k = kinematic_state(state<double>(c));
      const ModelParameters<double> params = blocking_params<double>(variant);
      DisselHullBreakdown<double> fast, ref;
      const Wrench<double> wf = model.evaluate_detailed(k, params, &fast);
      const Wrench<double> wr = model.evaluate_reference(k, params, &ref);
      const std::string what = std::string(c.name) + variant_name(variant);
      expect_close(wf.force, wr.force, 1e3, what + " force");
      expect_close(wf.moment, wr.moment, 1e4, what + " moment");
      expect_close(fast.blocked.force, ref.blocked.force, 1e3, what + " blocked force");
      expect_close(fast.blocked.moment, ref.blocked.moment, 1e4, what + " blocked moment");
      EXPECT_NEAR(fast.wetted_area_m2, ref.wetted_area_m2, 1e-9 * ref.wetted_area_m2) << what;
      EXPECT_NEAR(fast.effect_area_m2, ref.effect_area_m2, 1e-9 * std::max(ref.effect_area_m2, 1.0)) << what;
      if (blocking && (c.v != 0.0 || c.heel_rad != 0.0)) {
        EXPECT_GT(ref.effect_area_m2, 0.0) << what;
      }
      std::printf("%-50s %s: Y %.6e / %.6e N, N %.6e / %.6e N m, wetted %.3f m2, strip %.3f m2\n", c.name,
                  blocking ? "blocked" : "       ", wf.force.y(), wr.force.y(), wf.moment.z(), wr.moment.z(),
                  fast.wetted_area_m2, fast.effect_area_m2);
    }
    // Does the case take deep nodes out of the precomputed sum? (at least the heeled ones must)
    const KinematicState<double> k = kinematic_state(state<double>(c));
    const Eigen::Vector3d up(k.rotation(2, 0), k.rotation(2, 1), k.rotation(2, 2));
    const DisselPressureTables& f = model.data->fast;
    for (const auto& n : f.nodes)
      if (n.kind == DisselPressureTables::kDeep &&
          up.dot(n.centre - model.data->cog_hull_m) + k.cog_earth.z() + up.cwiseAbs().dot(n.half) >= 0.0)
        ++broken_deep;
  }
  EXPECT_GT(broken_deep, 0) << "no case leaves the precomputed deep sum: the fallback is untested";
}

TEST_F(FastPressure5514, JetDerivativesMatchTheReferenceLoop) {
  using J = ceres::Jet<double, 13>;
  const DisselHullModel& model = hull();
  for (const Case& c : cases()) {
    for (int variant : {0, 1, 2, 3}) {
      StateVector<J> x = state<J>(c);
      for (int i = 0; i < kRudder; ++i) x(i).v[i] = 1.0;
      ModelParameters<J> params = blocking_params<J>(variant);
      // In the rudder's slot: d/d c1 with blocking, d/d lift fraction with it too.
      if (variant == 1) params.hull_blocking[0].v[12] = 1.0;
      if (variant >= 2) params.hull_lift_fraction.v[12] = 1.0;
      const KinematicState<J> k = kinematic_state(x);
      DisselHullBreakdown<J> fast, ref;
      const Vector6<J> wf = model.evaluate_detailed(k, params, &fast).stacked();
      const Vector6<J> wr = model.evaluate_reference(k, params, &ref).stacked();
      const std::string what = std::string(c.name) + variant_name(variant);
      for (int part = 0; part < 2; ++part) {
        Eigen::Vector3d vf, vr;
        Eigen::Matrix<double, 3, 13> df, dr;
        for (int i = 0; i < 3; ++i) {
          vf[i] = wf[3 * part + i].a, vr[i] = wr[3 * part + i].a;
          df.row(i) = wf[3 * part + i].v.transpose(), dr.row(i) = wr[3 * part + i].v.transpose();
        }
        expect_close(vf, vr, 1e3, what + (part ? " moment" : " force"));
        Eigen::Vector3d bf, br;  // the blocking strip's part alone
        for (int i = 0; i < 3; ++i) {
          bf[i] = (part ? fast.blocked.moment[i] : fast.blocked.force[i]).a;
          br[i] = (part ? ref.blocked.moment[i] : ref.blocked.force[i]).a;
        }
        expect_close(bf, br, 1e3, what + (part ? " blocked moment" : " blocked force"));
        // The floor, 1e-14 of the largest derivative, is the rounding of a sum over the
        // ~6000 facets (eps sqrt(N) = 2e-14): a derivative that is zero by symmetry (in the
        // rates at rest) comes out as noise of that size on either path.
        const double largest = dr.colwise().norm().maxCoeff();
        for (int j = 0; j < 13; ++j)
          EXPECT_LE((df.col(j) - dr.col(j)).norm(), 1e-9 * std::max(dr.col(j).norm(), 1e-5 * largest))
              << what << (part ? " moment" : " force") << ", derivative " << j << ": fast " << df.col(j).transpose()
              << ", reference " << dr.col(j).transpose();
      }
      for (int j = 0; j < 13; ++j) {
        EXPECT_NEAR(fast.wetted_area_m2.v[j], ref.wetted_area_m2.v[j], 1e-9 * (std::abs(ref.wetted_area_m2.v[j]) + 1.0))
            << what << ", d wetted area " << j;
        EXPECT_NEAR(fast.effect_area_m2.v[j], ref.effect_area_m2.v[j], 1e-9 * (std::abs(ref.effect_area_m2.v[j]) + 1.0))
            << what << ", d strip area " << j;
      }
    }
  }
}

TEST_F(FastPressure5514, TheTreeShapeChangesTheSpeedOnly) {
  // Rebuilt with no deep sum and one-triangle leaves, and with a 3 m margin and 64-triangle
  // leaves: the same wrench as the default tables and the reference.
  const DisselHullModel& model = hull();
  const Placement<double> rest = rest_placement(*model_);
  for (const auto& [margin, leaf] : {std::pair{0.0, 1}, std::pair{3.0, 64}, std::pair{1e6, 8}}) {
    auto copy = std::make_shared<DisselHullData>(*model.data);
    build_pressure_tables(*copy, rest, margin, leaf);
    const DisselHullModel other{copy};
    for (const Case& c : cases()) {
      for (int variant : {1, 2}) {  // the lift-only node forms too, with a fraction other than 1
        const KinematicState<double> k = kinematic_state(state<double>(c));
        const ModelParameters<double> params = blocking_params<double>(variant);
        const Wrench<double> wf = other.evaluate_detailed(k, params);
        const Wrench<double> wr = model.evaluate_reference(k, params);
        const std::string what = std::string(c.name) + variant_name(variant) + ", margin " + std::to_string(margin);
        expect_close(wf.force, wr.force, 1e3, what + " force");
        expect_close(wf.moment, wr.moment, 1e4, what + " moment");
      }
    }
  }
}

}  // namespace
}  // namespace dissel
