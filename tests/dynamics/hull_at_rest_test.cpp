// The hull at its rest placement (dynamics/hull_at_rest.h): the steady pressure field that
// `dissel pressure` writes, checked against potential-flow laws rather than against itself.
#include "dissel/dynamics/hull_at_rest.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dissel/core/error.h"
#include "dissel/io/ship_file.h"
#include "support/hull_test_ships.h"

namespace dissel {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

SimulationModel wigley_potential_flow() {
  nlohmann::json j = test::hull_test_ship_json("wigley.json");
  j["forces"]["hull"] = {{"model", "dissel"}, {"dissel", {{"lift", false}, {"friction", false}}}};
  return build_simulation_model(parse_ship_text(j.dump(), "wigley (potential-flow hull)", test::project_path("data/ships")));
}

// Without lift the steady double-body pressure is Bernoulli's 1/2 rho (U^2 - |grad phi|^2)
// with grad phi linear in U: its coefficient does not depend on the speed, and is at most 1
// (the stagnation value) everywhere.
TEST(HullAtRest, SteadyPressureCoefficientIsIndependentOfSpeedAndAtMostOne) {
  const SimulationModel model = wigley_potential_flow();
  const SteadyHullPressure slow = steady_hull_pressure(model, 2.0, 4.0 * kDeg, 0.0);
  const SteadyHullPressure fast = steady_hull_pressure(model, 6.0, 4.0 * kDeg, 0.0);
  ASSERT_EQ(slow.pressure_coefficient.size(), model.ship.hull.triangles.size());
  int wet = 0;
  for (std::size_t t = 0; t < slow.pressure_coefficient.size(); ++t) {
    EXPECT_NEAR(slow.pressure_coefficient[t], fast.pressure_coefficient[t], 1e-9) << t;
    EXPECT_LE(slow.pressure_coefficient[t], 1.0 + 1e-9) << t;
    wet += slow.wetted_at_rest[t];
  }
  EXPECT_GT(wet, 50);
  // (The hull force itself is no such check here: without lift a steady drift gives no side
  // force but for the strips and the cross flow, which the mesh's resolution decides; the
  // program's test of `dissel pressure` checks its sign with the lift on.)
}

TEST(HullAtRest, AShipWithoutThePotentialFlowHullIsRefusedNamingTheKey) {
  const Ship mmg = load_ship(test::project_path("data/ships/kvlcc2-l7.json"));
  const SimulationModel model = build_simulation_model(mmg);
  try {
    (void)steady_hull_pressure(model, 1.0, 0.0, 0.0);
    ADD_FAILURE() << "the MMG ship was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location(), "/forces/hull/model");
  }
}

}  // namespace
}  // namespace dissel
