// The time-domain simulator (double precision): integrates the state under a rudder
// programme with the propeller rate held constant, records the time series with the forces,
// and stops with the time and state at which a run diverges. Output files are written by
// the tools, atomically, from a finished result only.
#pragma once

#include <memory>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "dissel/dynamics/model.h"
#include "dissel/dynamics/rhs.h"

namespace dissel {

struct IntegratorOptions {
  Integrator method = Integrator::kRk4;  // fixed step, or adaptive (core/model_choices.h)
  double time_step_s = 0.1;    // rk4 step; dopri5 initial step
  double relative_tolerance = 1e-6, absolute_tolerance = 1e-6;  // dopri5
  double max_step_s = 1.0;     // dopri5
};

// Decides the rudder order. The simulator evaluates the order at every stage of a step, and
// makes the steps land on the programme's break times (where the order jumps or kinks), so
// that no step straddles a discontinuity: the integrator keeps its order of accuracy. A
// programme whose order switches on the state (a zigzag's reversals) gives a switching
// function, positive until the switch; the simulator locates its zero inside the step to
// the integrator's accuracy (the step is redone to that time) and calls on_switch there.
// The order is right-continuous: at a break time it is the new value.
class RudderProgram {
 public:
  virtual ~RudderProgram() = default;
  virtual double order_rad(double t, const StateVector<double>& x) const = 0;
  // The first break time after t, or +infinity.
  virtual double next_break_s(double /*t*/) const { return std::numeric_limits<double>::infinity(); }
  // g(t, x) > 0 until the next switch; the default never switches.
  virtual double switching_function(double /*t*/, const StateVector<double>& /*x*/) const { return 1.0; }
  virtual void on_switch(double /*t*/, const StateVector<double>& /*x*/) {}
};

// Zero until the execute time, then `angle`: the turning-circle order.
class StepRudder : public RudderProgram {
 public:
  StepRudder(double execute_time_s, double angle_rad) : t0_(execute_time_s), angle_(angle_rad) {}
  double order_rad(double t, const StateVector<double>&) const override { return t >= t0_ ? angle_ : 0.0; }
  double next_break_s(double t) const override {
    return t < t0_ ? t0_ : std::numeric_limits<double>::infinity();
  }

 private:
  double t0_, angle_;
};

// Linear interpolation in a (time, angle) table, held at its ends; its times are breaks.
class TabulatedRudder : public RudderProgram {
 public:
  TabulatedRudder(std::vector<double> time_s, std::vector<double> angle_rad);
  double order_rad(double t, const StateVector<double>&) const override;
  double next_break_s(double t) const override;

 private:
  std::vector<double> t_, a_;
};

// The delta/psi zigzag: at the execute time the rudder goes to +delta (turning to
// starboard, so the heading decreases) or -delta; each time the heading change from the
// initial heading reaches the check angle on the side the ship is turning to, it reverses.
// The reversals are switches, located in time (execute_times()).
class ZigzagRudder : public RudderProgram {
 public:
  ZigzagRudder(double execute_time_s, double rudder_rad, double check_rad, double initial_heading_rad);
  double order_rad(double t, const StateVector<double>& x) const override;
  double next_break_s(double t) const override {
    return t < t0_ ? t0_ : std::numeric_limits<double>::infinity();
  }
  double switching_function(double t, const StateVector<double>& x) const override;
  void on_switch(double t, const StateVector<double>& x) override;
  const std::vector<double>& execute_times() const { return executes_; }

 private:
  double t0_, rudder_, check_, psi0_;
  double sign_;  // +1: order +rudder (heading should go down), -1: order -rudder
  std::vector<double> executes_;
};

struct SimulationRecord {
  double time_s = 0;
  StateVector<double> state;
  double rudder_order_rad = 0;
  ForceBreakdown<double> forces;
};

struct SimulationResult {
  std::vector<SimulationRecord> records;
  bool completed = false;
  bool stopped_early = false;  // completed, ended by SimulationSetup::stop_after before the duration
  std::string message;  // why it stopped early: the time and the state at divergence
  int steps = 0, rejected_steps = 0, rhs_evaluations = 0;
  // The rudder switches located inside steps (a zigzag's reversals): their times and the
  // state there, between the output records.
  std::vector<double> switch_times_s;
  std::vector<StateVector<double>> switch_states;
};

struct SimulationSetup {
  StateVector<double> initial_state;
  double propeller_rps = 0.0;
  double duration_s = 600.0;
  double output_interval_s = 1.0;
  IntegratorOptions integrator;
  // Optional: ends the run (completed, stopped_early) as soon as it returns true for a new
  // output record, when the caller has what it needs. The records up to there are exactly
  // those of the full run.
  std::function<bool(const SimulationRecord&)> stop_after;
  // The program gives the blade's actual angle (a measured rudder history), not an order
  // that the steering gear follows: the forces see it directly, and each record's rudder
  // state is it.
  bool rudder_angle_prescribed = false;
};

SimulationResult simulate(const SimulationModel& model, const ModelParameters<double>& params,
                          const SimulationSetup& setup, RudderProgram& rudder);

// The propeller rate at which the ship is self-propelled (surge acceleration zero) at
// `speed_m_s` straight ahead with the rudder amidships. Throws InputError if there is none
// between 0.01 and 100 rps (no propellers, or a thrust curve that cannot balance the hull).
double self_propulsion_rps(const SimulationModel& model, const ModelParameters<double>& params,
                           double speed_m_s);

// Drift angle [17] beta = atan2(v, u).
inline double drift_angle(const StateVector<double>& x) { return std::atan2(x(kV), x(kU)); }

}  // namespace dissel
