#include "dissel/report/campaign.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "dissel/core/error.h"
#include "dissel/io/csv.h"
#include "dissel/io/json_reader.h"
#include "dissel/core/units.h"

namespace dissel::report {
namespace {

namespace fs = std::filesystem;

// A path in the campaign, relative to its folder; the file must exist and be a regular file.
std::string input_file(const JsonValue& v, const fs::path& base, std::vector<std::string>& inputs) {
  const std::string given = v.non_empty_string("a file path, relative to the campaign file's folder");
  const fs::path p = fs::path(given).is_absolute() ? fs::path(given) : base / given;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    v.fail("an existing file (relative to the campaign file's folder)",
           "'" + given + "', which is not a readable file (" + fs::absolute(p).lexically_normal().string() + ")");
  const std::string abs = fs::absolute(p).lexically_normal().string();
  if (std::find(inputs.begin(), inputs.end(), abs) == inputs.end()) inputs.push_back(abs);
  return abs;
}

// The speed of an object with "speed_kn" or "speed_m_s" (exactly one), in m/s.
double speed_of(const JsonObject& o) {
  const std::string which = o.exactly_one_of({"speed_kn", "speed_m_s"});
  if (which == "speed_kn") return o["speed_kn"].positive("a positive approach speed in kn") * kKnot;
  return o["speed_m_s"].positive("a positive approach speed in m/s");
}

std::string safe_id(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '-';
  return out.empty() ? std::string("case") : out;
}

std::map<std::string, double> measured_of(const std::optional<JsonValue>& v, const std::vector<std::string>& allowed) {
  std::map<std::string, double> out;
  if (!v) return out;
  std::vector<const char*> keys;
  for (const auto& k : allowed) keys.push_back(k.c_str());
  const JsonObject o = v->object(std::span<const char* const>(keys.data(), keys.size()));
  for (const auto& k : allowed)
    if (auto x = o.optional(k.c_str())) out[k] = x->number("a finite measured value in the unit of the key's name");
  return out;
}

void unique_id(ReportManoeuvre& m, std::set<std::string>& ids, const JsonValue& where) {
  if (!ids.insert(m.id).second)
    where.fail("a case name used once in the campaign", "a second case named '" + m.id + "'");
}

}  // namespace

const std::vector<std::string>& turning_quantities() {
  static const std::vector<std::string> q = {
      "advance_m", "transfer_m", "tactical_diameter_m", "steady_diameter_m", "steady_heel_deg",
      "steady_drift_deg", "steady_yaw_rate_deg_s", "speed_loss_ratio", "time_to_90_s", "time_to_180_s"};
  return q;
}

const std::vector<std::string>& zigzag_quantities() {
  static const std::vector<std::string> q = {"first_overshoot_deg", "second_overshoot_deg", "initial_turning_time_s",
                                             "time_to_second_execute_s", "first_cycle_period_s"};
  return q;
}

ReportCampaign load_report_campaign(const std::string& path) {
  const JsonDocument doc = read_json_document(path);
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  ReportCampaign c;
  c.source = path;
  c.input_files.push_back(fs::absolute(path).lexically_normal().string());
  const JsonObject top = doc.root().object(
      {"name", "notes", "calibration", "ship", "settings", "captive", "turning", "zigzag", "imo", "inverse"});
  c.name = top["name"].non_empty_string("a non-empty campaign name");
  if (auto n = top.optional("notes"))
    for (const JsonValue& line : n->array("an array of note lines")) c.notes.push_back(line.string("a note line (text)"));
  const std::string which = top.exactly_one_of({"calibration", "ship"});
  if (which == "calibration")
    c.calibration_file = input_file(top["calibration"], base, c.input_files);
  else
    c.ship_file = input_file(top["ship"], base, c.input_files);

  if (auto s = top.optional("settings")) {
    const JsonObject o = s->object({"time_step_s", "output_interval_s", "integrator", "approach_time_s", "threads"});
    if (auto v = o.optional("time_step_s")) c.settings.time_step_s = v->in_range(0.0, 10.0, "an integration step in s, in (0, 10]");
    if (auto v = o.optional("output_interval_s"))
      c.settings.output_interval_s = v->in_range(0.0, 60.0, "an output interval in s, in (0, 60]");
    if (auto v = o.optional("integrator")) c.settings.integrator = choice_of<Integrator>(*v);
    if (auto v = o.optional("approach_time_s"))
      c.settings.approach_time_s = v->in_range(0.0, 3600.0, "a straight approach before the execute in s, in (0, 3600]");
    if (auto v = o.optional("threads")) c.settings.threads = v->integer(0, 256, "a thread count (0: every core)");
  }

  std::set<std::string> ids;
  if (auto list = top.optional("captive")) {
    for (const JsonValue& v : list->array("an array of captive data sets")) {
      const JsonObject o = v.object({"name", "file", "max_rudder_deg", "propeller_rps", "uncertainty_floor"});
      ReportCaptiveSet s;
      s.pointer = v.pointer();
      s.name = o["name"].non_empty_string("a name for the captive data set");
      s.file = input_file(o["file"], base, c.input_files);
      if (auto x = o.optional("max_rudder_deg")) s.max_rudder_deg = x->in_range(0.0, 89.999, "a rudder limit in deg, in (0, 90)");
      if (auto x = o.optional("propeller_rps")) s.propeller_rps = x->non_negative("a propeller rate in 1/s, >= 0");
      if (auto f = o.optional("uncertainty_floor")) {
        const JsonObject fo = f->object({"surge_kN", "sway_kN", "yaw_kNm", "roll_kNm"});
        for (const char* k : {"surge_kN", "sway_kN", "yaw_kNm", "roll_kNm"})
          if (auto x = fo.optional(k)) s.uncertainty_floor[k] = x->positive("a positive uncertainty floor in the data file's unit");
      }
      c.captive.push_back(s);
    }
  }

  if (auto list = top.optional("turning")) {
    for (const JsonValue& v : list->array("an array of turning cases")) {
      const JsonObject o = v.object({"name", "conditions", "rudder_deg", "speed_kn", "speed_m_s", "duration_s",
                                     "propeller_rps", "measured"});
      const std::string name = o["name"].non_empty_string("a name for the turning case");
      const double duration = o["duration_s"].in_range(0.0, 7200.0, "a duration after the execute in s, in (0, 7200]");
      std::optional<double> rps;
      if (auto x = o.optional("propeller_rps")) rps = x->non_negative("a propeller rate in 1/s, >= 0");
      if (auto cond = o.optional("conditions")) {
        // A table of conditions: run, rudder_deg, approach_speed_m_s or speed_kn, and any measured quantity.
        for (const char* k : {"rudder_deg", "speed_kn", "speed_m_s", "measured"})
          if (o.has(k)) o[k].fail("no \"" + std::string(k) + "\" beside \"conditions\" (the table gives it)", "both");
        const std::string file = input_file(*cond, base, c.input_files);
        const CsvTable t = read_csv(file);
        const int run = t.column("run"), rudder = t.column("rudder_deg");
        const bool kn = !t.has_column("approach_speed_m_s") && t.has_column("speed_kn");
        const int speed = t.column(kn ? "speed_kn" : "approach_speed_m_s");
        if (t.rows.empty()) throw InputError(file, "", "at least one turning condition", "no rows");
        for (std::size_t i = 0; i < t.rows.size(); ++i) {
          ReportManoeuvre m;
          m.kind = ReportManoeuvre::Kind::kTurning;
          m.group = "turning";
          const std::string run_name = t.rows[i].cells[std::size_t(run)];
          if (run_name.empty()) throw InputError(file, "line " + std::to_string(t.rows[i].line) + ", column run", "a run name", "an empty cell");
          m.label = name + ": run " + run_name;
          m.id = "turning-" + safe_id(run_name);
          m.source = file + ": line " + std::to_string(t.rows[i].line);
          m.rudder_deg = t.number(i, rudder);
          const double sp = t.number(i, speed);
          m.speed_m_s = kn ? sp * kKnot : sp;
          const std::string where = "line " + std::to_string(t.rows[i].line) + ", column ";
          if (!(m.speed_m_s > 0.0)) throw InputError(file, where + t.columns[std::size_t(speed)], "a positive approach speed", t.rows[i].cells[std::size_t(speed)]);
          if (!(std::abs(m.rudder_deg) > 0.0 && std::abs(m.rudder_deg) < 90.0))
            throw InputError(file, where + "rudder_deg", "a non-zero rudder angle in deg, |delta| < 90", t.rows[i].cells[std::size_t(rudder)]);
          for (const auto& q : turning_quantities())
            if (t.has_column(q))
              if (auto x = t.optional_number(i, t.column(q))) m.measured[q] = *x;
          m.duration_s = duration;
          m.propeller_rps = rps;
          unique_id(m, ids, *cond);
          c.manoeuvres.push_back(m);
        }
      } else {
        ReportManoeuvre m;
        m.kind = ReportManoeuvre::Kind::kTurning;
        m.group = "turning";
        m.label = name;
        m.id = "turning-" + safe_id(name);
        m.source = path + ": " + v.pointer();
        m.rudder_deg = o["rudder_deg"].number("a rudder angle in deg, positive to starboard");
        if (!(std::abs(m.rudder_deg) > 0.0 && std::abs(m.rudder_deg) < 90.0))
          o["rudder_deg"].fail("a non-zero rudder angle in deg, |delta| < 90");
        m.speed_m_s = speed_of(o);
        m.duration_s = duration;
        m.propeller_rps = rps;
        m.measured = measured_of(o.optional("measured"), turning_quantities());
        unique_id(m, ids, v);
        c.manoeuvres.push_back(m);
      }
    }
  }

  if (auto list = top.optional("zigzag")) {
    for (const JsonValue& v : list->array("an array of zigzag cases")) {
      const JsonObject o = v.object({"name", "rudder_deg", "check_deg", "speed_kn", "speed_m_s", "duration_s",
                                     "propeller_rps", "measured"});
      ReportManoeuvre m;
      m.kind = ReportManoeuvre::Kind::kZigzag;
      m.group = "zigzag";
      m.label = o["name"].non_empty_string("a name for the zigzag case");
      m.id = "zigzag-" + safe_id(m.label);
      m.source = path + ": " + v.pointer();
      m.rudder_deg = o["rudder_deg"].in_range(0.0, 89.999, "a rudder angle in deg, in (0, 90): the first order is to starboard");
      m.check_deg = o["check_deg"].in_range(0.0, 89.999, "a heading check angle in deg, in (0, 90)");
      m.speed_m_s = speed_of(o);
      m.duration_s = o["duration_s"].in_range(0.0, 7200.0, "a duration after the execute in s, in (0, 7200]");
      if (auto x = o.optional("propeller_rps")) m.propeller_rps = x->non_negative("a propeller rate in 1/s, >= 0");
      m.measured = measured_of(o.optional("measured"), zigzag_quantities());
      unique_id(m, ids, v);
      c.manoeuvres.push_back(m);
    }
  }

  if (auto v = top.optional("imo")) {
    const JsonObject o = v->object({"speed_kn", "speed_m_s", "speed_basis", "rudder_deg", "turn_duration_s", "zigzag_duration_s"});
    c.imo.enabled = true;
    c.imo.speed_m_s = speed_of(o);
    if (auto x = o.optional("speed_basis")) c.imo.speed_basis = x->non_empty_string("a text saying where the IMO speed comes from");
    if (auto x = o.optional("rudder_deg")) c.imo.rudder_deg = x->in_range(0.0, 89.999, "the turning rudder angle in deg, in (0, 90) (MSC.137(76): 35)");
    if (auto x = o.optional("turn_duration_s")) c.imo.turn_duration_s = x->in_range(0.0, 7200.0, "a duration in s, in (0, 7200]");
    if (auto x = o.optional("zigzag_duration_s")) c.imo.zigzag_duration_s = x->in_range(0.0, 7200.0, "a duration in s, in (0, 7200]");
  }

  if (auto list = top.optional("inverse")) {
    std::set<std::string> inv_ids;
    for (const JsonValue& v : list->array("an array of inverse cases")) {
      const JsonObject o = v.object({"name", "method", "speed_kn", "speed_m_s", "track", "reference_column", "synthetic",
                                     "noise_m", "knot_spacing_s", "rudder_prior", "initial_rudder_deg"});
      ReportInverse r;
      r.pointer = v.pointer();
      r.name = o["name"].non_empty_string("a name for the inverse case");
      r.id = "inverse-" + safe_id(r.name);
      if (!inv_ids.insert(r.id).second) v.fail("an inverse case name used once", "a second case named '" + r.name + "'");
      if (auto m = o.optional("method")) r.method = m->choice({"least-squares", "quasi-steady"});
      r.speed_m_s = speed_of(o);
      if (auto x = o.optional("noise_m")) r.noise_m = x->positive("the track's position noise in m (standard deviation per axis), > 0");
      if (auto x = o.optional("knot_spacing_s")) r.knot_spacing_s = x->positive("a rudder knot spacing in s, > 0");
      if (auto x = o.optional("rudder_prior")) r.rudder_prior = x->choice({"smooth", "held"});
      if (auto x = o.optional("initial_rudder_deg"))
        r.initial_rudder_deg = x->in_range(-90.0, 90.0, "the rudder angle at the first fix in deg, in (-90, 90]");
      const std::string src = o.exactly_one_of({"track", "synthetic"});
      if (src == "track") {
        r.track_file = input_file(o["track"], base, c.input_files);
        if (auto x = o.optional("reference_column")) r.reference_column = x->non_empty_string("the name of the track's column with the reference rudder in deg");
      } else {
        if (o.has("reference_column")) o["reference_column"].fail("no reference_column for a synthetic track (its rudder is the reference)", "one");
        r.synthetic = true;
        const JsonObject s = o["synthetic"].object({"manoeuvre", "rudder_deg", "check_deg", "duration_s", "fix_interval_s",
                                                    "noise_m", "seed"});
        r.synthetic_manoeuvre = s["manoeuvre"].choice({"zigzag", "turning"});
        r.synthetic_rudder_deg = s["rudder_deg"].in_range(0.0, 89.999, "a rudder angle in deg, in (0, 90)");
        if (r.synthetic_manoeuvre == "zigzag")
          r.synthetic_check_deg = s["check_deg"].in_range(0.0, 89.999, "a heading check angle in deg, in (0, 90)");
        else if (s.has("check_deg"))
          s["check_deg"].fail("no check angle for a turning circle", "one");
        r.synthetic_duration_s = s["duration_s"].in_range(10.0, 3600.0, "a track length after the execute in s, in (10, 3600]");
        if (auto x = s.optional("fix_interval_s")) r.fix_interval_s = x->in_range(0.0, 60.0, "a fix interval in s, in (0, 60]");
        if (auto x = s.optional("noise_m")) r.synthetic_noise_m = x->non_negative("a position noise in m (standard deviation per axis), >= 0");
        if (auto x = s.optional("seed")) r.seed = static_cast<unsigned long long>(x->integer(0, 2147483647, "a random seed"));
      }
      c.inverse.push_back(r);
    }
  }
  if (c.captive.empty() && c.manoeuvres.empty() && !c.imo.enabled && c.inverse.empty() && c.calibration_file.empty())
    doc.root().fail("a campaign with something to run (calibration, captive, turning, zigzag, imo or inverse)",
                    "nothing to run");
  return c;
}

}  // namespace dissel::report
