// Standard manoeuvres on the simulator: the approach condition (propeller rate at the
// self-propulsion point of the approach speed, then held), turning circles, zigzags, an
// arbitrary rudder history, and steady captive (towed) conditions. Each returns the
// simulation result; measures.h turns a result into the ITTC/IMO measures.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dissel/dynamics/simulation.h"
#include "dissel/manoeuvres/measures.h"

namespace dissel {

struct ManoeuvreSetup {
  double approach_speed_m_s = 0.0;
  std::optional<double> propeller_rps;  // given, or solved at the self-propulsion point
  double initial_heading_rad = 0.0;
  double approach_time_s = 10.0;       // straight run before the execute
  double duration_s = 600.0;           // after the execute
  double output_interval_s = 0.5;
  IntegratorOptions integrator;
  // Turning circles only: end the run at the first output record after the heading has
  // changed by more than this since the execute (e.g. a little over 180 deg when only the
  // advance, transfer and tactical diameter are wanted). Unset: the whole duration.
  std::optional<double> stop_after_heading_change_rad;
  // The first state's velocities where they are known (a run that starts from a measured
  // state, e.g. a time series cut from a manoeuvre); unset: the straight approach,
  // u = approach speed, v = r = 0.
  std::optional<double> initial_u_m_s, initial_v_m_s, initial_r_rad_s;
  // The first state's roll angle and roll rate where known; unset: the rest state's.
  std::optional<double> initial_roll_rad, initial_roll_rate_rad_s;
  // A rudder history only: its angles are the blade's measured angle, applied as they are
  // (SimulationSetup::rudder_angle_prescribed), not orders through the steering gear.
  bool rudder_angle_prescribed = false;
};

struct ManoeuvreRun {
  SimulationResult result;
  double propeller_rps = 0.0;
  bool propeller_rps_solved = false;
  double execute_time_s = 0.0;
};

ManoeuvreRun run_turning(const SimulationModel& model, const ModelParameters<double>& params,
                         const ManoeuvreSetup& setup, double rudder_rad);
// The zigzag delta/psi with the first rudder order +delta (a starboard first turn) for a
// positive `rudder_rad`.
ManoeuvreRun run_zigzag(const SimulationModel& model, const ModelParameters<double>& params,
                        const ManoeuvreSetup& setup, double rudder_rad, double check_rad);
// A rudder history (time from the start of the run, angle); no approach phase. The rudder
// starts at the history's first angle (a measured rudder angle, not an order from amidships).
ManoeuvreRun run_rudder_history(const SimulationModel& model, const ModelParameters<double>& params,
                                const ManoeuvreSetup& setup, std::vector<double> time_s,
                                std::vector<double> rudder_rad);

std::vector<TrackSample> track_samples(const SimulationResult& result);

// A steady captive condition, in dissel's frame: the ship towed at `speed_m_s` with drift
// angle beta = atan2(v, u), rudder delta and heel phi fixed, at the rest sinkage and trim.
// `yaw_rate_rad_s` (positive bow to port) makes it a circular-motion (rotating-arm) test:
// the ship moves on a circle, speed and drift taken at the centre of gravity, where the
// moments are taken too. The forces are those of the steady flow in the ship frame, so they
// include the added mass's steady terms (Y = -A11 u r, ...), as a rig's balance measures them.
struct CaptiveCondition {
  double drift_rad = 0, rudder_rad = 0, heel_rad = 0, speed_m_s = 0, yaw_rate_rad_s = 0;
  std::optional<double> propeller_rps;  // default: self-propulsion at the speed
};
struct CaptiveForces {
  Wrench<double> hydrodynamic;  // hull + rudder + propeller, no hydrostatics or gravity
  Wrench<double> hull, rudders, propellers;  // its three parts, about G
  double propeller_rps = 0;
};
CaptiveForces captive_forces(const SimulationModel& model, const ModelParameters<double>& params,
                             const CaptiveCondition& condition);

}  // namespace dissel
