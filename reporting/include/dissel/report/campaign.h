// The report campaign (issue 7, docs/report.md): what `dissel report` runs. A campaign names
// either a calibration campaign (whose fitted ship is then used for everything else) or a
// ship file, and lists captive comparisons, turning circles, zigzags, the IMO check and
// inverse cases. Paths inside it are relative to its folder. Reading it is strict: unknown
// keys, missing files, bad values stop with an InputError naming the campaign file and the
// JSON pointer (or the data file and its line), before anything runs.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dissel/core/model_choices.h"

namespace dissel::report {

// The integration settings every free-running run uses (campaign key "settings").
struct ReportSettings {
  double time_step_s = 0.5;
  double output_interval_s = 1.0;
  Integrator integrator = Integrator::kRk4;
  double approach_time_s = 10.0;
  int threads = 0;  // for the calibration's cases: 0 = every core
};

struct ReportCaptiveSet {
  std::string name, file;  // file: absolute path
  std::optional<double> max_rudder_deg, propeller_rps;
  // The uncertainty floor of each component (the data file's unit), below which a measured
  // value is too close to zero for E% to mean anything; default 2 % of the component's
  // largest |measured| in the set (the convention of calibration/5514.json).
  std::map<std::string, double> uncertainty_floor;
  std::string pointer;  // of the set in the campaign, for messages
};

// One turning circle or zigzag.
struct ReportManoeuvre {
  enum class Kind { kTurning, kZigzag } kind = Kind::kTurning;
  std::string id;     // unique, file-name safe: "turning-157", "imo-turning-starboard"
  std::string label;  // for the reader: "run 157: 11.3° at 21.4 kn"
  std::string group;  // "turning", "zigzag", "imo"
  double rudder_deg = 0, check_deg = 0, speed_m_s = 0, duration_s = 0;
  std::optional<double> propeller_rps;
  std::map<std::string, double> measured;  // quantity key (with unit) -> measured value
  std::string source;                      // where the case came from (file: line, or pointer)
};

struct ReportImo {
  bool enabled = false;
  double speed_m_s = 0, rudder_deg = 35, turn_duration_s = 600, zigzag_duration_s = 400;
  // Where the approach speed comes from, said beside the verdict: MSC.137(76) applies at
  // the service speed (at least 90 % of the speed at 85 % of the maximum engine output).
  std::string speed_basis =
      "the campaign's imo speed; the standards apply at the service speed, which this campaign does not verify";
};

struct ReportInverse {
  std::string name, id, method = "least-squares";
  double speed_m_s = 0;
  // A track file (time_s,x_m,y_m[,heading_deg,speed_m_s]) with an optional column holding
  // the reference rudder [deg] ...
  std::string track_file, reference_column;
  // ... or a synthetic track: the campaign's ship flown through a zigzag (rudder, check) or
  // a turn (check 0), fixes every fix_interval_s with Gaussian noise of noise_m per axis.
  bool synthetic = false;
  std::string synthetic_manoeuvre;  // "zigzag" or "turning"
  double synthetic_rudder_deg = 0, synthetic_check_deg = 0, synthetic_duration_s = 0;
  double fix_interval_s = 1.0, synthetic_noise_m = 0.0;
  unsigned long long seed = 1;
  std::optional<double> noise_m, knot_spacing_s;
  std::string rudder_prior = "smooth";       // "smooth" or "held" (docs/inverse.md)
  std::optional<double> initial_rudder_deg;  // the rudder at the first fix, when known
  std::string pointer;
};

struct ReportCampaign {
  std::string source;  // the campaign file as given
  std::string name;
  std::vector<std::string> notes;
  std::string calibration_file;  // absolute; exactly one of calibration_file, ship_file
  std::string ship_file;
  ReportSettings settings;
  std::vector<ReportCaptiveSet> captive;
  std::vector<ReportManoeuvre> manoeuvres;  // turning, zigzag (the IMO runs are added later)
  ReportImo imo;
  std::vector<ReportInverse> inverse;
  std::vector<std::string> input_files;  // every file the campaign reads (absolute), in order
};

// The measured quantities a turning case or a zigzag case may give, with their units.
const std::vector<std::string>& turning_quantities();
const std::vector<std::string>& zigzag_quantities();

ReportCampaign load_report_campaign(const std::string& path);

}  // namespace dissel::report
