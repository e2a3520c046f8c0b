// The report engine (dissel/report/report.h, docs/report.md): runs a validation campaign and
// writes its folder through a staging folder that is moved into place only when complete.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "dissel/report/report.h"

#include "dissel/core/units.h"
#include "dissel/manoeuvres/captive_cases.h"
#include "dissel/calibration/campaign.h"
#include "dissel/core/error.h"
#include "dissel/core/frames.h"
#include "dissel/core/interpolation.h"
#include "dissel/geometry/hydrostatics.h"
#include "dissel/inverse/inverse.h"
#include "dissel/inverse/results_json.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/csv.h"
#include "dissel/io/json_reader.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/captive_signs.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "dissel/manoeuvres/results_json.h"
#include "dissel/manoeuvres/timeseries_csv.h"
#include "dissel_git_info.h"
#include "dissel/report/campaign.h"
#include "dissel/report/html.h"
#include "dissel/report/plots.h"

namespace dissel::report {

namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

Json opt(const std::optional<double>& v, double scale = 1.0) {
  return v && std::isfinite(*v * scale) ? Json(*v * scale) : Json(nullptr);
}
Json finite(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=:,+@") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// ---- progress on stderr: "[3/9] turning circle ... 4.2 s"
class Progress {
 public:
  Progress(int total, std::ostream* out) : total_(total), out_(out) {}
  // Runs `f`; `chatty` steps print their own lines in between (the calibration).
  template <class F>
  void step(const std::string& label, bool chatty, F&& f) {
    ++done_;
    const std::string tag = "[" + std::to_string(done_) + "/" + std::to_string(total_) + "] ";
    if (out_) *out_ << tag << label << " ..." << (chatty ? "\n" : "") << std::flush;
    const auto t0 = Clock::now();
    f();
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (out_) {
      std::ostringstream line;
      line << (chatty ? tag + label + ": " : std::string(" ")) << std::fixed << std::setprecision(1) << s << " s\n";
      *out_ << line.str() << std::flush;
    }
    steps_.push_back({{"step", label}, {"seconds", std::round(s * 100.0) / 100.0}});
    last_ = s;
  }
  double last_seconds() const { return last_; }
  const Json& steps() const { return steps_; }

 private:
  int total_, done_ = 0;
  std::ostream* out_;
  double last_ = 0;
  Json steps_ = Json::array();
};

// ---- the staging folder: removed unless committed
class Staging {
 public:
  Staging(const fs::path& out, const std::string& source, const std::string& field) : out_(fs::absolute(out).lexically_normal()) {
    if (out_.filename().empty()) out_ = out_.parent_path();
    std::error_code ec;
    if (fs::exists(out_, ec)) {
      if (!fs::is_directory(out_, ec))
        throw InputError(source, field, "a folder for the report", "'" + out.string() + "', which is a file");
      const bool empty = fs::is_empty(out_, ec);
      if (!empty && !fs::exists(out_ / "report.json"))
        throw InputError(source, field,
                         "a new folder, an empty one or a previous report's (with report.json) to replace",
                         "'" + out.string() + "', a folder with other files");
    }
    fs::create_directories(out_.parent_path(), ec);
    if (ec) throw InputError(source, field, "a folder whose parent can be created", ec.message());
    // A run killed by a signal cannot clean up after itself: its staging folder (named by its
    // process id) is removed here once that process is gone.
    const std::string prefix = "." + out_.filename().string() + ".tmp-";
    for (const auto& e : fs::directory_iterator(out_.parent_path(), ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind(prefix, 0) != 0) continue;
      const std::string pid = name.substr(prefix.size());
      if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      if (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
    }
    ec.clear();
    tmp_ = out_.parent_path() / (prefix + std::to_string(::getpid()));
    fs::remove_all(tmp_, ec);
    fs::create_directories(tmp_ / "plots", ec);
    if (!ec) fs::create_directories(tmp_ / "timeseries", ec);
    if (ec) throw InputError(tmp_.string(), "", "a folder that can be created", ec.message());
  }
  ~Staging() {
    std::error_code ec;
    if (!committed_) fs::remove_all(tmp_, ec);
  }
  const fs::path& dir() const { return tmp_; }
  const fs::path& out() const { return out_; }
  // Moves the finished report into place, replacing a previous one.
  void commit() {
    std::error_code ec;
    fs::path old;
    if (fs::exists(out_)) {
      old = out_.parent_path() / ("." + out_.filename().string() + ".old-" + std::to_string(::getpid()));
      fs::rename(out_, old, ec);
      if (ec) throw InputError(out_.string(), "", "a folder that can be replaced", ec.message());
    }
    fs::rename(tmp_, out_, ec);
    if (ec) {
      if (!old.empty()) fs::rename(old, out_);
      throw InputError(out_.string(), "", "a folder that can be written", ec.message());
    }
    committed_ = true;
    if (!old.empty()) fs::remove_all(old, ec);
  }

 private:
  fs::path out_, tmp_;
  bool committed_ = false;
};

// ---- checksums (sha256sum, GNU coreutils, as a process)
std::string sha256_of(const std::string& path) {
  const std::string cmd = "sha256sum -- " + shell_quote(path) + " 2>/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run sha256sum");
  char buf[512] = {0};
  std::string line;
  if (std::fgets(buf, sizeof buf, p)) line = buf;
  const int status = ::pclose(p);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || line.size() < 64)
    throw std::runtime_error("sha256sum failed on " + path + " (GNU coreutils' sha256sum is needed for the report's checksums)");
  return line.substr(0, 64);
}

// The PDF of the page, printed by headless Chromium (Debian's chromium), A4 as the page's
// print style sets it. Empty when Chromium is not installed (the report then says so).
std::string find_chromium() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    const std::string cmd = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return name;
  }
  return "";
}

// Returns an empty string on success, else what went wrong (the PDF is then removed).
std::string print_pdf(const std::string& chromium, const fs::path& html, const fs::path& pdf, const fs::path& work) {
  const fs::path profile = work / ".chromium-profile", log = work / ".chromium.log";
  const std::string cmd = "timeout 180 " + chromium + " --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir=" +
                          shell_quote(profile.string()) + " --no-pdf-header-footer --print-to-pdf=" + shell_quote(pdf.string()) +
                          " " + shell_quote("file://" + html.string()) + " >" + shell_quote(log.string()) + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::error_code ec;
  fs::remove_all(profile, ec);
  fs::remove(log, ec);
  if (status == 0 && fs::exists(pdf, ec) && fs::file_size(pdf, ec) > 0) return "";
  fs::remove(pdf, ec);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return "chromium could not print " + html.filename().string() + " to PDF (exit status " + std::to_string(code) + ")";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

std::string deg_text(double v) {
  std::ostringstream s;
  s << std::setprecision(4) << v;
  return s.str();
}

// ---- the ship section
std::string unit_of_key(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> suffix = {
      {"_n_m_s2", "N m s²"}, {"_n_m_s", "N m s"}, {"_kg_m2", "kg m²"}, {"_kg_m3", "kg/m³"}, {"_deg_s", "deg/s"},
      {"_m2", "m²"},         {"_m3", "m³"},       {"_deg", "deg"},     {"_kg", "kg"},      {"_m", "m"},
      {"_s", "s"},           {"_t", "t"},         {"_rps", "1/s"}};
  for (const auto& [s, u] : suffix)
    if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) return u;
  return "non-dimensional";
}

// The numbers under /model_constants and /forces of the ship, with where each came from.
Json constants_table(const Ship& ship, const Json& file_json, const Json& overridden_json,
                     const std::vector<std::pair<std::string, double>>& fitted,
                     const std::vector<std::pair<std::string, double>>& no_effect, const std::string& ship_file,
                     const std::string& calibration_file) {
  const Json full = Json::parse(ship_to_json(ship));
  Json rows = Json::array();
  for (const char* top : {"/model_constants", "/forces"}) {
    if (!full.contains(Json::json_pointer(top))) continue;
    const Json flat = full.at(Json::json_pointer(top)).flatten();
    for (auto it = flat.begin(); it != flat.end(); ++it) {
      if (!it.value().is_number()) continue;
      const std::string ptr = std::string(top) + it.key();
      const std::string last = ptr.substr(ptr.rfind('/') + 1);
      const bool index = !last.empty() && std::all_of(last.begin(), last.end(), ::isdigit);
      std::string key = index ? ptr.substr(0, ptr.rfind('/')) : ptr;
      key = key.substr(key.rfind('/') + 1);
      std::string source;
      const auto f = std::find_if(fitted.begin(), fitted.end(), [&](const auto& x) { return x.first == ptr; });
      const Json::json_pointer jp(ptr);
      const auto ne = std::find_if(no_effect.begin(), no_effect.end(), [&](const auto& x) { return x.first == ptr; });
      if (f != fitted.end())
        source = "fitted by the calibration " + calibration_file;
      else if (ne != no_effect.end())
        source = "named by the calibration " + calibration_file + ", which found it has no effect on the data: kept at its start";
      else if (overridden_json.contains(jp) && (!file_json.contains(jp) || file_json.at(jp) != overridden_json.at(jp)))
        source = "ship_overrides of the calibration " + calibration_file;
      else if (file_json.contains(jp))
        source = "ship file " + ship_file;
      else
        source = "default of the ship file schema (docs/ship-file.md)";
      rows.push_back({{"name", ptr}, {"value", it.value().get<double>()}, {"unit", unit_of_key(key)}, {"source", source}});
    }
  }
  return rows;
}

