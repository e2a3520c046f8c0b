// The spec's rudder (section 5): forces against [15], [16], [12] in closed form; the effective
// angle of attack includes drift and yaw rate; blocking theory removes L_object W_block of
// area; the steering gear respects its rate; derivatives through the right-hand side are
// exact (Jets against central differences).
#include "dissel/forces/rudder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dissel/dynamics/rhs.h"
#include "dissel/dynamics/simulation.h"
#include "dissel/io/ship_file.h"
#include "support/test_util.h"

namespace dissel {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Ship one_rudder_ship() {
  Ship ship = load_ship(test::project_path("data/ships/wigley.json"));
  ship.forces = ForcesSpec{};
  return ship;
}

KinematicState<double> moving(double u, double v, double r) {
  StateVector<double> x = StateVector<double>::Zero();
  x(kU) = u, x(kV) = v, x(kR) = r;
  return kinematic_state(x);
}

TEST(Rudder, SpecFormulasStraightAhead) {
  const Ship ship = one_rudder_ship();
  const Rudder& rd = ship.rudders.front();
  ModelParameters<double> p;
  p.slipstream_factor = 1.6;
  const double u = 5.0, delta = 20 * kDeg, rho = ship.water.density_kg_m3;
  const auto out = rudder_forces(ship, ship.centre_of_gravity_m, p, moving(u, 0, 0), delta, PropellerOutput<double>{});
  const double ur = 1.6 * u, q = 0.5 * rho * ur * ur * rd.area_m2;
  EXPECT_NEAR(out.wrench.force.x(), -q * std::sin(delta) * std::sin(delta), 1e-9 * q);      // [15]
  EXPECT_NEAR(out.wrench.force.y(), q * std::sin(delta) * std::cos(delta), 1e-9 * q);       // [16]
  const double r3 = rd.position_m.x() - ship.centre_of_gravity_m.x();
  EXPECT_NEAR(out.wrench.moment.z(), 0.25 * rho * ur * ur * rd.area_m2 * std::sin(2 * delta) * r3,
              1e-9 * q * std::abs(r3));  // [12]
  EXPECT_LT(out.wrench.moment.z(), 0.0);  // positive rudder turns the bow to starboard
}

// The declared hull interaction (forces.rudder.hull_interaction) in MMG's published form
// (Yasukawa & Yoshimura 2015): straight ahead X_R = -(1 - t_R) F_N sin(delta),
// Y_R = (1 + a_H) F_N cos(delta), and the yaw moment about midships
// (x_R + a_H x_H) F_N cos(delta), so that its lever is (x_R + a_H x_H) / (1 + a_H), between
// the blade and x_H. With the KVLCC2's constants, under drift and yaw too.
TEST(Rudder, DeclaredHullInteractionIsMmgsForm) {
  Ship plain = one_rudder_ship();
  Ship with = plain;
  with.forces.rudder.hull_interaction = {0.387, 0.312, -0.464};
  const double lpp = plain.particulars.length_pp_m, x_mid = 0.5 * lpp;
  const Eigen::Vector3d& cog = plain.centre_of_gravity_m;
  ModelParameters<double> p;
  p.slipstream_factor = 1.6;
  for (const auto& k : {moving(5.0, 0.0, 0.0), moving(5.0, 0.4, -0.01)}) {
    const double delta = 20 * kDeg;
    const auto a = rudder_forces(plain, cog, p, k, delta, PropellerOutput<double>{});
    const auto b = rudder_forces(with, cog, p, k, delta, PropellerOutput<double>{});
    EXPECT_NEAR(b.wrench.force.x(), (1.0 - 0.387) * a.wrench.force.x(), 1e-12 * std::abs(a.wrench.force.x()));
    EXPECT_NEAR(b.wrench.force.y(), 1.312 * a.wrench.force.y(), 1e-12 * std::abs(a.wrench.force.y()));
    // The lever of the side force about midships (yaw moment about midships / side force).
    const double x_r = plain.rudders.front().position_m.x() - x_mid, x_h = -0.464 * lpp;
    const double lever = (b.wrench.moment.z() - (x_mid - cog.x()) * b.wrench.force.y()) / b.wrench.force.y();
    EXPECT_NEAR(lever, (x_r + 0.312 * x_h) / 1.312, 1e-9 * lpp);
    EXPECT_DOUBLE_EQ(b.effective_area_m2, a.effective_area_m2);
  }
}

TEST(Rudder, DriftAndYawRateEnterTheAngleOfAttack) {
  const Ship ship = one_rudder_ship();
  const Rudder& rd = ship.rudders.front();
  ModelParameters<double> p;
  p.slipstream_factor = 1.0;
  const double u = 4.0;
  const double x_r = rd.position_m.x() - ship.centre_of_gravity_m.x();
  // A yaw rate r moves the rudder sideways at r x_r; with v = -r x_r the inflow is straight.
  const double r = 0.02;
  const auto straight = rudder_forces(ship, ship.centre_of_gravity_m, p, moving(u, -r * x_r, r), 0.0,
                                      PropellerOutput<double>{});
  EXPECT_NEAR(straight.wrench.force.y(), 0.0, 1e-9);
  // The same rudder angle as the inflow angle gives no force either.
  const double v = 0.5;
  const auto aligned = rudder_forces(ship, ship.centre_of_gravity_m, p, moving(u, v, 0.0), std::atan2(v, u),
                                     PropellerOutput<double>{});
  EXPECT_NEAR(aligned.wrench.force.y(), 0.0, 1e-9);
  // Drift to port (v > 0) at zero rudder pushes the stern to starboard.
  const auto drifting = rudder_forces(ship, ship.centre_of_gravity_m, p, moving(u, v, 0.0), 0.0,
                                      PropellerOutput<double>{});
  EXPECT_LT(drifting.wrench.force.y(), 0.0);
}

TEST(Rudder, BlockingRemovesTheEffectArea) {
  const Ship ship = one_rudder_ship();
  const Rudder& rd = ship.rudders.front();
  ModelParameters<double> p;
  p.slipstream_factor = 1.0;
  p.rudder_blocking = {0.8, 0.3, 0.0, 0.0};
  p.rudder_blocking_terms = 2;
  const double u = 4.0, r = -0.03, delta = 25 * kDeg;
  const double x_r = rd.position_m.x() - ship.centre_of_gravity_m.x();
  const auto k = moving(u, -r * x_r, r);  // straight inflow: alpha = delta
  const auto out = rudder_forces(ship, ship.centre_of_gravity_m, p, k, delta, PropellerOutput<double>{});
  const double theta_omega = delta * std::abs(r);
  const double w = 0.8 * theta_omega + 0.3 * std::pow(theta_omega, 3);  // [BK4]
  EXPECT_NEAR(out.effective_area_m2, rd.area_m2 - rd.span_m * w, 1e-12);  // [BK3]
  // In a captive condition (no yaw rate) there is no effect area at all.
  const auto captive = rudder_forces(ship, ship.centre_of_gravity_m, p, moving(u, 0, 0), delta,
                                     PropellerOutput<double>{});
  EXPECT_NEAR(captive.effective_area_m2, rd.area_m2, 1e-12);
}

TEST(Rudder, LowAspectLiftIsThePapersEmpiricalLine) {
  Ship ship = one_rudder_ship();
  ship.forces.rudder.model = RudderModel::kLowAspectLift;
  const Rudder& rd = ship.rudders.front();
  ModelParameters<double> p;
  p.slipstream_factor = 1.6;
  const double u = 5.0, delta = 10 * kDeg, ur = 1.6 * u;
  const auto out = rudder_forces(ship, ship.centre_of_gravity_m, p, moving(u, 0, 0), delta, PropellerOutput<double>{});
  // c_l = 5.7 theta_deg pi / 180, F_l = 0.5 c_l A0 rho ur^2.
  EXPECT_NEAR(out.wrench.force.y(), 0.5 * 5.7 * 10 * kDeg * rd.area_m2 * ship.water.density_kg_m3 * ur * ur, 1e-6);
}

// Off the straight course (spec section 5): the pressure over the flat blade is normal to it,
// N = q A0' sin(alpha) with q = rho |V_R|^2 / 2 and alpha = delta - atan2(v_R, u_R), whatever
// the inflow angle. The force has no component along the blade's chord (cos delta, sin delta),
// its size is |N| and its direction the blade normal (-sin delta, cos delta) times sign(alpha).
// Under drift and yaw rate, both signs of delta and of the inflow angle.
TEST(Rudder, BlockingForceIsNormalToTheBladeUnderDriftAndYawRate) {
  const Ship ship = one_rudder_ship();
  const Rudder& rd = ship.rudders.front();
  ModelParameters<double> p;
  p.slipstream_factor = 1.4;
  p.rudder_blocking_terms = 0;  // A0' = A0: the direction is the point here
  const double rho = ship.water.density_kg_m3, u = 4.0;
  const Eigen::Vector3d arm = rd.position_m - ship.centre_of_gravity_m;
  for (const double delta_deg : {-30.0, -12.0, 12.0, 30.0}) {
    for (const double v : {-0.6, 0.4}) {
      for (const double r : {-0.03, 0.0, 0.02}) {
        const double delta = delta_deg * kDeg;
        const auto out = rudder_forces(ship, ship.centre_of_gravity_m, p, moving(u, v, r), delta,
                                       PropellerOutput<double>{});
        // The rudder's velocity through the water: (u - r y, v + r x, 0) at its arm.
        const double u_r = 1.4 * (u - r * arm.y()), v_r = v + r * arm.x();
        const double alpha = delta - std::atan2(v_r, u_r);
        const double n = 0.5 * rho * (u_r * u_r + v_r * v_r) * rd.area_m2 * std::sin(alpha);
        const Eigen::Vector2d f(out.wrench.force.x(), out.wrench.force.y());
        const Eigen::Vector2d chord(std::cos(delta), std::sin(delta)), normal(-std::sin(delta), std::cos(delta));
        SCOPED_TRACE("delta " + std::to_string(delta_deg) + " v " + std::to_string(v) + " r " + std::to_string(r));
        EXPECT_NEAR(f.dot(chord), 0.0, 1e-12 * std::abs(n));
        EXPECT_NEAR(f.dot(normal), n, 1e-9 * std::abs(n));
        EXPECT_NEAR(out.angle_of_attack, alpha, 1e-12);
        EXPECT_NEAR(out.wrench.moment.z(), arm.x() * f.y() - arm.y() * f.x(), 1e-9 * std::abs(n) * arm.norm());
        // The drag (along -x) is N sin(delta): with the inflow angle against the rudder it
        // is larger than the force at the angle of attack (q A0' sin^2 alpha) would give.
        EXPECT_NEAR(f.x(), -n * std::sin(delta), 1e-9 * std::abs(n));
      }
    }
  }
}

// The lift-curve model: lift normal to the inflow, induced drag c_l^2 / (pi AR) along it.
TEST(Rudder, LowAspectLiftIsNormalToTheInflowWithInducedDragAlongIt) {
  Ship ship = one_rudder_ship();
  ship.forces.rudder.model = RudderModel::kLowAspectLift;
  const Rudder& rd = ship.rudders.front();
  ModelParameters<double> p;
  p.slipstream_factor = 1.0;
  const double rho = ship.water.density_kg_m3, u = 4.0;
  const double aspect = rd.span_m * rd.span_m / rd.area_m2;
  for (const double delta_deg : {-20.0, 15.0}) {
    for (const double v : {-0.5, 0.3}) {
      const double delta = delta_deg * kDeg;
      const auto out = rudder_forces(ship, ship.centre_of_gravity_m, p, moving(u, v, 0.0), delta,
                                     PropellerOutput<double>{});
      const Eigen::Vector2d vel(u, v);
      const Eigen::Vector2d along = vel / vel.norm();  // the rudder's motion; the water meets it from -along
      const Eigen::Vector2d across(-along.y(), along.x());
      const double alpha = delta - std::atan2(v, u);
      const double q_area = 0.5 * rho * vel.squaredNorm() * rd.area_m2;
      const double c_l = 5.7 * alpha;
      const Eigen::Vector2d f(out.wrench.force.x(), out.wrench.force.y());
      EXPECT_NEAR(f.dot(across), q_area * c_l, 1e-9 * q_area);
      EXPECT_NEAR(f.dot(along), -q_area * c_l * c_l / (M_PI * aspect), 1e-9 * q_area);
    }
  }
}

TEST(SteeringGear, MovesAtItsRateLimit) {
  Ship ship = one_rudder_ship();
  const SimulationModel model = build_simulation_model(ship);
  const Rudder& gear = model.ship.rudders.front();
  SimulationSetup setup;
  setup.initial_state = rest_state(model, 3.0, 0.0);
  setup.duration_s = 30.0;
  setup.output_interval_s = 0.1;
  setup.integrator.time_step_s = 0.02;
  StepRudder order(1.0, 35 * kDeg);
  const SimulationResult r = simulate(model, model.parameters, setup, order);
  ASSERT_TRUE(r.completed) << r.message;
  for (std::size_t i = 1; i < r.records.size(); ++i) {
    const double rate = (r.records[i].state(kRudder) - r.records[i - 1].state(kRudder)) /
                        (r.records[i].time_s - r.records[i - 1].time_s);
    EXPECT_LE(std::abs(rate), gear.max_rate_rad_s * (1 + 1e-9)) << "t = " << r.records[i].time_s;
  }
  // 35 deg at the gear's rate, plus the gear's 0.2 s time constant to settle.
  const double travel_time = 35 * kDeg / gear.max_rate_rad_s;
  for (const auto& rec : r.records) {
    if (rec.time_s > 1.0 + travel_time + 1.5) {
      EXPECT_NEAR(rec.state(kRudder), 35 * kDeg, 0.002);
    }
    if (rec.time_s < 1.0 + 0.5 * travel_time) {
      EXPECT_LT(rec.state(kRudder), 20 * kDeg);
    }
  }
}

TEST(RightHandSide, JetDerivativesMatchCentralDifferences) {
  // The inverse and calibration rely on these: d(dx/dt)/dx and d(dx/dt)/d(k_s) through every
  // force model, including the body-exact clipping.
  const SimulationModel model = build_simulation_model(load_ship(test::project_path("data/ships/wigley.json")));
  StateVector<double> x = rest_state(model, 5.0, 0.2);
  x(kV) = 0.3, x(kR) = -0.01, x(kRoll) += 0.05, x(kZ) += 0.1, x(kP) = 0.01, x(kRudder) = 10 * kDeg;
  using J = ceres::Jet<double, kStateSize + 1>;
  StateVector<J> xj;
  for (int i = 0; i < kStateSize; ++i) xj(i) = J(x(i), i);
  ModelParameters<J> pj;
  pj.slipstream_factor = J(model.parameters.slipstream_factor, kStateSize);
  Commands<J> cj;
  cj.rudder_order_rad = J(5 * kDeg);
  RhsWorkspace<J> wsj;
  const StateVector<J> fj = state_derivative(model, pj, xj, cj, wsj);
  RhsWorkspace<double> ws;
  Commands<double> c;
  c.rudder_order_rad = 5 * kDeg;
  auto f = [&](const StateVector<double>& s, double ks) {
    ModelParameters<double> p = model.parameters;
    p.slipstream_factor = ks;
    return state_derivative(model, p, s, c, ws);
  };
  for (int k = 0; k <= kStateSize; ++k) {
    const double h = k < kStateSize ? 1e-6 * std::max(1.0, std::abs(x(k))) : 1e-6;
    StateVector<double> xp = x, xm = x;
    double kp = model.parameters.slipstream_factor, km = kp;
    if (k < kStateSize) {
      xp(k) += h, xm(k) -= h;
    } else {
      kp += h, km -= h;
    }
    const StateVector<double> fd = (f(xp, kp) - f(xm, km)) / (2 * h);
    for (int i = 0; i < kStateSize; ++i) {
      const double scale = std::max(1.0, std::abs(fd(i)));
      EXPECT_NEAR(fj(i).v[k], fd(i), 2e-4 * scale) << "d f" << i << " / d x" << k;
    }
  }
}

}  // namespace
}  // namespace dissel
