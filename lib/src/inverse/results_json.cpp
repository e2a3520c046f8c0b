#include "dissel/inverse/results_json.h"
#include "dissel/core/units.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dissel/core/error.h"
#include "dissel/io/text.h"
#include "dissel/manoeuvres/results_json.h"  // check_rudder_order

namespace dissel {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

double inverse_approach_speed(std::optional<double> speed_kn, std::optional<double> speed_m_s,
                              const InverseArgumentNames& names) {
  if (speed_kn.has_value() == speed_m_s.has_value())
    throw InputError(names.source, names.speed_kn, "one of " + names.speed_kn + " or " + names.speed_m_s,
                     "neither or both");
  const double speed = speed_m_s ? *speed_m_s : *speed_kn * kKnot;
  if (!(speed > 0.0 && std::isfinite(speed)))
    throw InputError(names.source, speed_m_s ? names.speed_m_s : names.speed_kn, "a positive speed",
                     format_number(speed_m_s ? *speed_m_s : *speed_kn));
  return speed;
}

void check_inverse_options(const InverseOptions& o, const Ship& ship, const InverseArgumentNames& names) {
  if (!(o.num_threads >= 0))
    throw InputError(names.source, names.threads, "0 (all cores) or a positive count", std::to_string(o.num_threads));
  if (!(o.function_tolerance > 0 && o.function_tolerance < 1))
    throw InputError(names.source, names.function_tolerance, "a relative tolerance in (0, 1)",
                     format_number(o.function_tolerance));
  if (!(o.stall_chi2 >= 0 && std::isfinite(o.stall_chi2)))
    throw InputError(names.source, names.stall_chi2, "a chi-square gain >= 0 (0 turns the rule off)",
                     format_number(o.stall_chi2));
  if (!(o.heading_noise_rad > 0))
    throw InputError(names.source, names.heading_noise, "a positive noise", format_number(o.heading_noise_rad / kDegree));
  if (!(o.speed_noise_m_s > 0))
    throw InputError(names.source, names.speed_noise, "a positive noise", format_number(o.speed_noise_m_s));
  if (o.initial_rudder_rad) check_rudder_order(ship, *o.initial_rudder_rad / kDegree, names.source, names.initial_rudder);
}

nlohmann::json inverse_result_json(const Ship& ship, const InverseOptions& o, const InverseResult& r) {
  using Json = nlohmann::json;
  Json limits = Json::array();
  for (const auto& l : r.active_limits) {
    Json j = {{"kind", l.kind}, {"start_s", l.start_s}, {"end_s", l.end_s}};
    if (l.kind == "max_angle") j["rudder_deg"] = l.value / kDegree;
    else j["rate_deg_s"] = l.value / kDegree;
    limits.push_back(j);
  }
  double max_sigma = 0;
  for (double s : r.rudder_sigma_rad) max_sigma = std::max(max_sigma, s);
  return Json{{"ship", ship.name},
              {"method", r.method},
              {"status", r.status},
              {"warnings", r.warnings},
              {"rms_track_error_m", finite_or_zero(r.rms_track_error_m)},
              {"rms_track_error_all_fixes_m", finite_or_zero(r.rms_all_fixes_m)},
              {"max_track_error_m", finite_or_zero(r.max_track_error_m)},
              {"rms_single_shooting_m",
               std::isfinite(r.rms_single_shooting_m) ? Json(r.rms_single_shooting_m) : Json(nullptr)},
              {"outliers", r.outliers},
              {"noise_m", r.noise_m},
              {"noise_estimated", r.noise_estimated},
              {"iterations", r.iterations},
              {"solves", r.solves},
              {"termination", r.termination},
              {"converged", r.stopping == "closed_form" ? Json(nullptr) : Json(r.converged)},
              {"stopping", r.stopping},
              {"band", kInverseBandDescription},
              {"active_limits", limits},
              {"smoothing_weight_1_rad", r.smoothing_weight},
              {"smoothing_choice", r.smoothing_choice},
              {"rudder_prior", kRudderPriorNames[o.rudder_prior == InverseOptions::RudderPrior::kHeld ? 1 : 0]},
              {"steady_start", o.steady_start},
              {"initial_rudder_deg", o.initial_rudder_rad ? Json(*o.initial_rudder_rad / kDegree) : Json(nullptr)},
              {"knot_spacing_s", r.knot_spacing_s},
              {"knots", r.knot_time_s.size()},
              {"segment_s", r.segment_s},
              {"segments", r.segments},
              {"time_step_s", r.time_step_s},
              {"yaw_time_constant_s", r.yaw_time_constant_s},
              {"max_continuity_defect_m", r.max_continuity_defect_m},
              {"propeller_rps", r.propeller_rps},
              {"propeller_rps_solved", r.propeller_rps_solved},
              {"covariance_computed", r.covariance_ok},
              {"well_determined", r.well_determined},
              {"max_rudder_sigma_deg", max_sigma / kDegree}};
}

}  // namespace dissel
