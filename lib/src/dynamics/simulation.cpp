#include "dissel/dynamics/simulation.h"
#include "dissel/core/units.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "dissel/core/error.h"
#include "dissel/core/interpolation.h"
#include "dissel/dynamics/integrators.h"

namespace dissel {
namespace {


std::string describe_state(double t, const StateVector<double>& x) {
  std::ostringstream s;
  s.precision(5);
  s << "t = " << t << " s: x = " << x(kX) << " m, y = " << x(kY) << " m, z = " << x(kZ)
    << " m, roll = " << x(kRoll) / kDeg << " deg, pitch = " << x(kPitch) / kDeg
    << " deg, heading = " << x(kYaw) / kDeg << " deg, u = " << x(kU) << " m/s, v = " << x(kV)
    << " m/s, w = " << x(kW) << " m/s, p = " << x(kP) / kDeg << " deg/s, q = " << x(kQ) / kDeg
    << " deg/s, r = " << x(kR) / kDeg << " deg/s, rudder = " << x(kRudder) / kDeg << " deg";
  return s.str();
}

// Why a state is not physical any more, or empty if it is.
std::string divergence_reason(const StateVector<double>& x, double reference_speed) {
  if (!x.allFinite()) return "a state variable is not finite";
  if (std::abs(x(kRoll)) > 80 * kDeg) return "the ship capsized (|roll| > 80 deg)";
  if (std::abs(x(kPitch)) > 45 * kDeg) return "|pitch| > 45 deg";
  const double speed = std::sqrt(x(kU) * x(kU) + x(kV) * x(kV) + x(kW) * x(kW));
  if (speed > 10.0 * std::max(reference_speed, 1.0)) return "the speed grew tenfold";
  return {};
}

}  // namespace

TabulatedRudder::TabulatedRudder(std::vector<double> time_s, std::vector<double> angle_rad)
    : t_(std::move(time_s)), a_(std::move(angle_rad)) {}

double TabulatedRudder::order_rad(double t, const StateVector<double>&) const {
  return interpolate_held(t_, a_, t);
}

double TabulatedRudder::next_break_s(double t) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  return it == t_.end() ? std::numeric_limits<double>::infinity() : *it;
}

ZigzagRudder::ZigzagRudder(double execute_time_s, double rudder_rad, double check_rad,
                           double initial_heading_rad)
    : t0_(execute_time_s), rudder_(std::abs(rudder_rad)), check_(std::abs(check_rad)),
      psi0_(initial_heading_rad), sign_(rudder_rad >= 0 ? 1.0 : -1.0) {}

double ZigzagRudder::order_rad(double t, const StateVector<double>&) const {
  return t >= t0_ ? sign_ * rudder_ : 0.0;
}

double ZigzagRudder::switching_function(double t, const StateVector<double>& x) const {
  if (t < t0_) return 1.0;
  // Positive rudder turns to starboard: the heading change goes negative, and the rudder
  // reverses where it reaches -check (and +check on the way back).
  const double change = x(kYaw) - psi0_;
  return sign_ > 0 ? change + check_ : check_ - change;
}

void ZigzagRudder::on_switch(double t, const StateVector<double>&) {
  sign_ = -sign_;
  executes_.push_back(t);
}

