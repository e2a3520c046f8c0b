#include "manoeuvre_common.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <system_error>

#include "commands.h"
#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/text.h"

namespace dissel::cli {

void add_speed_options(CLI::App* sub, CommonOptions& o, bool required) {
  auto* kn = sub->add_option("--speed-kn", o.speed_kn, "Approach speed [kn]");
  auto* ms = sub->add_option("--speed-m-s", o.speed_m_s, "Approach speed [m/s]");
  kn->excludes(ms);
  ms->excludes(kn);
  if (required)
    sub->callback([kn, ms]() {
      if (kn->count() + ms->count() == 0) throw CLI::RequiredError("--speed-kn or --speed-m-s");
    });
}

void add_common(CLI::App* sub, CommonOptions& o, bool speed_required, const std::string& file_name,
                const std::string& file_help) {
  sub->add_option(file_name, o.ship_path, file_help)->required();
  add_speed_options(sub, o, speed_required);
  sub->add_option("--propeller-rps", o.propeller_rps,
                  "Propeller rate [1/s] (default: self-propulsion at the approach speed)");
  sub->add_option("--duration-s", o.duration_s, "Duration after the execute [s]");
  sub->add_option("--initial-heading-deg", o.heading_deg, "Initial heading [deg]");
  sub->add_option("--output-interval-s", o.output_interval_s, "Time between output samples [s]");
  sub->add_option("--time-step-s", o.time_step_s,
                  "Integration step [s] (rk4's step; dopri5's first step; default 0.05)");
  sub->add_option("--integrator", o.integrator,
                  "dopri5 (adaptive, error-controlled; the default) or rk4 (fixed step)")
      ->check(CLI::IsMember({"rk4", "dopri5"}));
  sub->add_option("--tolerance", o.tolerance,
                  "dopri5's relative and absolute error tolerance per step (default " +
                      format_number(IntegratorOptions{}.relative_tolerance) + ")");
  sub->add_option("--out", o.out_dir, "Folder for timeseries.csv");
  sub->add_flag("--json", o.json, "Machine-readable output");
}

double speed_m_s(const CommonOptions& o) {
  const double v = o.speed_m_s ? *o.speed_m_s : o.speed_kn.value_or(0.0) * kKnot;
  if (!(v > 0.0) || !std::isfinite(v))
    throw InputError("command line", o.speed_m_s ? "--speed-m-s" : "--speed-kn", "a positive speed",
                     std::to_string(v));
  return v;
}

ManoeuvreSetup setup_from(const CommonOptions& o, double default_duration) {
  ManoeuvreSetup s;
  s.approach_speed_m_s = speed_m_s(o);
  s.propeller_rps = o.propeller_rps;
  s.initial_heading_rad = o.heading_deg * kDeg;
  s.duration_s = o.duration_s.value_or(default_duration);
  if (!(s.duration_s > 0.0 && s.duration_s <= kMaxDurationS))
    throw InputError("command line", "--duration-s",
                     "a positive duration of at most " + csv_number(kMaxDurationS) + " s (a day)",
                     csv_number(s.duration_s));
  if (!(o.output_interval_s > 0.0))
    throw InputError("command line", "--output-interval-s", "a positive interval",
                     std::to_string(o.output_interval_s));
  if (!(o.time_step_s > 0.0))
    throw InputError("command line", "--time-step-s", "a positive step",
                     std::to_string(o.time_step_s));
  s.output_interval_s = o.output_interval_s;
  s.integrator.method = *enum_from_name<Integrator>(o.integrator);
  s.integrator.time_step_s = o.time_step_s;
  if (o.tolerance)
    apply_tolerance(s.integrator, *o.tolerance, "command line", "--tolerance", "--integrator " + o.integrator,
                    "--integrator dopri5");
  return s;
}

void require_completed(const ManoeuvreRun& run) {
  if (!run.result.completed) throw SimulationFailed(run.result.message);
}

void write_timeseries(const std::string& out_dir, const SimulationModel& model,
                      const ManoeuvreRun& run) {
  if (out_dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir, "", "a folder that can be created", ec.message());
  write_file_atomic(out_dir + "/timeseries.csv", timeseries_csv(model, run.result));
}

void write_outputs(const CommonOptions& o, const SimulationModel& model, const ManoeuvreRun& run) {
  write_timeseries(o.out_dir, model, run);
}

}  // namespace dissel::cli
