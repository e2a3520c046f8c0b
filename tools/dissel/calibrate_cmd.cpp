// dissel calibrate: fits the constants a calibration campaign names to its data sets
// (docs/calibration.md) and writes DIR/summary.json, DIR/residuals.csv and
// DIR/ship-calibrated.json, each atomically. Progress goes to stderr; DIR/checkpoint.json
// keeps every evaluation while the run lasts, so that an interrupted run resumes, and is
// removed when the run finishes.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>

#include "commands.h"
#include "dissel/calibration/campaign.h"
#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/captive_signs.h"

namespace dissel::cli {
namespace {

struct CalibrateOptions {
  std::string campaign_path, out_dir, checkpoint;
  bool no_checkpoint = false, keep_checkpoint = false;
  int threads = -1;
};

void print_summary(const calibration::Campaign& c, const calibration::FitResult& r) {
  std::cout << "Calibration " << (c.name.empty() ? c.source : c.name) << ": " << r.status
            << (r.message.empty() ? "" : " (" + r.message + ")") << "\n"
            << "chi2 " << r.objective_start << " -> " << r.objective_fit << " over " << r.measurements
            << " measurements; " << r.evaluations << " model evaluations (" << r.cached_evaluations
            << " from the checkpoint), " << std::fixed << std::setprecision(1) << r.wall_time_s << " s\n";
  std::cout.unsetf(std::ios::floatfield);
  std::cout << std::setprecision(6);
  for (const auto& k : r.constants) {
    std::cout << "  " << std::left << std::setw(28) << k.name << std::right << " ";
    if (k.no_effect) {
      // The optimiser's value of such a constant means nothing; it is not what is written.
      std::cout << std::setw(12) << k.start << "   no effect on these data: kept at its start value\n";
      continue;
    }
    std::cout << std::setw(12) << k.value;
    if (k.interval_low && k.interval_high)
      std::cout << "   95 % [" << *k.interval_low << ", " << *k.interval_high << "]";
    else
      std::cout << "   not identifiable from these data";
    if (k.at_bound) std::cout << "  (at a bound)";
    std::cout << "\n";
  }
  if (!r.offsets.empty()) std::cout << "  data-set offsets (of the data, not written into the ship):\n";
  for (std::size_t k = 0; k < r.offsets.size() && k < c.offsets.size(); ++k) {
    const auto& x = r.offsets[k];
    const auto& d = c.offsets[k];
    std::cout << "  " << std::left << std::setw(28) << x.name << std::right << " " << std::setw(12) << x.value << " "
              << d.unit;
    if (x.interval_low && x.interval_high) std::cout << "   95 % [" << *x.interval_low << ", " << *x.interval_high << "]";
    else if (r.status == "converged") std::cout << "   not identifiable from these data";
    else std::cout << "   (no interval: the fit did not converge)";
    if (d.scaling == calibration::DatasetOffset::Scaling::kDynamic)
      std::cout << "   (dynamic: at " << d.reference_speed_m_s / kCaptiveFileKnot << " kn, scaled with speed squared)";
    else
      std::cout << "   (constant)";
    std::cout << "\n";
  }
  for (const auto& w : r.warnings) std::cout << "  warning: " << w << "\n";
  for (const auto& w : r.identifiability.warnings) std::cout << "  warning: " << w << "\n";
  if (r.status == "budget_exhausted")
    std::cout << (c.fit.accept_budget_exhausted
                      ? "  the campaign accepts an exhausted budget (optimizer.accept_budget_exhausted): the ship is written\n"
                      : "  not converged: ship-calibrated.json is not written (exit 3); raise the budget, or set "
                        "optimizer.accept_budget_exhausted to use the best point found\n");
}


}  // namespace

void register_calibrate_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  auto* sub = app.add_subcommand("calibrate", "Fit model constants to captive and free-running data (NLopt)");
  auto o = std::make_shared<CalibrateOptions>();
  sub->add_option("CALIBRATION", o->campaign_path, "Calibration campaign file (JSON, docs/calibration.md)")->required();
  sub->add_option("--out", o->out_dir, "Folder for summary.json, residuals.csv and ship-calibrated.json")->required();
  sub->add_option("--checkpoint", o->checkpoint, "Checkpoint file (default: OUT/checkpoint.json)");
  sub->add_flag("--no-checkpoint", o->no_checkpoint, "Keep no checkpoint");
  sub->add_flag("--keep-checkpoint", o->keep_checkpoint, "Keep the checkpoint after a finished run");
  sub->add_option("--threads", o->threads, "Threads for the cases (default: the campaign's, 0 = every core)");
  actions.emplace_back(sub, [o]() {
    calibration::Campaign c = calibration::load_campaign(o->campaign_path);
    if (o->threads >= 0) c.threads = o->threads;
    // The problem first: a fault in the data (make_problem's checks) leaves no folder behind.
    const calibration::Problem problem = calibration::make_problem(c);
    std::error_code ec;
    std::filesystem::create_directories(o->out_dir, ec);
    if (ec) throw InputError(o->out_dir, "", "a folder that can be created", ec.message());
    calibration::FitOptions fo = c.fit;
    if (!o->no_checkpoint) fo.checkpoint_path = o->checkpoint.empty() ? o->out_dir + "/checkpoint.json" : o->checkpoint;
    fo.progress = &std::cerr;
    const calibration::FitResult r = calibration::fit(problem, fo, c.source);
    write_file_atomic(o->out_dir + "/summary.json", calibration::summary_json(c, problem, r).dump(2) + "\n");
    write_file_atomic(o->out_dir + "/residuals.csv", calibration::residuals_csv(c, problem, r));
    if (calibration::constants_usable(r.status, c.fit.accept_budget_exhausted)) {
      // A constant with no effect on any measurement keeps its start (calibration::calibrated_theta);
      // the data-set offsets are not the ship's (the notes say so).
      const Ship ship = calibration::calibrated_ship(c, r, "dissel calibrate " + o->campaign_path, "summary.json");
      write_file_atomic(o->out_dir + "/ship-calibrated.json", ship_to_json(ship, std::filesystem::absolute(o->out_dir)) + "\n");
    }
    if (!fo.checkpoint_path.empty() && !o->keep_checkpoint && r.status == "converged")
      std::filesystem::remove(fo.checkpoint_path, ec);
    print_summary(c, r);
    for (const std::string& note : problem.notes) std::cout << "  " << note << "\n";
    return calibration::constants_usable(r.status, c.fit.accept_budget_exhausted) ? 0 : 3;
  });
}

}  // namespace dissel::cli
