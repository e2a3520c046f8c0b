// dissel invert: the rudder history that makes the ship follow a track (issue 5,
// docs/inverse.md). Writes OUT/rudder.csv, OUT/track.csv, OUT/residuals.csv and
// OUT/summary.json, each atomically, after the inverse has finished. A fit that does not
// follow the track, or that Ceres did not converge on, is still written, flagged in the
// summary, and the exit code is 3.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "commands.h"
#include "dissel/core/error.h"
#include "dissel/inverse/inverse.h"
#include "dissel/inverse/results_json.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/ship_file.h"
#include "manoeuvre_common.h"

namespace dissel::cli {
namespace {

using Json = nlohmann::json;

struct InvertOptions {
  std::string ship_path, track_path, out_dir, method = "least-squares", rudder_prior = "smooth",
      smoothing_rule = "evidence";
  std::optional<double> speed_kn, speed_m_s, propeller_rps, noise_m, knot_spacing_s, segment_s, time_step_s,
      smoothing_weight, initial_rudder_deg;
  bool unsteady_start = false;
  double heading_noise_deg = 1.0, speed_noise_m_s = 0.05;
  double function_tolerance = 1e-8, stall_chi2 = 1.0;
  int threads = 0;
  bool json = false;
};

void row(std::ostringstream& out, std::initializer_list<double> values) {
  bool first = true;
  for (double v : values) {
    if (!std::isfinite(v)) throw std::runtime_error("non-finite value in an inverse result");
    out << (first ? "" : ",") << csv_number(v);
    first = false;
  }
  out << "\n";
}

std::string rudder_csv(const InverseResult& r) {
  std::ostringstream out;
  out << "# dissel invert (" << r.method << "): rudder angle at the knots, linear between them; "
      << "positive turns the ship to starboard (docs/frames.md). 95 % band: +-1.96 sqrt(sigma^2 + bias^2), sigma the "
         "posterior standard deviation from the noise, bias the estimated smoothing bias (docs/inverse.md); model "
         "error is not in it.\n";
  out << "time_s,rudder_deg,rudder_lo_deg,rudder_hi_deg,sigma_deg,bias_deg\n";
  for (std::size_t k = 0; k < r.knot_time_s.size(); ++k)
    row(out, {r.knot_time_s[k], r.rudder_rad[k] / kDeg, r.rudder_lo_rad[k] / kDeg, r.rudder_hi_rad[k] / kDeg,
              k < r.rudder_sigma_rad.size() ? r.rudder_sigma_rad[k] / kDeg : 0.0,
              k < r.rudder_bias_rad.size() ? r.rudder_bias_rad[k] / kDeg : 0.0});
  return out.str();
}

std::string track_csv(const Track& t, const InverseResult& r) {
  std::ostringstream out;
  out << "# dissel invert (" << r.method << "): the track re-simulated under the fitted rudder history, at the "
      << "given fix times (least squares: each multiple-shooting segment from its fitted initial state; "
         "quasi-steady: one shooting from the track's first state).\n";
  out << "time_s,x_m,y_m,heading_deg,u_m_s,v_m_s,r_deg_s,roll_deg,rudder_deg\n";
  for (std::size_t i = 0; i < t.size(); ++i)
    row(out, {t.time_s[i], r.sim_x_m[i], r.sim_y_m[i], r.sim_heading_rad[i] / kDeg, r.sim_u_m_s[i], r.sim_v_m_s[i],
              r.sim_r_rad_s[i] / kDeg, r.sim_roll_rad[i] / kDeg, r.sim_rudder_rad[i] / kDeg});
  return out.str();
}

std::string residuals_csv(const Track& t, const InverseResult& r) {
  std::ostringstream out;
  out << "# dissel invert: re-simulated minus given position; outlier = 1 beyond 5 sigma.\n";
  out << "time_s,x_m,y_m,residual_x_m,residual_y_m,residual_m,outlier\n";
  for (std::size_t i = 0; i < t.size(); ++i)
    row(out, {t.time_s[i], t.x_m[i], t.y_m[i], r.residual_x_m[i], r.residual_y_m[i],
              std::hypot(r.residual_x_m[i], r.residual_y_m[i]), r.outlier[i] ? 1.0 : 0.0});
  return out.str();
}

Json summary_json(const InvertOptions& o, const Ship& ship, const InverseOptions& io, const InverseResult& r) {
  Json j = inverse_result_json(ship, io, r);
  j["ship_file"] = o.ship_path;
  j["track_file"] = o.track_path;
  j["files"] = {{"rudder_csv", o.out_dir + "/rudder.csv"},
                {"track_csv", o.out_dir + "/track.csv"},
                {"residuals_csv", o.out_dir + "/residuals.csv"}};
  return j;
}

int run(const InvertOptions& o) {
  const double speed = inverse_approach_speed(o.speed_kn, o.speed_m_s);
  const Track track = read_track_csv(o.track_path);
  const Ship ship = load_ship(o.ship_path);
  InverseOptions io;
  io.method = o.method == "quasi-steady" ? InverseOptions::Method::kQuasiSteady : InverseOptions::Method::kLeastSquares;
  io.approach_speed_m_s = speed;
  io.propeller_rps = o.propeller_rps;
  io.noise_m = o.noise_m;
  io.knot_spacing_s = o.knot_spacing_s;
  io.segment_s = o.segment_s;
  io.time_step_s = o.time_step_s;
  io.smoothing_weight = o.smoothing_weight;
  io.smoothing_rule = o.smoothing_rule == "discrepancy" ? InverseOptions::SmoothingRule::kDiscrepancy
                                                        : InverseOptions::SmoothingRule::kEvidence;
  io.rudder_prior = rudder_prior_from_name(o.rudder_prior);
  io.steady_start = !o.unsteady_start;
  if (o.initial_rudder_deg) io.initial_rudder_rad = *o.initial_rudder_deg * kDeg;
  io.heading_noise_rad = o.heading_noise_deg * kDeg;
  io.speed_noise_m_s = o.speed_noise_m_s;
  io.num_threads = o.threads;
  io.function_tolerance = o.function_tolerance;
  io.stall_chi2 = o.stall_chi2;
  check_inverse_options(io, ship);
  const SimulationModel model = build_simulation_model(ship);
  const InverseResult r = invert_track(model, model.parameters, track, io);

  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw InputError(o.out_dir, "", "a folder that can be created", ec.message());
  const Json summary = summary_json(o, ship, io, r);
  write_file_atomic(o.out_dir + "/rudder.csv", rudder_csv(r));
  write_file_atomic(o.out_dir + "/track.csv", track_csv(track, r));
  write_file_atomic(o.out_dir + "/residuals.csv", residuals_csv(track, r));
  write_file_atomic(o.out_dir + "/summary.json", summary.dump(2) + "\n");
  if (o.json) {
    std::cout << summary.dump(2) << "\n";
  } else {
    std::cout << "Inverted " << track.size() << " fixes of " << o.track_path << " for " << ship.name << " ("
              << r.method << "): status " << r.status << "\n"
              << std::setprecision(4) << "  track RMS error " << r.rms_track_error_m << " m (noise " << r.noise_m
              << " m" << (r.noise_estimated ? ", estimated" : "") << "), " << r.outliers << " outliers, "
              << r.knot_time_s.size() << " knots every " << r.knot_spacing_s << " s, " << r.iterations
              << " iterations (" << r.termination << (r.converged ? ", converged" : "") << ")\n";
    for (const auto& l : r.active_limits)
      std::cout << "  limit active: " << l.kind << " from " << l.start_s << " s to " << l.end_s << " s\n";
    for (const auto& w : r.warnings) std::cout << "  warning: " << w << "\n";
    std::cout << "  wrote " << o.out_dir << "/{rudder.csv,track.csv,residuals.csv,summary.json}\n";
  }
  if (r.status == "poor_fit" || r.status == "not_converged") {
    std::cerr << "dissel: the inverse did not find a rudder history that follows the track (" << r.status
              << "); the best fit is written and flagged in summary.json\n";
    return 3;
  }
  return 0;
}

}  // namespace

void register_invert_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  auto* sub = app.add_subcommand("invert", "The rudder history that makes the ship follow a track (Ceres)");
  auto o = std::make_shared<InvertOptions>();
  sub->add_option("SHIP", o->ship_path, "Ship file (JSON)")->required();
  sub->add_option("--track", o->track_path,
                  "Track CSV: time_s,x_m,y_m (earth frame, as dissel simulate writes), optional heading_deg, speed_m_s")
      ->required();
  auto* kn = sub->add_option("--speed-kn", o->speed_kn, "Approach speed [kn]");
  auto* ms = sub->add_option("--speed-m-s", o->speed_m_s, "Approach speed [m/s]");
  kn->excludes(ms);
  ms->excludes(kn);
  sub->add_option("--propeller-rps", o->propeller_rps,
                  "Propeller rate [1/s], held (default: self-propulsion at the approach speed)");
  sub->add_option("--noise-m", o->noise_m, "Position noise, standard deviation per axis [m] (default: estimated)");
  sub->add_option("--method", o->method, "least-squares (default) or quasi-steady")
      ->check(CLI::IsMember({"least-squares", "quasi-steady"}));
  sub->add_option("--knot-spacing-s", o->knot_spacing_s, "Rudder knot spacing [s] (default from the data rate and the yaw time constant)");
  sub->add_option("--segment-s", o->segment_s, "Multiple-shooting segment length [s] (default 10 knot spacings)");
  sub->add_option("--time-step-s", o->time_step_s, "RK4 step bound [s] (default from the stiffest mode)");
  sub->add_option("--smoothing-weight", o->smoothing_weight,
                  "Weight of the rudder prior [1/rad] (default: chosen by --smoothing-rule)");
  sub->add_option("--smoothing-rule", o->smoothing_rule,
                  "evidence (default for the smooth prior: the weight of the largest marginal likelihood) or "
                  "discrepancy (the fit's residual equal to the noise; always used by the held prior)")
      ->check(CLI::IsMember({"evidence", "discrepancy"}));
  sub->add_option("--rudder-prior", o->rudder_prior,
                  "smooth (default: second differences, an autopilot or a smooth history) or held (total "
                  "variation: holds joined by moves, as in zigzags, turning circles and a helmsman's steps)")
      ->check(CLI::IsMember(std::vector<std::string>(kRudderPriorNames.begin(), kRudderPriorNames.end())));
  sub->add_option("--initial-rudder-deg", o->initial_rudder_deg,
                  "The rudder angle at the first fix when known (0 for a standard manoeuvre's approach), held within "
                  "0.5 deg [deg]");
  sub->add_flag("--unsteady-start", o->unsteady_start,
                "The track does not start from a steady condition (cut from the middle of a manoeuvre): no "
                "steady-start prior");
  sub->add_option("--heading-noise-deg", o->heading_noise_deg, "Heading noise when the track has heading_deg [deg]");
  sub->add_option("--speed-noise-m-s", o->speed_noise_m_s, "Speed noise when the track has speed_m_s [m/s]");
  sub->add_option("--threads", o->threads, "Threads for Ceres (default 0: all cores)");
  sub->add_option("--function-tolerance", o->function_tolerance,
                  "Ceres' relative function tolerance per solve (default 1e-8)");
  sub->add_option("--stall-chi2", o->stall_chi2,
                  "Stop a solve when three successive iterations lower chi^2 by less than this in all "
                  "(default 1; 0: off)");
  sub->add_option("--out", o->out_dir, "Folder for rudder.csv, track.csv, residuals.csv, summary.json")->required();
  sub->add_flag("--json", o->json, "Print the summary as JSON");
  actions.emplace_back(sub, [o]() { return run(*o); });
}

}  // namespace dissel::cli