// The ship pointer of a calibration constant's name (for the "fitted" source).
std::string pointer_of_constant(const std::string& name) {
  if (name == "k_s" || name == "slipstream_factor") return "/model_constants/slipstream_factor";
  if (name == "cross_flow_drag") return "/forces/hull/dissel/cross_flow_drag";
  if (name == "lift_fraction") return "/forces/hull/dissel/lift_fraction";
  for (const char* family : {"rudder_blocking", "hull_blocking"}) {
    const std::string prefix = std::string(family) + ".c";
    if (name.rfind(prefix, 0) == 0) {
      const int n = std::atoi(name.c_str() + prefix.size());
      return "/model_constants/" + std::string(family) + "/c/" + std::to_string((n - 1) / 2);
    }
  }
  return name;  // a JSON pointer already
}

Json ship_json(const Ship& ship, const SimulationModel& model, const std::string& origin, const Json& constants,
               const Json& hull_plot) {
  Json equilibrium;
  if (ship.hull.triangles.empty()) {
    // An MMG ship given by its derivatives and particulars: no mesh to float.
    equilibrium = {{"converged", false},
                   {"message", "no hull mesh (hull model " + ship.forces.hull.model + "): no hydrostatics from geometry"}};
  } else {
    const Equilibrium eq = solve_equilibrium(ship.hull, ship.water, ship.mass_kg, ship.centre_of_gravity_m,
                                             0.5 * ship.particulars.length_pp_m, ship.particulars.length_pp_m, ship.source_file);
    const Hydrostatics& h = eq.hydrostatics;
    equilibrium = {{"converged", eq.summary.converged}, {"message", eq.summary.message}, {"draft_m", finite(eq.sinkage_draft_m)},
                   {"heel_deg", finite(eq.heel_rad / kDeg)}, {"trim_deg", finite(eq.trim_rad / kDeg)},
                   {"volume_m3", finite(h.volume_m3)}, {"displacement_t", finite(h.displacement_kg / 1000.0)},
                   {"lcb_m", finite(h.centre_of_buoyancy_m.x())}, {"kb_m", finite(h.centre_of_buoyancy_m.z())},
                   {"wetted_area_m2", finite(h.wetted_area_m2)}, {"waterplane_area_m2", finite(h.waterplane_area_m2)},
                   {"lcf_m", finite(h.centre_of_flotation_m.x())}, {"bm_transverse_m", finite(h.bm_transverse_m)},
                   {"km_transverse_m", finite(h.km_transverse_m)}, {"gm_transverse_m", finite(eq.gm_transverse_m)},
                   {"gm_longitudinal_m", finite(eq.gm_longitudinal_m)}};
  }
  Json rudders = Json::array(), props = Json::array();
  for (const auto& r : ship.rudders)
    rudders.push_back({{"name", r.name}, {"area_m2", r.area_m2}, {"max_angle_deg", r.max_angle_rad / kDeg},
                       {"max_rate_deg_s", r.max_rate_rad_s / kDeg}});
  for (const auto& p : ship.propellers) props.push_back({{"name", p.name}, {"diameter_m", p.diameter_m}});
  (void)model;
  return {{"name", ship.name},
          {"file", ship.source_file},
          {"origin", origin},
          {"hull_model", ship.forces.hull.model},
          {"rudder_model", name_of(ship.forces.rudder.model)},
          {"particulars",
           {{"length_pp_m", ship.particulars.length_pp_m}, {"beam_m", ship.particulars.beam_m},
            {"draft_m", ship.particulars.draft_m}, {"depth_m", ship.particulars.depth_m},
            {"displacement_t", ship.mass_kg / 1000.0}, {"lcg_m", ship.centre_of_gravity_m.x()},
            {"tcg_m", ship.centre_of_gravity_m.y()}, {"kg_m", ship.centre_of_gravity_m.z()},
            {"roll_gyradius_m", ship.radii_of_gyration_m.x()}, {"pitch_gyradius_m", ship.radii_of_gyration_m.y()},
            {"yaw_gyradius_m", ship.radii_of_gyration_m.z()}}},
          {"equilibrium", equilibrium},
          {"rudders", rudders},
          {"propellers", props},
          {"hull",
           {{"source", ship.hull.triangles.empty() ? std::string("none") : ship.hull_source.path.empty() ? std::string("generated") : ship.hull_source.path},
            {"vertices", ship.hull.vertices.size()}, {"triangles", ship.hull.triangles.size()}, {"plot", hull_plot}}},
          {"constants", constants},
          {"notes", ship.notes}};
}

// ---- captive
struct CaptiveData {
  ReportCaptiveSet set;
  std::vector<CaptiveCase> cases;
};

// How far the prediction is from a measurement, in terms that stay meaningful near zero: the
// error normalised by the component's range over the data set's runs (in percent), beside
// E% = (D - S)/D, which is given only where |D| is at least kErrorPctFloorFactor times the
// component's uncertainty floor (the calibration's rule). A component the data cannot compare
// with the model (the surge, when the tests' propeller rate is not given) has neither, and
// says why.
constexpr double kErrorPctFloorFactor = calibration::kErrorPctMinUncertainties;

Json run_captive(const CaptiveData& d, const SimulationModel& model, const fs::path& staging, std::size_t index) {
  const std::string tag = std::to_string(index);
  struct Component {
    bool comparable = true;
    std::string reason;
    double floor = 0, floor_max = 0, lo = 0, hi = 0;
    bool any = false;
    std::string floor_source;
  };
  std::array<Component, 4> comp;
  for (std::size_t k = 0; k < 4; ++k) {
    for (const CaptiveCase& c : d.cases)
      if (c.measured[k]) {
        const double v = *c.measured[k];
        comp[k].lo = comp[k].any ? std::min(comp[k].lo, v) : v;
        comp[k].hi = comp[k].any ? std::max(comp[k].hi, v) : v;
        comp[k].floor_max = std::max(comp[k].floor_max, std::abs(v));
        comp[k].any = true;
      }
    const auto f = d.set.uncertainty_floor.find(kCaptiveComponents[k].column);
    if (f != d.set.uncertainty_floor.end()) {
      comp[k].floor = f->second;
      comp[k].floor_source = "the campaign's uncertainty_floor";
    } else {
      comp[k].floor = 0.02 * comp[k].floor_max;
      comp[k].floor_source = "2 % of the component's largest measured magnitude in the data set";
    }
  }
  if (!d.set.propeller_rps) {
    comp[0].comparable = false;
    comp[0].reason = "not compared: the data do not give the tests' propeller rate, and the prediction runs the propellers at "
                     "the self-propulsion rate of each speed, so the surge force is not the same quantity";
  }
  Json runs = Json::array();
  std::vector<CaptivePlotPoint> points;
  std::array<double, 4> sum{}, sum_range{};
  std::array<int, 4> count{}, count_range{};
  for (const CaptiveCase& c : d.cases) {
    const CaptiveForces f =
        captive_forces(model, model.parameters, captive_condition_from_file(c.beta_deg, c.delta_deg, c.heel_deg, c.speed_kn, d.set.propeller_rps, c.yaw_rate_deg_s));
    const std::array<double, 4> s = captive_components_to_file(f.hydrodynamic);
    Json r = {{"run", c.run}, {"beta_deg", c.beta_deg}, {"delta_deg", c.delta_deg}, {"heel_deg", c.heel_deg},
              {"speed_kn", c.speed_kn}, {"yaw_rate_deg_s", c.yaw_rate_deg_s}, {"propeller_rps", finite(f.propeller_rps)}};
    points.push_back({c.run, c.beta_deg, c.delta_deg, c.speed_kn, s, c.measured});
    for (std::size_t k = 0; k < 4; ++k) {
      if (!std::isfinite(s[k])) throw std::runtime_error("non-finite captive force for run " + c.run);
      Json cell = {{"measured", opt(c.measured[k])}, {"predicted", s[k]}, {"error_pct", nullptr}, {"error_range_pct", nullptr}};
      if (!c.measured[k]) {
        cell["error_note"] = "no measurement";
      } else if (!comp[k].comparable) {
        cell["error_note"] = comp[k].reason;
      } else {
        const double dv = *c.measured[k];
        if (comp[k].hi > comp[k].lo) {
          const double e = (dv - s[k]) / (comp[k].hi - comp[k].lo) * 100.0;
          cell["error_range_pct"] = e;
          sum_range[k] += e * e;
          ++count_range[k];
        }
        if (std::abs(dv) >= kErrorPctFloorFactor * comp[k].floor) {
          const double e = *captive_error_pct(c.measured[k], s[k]);
          cell["error_pct"] = e;
          sum[k] += e * e;
          ++count[k];
        } else {
          cell["error_note"] = "no E%: |measured| " + deg_text(std::abs(dv)) + " is below " + deg_text(kErrorPctFloorFactor) +
                               " times the uncertainty floor (" + deg_text(comp[k].floor) + ")";
        }
      }
      r[kCaptiveComponents[k].column] = cell;
    }
    runs.push_back(r);
  }
  Json rms, rms_range, components;
  for (std::size_t k = 0; k < 4; ++k) {
    const std::string key = kCaptiveComponents[k].column;
    rms[key] = count[k] ? Json(std::sqrt(sum[k] / count[k])) : Json(nullptr);
    rms_range[key] = count_range[k] ? Json(std::sqrt(sum_range[k] / count_range[k])) : Json(nullptr);
    components[key] = {{"comparable", comp[k].comparable},
                       {"reason", comp[k].reason},
                       {"uncertainty_floor", comp[k].floor},
                       {"uncertainty_floor_source", comp[k].floor_source},
                       {"measured_range", comp[k].any ? Json(comp[k].hi - comp[k].lo) : Json(nullptr)},
                       {"error_pct_runs", count[k]}};
  }
  CaptivePlotScale scale;
  scale.density_kg_m3 = model.ship.water.density_kg_m3;
  scale.length_m = model.ship.particulars.length_pp_m;
  scale.draft_m = model.ship.particulars.draft_m;
  for (std::size_t k = 0; k < 4; ++k) scale.comparable[k] = comp[k].comparable;
  const std::string parity = "plots/captive-parity-" + tag + ".png", drift = "plots/captive-drift-" + tag + ".png",
                    rudder = "plots/captive-rudder-" + tag + ".png";
  plot_captive_parity(d.set.name, points, scale, staging / parity);
  Json plots = {{"parity", parity}};
  plots["drift"] = plot_captive_sweep(d.set.name, points, scale, false, staging / drift) ? Json(drift) : Json(nullptr);
  plots["rudder"] = plot_captive_sweep(d.set.name, points, scale, true, staging / rudder) ? Json(rudder) : Json(nullptr);
  return {{"name", d.set.name},
          {"file", d.set.file},
          {"propeller", d.set.propeller_rps ? "propellers at " + deg_text(*d.set.propeller_rps) + " rps in every run"
                                            : std::string("propellers at the self-propulsion rate of each speed")},
          {"runs", runs},
          {"components", components},
          {"error_pct_floor_factor", kErrorPctFloorFactor},
          {"rms_error_pct", rms},
          {"rms_error_range_pct", rms_range},
          {"plots", plots}};
}