SimulationResult simulate(const SimulationModel& model, const ModelParameters<double>& params,
                          const SimulationSetup& setup, RudderProgram& rudder) {
  SimulationResult result;
  RhsWorkspace<double> ws;
  StateVector<double> x = setup.initial_state;
  const double reference_speed = std::abs(x(kU));
  // The order at a stage time, within the current step [t_a, t_b]: at t_b its left limit
  // (the step ends on a break, where a right-continuous order would already have jumped).
  double stage_limit = 0.0;
  auto f = [&](double t_stage, const StateVector<double>& state) {
    ++result.rhs_evaluations;
    Commands<double> c;
    c.rudder_order_rad = rudder.order_rad(std::min(t_stage, stage_limit), state);
    c.rudder_angle_prescribed = setup.rudder_angle_prescribed;
    c.propeller_rps = setup.propeller_rps;
    return state_derivative(model, params, state, c, ws);
  };
  auto record = [&](double t, const StateVector<double>& state) {
    SimulationRecord r;
    r.time_s = t;
    r.state = state;
    r.rudder_order_rad = rudder.order_rad(t, state);
    if (setup.rudder_angle_prescribed) r.state(kRudder) = r.rudder_order_rad;
    Commands<double> c;
    c.rudder_order_rad = r.rudder_order_rad;
    c.rudder_angle_prescribed = setup.rudder_angle_prescribed;
    c.propeller_rps = setup.propeller_rps;
    state_derivative(model, params, state, c, ws, &r.forces);
    result.records.push_back(r);
  };
  const double out_dt = setup.output_interval_s;
  const IntegratorOptions& opt = setup.integrator;
  const bool adaptive = opt.method != Integrator::kRk4;
  // dopri5: the stages of the last attempt (for the dense output), and f(t, x) when the last
  // accepted step's k7 is it (no break or switch at its end).
  Dopri5Stages<StateVector<double>> stages;
  std::optional<StateVector<double>> first_stage;
  // One attempt from (t, x) of size `step`; for dopri5 also its error test.
  auto attempt = [&](double t0, const StateVector<double>& x0, double step, StateVector<double>& x1,
                     Dopri5Stages<StateVector<double>>* keep = nullptr, const StateVector<double>* k1 = nullptr) {
    stage_limit = std::nextafter(t0 + step, t0);
    if (!adaptive) {
      x1 = rk4_step(f, t0, x0, step);
      return AdaptiveStepResult{true, 0.0, step};
    }
    return dopri5_step(f, t0, x0, step, opt.relative_tolerance, opt.absolute_tolerance, x1, keep, k1);
  };
  // Output times as multiples of the interval (not a running sum, which drifts by rounding).
  long output_index = 0;
  double t = 0.0, h = opt.time_step_s, next_output = 0.0;
  record(t, x);
  next_output = double(++output_index) * out_dt;
  const double t_end = setup.duration_s;
  while (t < t_end - 1e-9) {
    // A time within 1e-9 s of a break is the break itself: the order there is the new one.
    if (const double brk = rudder.next_break_s(t - 1e-9); std::abs(brk - t) < 1e-9) t = brk;
    // Land exactly on break times (and, for rk4, on output times); a step never straddles
    // one. dopri5's outputs come from its dense output, so they do not bound its steps.
    const double target =
        std::min({adaptive ? t_end : next_output, t_end, rudder.next_break_s(t + 1e-9)});
    const double step = std::min(adaptive ? std::min(h, opt.max_step_s) : opt.time_step_s, target - t);
    StateVector<double> x_new;
    const AdaptiveStepResult s =
        attempt(t, x, step, x_new, &stages, first_stage ? &*first_stage : nullptr);
    if (adaptive) {
      h = s.next_step;
      if (!s.accepted || !x_new.allFinite()) {
        ++result.rejected_steps;
        if (!x_new.allFinite()) h = 0.25 * step;
        if (h < 1e-8) {
          result.message = "the adaptive step fell below 1e-8 s at " + describe_state(t, x);
          return result;
        }
        continue;
      }
    }
    double t_new = (target - (t + step) < 1e-9) ? target : t + step;
    const double t_step_end = t_new;
    const StateVector<double> x_attempted = x_new;
    // A switch inside the step: its time by Illinois regula falsi on g(t + s, x(t + s)),
    // each x(t + s) one step of size s from (t, x) with the same method, to 1e-9 s; the step
    // is then taken to the switch (g <= 0 there) and the programme switches.
    const double g0 = rudder.switching_function(t, x);
    bool switched = false;
    if (g0 > 0.0 && x_new.allFinite() && rudder.switching_function(t_new, x_new) <= 0.0) {
      double s_lo = 0.0, g_lo = g0, s_hi = t_new - t, g_hi = rudder.switching_function(t_new, x_new);
      StateVector<double> x_hi = x_new, x_try;
      int side = 0;
      for (int iter = 0; iter < 100 && s_hi - s_lo > 1e-9; ++iter) {
        double s_try = (s_lo * g_hi - s_hi * g_lo) / (g_hi - g_lo);
        if (!(s_try > s_lo && s_try < s_hi)) s_try = 0.5 * (s_lo + s_hi);
        attempt(t, x, s_try, x_try);
        const double g = rudder.switching_function(t + s_try, x_try);
        if (g > 0.0) {
          s_lo = s_try, g_lo = g;
          if (side == -1) g_hi *= 0.5;
          side = -1;
        } else {
          s_hi = s_try, g_hi = g, x_hi = x_try;
          if (side == 1) g_lo *= 0.5;
          side = 1;
        }
      }
      if (t + s_hi < t_new) t_new = t + s_hi;
      x_new = x_hi;
      switched = true;
    }
    // dopri5's outputs inside the step come from the dense output of the step as attempted
    // (up to a switch the order was the step's, so its trajectory is the run's).
    const StateVector<double> x_old = x;
    const double t_old = t;
    x = x_new;
    t = t_new;
    ++result.steps;
    if (adaptive) {
      const bool break_at_end = std::abs(rudder.next_break_s(t - 1e-9) - t) < 1e-9;
      if (switched || break_at_end)
        first_stage.reset();
      else
        first_stage = stages.k7;
    }
    if (const std::string why = divergence_reason(x, reference_speed); !why.empty()) {
      result.message = "the simulation diverged (" + why + ") at " + describe_state(t, x) +
                       ". Try a smaller time step, or check the ship's mass, inertia and force constants.";
      return result;
    }
    // The output times up to the step's end (rk4 lands on them; dopri5 interpolates those
    // inside), those before a switch with the order before it; then the end of the run when
    // it is not on the output grid. True when the caller's stop condition ended the run.
    auto emit_outputs = [&](bool through_end) {
      while (next_output < t + (through_end ? 1e-9 : -1e-9)) {
        const bool at_step_end = std::abs(next_output - t) < 1e-9;
        const double t_out = at_step_end ? t : next_output;
        if (at_step_end)
          record(t, x);
        else
          record(t_out, dopri5_dense_output(x_old, x_attempted, t_step_end - t_old, stages,
                                            (t_out - t_old) / (t_step_end - t_old)));
        next_output = double(++output_index) * out_dt;
        if (setup.stop_after && t_out < t_end - 1e-9 && setup.stop_after(result.records.back())) {
          result.completed = true;
          result.stopped_early = true;
          std::ostringstream m;
          m << "completed early at t = " << t_out << " s (the caller's stop condition)";
          result.message = m.str();
          return true;
        }
      }
      return false;
    };
    if (emit_outputs(false)) return result;
    if (switched) {
      rudder.on_switch(t, x);
      result.switch_times_s.push_back(t);
      result.switch_states.push_back(x);
    }
    if (emit_outputs(true)) return result;
    if (t >= t_end - 1e-9 && result.records.back().time_s < t - 1e-9) record(t, x);
  }
  result.completed = true;
  result.message = "completed";
  return result;
}

