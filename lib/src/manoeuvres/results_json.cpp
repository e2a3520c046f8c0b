#include "dissel/manoeuvres/results_json.h"

#include <cmath>
#include <numbers>
#include <optional>

#include "dissel/core/error.h"
#include "dissel/io/text.h"

namespace dissel {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

nlohmann::json opt(const std::optional<double>& v, double scale = 1.0) {
  return v ? nlohmann::json(*v * scale) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json simulation_result_json(const Ship& ship, const ManoeuvreSetup& setup, const ManoeuvreRun& run) {
  const SimulationRecord& last = run.result.records.back();
  const auto& x = last.state;
  return {{"ship", ship.name},
          {"approach_speed_m_s", setup.approach_speed_m_s},
          {"propeller_rps", run.propeller_rps},
          {"propeller_rps_solved", run.propeller_rps_solved},
          {"integrator", name_of(setup.integrator.method)},
          {"duration_s", last.time_s},
          {"samples", run.result.records.size()},
          {"steps", run.result.steps},
          {"rejected_steps", run.result.rejected_steps},
          {"rhs_evaluations", run.result.rhs_evaluations},
          {"final",
           {{"time_s", last.time_s},
            {"x_m", x(kX)},
            {"y_m", x(kY)},
            {"heading_deg", x(kYaw) / kDegree},
            {"u_m_s", x(kU)},
            {"v_m_s", x(kV)},
            {"r_deg_s", x(kR) / kDegree},
            {"roll_deg", x(kRoll) / kDegree},
            {"rudder_deg", x(kRudder) / kDegree}}}};
}

nlohmann::json turning_result_json(const Ship& ship, double rudder_deg, const ManoeuvreSetup& setup,
                                   const ManoeuvreRun& run, const TurningMeasures& m) {
  const double lpp = ship.particulars.length_pp_m;
  return {{"ship", ship.name},
          {"rudder_deg", rudder_deg},
          {"approach_speed_m_s", setup.approach_speed_m_s},
          {"propeller_rps", run.propeller_rps},
          {"propeller_rps_solved", run.propeller_rps_solved},
          {"advance_m", opt(m.advance_m)},
          {"transfer_m", opt(m.transfer_m)},
          {"tactical_diameter_m", opt(m.tactical_diameter_m)},
          {"steady_turning_diameter_m", opt(m.steady_diameter_m)},
          {"advance_lpp", opt(m.advance_m, 1.0 / lpp)},
          {"tactical_diameter_lpp", opt(m.tactical_diameter_m, 1.0 / lpp)},
          {"steady_turning_diameter_lpp", opt(m.steady_diameter_m, 1.0 / lpp)},
          {"speed_loss_ratio", opt(m.speed_loss_ratio)},
          {"steady_speed_ratio", opt(m.steady_speed_ratio)},
          {"steady_heel_deg", opt(m.steady_heel_rad, 1.0 / kDegree)},
          {"steady_drift_deg", opt(m.steady_drift_rad, 1.0 / kDegree)},
          {"steady_yaw_rate_deg_s", opt(m.steady_yaw_rate_rad_s, 1.0 / kDegree)},
          {"time_to_90_s", opt(m.time_to_90_s)},
          {"time_to_180_s", opt(m.time_to_180_s)},
          {"warnings", m.warnings}};
}

nlohmann::json zigzag_result_json(const Ship& ship, double rudder_deg, double heading_deg, const ManoeuvreSetup& setup,
                                  const ManoeuvreRun& run, const ZigzagMeasures& m) {
  return {{"ship", ship.name},
          {"rudder_deg", rudder_deg},
          {"heading_deg", heading_deg},
          {"approach_speed_m_s", setup.approach_speed_m_s},
          {"propeller_rps", run.propeller_rps},
          {"first_overshoot_deg", opt(m.first_overshoot_rad, 1 / kDegree)},
          {"second_overshoot_deg", opt(m.second_overshoot_rad, 1 / kDegree)},
          {"time_to_second_execute_s", opt(m.time_to_second_execute_s)},
          {"initial_turning_time_s", opt(m.initial_turning_time_s)},
          {"warnings", m.warnings}};
}

void check_rudder_order(const Ship& ship, double order_deg, const std::string& source, const std::string& where) {
  const double stop_deg = ship.rudders.empty() ? 0.0 : ship.rudders.front().max_angle_rad / kDegree;
  if (!std::isfinite(order_deg) || std::abs(order_deg) > stop_deg * (1.0 + 1e-12)) {
    throw InputError(source, where,
                     ship.rudders.empty()
                         ? std::string("a rudder angle of 0 (the ship has no rudder)")
                         : "a rudder angle within the rudder's stop, |angle| <= " + format_number(stop_deg) +
                               " deg (rudders[0].max_angle_deg of " + ship.name + ")",
                     format_number(order_deg) + " deg");
  }
}

void apply_tolerance(IntegratorOptions& integrator, double tolerance, const std::string& source, const std::string& where,
                     const std::string& integrator_spelled, const std::string& dopri5_spelled) {
  if (integrator.method != Integrator::kDopri5)
    throw InputError(source, where, "the adaptive integrator (" + dopri5_spelled + ")", integrator_spelled);
  if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 1.0))
    throw InputError(source, where, "a tolerance between 0 and 1", format_number(tolerance));
  integrator.relative_tolerance = integrator.absolute_tolerance = tolerance;
}

}  // namespace dissel
