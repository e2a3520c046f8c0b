// The blocking rudder's normal-force slope from the blade's aspect ratio, checked against an
// independent method (the project's vortex lattice on the KVLCC2 rudder's own tapered
// planform), and the actuator-disk inflow over the part of the blade in the propeller race.
#include <gtest/gtest.h>

#include <cmath>

#include "dissel/forces/rudder.h"
#include "dissel/hydro/lifting_surface.h"
#include "dissel/io/ship_file.h"
#include "support/test_util.h"

namespace dissel {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

KinematicState<double> ahead(double u) {
  StateVector<double> x = StateVector<double>::Zero();
  x(kU) = u;
  return kinematic_state(x);
}

TEST(RudderSlope, AspectRatioSlopeAgreesWithTheVortexLatticeOfTheBlade) {
  const Ship ship = load_ship(test::project_path("data/ships/kvlcc2-l7-dissel.json"),
                              ShipParseOptions{.build_hull = false});
  const Rudder& rd = ship.rudders.front();
  ASSERT_EQ(ship.forces.rudder.normal_force_slope, NormalForceSlope::kAspectRatio);
  const double slope = rudder_normal_force_slope(ship.forces.rudder, rd);
  // The blade as a trapezoid (root and tip chords over the span, straight quarter-chord line),
  // solved as a wing in an infinite fluid: lift per unit dynamic pressure, area and angle.
  LiftingSurfaceGeometry g;
  const double root = rd.root_chord_m, tip = rd.tip_chord_m, b = rd.span_m;
  g.stations = {{-0.5 * b, 0.25 * (root - tip), 0.25 * (root - tip) + tip},
                {0.0, 0.0, root},
                {0.5 * b, 0.25 * (root - tip), 0.25 * (root - tip) + tip}};
  LatticeOptions lattice;
  lattice.chordwise_panels = 16;
  lattice.spanwise_panels = 24;
  lattice.spanwise_spacing = LatticeSpacing::kCosine;
  const LiftingSurface wing(g, lattice);
  const double vlm = wing.loads(wing.solve_uniform(), 1.0, 1.0, Eigen::Vector3d::Zero()).force_coefficient;
  // Helmbold is a single formula in the aspect ratio; the lattice sees the taper as well.
  EXPECT_NEAR(slope / vlm, 1.0, 0.05) << "Helmbold " << slope << ", lattice " << vlm;
  EXPECT_GT(slope, 2.5);  // far from the flat plate's 1 per rad
  // Through the rudder model, at a small angle in straight flow: the flat plate's force
  // times that slope.
  Ship flat = ship;
  flat.forces.rudder.normal_force_slope = NormalForceSlope::kFlatPlate;
  flat.forces.rudder.inflow = RudderInflow::kSlipstream;
  Ship wing_ship = flat;
  wing_ship.forces.rudder.normal_force_slope = NormalForceSlope::kAspectRatio;
  ModelParameters<double> p;
  p.slipstream_factor = 1.0;
  const double delta = 3.0 * kDeg;
  const auto f0 = rudder_forces(flat, flat.centre_of_gravity_m, p, ahead(1.0), delta, PropellerOutput<double>{});
  const auto f1 = rudder_forces(wing_ship, flat.centre_of_gravity_m, p, ahead(1.0), delta, PropellerOutput<double>{});
  EXPECT_NEAR(f1.wrench.force.y() / f0.wrench.force.y(), slope, 1e-12);
}

// The race covers eta = D / span of a blade taller than the disk: the normal force, which
// goes with u_R^2, is then eta of the force with the whole blade in the race plus (1 - eta)
// of the force with none of it there.
TEST(RudderInflow, ThePropellerRaceLoadsOnlyThePartOfTheBladeBehindTheDisk) {
  Ship ship = load_ship(test::project_path("data/ships/kvlcc2-l7-dissel.json"),
                        ShipParseOptions{.build_hull = false});
  ASSERT_EQ(ship.forces.rudder.inflow, RudderInflow::kActuatorDisk);
  ModelParameters<double> p;
  PropellerOutput<double> prop;
  prop.thrust_loading.push_back(3.0);   // a heavily loaded screw, C_T = 3
  prop.advance_speed.push_back(0.7);    // u_a [m/s]
  PropellerOutput<double> unloaded;
  unloaded.thrust_loading.push_back(0.0);
  unloaded.advance_speed.push_back(0.7);
  const double delta = 10.0 * kDeg;
  const double eta = ship.propellers[0].diameter_m / ship.rudders[0].span_m;
  ASSERT_LT(eta, 1.0);
  const Eigen::Vector3d g = ship.centre_of_gravity_m;
  const double part = rudder_forces(ship, g, p, ahead(1.0), delta, prop).wrench.force.y();
  const double none = rudder_forces(ship, g, p, ahead(1.0), delta, unloaded).wrench.force.y();
  ship.propellers[0].diameter_m = ship.rudders[0].span_m;  // now the whole blade is in it
  const double whole = rudder_forces(ship, g, p, ahead(1.0), delta, prop).wrench.force.y();
  EXPECT_GT(whole, part);
  EXPECT_GT(part, none);
  EXPECT_NEAR(part, eta * whole + (1.0 - eta) * none, 1e-12 * whole);
}

}  // namespace
}  // namespace dissel