// ---- free-running manoeuvres
struct ManoeuvreOutcome {
  Json json;
  std::optional<TurningMeasures> turning;
  std::optional<ZigzagMeasures> zigzag;
  std::optional<double> initial_turning_distance_m;
};

// The samples of a run for its figure (`track`: track_samples of the run), up to where it
// diverged if it did.
ManoeuvrePlotData plot_data(const ManoeuvreRun& run, const std::vector<TrackSample>& track) {
  ManoeuvrePlotData d;
  d.execute_time_s = run.execute_time_s;
  for (const auto& rec : run.result.records) {
    if (!rec.state.allFinite() || !std::isfinite(rec.rudder_order_rad)) break;  // a diverged run: plot up to there
    d.order_deg.push_back(rec.rudder_order_rad / kDeg);
  }
  d.track.assign(track.begin(), track.begin() + std::ptrdiff_t(std::min(d.order_deg.size(), track.size())));
  return d;
}

// Plot files are named by kind: turning-*.png, zigzag-*.png (the case id, prefixed with the
// kind unless it starts with it).
std::string plot_file(const std::string& kind, const std::string& id) {
  return "plots/" + (id.rfind(kind + "-", 0) == 0 ? id : kind + "-" + id) + ".png";
}

ManoeuvreOutcome run_manoeuvre(const ReportManoeuvre& m, const SimulationModel& model, const ReportSettings& st,
                               const fs::path& staging) {
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = m.speed_m_s;
  setup.propeller_rps = m.propeller_rps;
  setup.approach_time_s = st.approach_time_s;
  setup.duration_s = m.duration_s;
  setup.output_interval_s = st.output_interval_s;
  setup.integrator.method = st.integrator;
  setup.integrator.time_step_s = st.time_step_s;
  const bool turning = m.kind == ReportManoeuvre::Kind::kTurning;
  const ManoeuvreRun run = turning ? run_turning(model, model.parameters, setup, m.rudder_deg * kDeg)
                                   : run_zigzag(model, model.parameters, setup, m.rudder_deg * kDeg, m.check_deg * kDeg);
  const double lpp = model.ship.particulars.length_pp_m;
  ManoeuvreOutcome out;
  Json j = {{"id", m.id},
            {"label", m.label},
            {"group", m.group},
            {"kind", turning ? "turning" : "zigzag"},
            {"source", m.source},
            {"rudder_deg", m.rudder_deg},
            {"speed_m_s", m.speed_m_s},
            {"speed_kn", m.speed_m_s / kKnot},
            {"duration_s", m.duration_s},
            {"propeller_rps", finite(run.propeller_rps)},
            {"status", run.result.completed ? "completed" : "diverged"},
            {"message", run.result.completed ? std::string() : run.result.message},
            {"warnings", Json::array()}};
  if (!turning) j["check_deg"] = m.check_deg;
  Json measures = Json::object();
  const std::string plot_rel = plot_file(turning ? "turning" : "zigzag", m.id);
  if (run.result.records.size() >= 2) {
    const std::vector<TrackSample> track = track_samples(run.result);
    double max_heel = 0, max_dpsi = 0;
    double psi0 = track.front().heading_rad;
    for (const auto& s : track) {
      if (s.time_s <= run.execute_time_s) psi0 = s.heading_rad;
      else max_dpsi = std::max(max_dpsi, std::abs(s.heading_rad - psi0));
      max_heel = std::max(max_heel, std::abs(s.roll_rad));
    }
    measures["max_heel_deg"] = max_heel / kDeg;
    const bool usable = run.result.completed && track.back().time_s > run.execute_time_s;
    if (turning) {
      measures["max_heading_change_deg"] = max_dpsi / kDeg;
      if (usable) {
        const TurningMeasures t = turning_measures(track, run.execute_time_s, m.source);
        out.turning = t;
        measures.update({{"advance_m", opt(t.advance_m)}, {"advance_lpp", opt(t.advance_m, 1 / lpp)},
                         {"transfer_m", opt(t.transfer_m)}, {"tactical_diameter_m", opt(t.tactical_diameter_m)},
                         {"tactical_diameter_lpp", opt(t.tactical_diameter_m, 1 / lpp)},
                         {"steady_diameter_m", opt(t.steady_diameter_m)}, {"steady_diameter_lpp", opt(t.steady_diameter_m, 1 / lpp)},
                         {"steady_heel_deg", opt(t.steady_heel_rad, 1 / kDeg)}, {"steady_drift_deg", opt(t.steady_drift_rad, 1 / kDeg)},
                         {"steady_yaw_rate_deg_s", opt(t.steady_yaw_rate_rad_s, 1 / kDeg)},
                         {"speed_loss_ratio", opt(t.speed_loss_ratio)}, {"time_to_90_s", opt(t.time_to_90_s)},
                         {"time_to_180_s", opt(t.time_to_180_s)}});
        j["warnings"] = t.warnings;
      }
    } else if (usable) {
      const ZigzagMeasures z = zigzag_measures(track, run.execute_time_s, m.rudder_deg * kDeg, m.check_deg * kDeg, m.source);
      out.zigzag = z;
      out.initial_turning_distance_m = initial_turning_distance(track, run.execute_time_s, 10.0 * kDeg, m.source);
      measures.update({{"first_overshoot_deg", opt(z.first_overshoot_rad, 1 / kDeg)},
                       {"second_overshoot_deg", opt(z.second_overshoot_rad, 1 / kDeg)},
                       {"initial_turning_time_s", opt(z.initial_turning_time_s)},
                       {"time_to_second_execute_s", opt(z.time_to_second_execute_s)},
                       {"first_cycle_period_s", opt(z.first_cycle_period_s)},
                       {"initial_turning_distance_m", opt(out.initial_turning_distance_m)}});
      j["warnings"] = z.warnings;
    }
    ManoeuvrePlotData pd = plot_data(run, track);
    pd.measured = m.measured;
    if (pd.track.size() >= 2 && pd.track.back().time_s > run.execute_time_s) {
      const std::string title = m.label + (run.result.completed ? "" : " (diverged)");
      if (turning)
        plot_turning(title, pd, out.turning ? &*out.turning : nullptr, lpp, m.group == "imo", staging / plot_rel);
      else
        plot_zigzag(title, pd, out.zigzag ? &*out.zigzag : nullptr, m.check_deg, staging / plot_rel);
      j["plot"] = plot_rel;
    } else {
      j["plot"] = nullptr;
    }
    if (run.result.completed) write_file_atomic((staging / "timeseries" / (m.id + ".csv")).string(), timeseries_csv(model, run.result));
  } else {
    j["plot"] = nullptr;
  }
  j["measures"] = measures;
  Json cmp = Json::object();
  for (const auto& [q, d] : m.measured) {
    const Json s = measures.contains(q) ? measures[q] : Json(nullptr);
    Json e = nullptr;
    if (s.is_number() && d != 0.0) e = (d - s.get<double>()) / d * 100.0;
    cmp[q] = {{"measured", d}, {"predicted", s}, {"error_pct", e}};
  }
  j["comparison"] = cmp;
  out.json = j;
  return out;
}

