#include "dissel/manoeuvres/manoeuvres.h"

#include <cmath>
#include <functional>

#include "dissel/core/error.h"

namespace dissel {
namespace {

double approach_rps(const SimulationModel& model, const ModelParameters<double>& params,
                    const ManoeuvreSetup& setup, bool& solved) {
  solved = !setup.propeller_rps.has_value();
  if (setup.propeller_rps) return *setup.propeller_rps;
  if (model.ship.propellers.empty()) return 0.0;  // a towed or unpowered hull coasts
  return self_propulsion_rps(model, params, setup.approach_speed_m_s);
}

ManoeuvreRun run(const SimulationModel& model, const ModelParameters<double>& params,
                 const ManoeuvreSetup& setup, RudderProgram& rudder, double execute_time,
                 double duration, std::function<bool(const SimulationRecord&)> stop_after = {},
                 double initial_rudder_rad = 0.0) {
  ManoeuvreRun out;
  SimulationSetup s;
  s.stop_after = std::move(stop_after);
  s.initial_state = rest_state(model, setup.approach_speed_m_s, setup.initial_heading_rad);
  if (setup.initial_u_m_s) s.initial_state(kU) = *setup.initial_u_m_s;
  if (setup.initial_v_m_s) s.initial_state(kV) = *setup.initial_v_m_s;
  if (setup.initial_r_rad_s) s.initial_state(kR) = *setup.initial_r_rad_s;
  if (setup.initial_roll_rad) s.initial_state(kRoll) = *setup.initial_roll_rad;
  if (setup.initial_roll_rate_rad_s) s.initial_state(kP) = *setup.initial_roll_rate_rad_s;
  s.initial_state(kRudder) = initial_rudder_rad;
  s.rudder_angle_prescribed = setup.rudder_angle_prescribed;
  s.propeller_rps = approach_rps(model, params, setup, out.propeller_rps_solved);
  s.duration_s = duration;
  s.output_interval_s = setup.output_interval_s;
  s.integrator = setup.integrator;
  out.propeller_rps = s.propeller_rps;
  out.execute_time_s = execute_time;
  out.result = simulate(model, params, s, rudder);
  return out;
}

}  // namespace

ManoeuvreRun run_turning(const SimulationModel& model, const ModelParameters<double>& params,
                         const ManoeuvreSetup& setup, double rudder_rad) {
  StepRudder rudder(setup.approach_time_s, rudder_rad);
  std::function<bool(const SimulationRecord&)> stop;
  if (setup.stop_after_heading_change_rad) {
    const double limit = *setup.stop_after_heading_change_rad, execute = setup.approach_time_s;
    // Against the heading at the last record up to the execute (the state's heading is continuous).
    stop = [limit, execute, psi0 = setup.initial_heading_rad](const SimulationRecord& r) mutable {
      if (r.time_s <= execute + 1e-9) {
        psi0 = r.state(kYaw);
        return false;
      }
      return std::abs(r.state(kYaw) - psi0) > limit;
    };
  }
  return run(model, params, setup, rudder, setup.approach_time_s, setup.approach_time_s + setup.duration_s,
             std::move(stop));
}

ManoeuvreRun run_zigzag(const SimulationModel& model, const ModelParameters<double>& params,
                        const ManoeuvreSetup& setup, double rudder_rad, double check_rad) {
  ZigzagRudder rudder(setup.approach_time_s, rudder_rad, check_rad, setup.initial_heading_rad);
  return run(model, params, setup, rudder, setup.approach_time_s, setup.approach_time_s + setup.duration_s);
}

ManoeuvreRun run_rudder_history(const SimulationModel& model, const ModelParameters<double>& params,
                                const ManoeuvreSetup& setup, std::vector<double> time_s,
                                std::vector<double> rudder_rad) {
  const double first = rudder_rad.empty() ? 0.0 : rudder_rad.front();
  TabulatedRudder rudder(std::move(time_s), std::move(rudder_rad));
  return run(model, params, setup, rudder, 0.0, setup.duration_s, {}, first);
}

std::vector<TrackSample> track_samples(const SimulationResult& result) {
  std::vector<TrackSample> out;
  out.reserve(result.records.size());
  for (const auto& r : result.records) {
    const auto& x = r.state;
    TrackSample s;
    s.time_s = r.time_s;
    s.x_m = x(kX);
    s.y_m = x(kY);
    s.heading_rad = x(kYaw);
    s.drift_rad = drift_angle(x);
    s.roll_rad = x(kRoll);
    s.u_m_s = x(kU);
    s.v_m_s = x(kV);
    s.yaw_rate_rad_s = x(kR);
    s.rudder_rad = x(kRudder);
    out.push_back(s);
  }
  return out;
}

CaptiveForces captive_forces(const SimulationModel& model, const ModelParameters<double>& params,
                             const CaptiveCondition& c) {
  CaptiveForces out;
  StateVector<double> x = rest_state(model, 0.0, 0.0);
  x(kU) = c.speed_m_s * std::cos(c.drift_rad);
  x(kV) = c.speed_m_s * std::sin(c.drift_rad);
  x(kR) = c.yaw_rate_rad_s;
  x(kRoll) = c.heel_rad;
  x(kRudder) = c.rudder_rad;
  if (c.propeller_rps) {
    out.propeller_rps = *c.propeller_rps;
  } else if (!model.ship.propellers.empty()) {
    out.propeller_rps = self_propulsion_rps(model, params, c.speed_m_s);
  }
  Commands<double> cmd;
  cmd.rudder_order_rad = c.rudder_rad;
  cmd.rudder_angle_prescribed = true;
  cmd.propeller_rps = out.propeller_rps;
  RhsWorkspace<double> ws;
  ForceBreakdown<double> b;
  state_derivative(model, params, x, cmd, ws, &b);
  out.hull = b.hull;
  out.rudders = b.rudder;
  out.propellers = b.propeller;
  out.hydrodynamic = b.hull;
  out.hydrodynamic += b.rudder;
  out.hydrodynamic += b.propeller;
  return out;
}

}  // namespace dissel