double self_propulsion_rps(const SimulationModel& model, const ModelParameters<double>& params,
                           double speed_m_s) {
  const StateVector<double> x = rest_state(model, speed_m_s, 0.0);
  RhsWorkspace<double> ws;
  auto surge_force = [&](double n) {
    Commands<double> c;
    c.propeller_rps = n;
    c.rudder_angle_prescribed = true;
    ForceBreakdown<double> b;
    state_derivative(model, params, x, c, ws, &b);
    return b.hydrostatic.force.x() + b.hull.force.x() + b.rudder.force.x() + b.propeller.force.x();
  };
  double lo = 0.01, hi = 100.0;
  double f_lo = surge_force(lo), f_hi = surge_force(hi);
  if (model.ship.propellers.empty() || !(f_lo < 0.0 && f_hi > 0.0)) {
    throw InputError(model.ship.source_file, "/propellers",
                     "propellers that can balance the resistance at " + std::to_string(speed_m_s) +
                         " m/s between 0.01 and 100 rps",
                     "a surge force of " + std::to_string(f_lo) + " N at 0.01 rps and " +
                         std::to_string(f_hi) + " N at 100 rps");
  }
  // Bisection refined by the secant (Illinois); the surge force grows with n.
  for (int i = 0; i < 200 && hi - lo > 1e-10 * hi; ++i) {
    double n = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(n > lo && n < hi)) n = 0.5 * (lo + hi);
    const double fn = surge_force(n);
    if (fn == 0.0) return n;
    if (fn < 0.0) {
      lo = n, f_lo = fn;
      f_hi *= 0.5;
    } else {
      hi = n, f_hi = fn;
      f_lo *= 0.5;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace dissel