// ---- IMO
Json imo_json(const ReportImo& imo, double lpp, const std::vector<ReportManoeuvre>& cases,
              const std::vector<ManoeuvreOutcome>& outcomes, std::size_t first_imo) {
  // first_imo .. +3: turning starboard, turning port, zigzag 10/10, zigzag 20/20.
  const ManoeuvreOutcome& ts = outcomes[first_imo];
  const ManoeuvreOutcome& tp = outcomes[first_imo + 1];
  const ManoeuvreOutcome& z10 = outcomes[first_imo + 2];
  const ManoeuvreOutcome& z20 = outcomes[first_imo + 3];
  ImoInputs in;
  in.length_pp_m = lpp;
  in.approach_speed_m_s = imo.speed_m_s;
  std::map<std::string, std::string> case_of;
  // The worse (larger) of the two sides; a side that did not reach 90/180 degrees leaves the criterion unevaluated.
  auto worse = [&](auto member, const std::string& name) -> std::optional<double> {
    const auto a = ts.turning ? (*ts.turning).*member : std::optional<double>();
    const auto b = tp.turning ? (*tp.turning).*member : std::optional<double>();
    if (!a || !b) return std::nullopt;
    case_of[name] = *a >= *b ? cases[first_imo].id : cases[first_imo + 1].id;
    return std::max(*a, *b);
  };
  in.advance_m = worse(&TurningMeasures::advance_m, "advance");
  in.tactical_diameter_m = worse(&TurningMeasures::tactical_diameter_m, "tactical_diameter");
  if (z10.zigzag) {
    in.zigzag_10_first_overshoot_rad = z10.zigzag->first_overshoot_rad;
    in.zigzag_10_second_overshoot_rad = z10.zigzag->second_overshoot_rad;
    in.initial_turning_distance_m = z10.initial_turning_distance_m;
  }
  if (z20.zigzag) in.zigzag_20_first_overshoot_rad = z20.zigzag->first_overshoot_rad;
  case_of["zigzag_10_10_first_overshoot"] = case_of["zigzag_10_10_second_overshoot"] =
      case_of["initial_turning_distance"] = cases[first_imo + 2].id;
  case_of["zigzag_20_20_first_overshoot"] = cases[first_imo + 3].id;
  const ImoCheck check = imo_check(in, "the IMO check of the campaign");
  struct Expected {
    const char* name;
    const char* reason;
  };
  const std::vector<Expected> expected = {
      {"advance", "90 deg of heading change not reached on both sides within the run"},
      {"tactical_diameter", "180 deg of heading change not reached on both sides within the run"},
      {"zigzag_10_10_first_overshoot", "no first overshoot in the 10/10 zigzag run"},
      {"zigzag_10_10_second_overshoot", "no second overshoot in the 10/10 zigzag run"},
      {"zigzag_20_20_first_overshoot", "no first overshoot in the 20/20 zigzag run"},
      {"initial_turning_distance", "10 deg of heading change not reached in the 10/10 zigzag run"},
      {"stopping_track_reach", "no crash stop in the campaign: dissel does not simulate the stopping test"}};
  Json rows = Json::array();
  bool all = true, any_missing = false;
  for (const Expected& e : expected) {
    const auto it = std::find_if(check.criteria.begin(), check.criteria.end(), [&](const ImoCriterion& c) { return c.name == e.name; });
    const std::string cs = case_of.count(e.name) ? case_of[e.name] : std::string();
    if (it == check.criteria.end()) {
      any_missing = any_missing || std::string(e.name) != "stopping_track_reach";
      rows.push_back({{"name", e.name}, {"case", cs.empty() ? Json(nullptr) : Json(cs)}, {"value", nullptr}, {"limit", nullptr},
                      {"unit", nullptr}, {"rule", nullptr}, {"result", "not evaluated"}, {"reason", e.reason}});
      continue;
    }
    const bool angle = it->unit == "rad";
    const double scale = angle ? 1 / kDeg : 1.0;
    all = all && it->pass;
    rows.push_back({{"name", it->name}, {"case", cs}, {"value", it->value * scale}, {"limit", it->limit * scale},
                    {"unit", angle ? "deg" : "m"}, {"rule", it->rule}, {"result", it->pass ? "pass" : "fail"}, {"reason", ""}});
  }
  return {{"speed_m_s", imo.speed_m_s},
          {"speed_kn", imo.speed_m_s / kKnot},
          {"rudder_deg", imo.rudder_deg},
          {"length_pp_m", lpp},
          {"length_over_speed_s", check.length_over_speed_s},
          {"criteria", rows},
          {"overall", !all ? "fail" : any_missing ? "not evaluated" : "pass"},
          {"overall_rule", "pass: every criterion dissel simulates passes (all but the stopping test, which is not simulated); "
                           "fail: any criterion fails; not evaluated: some simulated criterion could not be evaluated"}};
}

// ---- inverse
struct InverseInput {
  Track track;
  std::vector<double> ref_time_s, ref_deg;
  std::string description;
};

InverseInput inverse_input(const ReportInverse& c, const SimulationModel& model, const ReportSettings& st) {
  InverseInput in;
  if (!c.synthetic) {
    in.track = read_track_csv(c.track_file);
    in.description = c.track_file;
    if (!c.reference_column.empty()) {
      const CsvTable t = read_csv(c.track_file);
      const int tc = t.column("time_s"), rc = t.column(c.reference_column);
      for (std::size_t i = 0; i < t.rows.size(); ++i) {
        in.ref_time_s.push_back(t.number(i, tc));
        in.ref_deg.push_back(t.number(i, rc));
      }
      in.description += ", reference rudder from its column " + c.reference_column;
    }
    return in;
  }
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = c.speed_m_s;
  setup.approach_time_s = st.approach_time_s;
  setup.duration_s = c.synthetic_duration_s;
  setup.output_interval_s = c.fix_interval_s;
  setup.integrator.method = st.integrator;
  setup.integrator.time_step_s = std::min(st.time_step_s, c.fix_interval_s);
  const ManoeuvreRun run = c.synthetic_manoeuvre == "zigzag"
                               ? run_zigzag(model, model.parameters, setup, c.synthetic_rudder_deg * kDeg, c.synthetic_check_deg * kDeg)
                               : run_turning(model, model.parameters, setup, c.synthetic_rudder_deg * kDeg);
  if (!run.result.completed) throw SimulationFailed("inverse case " + c.name + ": the synthetic track diverged: " + run.result.message);
  // Gaussian noise from raw mt19937_64 draws (Box-Muller), portable for a seed.
  std::mt19937_64 rng(c.seed);
  auto uniform = [&]() { return (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0); };
  auto gauss = [&]() { return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * 3.14159265358979323846 * uniform()); };
  in.track.source = "synthetic track of inverse case " + c.name;
  for (const auto& rec : run.result.records) {
    in.track.time_s.push_back(rec.time_s);
    in.track.x_m.push_back(rec.state(kX) + c.synthetic_noise_m * gauss());
    in.track.y_m.push_back(rec.state(kY) + c.synthetic_noise_m * gauss());
    in.ref_time_s.push_back(rec.time_s);
    in.ref_deg.push_back(rec.state(kRudder) / kDeg);
  }
  check_track(in.track);
  std::ostringstream d;
  d << "synthetic: the ship's own " << c.synthetic_manoeuvre << " " << deg_text(c.synthetic_rudder_deg);
  if (c.synthetic_manoeuvre == "zigzag") d << "/" << deg_text(c.synthetic_check_deg);
  d << ", fixes every " << deg_text(c.fix_interval_s) << " s with " << deg_text(c.synthetic_noise_m)
    << " m noise (seed " << c.seed << "); reference = the simulated rudder";
  in.description = d.str();
  return in;
}

// ---- a calibration's time series: measured against one prediction over the whole series

// A run over the whole series from its first row's state under the measured rudder, read
// at the series' rows (NaN past the end of a run that diverged), and its errors against the
// measured heading and position.
struct SeriesPrediction {
  Json json;
  std::vector<double> x_m, y_m, heading_deg;
};

