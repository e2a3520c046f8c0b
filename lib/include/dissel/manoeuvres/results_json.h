// The results of a turning circle and of a zigzag as JSON, with the keys that
// `dissel turning --json` and `dissel zigzag --json` print (docs/manoeuvres.md). The program
// and the Python module (docs/python.md) both build their results here, so the two agree to
// the last digit. SI units, angles in degrees, as every key's suffix says; a value that the
// run did not reach (no 180 deg of heading, a turn not steady) is null, with a warning.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dissel/core/ship.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "dissel/manoeuvres/measures.h"

namespace dissel {

nlohmann::json turning_result_json(const Ship& ship, double rudder_deg, const ManoeuvreSetup& setup,
                                   const ManoeuvreRun& run, const TurningMeasures& measures);

// `heading_deg`: the heading change that reverses the rudder (the zigzag's check angle).
nlohmann::json zigzag_result_json(const Ship& ship, double rudder_deg, double heading_deg, const ManoeuvreSetup& setup,
                                  const ManoeuvreRun& run, const ZigzagMeasures& measures);

// A run under a rudder history (`dissel simulate --json` prints these keys and adds its
// files'): the ship, the approach and propeller, the integrator's counts and the final state.
nlohmann::json simulation_result_json(const Ship& ship, const ManoeuvreSetup& setup, const ManoeuvreRun& run);

// A rudder order beyond the rudder's stop (rudders[0].max_angle_deg, the steering gear's
// limit) is refused, not run at the stop: a run would otherwise report an angle it did not
// apply. InputError(source, where, "a rudder angle within the rudder's stop, |angle| <= S deg
// (rudders[0].max_angle_deg of SHIP)", "X deg"); a non-finite order likewise. `where` names the
// flag, the file's field or the argument that gave it (the CLI's exit code 2).
void check_rudder_order(const Ship& ship, double order_deg, const std::string& source, const std::string& where);

// The adaptive integrator's error tolerance asked for by a user, set as both the relative and
// the absolute tolerance of `integrator` (the rules of the CLI's --tolerance and the Python
// module's tolerance=): refused, InputError(source, where, ...), with any integrator but
// dopri5 (`integrator_spelled` is how the user chose the one in use, e.g. "--integrator rk4",
// and `dopri5_spelled` how to choose dopri5) and outside (0, 1).
void apply_tolerance(IntegratorOptions& integrator, double tolerance, const std::string& source, const std::string& where,
                     const std::string& integrator_spelled, const std::string& dopri5_spelled);

}  // namespace dissel
