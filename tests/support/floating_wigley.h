// The Wigley hull of data/ships/wigley.json floating free with no hull force, no rudder and no
// computed radiation damping: a body whose heave and roll are linear oscillators with the
// declared damping ratios alone (the free-motion and stability tests' closed forms).
#pragma once

#include "dissel/io/ship_file.h"
#include "support/test_util.h"

namespace dissel::test {

inline Ship floating_wigley(double heave_damping_ratio, double roll_damping_ratio) {
  Ship ship = load_ship(project_path("data/ships/wigley.json"));
  ship.rudders.clear();
  ship.forces = ForcesSpec{};
  ship.forces.radiation_damping.model = RadiationDampingModel::kNone;
  ship.forces.vertical_damping.heave_damping_ratio = heave_damping_ratio;
  ship.forces.roll_damping.linear_damping_ratio = roll_damping_ratio;
  return ship;
}

}  // namespace dissel::test