SeriesPrediction predict_series(const calibration::CaseSpec& cs, const SimulationModel& model) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  SeriesPrediction p;
  const ManoeuvreRun run = run_rudder_history(model, model.parameters, cs.setup, cs.history_time_s, cs.history_rudder_rad);
  std::vector<double> t, x, y, h;
  for (const SimulationRecord& r : run.result.records) {
    t.push_back(r.time_s);
    x.push_back(r.state(kX));
    y.push_back(r.state(kY));
    h.push_back(r.state(kYaw) / kDeg);
  }
  double heading_sq = 0, heading_max = 0, position_sq = 0, final_position = kNan;
  int headings = 0, positions = 0;
  for (std::size_t i = 0; i < cs.history_time_s.size(); ++i) {
    const double ti = cs.history_time_s[i];
    const bool reached = t.size() >= 2 && ti <= t.back() + 1e-9;
    p.x_m.push_back(reached ? cs.x0_m + interpolate_held(t, x, ti) : kNan);
    p.y_m.push_back(reached ? cs.y0_m + interpolate_held(t, y, ti) : kNan);
    p.heading_deg.push_back(reached ? interpolate_held(t, h, ti) : kNan);
    if (!reached) continue;
    if (!cs.track.heading_rad.empty() && std::isfinite(cs.track.heading_rad[i])) {
      // The measured heading may be wrapped (to +-180 deg): the error is taken modulo 360 deg.
      const double e = std::remainder(p.heading_deg[i] - cs.track.heading_rad[i] / kDeg, 360.0);
      heading_sq += e * e;
      heading_max = std::max(heading_max, std::abs(e));
      ++headings;
    }
    if (!cs.track.x_m.empty() && !cs.track.y_m.empty() && std::isfinite(cs.track.x_m[i]) && std::isfinite(cs.track.y_m[i])) {
      final_position = std::hypot(p.x_m[i] - cs.track.x_m[i], p.y_m[i] - cs.track.y_m[i]);
      position_sq += final_position * final_position;
      ++positions;
    }
  }
  p.json = {{"status", run.result.completed ? "completed" : "diverged"},
            {"message", run.result.message},
            {"heading_samples", headings},
            {"rms_heading_error_deg", headings ? Json(std::sqrt(heading_sq / headings)) : Json(nullptr)},
            {"max_heading_error_deg", headings ? Json(heading_max) : Json(nullptr)},
            {"position_samples", positions},
            {"rms_position_error_m", positions ? Json(std::sqrt(position_sq / positions)) : Json(nullptr)},
            {"final_position_error_m", positions ? Json(final_position) : Json(nullptr)}};
  return p;
}

// The measured values and a prediction as plot series, finite values only.
void finite_pairs(const std::vector<double>& a, const std::vector<double>& b, std::vector<double>& out_a,
                  std::vector<double>& out_b, double scale_b = 1.0) {
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) out_a.push_back(a[i]), out_b.push_back(b[i] * scale_b);
}

// The heading unwrapped (a measured heading wrapped to +-180 deg drawn as one curve) [deg];
// an empty cell (NaN) stays empty.
std::vector<double> unwrapped_deg(const std::vector<double>& rad) {
  std::vector<double> out;
  double last = std::numeric_limits<double>::quiet_NaN();
  for (double v : rad) {
    if (std::isfinite(v)) last = std::isfinite(last) ? nearest_turn(v, last) : v;
    out.push_back(std::isfinite(v) ? last / kDeg : v);
  }
  return out;
}

Json run_series(const calibration::CaseSpec& cs, std::size_t index, const SimulationModel& before,
                const SimulationModel* after, const fs::path& staging) {
  const SeriesPrediction b = predict_series(cs, before);
  std::optional<SeriesPrediction> a;
  if (after) a = predict_series(cs, *after);
  const std::string id = "series-" + std::to_string(index);
  // The CSV of the comparison, one row per row of the series.
  std::ostringstream csv;
  csv << "# dissel report: time series " << cs.dataset << " (" << cs.file << "), measured and predicted from the first "
      << "row's state under the measured rudder; heading positive to port, rudder positive to starboard\n"
      << "time_s,rudder_deg,x_m,y_m,heading_deg,before_x_m,before_y_m,before_heading_deg,after_x_m,after_y_m,after_heading_deg\n";
  auto cell = [](const std::vector<double>& v, std::size_t i) {
    return i < v.size() && std::isfinite(v[i]) ? csv_number(v[i]) : std::string();
  };
  const std::vector<double> rudder_deg = [&] {
    std::vector<double> r;
    for (double v : cs.history_rudder_rad) r.push_back(v / kDeg);
    return r;
  }();
  const std::vector<double> heading_deg = unwrapped_deg(cs.track.heading_rad);
  for (std::size_t i = 0; i < cs.history_time_s.size(); ++i) {
    csv << csv_number(cs.history_time_s[i]) << "," << cell(rudder_deg, i) << "," << cell(cs.track.x_m, i) << ","
        << cell(cs.track.y_m, i) << "," << cell(heading_deg, i) << "," << cell(b.x_m, i) << "," << cell(b.y_m, i) << ","
        << cell(b.heading_deg, i);
    if (a) csv << "," << cell(a->x_m, i) << "," << cell(a->y_m, i) << "," << cell(a->heading_deg, i) << "\n";
    else csv << ",,,\n";
  }
  write_file_atomic((staging / "timeseries" / (id + ".csv")).string(), csv.str());
  SeriesFitPlotData d;
  d.time_s = cs.history_time_s;
  d.rudder_deg = rudder_deg;
  finite_pairs(cs.history_time_s, heading_deg, d.heading_time_s, d.heading_deg);
  finite_pairs(cs.track.x_m, cs.track.y_m, d.track_x_m, d.track_y_m);
  finite_pairs(cs.history_time_s, b.heading_deg, d.before_time_s, d.before_heading_deg);
  finite_pairs(b.x_m, b.y_m, d.before_x_m, d.before_y_m);
  if (a) {
    finite_pairs(cs.history_time_s, a->heading_deg, d.after_time_s, d.after_heading_deg);
    finite_pairs(a->x_m, a->y_m, d.after_x_m, d.after_y_m);
  }
  const std::string plot = "plots/" + id + ".png";
  plot_series_fit("time series " + cs.dataset, d, staging / plot);
  return {{"data_set", cs.dataset},
          {"file", cs.file},
          {"rows", cs.history_time_s.size()},
          {"duration_s", cs.history_time_s.back()},
          {"start", "the first row's position and heading, the velocities from its u_m_s, v_m_s and yaw_rate_deg_s where "
                    "the file has them (else the straight approach at the data set's speed); the measured rudder angle "
                    "applied as it is; one run over the whole series"},
          {"before", b.json},
          {"after", a ? a->json : Json(nullptr)},
          {"plot", plot},
          {"csv", "timeseries/" + id + ".csv"}};
}

Json run_inverse(const ReportInverse& c, const InverseInput& in, const SimulationModel& model, const fs::path& staging) {
  InverseOptions io;
  io.method = c.method == "quasi-steady" ? InverseOptions::Method::kQuasiSteady : InverseOptions::Method::kLeastSquares;
  io.approach_speed_m_s = c.speed_m_s;
  io.noise_m = c.noise_m;
  if (!io.noise_m && c.synthetic && c.synthetic_noise_m > 0) io.noise_m = c.synthetic_noise_m;
  io.knot_spacing_s = c.knot_spacing_s;
  io.rudder_prior = rudder_prior_from_name(c.rudder_prior);
  if (c.initial_rudder_deg) io.initial_rudder_rad = *c.initial_rudder_deg * kDeg;
  io.num_threads = 2;
  const InverseResult r = invert_track(model, model.parameters, in.track, io);
  double max_sigma = 0;
  for (double s : r.rudder_sigma_rad) max_sigma = std::max(max_sigma, s);
  Json j = {{"id", c.id}, {"name", c.name}, {"method", r.method}, {"track", in.description}, {"band", kInverseBandDescription},
            {"fixes", in.track.size()}, {"speed_m_s", c.speed_m_s}, {"status", r.status}, {"warnings", r.warnings},
            {"converged", r.stopping == "closed_form" ? Json(nullptr) : Json(r.converged)}, {"stopping", r.stopping},
            {"smoothing_choice", r.smoothing_choice},
            {"noise_m", finite(r.noise_m)}, {"knots", r.knot_time_s.size()}, {"knot_spacing_s", finite(r.knot_spacing_s)},
            {"rms_track_error_m", finite(r.rms_track_error_m)}, {"outliers", r.outliers},
            {"max_rudder_sigma_deg", finite(max_sigma / kDeg)}, {"rudder_prior", c.rudder_prior},
            {"initial_rudder_deg", c.initial_rudder_deg ? Json(*c.initial_rudder_deg) : Json(nullptr)}};
  Json knots = Json::array();
  InversePlotData pd;
  // Against the reference: over the knots the track determines, all but those of the last
  // kUndeterminedEnd_s (a rudder change there has barely moved the ship by the last fix;
  // docs/report.md), and over every knot.
  constexpr double kUndeterminedEnd_s = 20.0;
  const double determined_until_s = in.track.time_s.back() - kUndeterminedEnd_s;
  struct ErrorSums {
    double sum = 0, max = 0;
    int n = 0, covered = 0;
    void add(double e, bool in_band) {
      sum += e * e;
      max = std::max(max, std::abs(e));
      ++n;
      covered += in_band;
    }
    Json rms() const { return n ? Json(std::sqrt(sum / n)) : Json(nullptr); }
    Json largest() const { return n ? Json(max) : Json(nullptr); }
    Json coverage() const { return n ? Json(double(covered) / n) : Json(nullptr); }
  } determined, all;
  for (std::size_t k = 0; k < r.knot_time_s.size(); ++k) {
    Json kj = {{"time_s", r.knot_time_s[k]}, {"rudder_deg", r.rudder_rad[k] / kDeg}, {"lo_deg", finite(r.rudder_lo_rad[k] / kDeg)},
               {"hi_deg", finite(r.rudder_hi_rad[k] / kDeg)}};
    if (!in.ref_time_s.empty()) {
      const double ref = interpolate_held(in.ref_time_s, in.ref_deg, r.knot_time_s[k]);
      kj["reference_deg"] = ref;
      const double e = r.rudder_rad[k] / kDeg - ref;
      const bool in_band = ref >= r.rudder_lo_rad[k] / kDeg && ref <= r.rudder_hi_rad[k] / kDeg;
      all.add(e, in_band);
      if (r.knot_time_s[k] <= determined_until_s) determined.add(e, in_band);
    }
    knots.push_back(kj);
    pd.knot_time_s.push_back(r.knot_time_s[k]);
    pd.rudder_deg.push_back(r.rudder_rad[k] / kDeg);
    pd.lo_deg.push_back(r.rudder_lo_rad[k] / kDeg);
    pd.hi_deg.push_back(r.rudder_hi_rad[k] / kDeg);
  }
  j["reference_rms_error_deg"] = determined.rms();
  j["reference_max_error_deg"] = determined.largest();
  j["band_coverage"] = determined.coverage();
  j["reference_compared_until_s"] = determined.n ? Json(determined_until_s) : Json(nullptr);
  j["reference_rms_error_all_knots_deg"] = all.rms();
  j["reference_max_error_all_knots_deg"] = all.largest();
  j["band_coverage_all_knots"] = all.coverage();
  j["knot_values"] = knots;
  pd.reference_time_s = in.ref_time_s;
  pd.reference_deg = in.ref_deg;
  pd.track_x_m = in.track.x_m;
  pd.track_y_m = in.track.y_m;
  pd.sim_x_m = r.sim_x_m;
  pd.sim_y_m = r.sim_y_m;
  for (std::size_t i = 0; i < in.track.size() && i < r.residual_x_m.size(); ++i) {
    pd.residual_time_s.push_back(in.track.time_s[i]);
    pd.residual_m.push_back(std::hypot(r.residual_x_m[i], r.residual_y_m[i]));
  }
  const std::string plot_rel = plot_file("inverse", c.id);
  plot_inverse(c.name, pd, staging / plot_rel);
  j["plot"] = plot_rel;
  return j;
}

// Every data file a calibration campaign reads (its "file" keys), relative to its folder.

// ---- the summary: what a client reads first (issue 17). Every number in it is copied from
// the section it summarises, whose pointer is given beside it ("from"), so the two agree.
Json summary_json(const ReportCampaign& c, const Json& ship, const Json& captive, const Json& manoeuvres, const Json& imo,
                  const Json& inverse, const Json& calibration, const Json& warnings) {
  Json sum;
  const Json& part = ship.at("particulars");
  sum["ship"] = {{"name", ship.at("name")}, {"origin", ship.at("origin")}, {"hull_model", ship.at("hull_model")},
                 {"rudder_model", ship.at("rudder_model")}, {"length_pp_m", part.at("length_pp_m")},
                 {"draft_m", part.at("draft_m")}, {"displacement_t", part.at("displacement_t")}};
  if (imo.is_null()) {
    sum["imo"] = nullptr;
  } else {
    Json rows = Json::array();
    for (std::size_t i = 0; i < imo.at("criteria").size(); ++i) {
      const Json& r = imo.at("criteria")[i];
      Json row = {{"name", r.at("name")}, {"value", r.at("value")}, {"limit", r.at("limit")}, {"unit", r.at("unit")},
                  {"result", r.at("result")}, {"reason", r.at("reason")}, {"from", "/imo/criteria/" + std::to_string(i)},
                  {"margin", nullptr}, {"margin_pct", nullptr}};
      // Every MSC.137(76) criterion is an upper limit: the margin is what is left below it.
      if (r.at("value").is_number() && r.at("limit").is_number()) {
        const double v = r.at("value").get<double>(), l = r.at("limit").get<double>();
        row["margin"] = l - v;
        row["margin_pct"] = (l - v) / l * 100.0;
      }
      rows.push_back(row);
    }
    sum["imo"] = {{"overall", imo.at("overall")}, {"speed_kn", imo.at("speed_kn")}, {"rudder_deg", imo.at("rudder_deg")},
                  {"speed_basis", c.imo.speed_basis}, {"criteria", rows},
                  {"margin_rule", "margin = limit - value (every criterion is an upper limit); in percent of the limit"}};
  }
  Json lines = Json::array();
  auto line = [&](const std::string& data_set, const std::string& quantity, const std::string& metric, const Json& value,
                  const std::string& unit, const std::string& from, const std::string& note) {
    lines.push_back({{"data_set", data_set}, {"quantity", quantity}, {"metric", metric}, {"value", value}, {"unit", unit},
                     {"from", from}, {"note", note}});
  };
  for (std::size_t i = 0; i < captive.size(); ++i) {
    const Json& set = captive[i];
    const std::string b = "/captive/" + std::to_string(i);
    for (const auto& k : kCaptiveComponents) {
      const Json& comp = set.at("components").at(k.column);
      if (!comp.at("measured_range").is_number()) continue;
      if (!comp.at("comparable").get<bool>()) {
        line(set.at("name"), k.column, "not compared", nullptr, "", b + "/components/" + k.column, comp.at("reason"));
        continue;
      }
      line(set.at("name"), k.column, "RMS of (D - S) / (range of D)", set.at("rms_error_range_pct").at(k.column),
           "% of the measured range", b + "/rms_error_range_pct/" + k.column,
           std::to_string(set.at("runs").size()) + " runs; E% is given on the " + std::to_string(comp.at("error_pct_runs").get<int>()) +
               " whose |D| is at least " + deg_text(set.at("error_pct_floor_factor").get<double>()) + " times the uncertainty floor");
    }
  }
  std::map<std::string, int> predicted_only;
  for (std::size_t i = 0; i < manoeuvres.size(); ++i) {
    const Json& m = manoeuvres[i];
    const Json& cmp = m.at("comparison");
    if (cmp.empty()) {
      if (m.at("group") != "imo") ++predicted_only[m.at("kind").get<std::string>()];
      continue;
    }
    for (auto it = cmp.begin(); it != cmp.end(); ++it)
      line(m.at("label"), it.key(), "E% = (D - S)/D", it.value().at("error_pct"), "%",
           "/manoeuvres/" + std::to_string(i) + "/comparison/" + json_pointer_token(it.key()) + "/error_pct", "");
  }
  for (const auto& [kind, n] : predicted_only)
    line(kind == "turning" ? "turning circles" : "zigzags", "measures", "predictions only", nullptr, "", "/manoeuvres",
         std::to_string(n) + " cases with no measurement in the campaign: the measures are predictions, not comparisons");
  for (std::size_t i = 0; i < inverse.size(); ++i) {
    const Json& v = inverse[i];
    const std::string b = "/inverse/" + std::to_string(i);
    if (v.contains("reference_rms_error_deg")) {
      line(v.at("name"), "rudder", "RMS error against the reference rudder", v.at("reference_rms_error_deg"), "deg",
           b + "/reference_rms_error_deg", "status " + v.at("status").get<std::string>());
      line(v.at("name"), "rudder band", "share of knots whose band holds the reference", v.at("band_coverage"), "",
           b + "/band_coverage", std::string("band: ") + kInverseBandDescription);
    }
    line(v.at("name"), "track", "RMS error of the re-simulated track", v.value("rms_track_error_m", Json(nullptr)), "m",
         b + "/rms_track_error_m", "status " + v.at("status").get<std::string>());
  }
  if (!calibration.is_null() && calibration.contains("statistics"))
    line("calibration " + calibration.value("name", std::string()), "all measurements", "reduced chi-squared",
         calibration.at("statistics").value("reduced_chi2", Json(nullptr)), "", "/calibration/statistics/reduced_chi2",
         "status " + calibration.value("status", std::string()));
  sum["agreement"] = lines;
  Json constants = Json::array();
  if (!calibration.is_null() && calibration.contains("constants")) {
    const Json& k = calibration.at("constants");
    for (std::size_t i = 0; i < k.size(); ++i) {
      const Json& x = k[i];
      const bool calibrated = x.contains("calibrated_value");
      std::string det;
      if (x.value("no_effect", false)) det = "not determined: no effect on these data (kept at its start)";
      else if (!x.value("identifiable", true)) det = "not determined: not identifiable from these data";
      else if (!x.at("ci95_low").is_number() || !x.at("ci95_high").is_number()) det = "not determined: no interval";
      else if (x.value("at_bound", false)) det = "at a bound of its search range";
      else if (x.at("ci95_high").get<double>() - x.at("ci95_low").get<double>() > x.at("upper").get<double>() - x.at("lower").get<double>())
        det = "weakly determined: its interval is wider than the search range";
      else det = "fitted";
      const std::string b = "/calibration/constants/" + std::to_string(i);
      constants.push_back({{"name", x.at("name")}, {"value", calibrated ? x.at("calibrated_value") : x.at("value")},
                           {"ci95_low", x.at("ci95_low")}, {"ci95_high", x.at("ci95_high")}, {"determination", det},
                           {"from", b + (calibrated ? "/calibrated_value" : "/value")}});
    }
  }
  sum["constants"] = constants;
  sum["interval_basis"] = !calibration.is_null() && calibration.contains("statistics")
                              ? calibration.at("statistics").value("interval_basis", Json(nullptr))
                              : Json(nullptr);
  Json all = warnings;
  for (const Json& m : manoeuvres)
    for (const Json& w : m.at("warnings")) all.push_back(m.at("label").get<std::string>() + ": " + w.get<std::string>());
  for (const Json& v : inverse)
    for (const Json& w : v.at("warnings")) all.push_back(v.at("name").get<std::string>() + ": " + w.get<std::string>());
  sum["warnings"] = all;
  return sum;
}

// Absolute paths in the report's text made relative to the working directory, so that a
// report handed on names its files as the command line did and not by this machine's folders
// (the working directory itself is recorded under /reproducibility).
void relativise_paths(Json& j, const std::vector<std::pair<std::string, std::string>>& map) {
  if (j.is_string()) {
    std::string v = j.get<std::string>();
    bool changed = false;
    for (const auto& [from, to] : map)
      for (std::size_t at = v.find(from); at != std::string::npos; at = v.find(from, at + to.size())) {
        v.replace(at, from.size(), to);
        changed = true;
      }
    if (changed) j = v;
  } else if (j.is_structured()) {
    for (auto& e : j) relativise_paths(e, map);
  }
}

// Each input's absolute path with its form relative to `cwd` (longest first), then `cwd/`
// itself; empty without a working directory.
std::vector<std::pair<std::string, std::string>> relative_path_map(const std::vector<std::string>& inputs, const std::string& cwd) {
  std::vector<std::pair<std::string, std::string>> rel;
  if (cwd.empty()) return rel;
  for (const auto& f : inputs) rel.emplace_back(f, fs::path(f).lexically_relative(cwd).generic_string());
  std::sort(rel.begin(), rel.end(), [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
  rel.emplace_back(cwd + "/", "");
  return rel;
}

// The campaign's ship file with `o.ship_patches` set in it.
Ship patched_ship(const std::string& path, const RunOptions& o) {
  const calibration::ShipPatches& patches = o.ship_patches;
  if (patches.values.empty()) return load_ship(path);
  const JsonDocument doc(read_file(path), path);
  Json j = doc.json();
  set_at_pointers(j, patches.values, patches.source, "the ship file " + path);
  return parse_ship_text(j.dump(2), path + " as " + patches.source + " sets it", fs::path(path).parent_path());
}

}  // namespace

std::string report_ship_file(const ReportCampaign& c) {
  if (!c.ship_file.empty()) return c.ship_file;
  const JsonDocument doc = read_json_document(c.calibration_file);
  const Json& j = doc.json();
  if (!j.is_object() || !j.contains("ship") || !j["ship"].is_string() || j["ship"].get<std::string>().empty())
    throw InputError(c.calibration_file, "/ship", "the ship file's path", j.is_object() && j.contains("ship") ? j["ship"].dump() : "none");
  const fs::path rel = j["ship"].get<std::string>();
  return fs::absolute(rel.is_absolute() ? rel : fs::path(c.calibration_file).parent_path() / rel).lexically_normal().string();
}

std::vector<std::string> report_input_files(const ReportCampaign& c) {
  std::vector<std::string> inputs = c.input_files;
  auto add = [&](const std::string& p) {
    const std::string a = fs::absolute(p).lexically_normal().string();
    if (std::find(inputs.begin(), inputs.end(), a) == inputs.end()) inputs.push_back(a);
  };
  if (c.calibration_file.empty()) return inputs;
  add(report_ship_file(c));
  const Json j = Json::parse(read_file(c.calibration_file), nullptr, false);
  if (!j.is_object() || !j.contains("data") || !j["data"].is_array()) return inputs;
  const fs::path base = fs::absolute(c.calibration_file).parent_path();
  for (const auto& d : j["data"])
    if (d.is_object() && d.contains("file") && d["file"].is_string()) add((base / d["file"].get<std::string>()).string());
  return inputs;
}

void require_report_tools() {
  require_gnuplot();
  if (std::system("command -v sha256sum >/dev/null 2>&1") != 0)
    throw std::runtime_error("sha256sum not found: dissel report checksums its inputs with GNU coreutils' sha256sum");
}

Outcome run_report(const ReportCampaign& c, const RunOptions& o) {
  const auto t_start = Clock::now();
  const std::string started = utc_now();
  // Everything that can be wrong with the input is found before anything runs.
  require_report_tools();
  std::vector<std::string> inputs = report_input_files(c);
  auto add_input = [&](const std::string& p) {
    if (p.empty()) return;
    const std::string a = fs::absolute(p).lexically_normal().string();
    if (std::find(inputs.begin(), inputs.end(), a) == inputs.end()) inputs.push_back(a);
  };
  std::optional<calibration::Campaign> cal;
  std::optional<Ship> given_ship;
  if (!c.calibration_file.empty()) {
    cal = calibration::load_campaign(c.calibration_file, o.ship_patches);
    if (c.settings.threads != 0) cal->threads = c.settings.threads;
    add_input(cal->ship.hull_source.path);
  } else {
    given_ship = patched_ship(c.ship_file, o);
    add_input(given_ship->hull_source.path);
  }
  const Ship& base_ship = cal ? cal->ship : *given_ship;
  std::vector<CaptiveData> captive;
  for (const auto& s : c.captive) {
    const double limit = captive_rudder_limit_deg(base_ship, s.max_rudder_deg, c.source, s.pointer + "/max_rudder_deg");
    captive.push_back({s, read_captive_cases(s.file, limit, base_ship.particulars.length_pp_m, "the data set's max_rudder_deg")});
  }
  for (const auto& inv : c.inverse)
    if (!inv.synthetic) read_track_csv(inv.track_file);  // checked now; read again when run

  std::vector<ReportManoeuvre> manoeuvres = c.manoeuvres;
  std::size_t first_imo = manoeuvres.size();
  if (c.imo.enabled) {
    auto add = [&](ReportManoeuvre::Kind kind, const std::string& id, const std::string& label, double rudder, double check,
                   double duration) {
      ReportManoeuvre m;
      m.kind = kind;
      m.id = id;
      m.label = label;
      m.group = "imo";
      m.rudder_deg = rudder;
      m.check_deg = check;
      m.speed_m_s = c.imo.speed_m_s;
      m.duration_s = duration;
      m.source = c.source + ": /imo";
      manoeuvres.push_back(m);
    };
    add(ReportManoeuvre::Kind::kTurning, "imo-turning-starboard", "IMO turning circle to starboard", c.imo.rudder_deg, 0, c.imo.turn_duration_s);
    add(ReportManoeuvre::Kind::kTurning, "imo-turning-port", "IMO turning circle to port", -c.imo.rudder_deg, 0, c.imo.turn_duration_s);
    add(ReportManoeuvre::Kind::kZigzag, "imo-zigzag-10-10", "IMO zigzag 10/10", 10, 10, c.imo.zigzag_duration_s);
    add(ReportManoeuvre::Kind::kZigzag, "imo-zigzag-20-20", "IMO zigzag 20/20", 20, 20, c.imo.zigzag_duration_s);
  }
  // Every rudder order of the campaign within the ship's stop (as on every command: refused,
  // not run at the stop; docs/forward-model.md, part 5). The IMO runs are at imo.rudder_deg.
  for (const ReportManoeuvre& m : manoeuvres)
    check_rudder_order(base_ship, m.rudder_deg, m.source, "rudder_deg (" + m.label + ")");
  for (const ReportInverse& inv : c.inverse) {
    if (inv.synthetic) check_rudder_order(base_ship, inv.synthetic_rudder_deg, c.source, inv.pointer + "/synthetic/rudder_deg");
    if (inv.initial_rudder_deg) check_rudder_order(base_ship, *inv.initial_rudder_deg, c.source, inv.pointer + "/initial_rudder_deg");
  }
  std::vector<const calibration::CaseSpec*> series;
  if (cal)
    for (const calibration::CaseSpec& cs : cal->cases)
      if (cs.type == calibration::CaseSpec::Type::kTimeSeries) series.push_back(&cs);
  const int total = (cal ? 1 : 0) + 1 + int(captive.size()) + int(series.size()) + int(manoeuvres.size()) +
                    int(c.inverse.size()) + 1;
  Staging staging(o.out_dir, o.out_source, o.out_field);  // after the input checks: a bad campaign leaves no folder
  Progress progress(total, o.progress);
  Json warnings = Json::array();
  const std::string chromium = o.pdf ? find_chromium() : "";
  if (o.pdf && chromium.empty())
    warnings.push_back("No report.pdf: headless Chromium prints it, and chromium is not installed (Debian package chromium).");

  // 1. The ship: calibrated, or as given.
  Json calibration_json = nullptr;
  std::vector<std::pair<std::string, double>> fitted, no_effect;
  std::optional<Ship> ship;
  bool constants_fitted = false;   // the ship carries the calibration's fitted constants
  std::string origin;
  if (cal) {
    progress.step("calibration " + c.calibration_file, true, [&]() {
      const calibration::Problem problem = calibration::make_problem(*cal);
      calibration::FitOptions fo = cal->fit;
      fo.progress = o.progress;
      const calibration::FitResult r = calibration::fit(problem, fo, cal->source);
      calibration_json = calibration::summary_json(*cal, problem, r);
      write_file_atomic((staging.dir() / "calibration-residuals.csv").string(), calibration::residuals_csv(*cal, problem, r));
      for (const std::string& w : r.warnings) warnings.push_back("Calibration: " + w + ".");
      if (calibration::constants_usable(r.status, cal->fit.accept_budget_exhausted)) {
        // A constant the data do not reach keeps its start value (calibration::calibrated_theta).
        const std::vector<double> theta = calibration::calibrated_theta(r);
        ship = calibration::calibrated_ship(*cal, r, "dissel report (calibration " + c.calibration_file + ")", "report.json (/calibration)");
        constants_fitted = true;
        // A constant with no effect on the data is not "fitted": it keeps its start, and says so.
        for (std::size_t k = 0; k < r.constants.size(); ++k)
          (r.constants[k].no_effect ? no_effect : fitted).emplace_back(pointer_of_constant(r.constants[k].name), theta[k]);
        // Also every number the fit changed, whatever its constant's name.
        const Json before = Json::parse(ship_to_json(cal->ship)).flatten(), after = Json::parse(ship_to_json(*ship)).flatten();
        for (auto it = after.begin(); it != after.end(); ++it)
          if (it.value().is_number() && (!before.contains(it.key()) || before[it.key()] != it.value()) &&
              std::none_of(no_effect.begin(), no_effect.end(), [&](const auto& x) { return x.first == it.key(); }))
            fitted.emplace_back(it.key(), it.value().get<double>());
        origin = "fitted by the calibration " + c.calibration_file;
        write_file_atomic((staging.dir() / "ship-calibrated.json").string(), ship_to_json(*ship, staging.out()) + "\n");
      } else {
        ship = cal->ship;
        origin = "the calibration's ship without fitted constants (the calibration ended " + r.status + ")";
        warnings.push_back("The calibration ended " + r.status + (r.message.empty() ? "" : " (" + r.message + ")") +
                           ": every other section uses the ship of " + cal->ship_path + " as it is.");
      }
    });
  } else {
    ship = *given_ship;
    origin = "as given by the campaign";
  }
  const SimulationModel model = build_simulation_model(*ship);

  Json ship_section;
  progress.step("ship, hydrostatics and hull mesh picture", false, [&]() {
    const std::string ship_path = cal ? cal->ship_path : c.ship_file;
    const Json file_json = Json::parse(read_file(ship_path));
    const Json overridden = cal ? cal->ship_json : file_json;
    const Json constants = constants_table(*ship, file_json, overridden, fitted, no_effect, ship_path, c.calibration_file);
    // A ship without a hull mesh (an MMG ship given by its derivatives) has no hull picture.
    const bool mesh = !ship->hull.triangles.empty();
    if (mesh) plot_hull(*ship, staging.dir() / "plots/hull.png");
    ship_section = ship_json(*ship, model, origin, constants, mesh ? Json("plots/hull.png") : Json(nullptr));
    ship_section["file"] = ship_path;
  });

  Json captive_json = Json::array();
  for (std::size_t i = 0; i < captive.size(); ++i)
    progress.step("captive " + captive[i].set.name + " (" + std::to_string(captive[i].cases.size()) + " runs)", false, [&]() {
      captive_json.push_back(run_captive(captive[i], model, staging.dir(), i));
    });

  std::vector<ManoeuvreOutcome> outcomes;
  Json manoeuvres_json = Json::array();
  for (const auto& m : manoeuvres) {
    std::ostringstream label;
    label << (m.kind == ReportManoeuvre::Kind::kTurning ? "turning circle " : "zigzag ") << m.label << ": "
          << deg_text(m.rudder_deg) << " deg";
    if (m.kind == ReportManoeuvre::Kind::kZigzag) label << "/" << deg_text(m.check_deg) << " deg";
    label << " at " << deg_text(m.speed_m_s / kKnot) << " kn, " << deg_text(m.duration_s) << " s";
    progress.step(label.str(), false, [&]() { outcomes.push_back(run_manoeuvre(m, model, c.settings, staging.dir())); });
    outcomes.back().json["seconds"] = std::round(progress.last_seconds() * 100.0) / 100.0;
    if (outcomes.back().json["status"] != "completed")
      warnings.push_back("Case " + m.id + " diverged: " + outcomes.back().json["message"].get<std::string>());
    manoeuvres_json.push_back(outcomes.back().json);
  }
  const Json imo = c.imo.enabled ? imo_json(c.imo, ship->particulars.length_pp_m, manoeuvres, outcomes, first_imo) : Json(nullptr);

  // A calibration's time series, measured against one run over each before and after the fit.
  Json series_json = Json::array();
  if (!series.empty()) {
    std::vector<double> start;
    for (const calibration::ConstantSpec& k : cal->constants) start.push_back(k.start);
    const SimulationModel before = build_simulation_model(calibration::ship_with_constants(*cal, start));
    for (std::size_t i = 0; i < series.size(); ++i) {
      Json j;
      progress.step("time series " + series[i]->dataset + " (" + std::to_string(series[i]->history_time_s.size()) + " rows)",
                    false, [&]() { j = run_series(*series[i], i, before, constants_fitted ? &model : nullptr, staging.dir()); });
      for (const char* when : {"before", "after"})
        if (j[when].is_object() && j[when]["status"] != "completed")
          warnings.push_back("Time series " + series[i]->dataset + ": the run " +
                             (std::string(when) == "before" ? "with the constants at their start" : "with the fitted constants") +
                             " diverged: " + j[when]["message"].get<std::string>());
      series_json.push_back(j);
    }
  }

  Json inverse_json = Json::array();
  for (const auto& inv : c.inverse) {
    Json j;
    progress.step("inverse " + inv.name + " (" + inv.method + ")", false, [&]() {
      const InverseInput in = inverse_input(inv, model, c.settings);
      j = run_inverse(inv, in, model, staging.dir());
    });
    j["seconds"] = std::round(progress.last_seconds() * 100.0) / 100.0;
    inverse_json.push_back(j);
  }

  // Paths relative to the working directory (recorded beside them), so that a report handed
  // on names its inputs as the command line did, not by this machine's folders.
  std::string cwd;
  {
    std::error_code ec;
    cwd = fs::current_path(ec).string();
  }
  const auto rel = relative_path_map(inputs, cwd);
  Json report;
  progress.step("report: checksums, report.json, report.html", false, [&]() {
    Json files = Json::array();
    for (const auto& f : inputs) {
      const fs::path shown = cwd.empty() ? fs::path() : fs::path(f).lexically_relative(cwd);
      files.push_back({{"path", shown.empty() ? f : shown.generic_string()}, {"bytes", fs::file_size(f)}, {"sha256", sha256_of(f)}});
    }
    report = {{"format", "dissel report 1"},
              {"title", c.name},
              {"campaign_file", c.source},
              {"notes", c.notes},
              {"warnings", warnings},
              {"summary", summary_json(c, ship_section, captive_json, manoeuvres_json, imo, inverse_json, calibration_json, warnings)},
              {"ship", ship_section},
              {"captive", captive_json},
              {"manoeuvres", manoeuvres_json},
              {"imo", imo},
              {"inverse", inverse_json},
              {"time_series", series_json},
              {"calibration", calibration_json}};
    relativise_paths(report, rel);  // everything but the reproducibility record, added below
    report["reproducibility"] = {{"toolkit", "dissel"},
                                 {"version", DISSEL_VERSION},
                                 {"git_commit", DISSEL_GIT_COMMIT},
                                 {"git_tree", DISSEL_GIT_TREE},
                                 {"command_line", o.command_line},
                                 {"working_directory", cwd},
                                 {"started_utc", started},
                                 {"gnuplot", gnuplot_version()},
                                 {"checksum", "SHA-256 (sha256sum)"},
                                 {"inputs", files}};
  });
  Json steps = progress.steps();
  relativise_paths(steps, rel);  // the step labels name the campaign's files as the rest does
  report["reproducibility"]["steps"] = steps;
  report["reproducibility"]["run_time_s"] = std::round(std::chrono::duration<double>(Clock::now() - t_start).count() * 100.0) / 100.0;
  std::map<std::string, std::string> images;
  for (const auto& e : fs::recursive_directory_iterator(staging.dir() / "plots"))
    if (e.is_regular_file() && e.path().extension() == ".png")
      images["plots/" + e.path().filename().string()] = read_file(e.path().string());
  auto write_page = [&]() {
    write_file_atomic((staging.dir() / "report.json").string(), report.dump(2) + "\n");
    write_file_atomic((staging.dir() / "report.html").string(), render_report_html(report, images));
  };
  write_page();
  bool pdf = !chromium.empty();
  if (pdf) {
    // The PDF is a second output: when Chromium fails, the report stands without it and says so.
    const std::string failed = print_pdf(chromium, staging.dir() / "report.html", staging.dir() / "report.pdf", staging.dir());
    if (!failed.empty()) {
      pdf = false;
      const std::string w = "No report.pdf: " + failed + ".";
      report["warnings"].push_back(w);
      report["summary"]["warnings"].push_back(w);
      warnings.push_back(w);
      write_page();
    }
  }
  staging.commit();
  Outcome out;
  out.report = std::move(report);
  out.folder = staging.out();
  out.pdf = pdf;
  for (const auto& w : warnings) out.warnings.push_back(w.get<std::string>());
  return out;
}

Outcome run_report(const std::string& campaign_path, const RunOptions& options) {
  return run_report(load_report_campaign(campaign_path), options);
}

std::string quoted_command_line(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) line += ' ';
    line += shell_quote(argv[i]);
  }
  return line;
}

}  // namespace dissel::report
