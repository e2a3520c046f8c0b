#include "dissel/calibration/campaign.h"
#include "dissel/core/units.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "dissel/core/error.h"
#include "dissel/core/frames.h"
#include "dissel/core/local_fit.h"
#include "dissel/io/atomic_file.h"
#include "dissel/inverse/inverse.h"
#include "dissel/io/captive_table.h"
#include "dissel/io/csv.h"
#include "dissel/io/json_reader.h"
#include "dissel/io/ship_file.h"
#include "dissel/io/text.h"
#include "dissel/manoeuvres/captive_signs.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "dissel/manoeuvres/measures.h"

namespace dissel::calibration {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// ---- Quantities -------------------------------------------------------------------
// Each measurable quantity: its key in the campaign (unit in the name) and how the
// prediction is taken from a run, in that unit.

struct TurningQuantity {
  const char* key;
  std::function<std::optional<double>(const TurningMeasures&, double lpp)> get;
};
const std::vector<TurningQuantity>& turning_quantities() {
  static const std::vector<TurningQuantity> q = {
      {"advance_m", [](const TurningMeasures& m, double) { return m.advance_m; }},
      {"advance_lpp", [](const TurningMeasures& m, double l) { return m.advance_m ? std::optional(*m.advance_m / l) : std::nullopt; }},
      {"transfer_m", [](const TurningMeasures& m, double) { return m.transfer_m; }},
      {"transfer_lpp", [](const TurningMeasures& m, double l) { return m.transfer_m ? std::optional(*m.transfer_m / l) : std::nullopt; }},
      {"tactical_diameter_m", [](const TurningMeasures& m, double) { return m.tactical_diameter_m; }},
      {"tactical_diameter_lpp", [](const TurningMeasures& m, double l) { return m.tactical_diameter_m ? std::optional(*m.tactical_diameter_m / l) : std::nullopt; }},
      {"steady_diameter_m", [](const TurningMeasures& m, double) { return m.steady_diameter_m; }},
      {"steady_diameter_lpp", [](const TurningMeasures& m, double l) { return m.steady_diameter_m ? std::optional(*m.steady_diameter_m / l) : std::nullopt; }},
      {"steady_heel_deg", [](const TurningMeasures& m, double) { return m.steady_heel_rad ? std::optional(*m.steady_heel_rad / kDeg) : std::nullopt; }},
      {"steady_drift_deg", [](const TurningMeasures& m, double) { return m.steady_drift_rad ? std::optional(*m.steady_drift_rad / kDeg) : std::nullopt; }},
      {"steady_yaw_rate_deg_s", [](const TurningMeasures& m, double) { return m.steady_yaw_rate_rad_s ? std::optional(*m.steady_yaw_rate_rad_s / kDeg) : std::nullopt; }},
      {"speed_loss_ratio", [](const TurningMeasures& m, double) { return m.speed_loss_ratio; }},
      {"time_to_90_s", [](const TurningMeasures& m, double) { return m.time_to_90_s; }},
      {"time_to_180_s", [](const TurningMeasures& m, double) { return m.time_to_180_s; }},
  };
  return q;
}

struct ZigzagQuantity {
  const char* key;
  std::function<std::optional<double>(const ZigzagMeasures&)> get;
};
const std::vector<ZigzagQuantity>& zigzag_quantities() {
  static const std::vector<ZigzagQuantity> q = {
      {"first_overshoot_deg", [](const ZigzagMeasures& m) { return m.first_overshoot_rad ? std::optional(*m.first_overshoot_rad / kDeg) : std::nullopt; }},
      {"second_overshoot_deg", [](const ZigzagMeasures& m) { return m.second_overshoot_rad ? std::optional(*m.second_overshoot_rad / kDeg) : std::nullopt; }},
      {"initial_turning_time_s", [](const ZigzagMeasures& m) { return m.initial_turning_time_s; }},
      {"time_to_second_execute_s", [](const ZigzagMeasures& m) { return m.time_to_second_execute_s; }},
      {"first_cycle_period_s", [](const ZigzagMeasures& m) { return m.first_cycle_period_s; }},
  };
  return q;
}

const std::vector<std::string>& captive_components() {
  static const std::vector<std::string> c = {"surge_kN", "sway_kN", "yaw_kNm", "roll_kNm"};
  return c;
}
const std::vector<std::string>& time_series_channels() {
  static const std::vector<std::string> c = {"heading_deg", "roll_deg", "yaw_rate_deg_s", "drift_deg",
                                             "speed_m_s", "x_m", "y_m"};
  return c;
}

template <typename List>
std::string key_list(const List& list) {
  std::string s;
  for (std::size_t i = 0; i < list.size(); ++i) s += (i ? ", " : "") + std::string(list[i]);
  return s;
}
std::vector<std::string> turning_keys() {
  std::vector<std::string> k;
  for (const auto& q : turning_quantities()) k.push_back(q.key);
  return k;
}
std::vector<std::string> zigzag_keys() {
  std::vector<std::string> k;
  for (const auto& q : zigzag_quantities()) k.push_back(q.key);
  return k;
}

// ---- Ship JSON and constants --------------------------------------------------------

nlohmann::json::json_pointer pointer_of(const std::string& text, const std::string& source,
                                        const std::string& location) {
  try {
    return nlohmann::json::json_pointer(text);
  } catch (const std::exception& e) {
    throw InputError(source, location, "a JSON pointer (RFC 6901) such as /forces/rudder/mmg/f_alpha",
                     quoted(text) + " (" + e.what() + ")");
  }
}

// The pointers a pattern names: "*" in place of an array index stands for each element of
// that array (an RFC 6901 pointer has no wildcard; "*" is never an array index). Paths that
// lead to nothing are dropped; the caller checks what is left.
void expand_pointer_pattern(const nlohmann::json& node, const std::vector<std::string>& tokens, std::size_t i,
                            const std::string& prefix, std::vector<std::string>& out) {
  if (i == tokens.size()) {
    out.push_back(prefix);
    return;
  }
  const std::string& t = tokens[i];
  if (t == "*" && node.is_array()) {
    for (std::size_t k = 0; k < node.size(); ++k)
      expand_pointer_pattern(node[k], tokens, i + 1, prefix + "/" + std::to_string(k), out);
    return;
  }
  const std::string next = prefix + "/" + json_pointer_token(t);
  if (node.is_object() && node.contains(t)) {
    expand_pointer_pattern(node.at(t), tokens, i + 1, next, out);
  } else if (node.is_array() && !t.empty() && t.size() < 10 &&
             std::all_of(t.begin(), t.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; }) &&
             std::stoul(t) < node.size()) {
    expand_pointer_pattern(node[std::stoul(t)], tokens, i + 1, next, out);
  }
}

// Parses the ship JSON (the hull already built, or built here).
Ship parse_ship_json(const Campaign& c, const nlohmann::json& j, bool build_hull) {
  ShipParseOptions o;
  o.build_hull = build_hull;
  Ship s = parse_ship_text(j.dump(2), c.ship_path, std::filesystem::path(c.ship_path).parent_path(), o);
  s.source_file = c.ship_path;
  if (!build_hull) s.hull = c.ship.hull;
  return s;
}

void set_blocking(BlockingConstants& b, int index, double value) {
  if (int(b.c.size()) <= index) b.c.resize(std::size_t(index + 1), 0.0);
  b.c[std::size_t(index)] = value;
}

bool has_pointer_targets(const Campaign& c) {
  return std::any_of(c.targets.begin(), c.targets.end(),
                     [](const ConstantTarget& t) { return t.kind == ConstantTarget::Kind::kShipPointer; });
}

bool pointer_touches_hull(const Campaign& c) {
  return std::any_of(c.targets.begin(), c.targets.end(), [](const ConstantTarget& t) {
    return t.kind == ConstantTarget::Kind::kShipPointer && t.pointer.rfind("/hull", 0) == 0;
  });
}

// ---- Campaign reading -------------------------------------------------------------

double read_uncertainty(const JsonObject& o, const std::string& key, double measured, const std::string& what) {
  // "uncertainty": {key: sigma} or "relative_uncertainty": r with "uncertainty_floor": {key: s}.
  if (auto u = o.optional("uncertainty")) {
    if (!u->json().is_object()) u->fail("an object of standard deviations, one per measured quantity");
    if (u->json().contains(key))
      return JsonValue(u->document(), u->json()[key], u->pointer() + "/" + json_pointer_token(key))
          .positive("a positive standard deviation of " + key);
  }
  if (auto r = o.optional("relative_uncertainty")) {
    const double rel = r->positive("a positive relative uncertainty (a fraction of |measured|)");
    double floor = 0.0;
    if (auto f = o.optional("uncertainty_floor")) {
      if (!f->json().is_object()) f->fail("an object of smallest standard deviations, one per quantity");
      if (f->json().contains(key))
        floor = JsonValue(f->document(), f->json()[key], f->pointer() + "/" + json_pointer_token(key))
                    .non_negative("a standard deviation >= 0 of " + key);
    }
    const double s = std::max(rel * std::abs(measured), floor);
    if (!(s > 0.0))
      throw InputError(o.value().source(), o.pointer() + "/uncertainty_floor",
                       "a positive floor for " + key + " (" + what + " measures 0, so a relative uncertainty gives 0)",
                       "none");
    return s;
  }
  throw InputError(o.value().source(), o.pointer(),
                   "an uncertainty for " + key + " of " + what + ": \"uncertainty\": {\"" + key +
                       "\": ...} or \"relative_uncertainty\"",
                   "none");
}

struct DatasetContext {
  std::string name;
  double weight = 1.0;
};

void read_manoeuvre_setup(const JsonObject& o, ManoeuvreSetup& s, const JsonObject* defaults) {
  auto get = [&](const char* key) -> std::optional<JsonValue> {
    if (auto v = o.optional(key)) return v;
    if (defaults) return defaults->optional(key);
    return std::nullopt;
  };
  // The speed is one setting in either unit: the run's own where it gives one, else the set's
  // (a set's speed_kn must not override a run's speed_m_s); both units in one object are refused.
  auto speed_of = [](const JsonObject& x) -> std::optional<double> {
    const auto ms = x.optional("speed_m_s"), kn = x.optional("speed_kn");
    if (ms && kn) kn->fail("one of speed_m_s and speed_kn, not both");
    if (ms) return ms->positive("a positive approach speed in m/s");
    if (kn) return kn->positive("a positive approach speed in kn") * kCaptiveFileKnot;
    return std::nullopt;
  };
  if (auto v = speed_of(o)) s.approach_speed_m_s = *v;
  else if (defaults) {
    if (auto w = speed_of(*defaults)) s.approach_speed_m_s = *w;
  }
  if (!(s.approach_speed_m_s > 0.0))
    throw InputError(o.value().source(), o.pointer(), "an approach speed (speed_m_s or speed_kn)", "none");
  if (auto v = get("propeller_rps")) s.propeller_rps = v->non_negative("a propeller rate >= 0 in 1/s");
  if (auto v = get("approach_time_s")) s.approach_time_s = v->non_negative("an approach time >= 0 in s");
  if (auto v = get("duration_s")) s.duration_s = v->positive("a positive duration in s");
  if (auto v = get("output_interval_s")) s.output_interval_s = v->positive("a positive output interval in s");
  if (auto v = get("time_step_s")) s.integrator.time_step_s = v->positive("a positive time step in s");
  if (auto v = get("integrator")) s.integrator.method = choice_of<Integrator>(*v);
  if (s.duration_s > 1e6) throw InputError(o.value().source(), o.pointer() + "/duration_s", "a duration up to 1e6 s", format_number(s.duration_s));
  if (s.duration_s / s.integrator.time_step_s > 1e7)
    throw InputError(o.value().source(), o.pointer() + "/time_step_s", "at most 1e7 steps per run",
                     format_number(s.duration_s / s.integrator.time_step_s) + " steps");
}

constexpr const char* kRunSetupKeys[] = {"speed_m_s", "speed_kn", "propeller_rps", "approach_time_s",
                                         "duration_s", "output_interval_s", "time_step_s", "integrator"};

std::vector<QuantitySpec> read_measured(const JsonObject& run, const std::vector<std::string>& allowed,
                                        const std::string& what, double weight) {
  const JsonValue m = run["measured"];
  if (!m.json().is_object() || m.json().empty())
    m.fail("an object of measured values, with keys among " + key_list(allowed));
  std::vector<QuantitySpec> out;
  for (const auto& [key, value] : m.json().items()) {
    const JsonValue v(m.document(), value, m.pointer() + "/" + json_pointer_token(key));
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw InputError(m.source(), v.pointer(), "one of the quantities " + key_list(allowed), "the unknown quantity " + quoted(key));
    QuantitySpec q;
    q.key = key;
    q.measured = v.number("a finite measured value of " + key);
    q.uncertainty = read_uncertainty(run, key, q.measured, what);
    q.weight = weight;
    out.push_back(q);
  }
  if (auto u = run.optional("uncertainty"))
    for (const auto& [key, value] : u->json().items())
      if (!m.json().contains(key))
        throw InputError(u->source(), u->pointer() + "/" + json_pointer_token(key),
                         "an uncertainty only for a measured quantity (" + key_list(allowed) + ")",
                         "an uncertainty for " + quoted(key) + ", which is not measured");
  return out;
}

// "fit_offsets": [components], "offset_scaling": "dynamic" (default) or "constant",
// "offset_reference_speed_kn" (dynamic only; default the data set's highest speed).
void read_captive_offsets(const JsonObject& d, const DatasetContext& ctx, const std::string& file,
                          const std::vector<std::string>& components, std::size_t first_case, Campaign& c) {
  const std::string source = d.value().source();
  const auto list = d.optional("fit_offsets");
  if (!list) {
    for (const char* k : {"offset_scaling", "offset_reference_speed_kn"})
      if (d.has(k))
        throw InputError(source, d.pointer() + "/" + k, std::string(k) + " only with \"fit_offsets\" (the components to fit an offset to)",
                         std::string(k) + " without fit_offsets");
    return;
  }
  DatasetOffset::Scaling scaling = DatasetOffset::Scaling::kDynamic;
  if (auto v = d.optional("offset_scaling"))
    scaling = v->choice({"dynamic", "constant"}) == "dynamic" ? DatasetOffset::Scaling::kDynamic : DatasetOffset::Scaling::kConstant;
  double max_speed = 0.0;
  for (std::size_t i = first_case; i < c.cases.size(); ++i) max_speed = std::max(max_speed, c.cases[i].captive.speed_m_s);
  double reference = max_speed;
  if (auto v = d.optional("offset_reference_speed_kn")) {
    if (scaling != DatasetOffset::Scaling::kDynamic)
      v->fail("offset_reference_speed_kn only with \"offset_scaling\": \"dynamic\" (a constant offset has no reference speed)",
              "a reference speed with \"offset_scaling\": \"constant\"");
    reference = v->positive("a positive reference speed in kn (the speed at which the dynamic offsets are given)") * kCaptiveFileKnot;
  }
  const auto entries = list->array("an array of the components to fit a data-set offset to, among " + key_list(components));
  if (entries.empty()) list->fail("at least one component among " + key_list(components) + " (or no fit_offsets at all)");
  std::set<std::string> named;
  for (const JsonValue& e : entries) {
    const std::string k = e.string("a component name among " + key_list(components));
    if (std::find(components.begin(), components.end(), k) == components.end()) {
      const auto& all = captive_components();
      const bool known = std::find(all.begin(), all.end(), k) != all.end();
      e.fail("a component that this data set fits (" + key_list(components) + ")",
             known ? quoted(k) + ", which is not in the data set's \"components\"" : "the unknown component " + quoted(k));
    }
    if (!named.insert(k).second) e.fail("each component once", quoted(k) + " again");
    // The offset must be determined by the data: two runs at least measure the component.
    std::vector<std::string> runs;
    for (std::size_t i = first_case; i < c.cases.size(); ++i)
      for (const QuantitySpec& q : c.cases[i].quantities)
        if (q.key == k) runs.push_back(c.cases[i].name);
    if (runs.size() < 2)
      e.fail("a component measured in at least 2 runs of " + file +
                 " (with one run the offset absorbs it whole and the data cannot determine the offset apart from the model)",
             quoted(k) + ", measured in " + std::to_string(runs.size()) + " run" + (runs.size() == 1 ? " (" + runs[0] + ")" : "s"));
    DatasetOffset off;
    off.scaling = scaling;
    off.dataset = ctx.name;
    off.component = k;
    off.unit = k == "yaw_kNm" || k == "roll_kNm" ? "kN m" : "kN";
    off.reference_speed_m_s = scaling == DatasetOffset::Scaling::kDynamic ? reference : 0.0;
    off.pointer = e.pointer();
    c.offsets.push_back(off);
  }
}

void read_captive(const JsonObject& d, const DatasetContext& ctx, const std::filesystem::path& base, Campaign& c) {
  const std::string file = (base / d["file"].non_empty_string("the captive CSV file")).lexically_normal().string();
  std::vector<std::string> components = {"sway_kN", "yaw_kNm", "roll_kNm"};
  if (auto v = d.optional("components")) {
    components.clear();
    for (const JsonValue& e : v->array("an array of components among " + key_list(captive_components()))) {
      const std::string k = e.choice({"surge_kN", "sway_kN", "yaw_kNm", "roll_kNm"});
      if (std::find(components.begin(), components.end(), k) != components.end()) e.fail("each component once");
      components.push_back(k);
    }
    if (components.empty()) v->fail("at least one component among " + key_list(captive_components()));
  }
  std::optional<double> rps;
  if (auto v = d.optional("propeller_rps")) rps = v->non_negative("a propeller rate >= 0 in 1/s");
  double limit_deg = 0.0;
  for (std::size_t i = 0; i < c.ship.rudders.size(); ++i)
    limit_deg = i == 0 ? c.ship.rudders[i].max_angle_rad / kDeg : std::min(limit_deg, c.ship.rudders[i].max_angle_rad / kDeg);
  if (auto v = d.optional("max_rudder_deg")) limit_deg = v->in_range(0.0, 89.999, "a rudder limit in (0, 90) deg");
  std::set<std::string> only;
  if (auto v = d.optional("runs"))
    for (const JsonValue& e : v->array("an array of run names to use")) only.insert(e.non_empty_string("a run name"));

  const std::size_t first_case = c.cases.size();
  const CaptiveTable table = read_captive_table(file, limit_deg, c.ship.particulars.length_pp_m,
                                                "the data set's max_rudder_deg");
  const CsvTable& t = table.csv;
  std::vector<int> comp_col;
  for (const std::string& k : components) comp_col.push_back(t.column(k));
  std::set<std::string> seen;
  std::size_t used = 0;
  for (const CaptiveRow& row : table.rows) {
    const std::size_t i = row.index;
    const std::string& run = row.run;
    seen.insert(run);
    if (!only.empty() && !only.count(run)) continue;
    CaseSpec cs;
    cs.type = CaseSpec::Type::kCaptive;
    cs.dataset = ctx.name;
    cs.name = run;
    cs.captive = captive_condition_from_file(row.beta_deg, row.delta_deg, row.heel_deg,
                                             row.speed_kn, rps, row.yaw_rate_deg_s);
    for (std::size_t k = 0; k < components.size(); ++k) {
      const auto v = t.optional_number(i, comp_col[k]);
      if (!v) continue;  // not measured in this run
      QuantitySpec q;
      q.key = components[k];
      q.measured = *v;
      q.uncertainty = read_uncertainty(d, components[k], *v, "run " + run);
      q.weight = ctx.weight;
      cs.quantities.push_back(q);
    }
    if (cs.quantities.empty()) continue;
    c.cases.push_back(std::move(cs));
    ++used;
  }
  for (const std::string& r : only)
    if (!seen.count(r)) throw InputError(d.value().source(), d.pointer() + "/runs", "runs of " + file, "the run " + quoted(r) + ", which it does not have");
  if (used == 0)
    throw InputError(file, "", "at least one run with a measured " + key_list(components), "none");
  read_captive_offsets(d, ctx, file, components, first_case, c);
}

void read_free_running(const JsonObject& d, const DatasetContext& ctx, CaseSpec::Type type, Campaign& c) {
  const bool zigzag = type == CaseSpec::Type::kZigzag;
  const auto runs = d["runs"].array(zigzag ? "an array of zigzag runs" : "an array of turning circles");
  if (runs.empty()) d["runs"].fail("at least one run");
  std::vector<const char*> keys = {"run", "rudder_deg", "measured", "uncertainty", "relative_uncertainty", "uncertainty_floor", "weight"};
  if (zigzag) keys.push_back("check_deg");
  for (const char* k : kRunSetupKeys) keys.push_back(k);
  std::set<std::string> names;
  for (const JsonValue& rv : runs) {
    const JsonObject r = rv.object(std::span<const char* const>(keys.data(), keys.size()));
    CaseSpec cs;
    cs.type = type;
    cs.dataset = ctx.name;
    cs.name = r["run"].non_empty_string("a run name");
    if (!names.insert(cs.name).second) r["run"].fail("each run name once in a data set");
    read_manoeuvre_setup(r, cs.setup, &d);
    cs.rudder_rad = r["rudder_deg"].number("a rudder angle in deg") * kDeg;
    if (!(std::abs(cs.rudder_rad) > 0.0 && std::abs(cs.rudder_rad) < 90.0 * kDeg))
      r["rudder_deg"].fail("a rudder angle with 0 < |delta| < 90 deg");
    if (zigzag) {
      cs.check_rad = r["check_deg"].in_range(0.0, 90.0, "a heading check angle in (0, 90] deg") * kDeg;
      if (cs.rudder_rad < 0) r["rudder_deg"].fail("a positive rudder angle (zigzags start to starboard)");
    }
    double weight = ctx.weight;
    if (auto w = r.optional("weight")) weight *= w->positive("a positive weight");
    cs.quantities = read_measured(r, zigzag ? zigzag_keys() : turning_keys(), "run " + cs.name, weight);
    c.cases.push_back(std::move(cs));
  }
}

// The mean and the swing (max - min) of the finite values of column[first, last); NaN when
// there are none.
std::pair<double, double> mean_and_swing(const std::vector<double>& column, std::size_t first, std::size_t last) {
  double sum = 0.0, lo = kNan, hi = kNan;
  int count = 0;
  for (std::size_t i = first; i < last && i < column.size(); ++i) {
    const double v = column[i];
    if (!std::isfinite(v)) continue;
    sum += v;
    ++count;
    lo = count == 1 ? v : std::min(lo, v);
    hi = count == 1 ? v : std::max(hi, v);
  }
  return count ? std::make_pair(sum / count, hi - lo) : std::make_pair(kNan, kNan);
}

void read_time_series(const JsonObject& d, const DatasetContext& ctx, const std::filesystem::path& base, Campaign& c) {
  const std::string file = (base / d["file"].non_empty_string("the time-series CSV file")).lexically_normal().string();
  CaseSpec cs;
  cs.type = CaseSpec::Type::kTimeSeries;
  cs.dataset = ctx.name;
  cs.name = ctx.name;
  read_manoeuvre_setup(d, cs.setup, nullptr);
  int every = 1;
  if (auto v = d.optional("every")) every = v->integer(1, 1000000, "a sampling stride");
  // +1: the file's rudder is positive to starboard, as dissel's (docs/frames.md); -1: to port.
  double rudder_sign = 1.0;
  if (auto v = d.optional("rudder_sign")) {
    const double sign = v->number("+1 or -1");
    if (sign != 1.0 && sign != -1.0) v->fail("+1 (rudder positive to starboard) or -1 (positive to port)");
    rudder_sign = sign;
  }
  const JsonValue ch = d["channels"];
  if (!ch.json().is_object() || ch.json().empty())
    ch.fail("an object of channels with their standard deviations, among " + key_list(time_series_channels()));
  std::vector<std::pair<std::string, double>> channels;
  for (const auto& [key, value] : ch.json().items()) {
    const JsonValue v(ch.document(), value, ch.pointer() + "/" + json_pointer_token(key));
    const auto& all = time_series_channels();
    if (std::find(all.begin(), all.end(), key) == all.end())
      throw InputError(ch.source(), v.pointer(), "one of the channels " + key_list(all), "the unknown channel " + quoted(key));
    channels.emplace_back(key, v.positive("a positive standard deviation of " + key));
  }
  const CsvTable t = read_csv(file);
  const int time_col = t.column("time_s"), rudder_col = t.column("rudder_deg");
  std::vector<int> cols;
  for (const auto& chn : channels) cols.push_back(t.column(chn.first));
  if (t.rows.size() < 2) throw InputError(file, "", "a time series of at least 2 rows", std::to_string(t.rows.size()) + " rows");
  double last = -std::numeric_limits<double>::infinity();
  const bool has_x = t.has_column("x_m"), has_y = t.has_column("y_m"), has_h = t.has_column("heading_deg");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const double time = t.number(i, time_col);
    if (!(time > last)) throw InputError(file, "line " + std::to_string(t.rows[i].line) + ", column time_s", "times strictly increasing", format_number(time));
    last = time;
    cs.history_time_s.push_back(time);
    const double rudder = t.number(i, rudder_col);
    // A rudder angle beyond 90 deg is no rudder angle: most likely another unit.
    if (!(std::abs(rudder) <= 90.0))
      throw InputError(file, "line " + std::to_string(t.rows[i].line) + ", column rudder_deg",
                       "a rudder angle in degrees, within +-90", format_number(rudder));
    cs.history_rudder_rad.push_back(rudder_sign * rudder * kDeg);
  }
  cs.file = file;
  // The measured angle is the blade's: applied as it is, not followed by the steering gear.
  cs.setup.rudder_angle_prescribed = true;
  // The run starts from the measured state at the first sample: position and heading below,
  // the velocities from u_m_s, v_m_s and yaw_rate_deg_s where the file has them (else the
  // straight approach at the data set's speed), the rudder at its first angle.
  if (t.has_column("u_m_s")) cs.setup.initial_u_m_s = t.optional_number(0, t.column("u_m_s"));
  if (t.has_column("v_m_s")) cs.setup.initial_v_m_s = t.optional_number(0, t.column("v_m_s"));
  if (t.has_column("yaw_rate_deg_s"))
    if (const auto r = t.optional_number(0, t.column("yaw_rate_deg_s"))) cs.setup.initial_r_rad_s = *r * kDeg;
  if (std::abs(cs.history_time_s.front()) > 1e-9)
    throw InputError(file, "line " + std::to_string(t.rows[0].line) + ", column time_s", "a series that starts at 0 s", format_number(cs.history_time_s.front()));
  cs.setup.duration_s = cs.history_time_s.back();
  if (has_x) cs.x0_m = t.number(0, t.column("x_m"));
  if (has_y) cs.y0_m = t.number(0, t.column("y_m"));
  if (has_h) cs.setup.initial_heading_rad = t.number(0, t.column("heading_deg")) * kDeg;
  for (std::size_t i = 0; i < t.rows.size(); i += std::size_t(every)) {
    for (std::size_t k = 0; k < channels.size(); ++k) {
      const auto v = t.optional_number(i, cols[k]);
      if (!v) continue;
      QuantitySpec q;
      q.key = channels[k].first + "@" + format_number(cs.history_time_s[i]);
      q.measured = *v;
      q.uncertainty = channels[k].second;
      q.weight = ctx.weight;
      cs.quantities.push_back(q);
      cs.sample_time_s.push_back(cs.history_time_s[i]);
    }
  }
  if (cs.quantities.empty()) throw InputError(file, "", "at least one measured value in the channels", "only empty cells");
  // The measured track, kept for the segments' start states (NaN for an empty cell).
  auto column = [&](const char* name, double scale) {
    std::vector<double> out;
    if (!t.has_column(name)) return out;
    const int col = t.column(name);
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const auto v = t.optional_number(i, col);
      out.push_back(v ? *v * scale : kNan);
    }
    return out;
  };
  cs.track.x_m = column("x_m", 1.0);
  cs.track.y_m = column("y_m", 1.0);
  cs.track.heading_rad = column("heading_deg", kDeg);
  cs.track.u_m_s = column("u_m_s", 1.0);
  cs.track.v_m_s = column("v_m_s", 1.0);
  cs.track.r_rad_s = column("yaw_rate_deg_s", kDeg);
  cs.track.roll_rad = column("roll_deg", kDeg);
  // The measured propeller rate, where the file has it: the data set's setting is then refused
  // (one rate, not two), and a whole series runs at its mean (segments at theirs, below).
  if (t.has_column("propeller_rps")) {
    if (auto v = d.optional("propeller_rps"))
      v->fail("the propeller rate once: in the data set or in the column propeller_rps of " + file + ", not both");
    const int col = t.column("propeller_rps");
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const auto v = t.optional_number(i, col);
      if (v && !(*v >= 0.0))
        throw InputError(file, "line " + std::to_string(t.rows[i].line) + ", column propeller_rps",
                         "a propeller rate >= 0 in 1/s", format_number(*v));
      cs.track.propeller_rps.push_back(v ? *v : kNan);
    }
    const double mean = mean_and_swing(cs.track.propeller_rps, 0, cs.track.propeller_rps.size()).first;
    if (!std::isfinite(mean)) throw InputError(file, "column propeller_rps", "at least one measured propeller rate", "only empty cells");
    cs.setup.propeller_rps = mean;
  }
  if (auto v = d.optional("segment_s")) {
    if (v->json().is_string()) {
      (void)v->choice({"whole"});
      cs.one_shooting = true;
    } else {
      cs.segment_s = v->positive("a positive segment length [s], or \"whole\" (one shooting over the series)");
    }
    if (!cs.one_shooting && (cs.track.x_m.empty() || cs.track.y_m.empty() || cs.track.heading_rad.empty()))
      throw InputError(ch.source(), v->pointer(),
                       "segments of a series whose file has the measured track (columns x_m, y_m and heading_deg: each "
                       "segment starts from the state measured there), or \"whole\"",
                       "segment_s on " + file + ", which lacks " +
                           std::string(cs.track.x_m.empty() ? "x_m" : cs.track.y_m.empty() ? "y_m" : "heading_deg"));
  }
  c.cases.push_back(std::move(cs));
}

std::uint64_t fnv1a(const std::string& s, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

ConstantTarget parse_constant_name(const std::string& name, const nlohmann::json& ship_json,
                                   const std::string& source, const std::string& location) {
  ConstantTarget t;
  // The pointers of the named hull constants are those constants: the same bounds check, no
  // rebuild per evaluation, and an alias of the name is found (each constant once).
  if (name == "cross_flow_drag" || name == "/forces/hull/dissel/cross_flow_drag") {
    t.kind = ConstantTarget::Kind::kCrossFlow;
    return t;
  }
  if (name == "lift_fraction" || name == "/forces/hull/dissel/lift_fraction") {
    t.kind = ConstantTarget::Kind::kLiftFraction;
    return t;
  }
  if (name == "k_s" || name == "slipstream_factor") {
    t.kind = ConstantTarget::Kind::kSlipstream;
    return t;
  }
  for (const auto& [prefix, kind] : {std::pair{std::string("rudder_blocking.c"), ConstantTarget::Kind::kRudderBlocking},
                                     std::pair{std::string("hull_blocking.c"), ConstantTarget::Kind::kHullBlocking}}) {
    if (name.rfind(prefix, 0) == 0) {
      const std::string k = name.substr(prefix.size());
      if (k == "1" || k == "3" || k == "5" || k == "7") {
        t.kind = kind;
        t.index = (std::stoi(k) - 1) / 2;
        return t;
      }
    }
  }
  if (!name.empty() && name[0] == '/') {
    const auto ptr = pointer_of(name, source, location);
    std::vector<std::string> tokens;
    for (nlohmann::json::json_pointer p = ptr; !p.empty(); p = p.parent_pointer()) tokens.insert(tokens.begin(), p.back());
    if (std::find(tokens.begin(), tokens.end(), "*") != tokens.end()) {
      if (name.rfind("/model_constants", 0) == 0 || name.rfind("/forces/hull/dissel", 0) == 0)
        throw InputError(source, location, "a pattern outside /model_constants and /forces/hull/dissel (name those constants)", quoted(name));
      t.kind = ConstantTarget::Kind::kShipPointer;
      t.pointer = name;
      expand_pointer_pattern(ship_json, tokens, 0, "", t.pointers);
      std::erase_if(t.pointers, [&](const std::string& q) { return !ship_json.at(nlohmann::json::json_pointer(q)).is_number(); });
      if (t.pointers.empty())
        throw InputError(source, location, "a pattern (\"*\" for each element of an array) that matches numbers in the ship file",
                         quoted(name) + ", which matches none");
      const double first = ship_json.at(nlohmann::json::json_pointer(t.pointers[0])).get<double>();
      for (const std::string& q : t.pointers)
        if (ship_json.at(nlohmann::json::json_pointer(q)).get<double>() != first)
          throw InputError(source, location, "a pattern whose numbers are all equal (they are fitted as one constant)",
                           quoted(name) + ": " + format_number(first) + " at " + t.pointers[0] + " and " +
                               format_number(ship_json.at(nlohmann::json::json_pointer(q)).get<double>()) + " at " + q);
      return t;
    }
    if (!ship_json.contains(ptr) || !ship_json.at(ptr).is_number())
      throw InputError(source, location, "a JSON pointer to a number that the ship file declares",
                       quoted(name) + (ship_json.contains(ptr) ? ", which is not a number" : ", which the ship file does not have"));
    if (name.rfind("/model_constants", 0) == 0)
      throw InputError(source, location, "k_s, hull_blocking.cN or rudder_blocking.cN for the model constants", quoted(name));
    t.kind = ConstantTarget::Kind::kShipPointer;
    t.pointer = name;
    t.pointers = {name};
    return t;
  }
  throw InputError(source, location,
                   "a constant: k_s (slipstream_factor), cross_flow_drag, lift_fraction, rudder_blocking.c1, .c3, .c5, .c7, hull_blocking.c1, "
                   ".c3, .c5, .c7, or a JSON pointer to a number in the ship file (such as /forces/rudder/mmg/f_alpha)",
                   "the unknown constant " + quoted(name));
}

Campaign load_campaign(const std::string& path) {
  return load_campaign(path, ShipPatches{});
}

Campaign load_campaign(const std::string& path, const ShipPatches& patches) {
  return parse_campaign_text(read_file(path), path, std::filesystem::path(path).parent_path(), patches);
}

Campaign parse_campaign_text(const std::string& text, const std::string& source, const std::filesystem::path& base_dir) {
  return parse_campaign_text(text, source, base_dir, ShipPatches{});
}

Campaign parse_campaign_text(const std::string& text, const std::string& source, const std::filesystem::path& base_dir,
                             const ShipPatches& patches) {
  const JsonDocument doc(text, source);
  const JsonObject top = doc.root().object({"name", "notes", "ship", "ship_overrides", "constants", "data", "optimizer", "statistics"});
  Campaign c;
  c.source = source;
  if (auto v = top.optional("name")) c.name = v->string("a name");
  if (auto v = top.optional("notes"))
    for (const JsonValue& n : v->array("an array of lines")) c.notes.push_back(n.string("a line of text"));
  const std::filesystem::path base = base_dir.empty() ? std::filesystem::path(".") : base_dir;
  c.ship_path = (base / top["ship"].non_empty_string("the ship file")).lexically_normal().string();
  const std::string ship_text = read_file(c.ship_path);
  {
    const JsonDocument ship_doc(ship_text, c.ship_path);  // syntax check with line and column
    c.ship_json = ship_doc.json();
  }
  std::string overrides_text;
  if (auto v = top.optional("ship_overrides")) {
    if (!v->json().is_object()) v->fail("an object of JSON pointers into the ship file and their values");
    for (const auto& [key, value] : v->json().items()) {
      const std::string where = v->pointer() + "/" + json_pointer_token(key);
      const auto ptr = pointer_of(key, source, where);
      if (key.empty()) throw InputError(source, where, "a JSON pointer below the root", "\"\"");
      if (!c.ship_json.contains(ptr.parent_pointer()))
        throw InputError(source, where, "a pointer whose parent exists in the ship file", quoted(key));
      c.ship_json[ptr] = value;
    }
    overrides_text = v->json().dump();
  }
  set_at_pointers(c.ship_json, patches.values, patches.source, "the ship of " + source);
  for (const auto& [key, value] : patches.values) overrides_text += "\n" + key + "=" + value.dump();
  try {
    c.ship = parse_ship_json(c, c.ship_json, true);
  } catch (const InputError& e) {
    if (patches.values.empty()) throw;
    throw InputError(c.ship_path + " as " + patches.source + " sets it", e.location(), e.expected(), e.found());
  }
  // Fail early on a ship the simulator cannot run.
  (void)build_simulation_model(c.ship);

  const auto constants = top["constants"].array("an array of constants to fit");
  if (constants.empty()) top["constants"].fail("at least one constant to fit");
  for (const JsonValue& cv : constants) {
    const JsonObject o = cv.object({"name", "lower", "upper", "start"});
    ConstantSpec s;
    s.name = o["name"].non_empty_string("a constant's name");
    c.targets.push_back(parse_constant_name(s.name, c.ship_json, source, o.pointer() + "/name"));
    s.lower = o["lower"].number("a finite lower bound");
    s.upper = o["upper"].number("a finite upper bound");
    if (!(s.lower < s.upper))
      throw InputError(source, o.pointer() + "/upper", "an upper bound above the lower bound " + format_number(s.lower), format_number(s.upper));
    if (c.targets.back().kind == ConstantTarget::Kind::kLiftFraction) {
      // A fraction of the Kutta circulation: the ship file accepts 0 to 1 only.
      if (s.lower < 0.0) throw InputError(source, o.pointer() + "/lower", "a lift_fraction bound of at least 0", format_number(s.lower));
      if (s.upper > 1.0) throw InputError(source, o.pointer() + "/upper", "a lift_fraction bound of at most 1", format_number(s.upper));
    }
    if (c.targets.back().kind == ConstantTarget::Kind::kCrossFlow && s.lower < 0.0)
      throw InputError(source, o.pointer() + "/lower", "a cross_flow_drag bound of at least 0 (a drag coefficient)", format_number(s.lower));
    if (c.targets.back().kind == ConstantTarget::Kind::kShipPointer) {
      // A bound the ship file refuses would fail every evaluation near it: say so now, with
      // the ship file's own reason. (The hull is not rebuilt for this check.)
      for (const auto& [key, value] : {std::pair{"lower", s.lower}, std::pair{"upper", s.upper}}) {
        nlohmann::json j = c.ship_json;
        for (const std::string& q : c.targets.back().pointers) j[nlohmann::json::json_pointer(q)] = value;
        try {
          (void)parse_ship_json(c, j, false);
        } catch (const InputError& e) {
          throw InputError(source, o.pointer() + "/" + key, "a bound that the ship file accepts at " + s.name,
                           format_number(value) + ", which it refuses: expected " + e.expected() + ", found " + e.found());
        }
      }
    }
    if (auto v = o.optional("start")) {
      s.start = v->number("a finite start");
    } else {
      // The ship file's own value.
      const ConstantTarget& t = c.targets.back();
      const ModelConstants& m = c.ship.constants;
      auto term = [](const BlockingConstants& b, int i) { return std::size_t(i) < b.c.size() ? b.c[std::size_t(i)] : 0.0; };
      switch (t.kind) {
        case ConstantTarget::Kind::kSlipstream: s.start = m.slipstream_factor; break;
        case ConstantTarget::Kind::kCrossFlow: s.start = c.ship.forces.hull.dissel.cross_flow_drag; break;
        case ConstantTarget::Kind::kLiftFraction: s.start = c.ship.forces.hull.dissel.lift_fraction; break;
        case ConstantTarget::Kind::kHullBlocking: s.start = term(m.hull_blocking, t.index); break;
        case ConstantTarget::Kind::kRudderBlocking: s.start = term(m.rudder_blocking, t.index); break;
        case ConstantTarget::Kind::kShipPointer: s.start = c.ship_json.at(nlohmann::json::json_pointer(t.pointers[0])).get<double>(); break;
      }
    }
    if (s.start < s.lower || s.start > s.upper)
      throw InputError(source, o.pointer() + (o.has("start") ? "/start" : ""),
                       "a start inside the bounds [" + format_number(s.lower) + ", " + format_number(s.upper) + "] of " + s.name,
                       format_number(s.start) + (o.has("start") ? "" : " (the ship file's value)"));
    for (const ConstantSpec& e : c.constants)
      if (e.name == s.name) o["name"].fail("each constant once");
    for (std::size_t k = 0; k + 1 < c.targets.size(); ++k) {
      const ConstantTarget &a = c.targets[k], &b = c.targets.back();
      const bool shared = std::any_of(a.pointers.begin(), a.pointers.end(), [&](const std::string& q) {
        return std::find(b.pointers.begin(), b.pointers.end(), q) != b.pointers.end();
      });
      if ((a.kind == b.kind && a.index == b.index && a.pointer == b.pointer) || shared)
        o["name"].fail("each constant once (an alias of " + c.constants[k].name + ")");
    }
    c.constants.push_back(s);
  }

  const auto data = top["data"].array("an array of data sets");
  if (data.empty()) top["data"].fail("at least one data set");
  std::set<std::string> dataset_names;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const JsonValue& dv = data[i];
    if (!dv.json().is_object() || !dv.json().contains("type"))
      dv.fail("a data set object with a \"type\" (captive, turning, zigzag, time_series)");
    const std::string type = JsonValue(doc, dv.json()["type"], dv.pointer() + "/type").choice({"captive", "turning", "zigzag", "time_series"});
    std::vector<const char*> keys = {"type", "name", "weight", "uncertainty", "relative_uncertainty", "uncertainty_floor", "notes"};
    if (type == "captive")
      keys.insert(keys.end(), {"file", "components", "propeller_rps", "max_rudder_deg", "runs", "fit_offsets", "offset_scaling",
                               "offset_reference_speed_kn"});
    else
      for (const char* k : {"fit_offsets", "offset_scaling", "offset_reference_speed_kn"})
        if (dv.json().contains(k))
          throw InputError(source, dv.pointer() + "/" + k,
                           "data-set offsets only on a captive data set (a force or moment offset of the dynamometer or "
                           "the model); a " + type + " data set has none",
                           std::string(k) + " on a " + type + " data set");
    if (type == "turning" || type == "zigzag") {
      keys.push_back("runs");
      for (const char* k : kRunSetupKeys) keys.push_back(k);
    }
    if (type == "time_series") {
      keys.insert(keys.end(), {"file", "channels", "every", "rudder_sign", "segment_s"});
      for (const char* k : kRunSetupKeys) keys.push_back(k);
    }
    const JsonObject d = dv.object(std::span<const char* const>(keys.data(), keys.size()));
    DatasetContext ctx;
    ctx.name = d.has("name") ? d["name"].non_empty_string("a data set name") : type + "-" + std::to_string(i + 1);
    if (!dataset_names.insert(ctx.name).second) d["name"].fail("a data set name used once");
    if (auto w = d.optional("weight")) ctx.weight = w->positive("a positive weight");
    const std::size_t before = c.cases.size();
    if (type == "captive") read_captive(d, ctx, base, c);
    if (type == "turning") read_free_running(d, ctx, CaseSpec::Type::kTurning, c);
    if (type == "zigzag") read_free_running(d, ctx, CaseSpec::Type::kZigzag, c);
    if (type == "time_series") read_time_series(d, ctx, base, c);
    if (c.cases.size() == before) dv.fail("a data set with at least one measured value");
  }

  if (auto v = top.optional("optimizer")) {
    const JsonObject o = v->object({"global", "global_evaluations", "local", "local_evaluations", "multistart", "seed",
                                    "xtol_rel", "threads", "accept_budget_exhausted"});
    if (auto g = o.optional("global")) c.fit.global_algorithm = g->choice({"none", "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES"});
    if (auto g = o.optional("global_evaluations")) c.fit.global_evaluations = g->integer(1, 1000000, "an evaluation budget");
    if (auto g = o.optional("local")) c.fit.local_algorithm = g->choice({"LN_BOBYQA", "LN_SBPLX", "LN_NELDERMEAD", "LN_COBYLA", "LD_SLSQP", "LD_LBFGS"});
    if (auto g = o.optional("local_evaluations")) c.fit.local_evaluations = g->integer(1, 1000000, "an evaluation budget");
    if (auto g = o.optional("multistart")) c.fit.multistart = g->integer(1, 1000, "a number of local starts");
    if (auto g = o.optional("seed")) c.fit.seed = std::uint64_t(g->integer(0, 2147483647, "a seed"));
    if (auto g = o.optional("xtol_rel")) c.fit.xtol_rel = g->in_range(0.0, 0.1, "a relative tolerance in (0, 0.1]");
    if (auto g = o.optional("threads")) c.threads = g->integer(0, 1024, "a thread count (0: every core)");
    if (auto g = o.optional("accept_budget_exhausted")) c.fit.accept_budget_exhausted = g->boolean("true or false");
  }
  if (auto v = top.optional("statistics")) {
    const JsonObject o = v->object({"interval_basis", "cross_validation", "cross_validation_evaluations", "jacobian_step",
                                    "condition_index_limit", "vif_limit"});
    if (auto g = o.optional("interval_basis")) c.fit.interval_basis = g->choice({"auto", "stated", "residual"});
    if (auto g = o.optional("cross_validation")) c.fit.cross_validation = g->choice({"refit", "linearized", "none"});
    if (auto g = o.optional("cross_validation_evaluations")) c.fit.cross_validation_evaluations = g->integer(1, 1000000, "an evaluation budget");
    if (auto g = o.optional("jacobian_step")) c.fit.jacobian_step = g->in_range(0.0, 0.05, "a step in (0, 0.05] of each box");
    if (auto g = o.optional("condition_index_limit")) c.fit.condition_index_limit = g->positive("a positive limit");
    if (auto g = o.optional("vif_limit")) c.fit.vif_limit = g->positive("a positive limit");
  }
  std::uint64_t h = fnv1a(text);
  h = fnv1a(ship_text, h);
  h = fnv1a(overrides_text, h);
  std::ostringstream fp;
  fp << std::hex << h;
  c.fingerprint = fp.str();
  return c;
}

Ship ship_with_constants(const Campaign& c, const std::vector<double>& theta) {
  Ship s;
  if (has_pointer_targets(c)) {
    nlohmann::json j = c.ship_json;
    for (std::size_t k = 0; k < c.targets.size(); ++k)
      for (const std::string& q : c.targets[k].pointers) j[nlohmann::json::json_pointer(q)] = theta[k];
    s = parse_ship_json(c, j, pointer_touches_hull(c));
  } else {
    s = c.ship;
  }
  for (std::size_t k = 0; k < c.targets.size(); ++k) {
    const ConstantTarget& t = c.targets[k];
    if (t.kind == ConstantTarget::Kind::kSlipstream) s.constants.slipstream_factor = theta[k];
    if (t.kind == ConstantTarget::Kind::kCrossFlow) s.forces.hull.dissel.cross_flow_drag = theta[k];
    if (t.kind == ConstantTarget::Kind::kLiftFraction) s.forces.hull.dissel.lift_fraction = theta[k];
    if (t.kind == ConstantTarget::Kind::kHullBlocking) set_blocking(s.constants.hull_blocking, t.index, theta[k]);
    if (t.kind == ConstantTarget::Kind::kRudderBlocking) set_blocking(s.constants.rudder_blocking, t.index, theta[k]);
  }
  return s;
}

ModelParameters<double> parameters_with_constants(const Campaign& c, const ModelParameters<double>& base,
                                                  const std::vector<double>& theta) {
  ModelParameters<double> params = base;
  for (std::size_t k = 0; k < c.targets.size() && k < theta.size(); ++k) {
    const ConstantTarget& t = c.targets[k];
    if (t.kind == ConstantTarget::Kind::kSlipstream) params.slipstream_factor = theta[k];
    if (t.kind == ConstantTarget::Kind::kCrossFlow) params.hull_cross_flow_drag = theta[k];
    if (t.kind == ConstantTarget::Kind::kLiftFraction) params.hull_lift_fraction = theta[k];
    if (t.kind == ConstantTarget::Kind::kHullBlocking) {
      params.hull_blocking[std::size_t(t.index)] = theta[k];
      params.hull_blocking_terms = std::max(params.hull_blocking_terms, t.index + 1);
    }
    if (t.kind == ConstantTarget::Kind::kRudderBlocking) {
      params.rudder_blocking[std::size_t(t.index)] = theta[k];
      params.rudder_blocking_terms = std::max(params.rudder_blocking_terms, t.index + 1);
    }
  }
  return params;
}

ConstantsUncertainty read_constants_uncertainty(const std::string& summary_path, const std::string& ship_path) {
  ConstantsUncertainty u;
  u.source = summary_path;
  const JsonDocument doc = read_json_document(summary_path);
  // A summary has many keys (summary_json): members are looked up, not checked against a list.
  const auto member = [](const JsonValue& o, const std::string& key) {
    if (!o.json().is_object() || !o.json().contains(key)) o.fail("an object of dissel calibrate's summary with \"" + key + "\"");
    return JsonValue(o.document(), o.json().at(key), o.pointer() + "/" + json_pointer_token(key));
  };
  const JsonValue root = doc.root();
  const JsonValue status = member(root, "status");
  const bool accepted = root.json().value("accept_budget_exhausted", false);
  if (!status.json().is_string() || !constants_usable(status.json().get<std::string>(), accepted))
    status.fail("a converged calibration (or an exhausted budget the campaign accepted)");
  const std::vector<JsonValue> constants = member(root, "constants").array("an array of the fitted constants");
  if (constants.empty()) member(root, "constants").fail("a non-empty array of the fitted constants");
  u.campaign.source = summary_path;
  u.campaign.ship_path = std::filesystem::absolute(ship_path).lexically_normal().string();
  u.campaign.ship = load_ship(ship_path);  // checks the file, so the parse below cannot fail
  u.campaign.ship_json = nlohmann::json::parse(read_file(ship_path));
  const std::size_t p = constants.size();
  for (const JsonValue& k : constants) {
    const JsonValue name = member(k, "name");
    u.names.push_back(name.non_empty_string("a constant's name"));
    u.theta.push_back(member(k, "calibrated_value").number("the constant's calibrated value"));
    const nlohmann::json& o = k.json();
    const bool fitted = o.value("standard_error", nlohmann::json(nullptr)).is_number() && !o.value("no_effect", false) &&
                        o.value("identifiable", true);
    u.standard_error.push_back(fitted ? std::max(0.0, o["standard_error"].get<double>()) : 0.0);
    ConstantSpec spec;
    spec.name = u.names.back();
    spec.start = u.theta.back();
    u.campaign.constants.push_back(spec);
    u.campaign.targets.push_back(parse_constant_name(u.names.back(), u.campaign.ship_json, summary_path, name.pointer()));
  }
  u.covariance = Eigen::MatrixXd::Zero(Eigen::Index(p), Eigen::Index(p));
  const nlohmann::json corr = root.json().value("correlation", nlohmann::json(nullptr));
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = 0; b < p; ++b) {
      double r = a == b ? 1.0 : 0.0;
      if (a != b && corr.is_array() && corr.size() == p && corr[a].is_array() && corr[a].size() == p && corr[a][b].is_number())
        r = corr[a][b].get<double>();
      u.covariance(Eigen::Index(a), Eigen::Index(b)) = r * u.standard_error[a] * u.standard_error[b];
    }
  return u;
}

ConstantsUncertainty constants_uncertainty(const Campaign& c, const FitResult& r) {
  ConstantsUncertainty u;
  u.source = c.source;
  u.campaign = c;
  u.theta = calibrated_theta(r);
  u.campaign.ship = ship_with_constants(c, u.theta);
  const std::size_t p = u.theta.size();
  u.covariance = Eigen::MatrixXd::Zero(Eigen::Index(p), Eigen::Index(p));
  for (std::size_t k = 0; k < p; ++k) {
    u.names.push_back(r.constants[k].name);
    const bool fitted = r.constants[k].standard_error && !r.constants[k].no_effect && r.constants[k].identifiable;
    u.standard_error.push_back(fitted ? *r.constants[k].standard_error : 0.0);
  }
  if (r.covariance.rows() >= Eigen::Index(p))
    for (std::size_t a = 0; a < p; ++a)
      for (std::size_t b = 0; b < p; ++b)
        if (u.standard_error[a] > 0 && u.standard_error[b] > 0)
          u.covariance(Eigen::Index(a), Eigen::Index(b)) = r.covariance(Eigen::Index(a), Eigen::Index(b));
  return u;
}

std::vector<std::optional<double>> measure_standard_deviations(
    const ConstantsUncertainty& u, const SimulationModel& model,
    const std::function<std::vector<std::optional<double>>(const SimulationModel&, const ModelParameters<double>&)>& measures) {
  const std::size_t p = u.theta.size();
  const std::vector<std::optional<double>> centre = measures(model, parameters_with_constants(u.campaign, model.parameters, u.theta));
  const std::size_t m = centre.size();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(Eigen::Index(m), Eigen::Index(p));
  std::vector<bool> defined(m, true);
  for (std::size_t i = 0; i < m; ++i) defined[i] = centre[i].has_value();
  for (std::size_t k = 0; k < p; ++k) {
    const double h = u.standard_error[k];
    if (!(h > 0)) continue;  // not fitted: no uncertainty carried
    std::vector<std::optional<double>> side[2];
    for (int s = 0; s < 2; ++s) {
      std::vector<double> theta = u.theta;
      theta[k] += s == 0 ? h : -h;
      if (has_pointer_targets(u.campaign)) {
        const SimulationModel perturbed = build_simulation_model(ship_with_constants(u.campaign, theta));
        side[s] = measures(perturbed, parameters_with_constants(u.campaign, perturbed.parameters, theta));
      } else {
        side[s] = measures(model, parameters_with_constants(u.campaign, model.parameters, theta));
      }
    }
    for (std::size_t i = 0; i < m; ++i) {
      if (i >= side[0].size() || i >= side[1].size() || !side[0][i] || !side[1][i]) {
        defined[i] = false;
        continue;
      }
      g(Eigen::Index(i), Eigen::Index(k)) = (*side[0][i] - *side[1][i]) / (2.0 * h);
    }
  }
  std::vector<std::optional<double>> out(m);
  for (std::size_t i = 0; i < m; ++i)
    if (defined[i]) {
      const Eigen::RowVectorXd gi = g.row(Eigen::Index(i));
      out[i] = std::sqrt(std::max(0.0, double(gi * u.covariance * gi.transpose())));
    }
  return out;
}

Ship calibrated_ship(const Campaign& c, const FitResult& r, const std::string& made_by, const std::string& summary_file) {
  Ship ship = ship_with_constants(c, calibrated_theta(r));
  ship.notes.push_back("Calibrated by " + made_by + ": see " + summary_file + " for the intervals.");
  for (const auto& k : r.constants)
    if (k.no_effect) ship.notes.push_back(k.name + " is not fitted (these data do not depend on it): it keeps its start value.");
  if (!r.offsets.empty()) {
    std::string names;
    for (std::size_t k = 0; k < r.offsets.size(); ++k) names += (k ? ", " : "") + r.offsets[k].name;
    ship.notes.push_back("Fitted together with data-set offsets (" + names +
                         ") that belong to the test data, not to the ship: they are in " + summary_file + ", not here.");
  }
  return ship;
}

namespace {

// The start-state unknowns of a segment, beyond its position and heading: u, v, r, and where
// the segment measures the roll, the roll angle and rate (a lightly damped roll keeps a start
// error over much of a segment). Their difference steps: 1e-3 of the speed for u and v, of
// speed / length for r, 1e-3 rad for the roll and 1e-3 rad/s for its rate; and the prior's
// width in steps: 2 % of the speed (0.02 U/L on r) about the track's values, which keeps them
// out of directions a segment barely sees (sway on a straight stretch, mimicked by a shift of
// the start position); the roll's is wide (the roll channel determines it).
struct StartUnknowns {
  int count = 3;
  std::array<double, 5> step{};
  std::array<double, 5> prior_steps{20.0, 20.0, 20.0, 1000.0, 1000.0};
};
StartUnknowns start_unknowns(const ManoeuvreSetup& setup, bool roll, const SimulationModel& model) {
  StartUnknowns u;
  const double speed = std::max(std::abs(setup.initial_u_m_s.value_or(setup.approach_speed_m_s)), 1e-3);
  u.step = {1e-3 * speed, 1e-3 * speed, 1e-3 * speed / model.ship.particulars.length_pp_m, 1e-3, 1e-3};
  u.count = roll ? 5 : 3;
  return u;
}

// One stretch of a time series simulated on its own: from the state measured at its start,
// under the measured rudder from there (times from the segment's start).
struct SeriesSegment {
  double start_s = 0.0;                    // in the series' time
  ManoeuvreSetup setup;                    // the start state (heading, velocities, roll) and duration
  double x0_m = 0.0, y0_m = 0.0;           // the start position, earth frame
  std::vector<double> time_s, rudder_rad;  // the rudder from the start, times from 0
  std::size_t first = 0, last = 0;         // its quantities, [first, last) of the case's
  // Its start state fitted to its measurements (fit_start_velocities): the start unknowns,
  // then the position x, y and the heading where the channels reach them (`moves`).
  bool aligned = false;
  StartUnknowns unknowns;
  std::array<bool, 3> moves{};
  // Per quantity of the segment: 0 x_m, 1 y_m, 2 heading_deg, 3 another channel.
  std::vector<int> kind;
  // Aligned segments: the changes of each quantity's value and of the simulated position from
  // the start (ax, ay) for steps of the start unknowns, m x unknowns.count.
  Eigen::MatrixXd d_value, d_ax, d_ay;
  int nuisance() const { return unknowns.count + int(moves[0]) + int(moves[1]) + int(moves[2]); }
};
struct SeriesPlan {
  std::vector<SeriesSegment> segments;
  int nuisance = 0;  // the segments' fitted start states, in all
  std::string note;  // what was chosen, for the summary
};

// Runs fn(i) for i in [0, n) on `threads` threads (0: every core). Each index runs once.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& fn) {
  unsigned t = threads > 0 ? unsigned(threads) : std::max(1u, std::thread::hardware_concurrency());
  t = unsigned(std::min<std::size_t>(t, n));
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < t; ++k)
    pool.emplace_back([&]() {
      for (std::size_t i = next++; i < n; i = next++) fn(i);
    });
  for (auto& th : pool) th.join();
}

// ---- Time-series segments (docs/calibration.md, "Segments").

// A segment's length by default, in the ship's (slower, bounded) sway-yaw time constant at
// the series' speed (inverse.h, linearised_scales): about the time the rudder's effect on the
// yaw rate takes to build up, and short enough that model error and a course-unstable ship's
// divergence do not dominate a segment. Measured on a twin with model error
// (docs/calibration.md, "Segments"): one time constant fits to a reduced chi2 of 1.4 where
// four give 13 and one shooting 3141; f_alpha is within 1.7 % of the truth from 10 to 160 s
// segments, where one shooting's is 8 % off.
constexpr double kSegmentYawTimeConstants = 1.0;

// A column's local polynomial fit at t0 over its finite samples: value and rate (NaN where the
// column has too few values). `angle`: unwrapped before the fit, and the value put on the
// branch of the nearest measured sample.
std::pair<double, double> fit_column(const std::vector<double>& time, const std::vector<double>& column, double t0,
                                     double half_window_s, bool angle, int degree = 2) {
  std::vector<double> t, v, raw;
  for (std::size_t i = 0; i < column.size() && i < time.size(); ++i) {
    if (!std::isfinite(column[i])) continue;
    double x = column[i];
    if (angle && !v.empty()) x = nearest_turn(x, v.back());
    t.push_back(time[i]);
    v.push_back(x);
    raw.push_back(column[i]);
  }
  if (t.size() < 5) return {kNan, kNan};
  std::size_t j = std::size_t(std::lower_bound(t.begin(), t.end(), t0) - t.begin());
  if (j == t.size() || (j > 0 && t0 - t[j - 1] < t[j] - t0)) --j;
  // Near either end of the record the window is one-sided, where a polynomial's value and
  // slope are extrapolations: a straight line there (its slope's noise grows far less).
  if (t[j] - t.front() < half_window_s || t.back() - t[j] < half_window_s) degree = 1;
  const Eigen::Vector3d f = local_fit(t, v, j, half_window_s, degree);
  const double dt = t0 - t[j];
  double value = f(0) + f(1) * dt + 0.5 * f(2) * dt * dt;
  if (angle) value += raw[j] - v[j];
  return {value, f(1) + f(2) * dt};
}

SeriesPlan plan_segments(const CaseSpec& cs, const SimulationModel& model) {
  SeriesPlan plan;
  const std::vector<double>& time = cs.history_time_s;
  const double total = time.back();
  const bool has_track = !cs.track.x_m.empty() && !cs.track.y_m.empty() && !cs.track.heading_rad.empty();
  if (cs.one_shooting || (!cs.segment_s && !has_track)) {
    SeriesSegment seg;
    seg.setup = cs.setup;
    seg.x0_m = cs.x0_m;
    seg.y0_m = cs.y0_m;
    seg.time_s = time;
    seg.rudder_rad = cs.history_rudder_rad;
    seg.last = cs.quantities.size();
    plan.segments.push_back(std::move(seg));
    plan.note = "time series " + cs.dataset + ": one shooting over " + format_number(total) +
                " s from the first row's state (" +
                (cs.one_shooting ? std::string("segment_s \"whole\"")
                                 : std::string("the file has no measured track x_m, y_m, heading_deg to start segments from")) +
                ")";
    if (!cs.track.propeller_rps.empty()) {
      const auto [mean, swing] = mean_and_swing(cs.track.propeller_rps, 0, cs.track.propeller_rps.size());
      plan.note += "; the propeller rate held at the series' mean of the column propeller_rps, " + format_number(mean) +
                   " 1/s (its swing " + format_number(mean > 0 ? 100.0 * swing / mean : 0.0) + " % of it)";
    }
    return plan;
  }
  const double speed = cs.setup.approach_speed_m_s;
  const double rps = cs.setup.propeller_rps ? *cs.setup.propeller_rps
                                            : (model.ship.propellers.empty() ? 0.0 : self_propulsion_rps(model, model.parameters, speed));
  const LinearisedScales ls = linearised_scales(model, model.parameters, speed, rps);
  const double length = cs.segment_s ? *cs.segment_s : kSegmentYawTimeConstants * ls.yaw_time_constant_s;
  std::vector<double> steps;
  for (std::size_t i = 1; i < time.size(); ++i) steps.push_back(time[i] - time[i - 1]);
  std::nth_element(steps.begin(), steps.begin() + std::ptrdiff_t(steps.size() / 2), steps.end());
  const double dt_median = steps[steps.size() / 2];
  // The local fits reach over +-(the faster sway-yaw time constant, at most a quarter of a
  // segment), and at least three samples: the start values from which the segment's start
  // state is fitted (fit_start_velocities).
  const double half_window = std::max(3.0 * dt_median, std::min(ls.fast_time_constant_s, 0.25 * length));
  const int n = int(time.size());
  double rps_swing = 0.0;  // the largest swing (max - min) of the propeller rate within a segment, of its mean
  int a = 0;
  while (a < n - 1) {
    int b = a + 1;
    while (b < n - 1 && time[std::size_t(b)] - time[std::size_t(a)] < length) ++b;
    // No last sliver shorter than a third of a segment.
    if (b < n - 1 && total - time[std::size_t(b)] < length / 3) b = n - 1;
    const double t0 = time[std::size_t(a)], t1 = time[std::size_t(b)];
    SeriesSegment seg;
    seg.start_s = t0;
    seg.setup = cs.setup;
    seg.setup.duration_s = t1 - t0;
    if (!cs.track.propeller_rps.empty()) {
      const auto [mean, swing] = mean_and_swing(cs.track.propeller_rps, std::size_t(a), std::size_t(b) + 1);
      if (std::isfinite(mean)) seg.setup.propeller_rps = mean;
      if (std::isfinite(mean) && mean > 0.0) rps_swing = std::max(rps_swing, swing / mean);
    }
    auto fit = [&](const std::vector<double>& column, const char* name, bool angle, int degree = 2) {
      const auto f = fit_column(time, column, t0, half_window, angle, degree);
      if (!std::isfinite(f.first) || !std::isfinite(f.second))
        throw InputError(cs.file, std::string("column ") + name,
                         "at least 5 measured values to fit the state of the segment at " + format_number(t0) + " s",
                         "too few");
      return f;
    };
    const auto x = fit(cs.track.x_m, "x_m", false), y = fit(cs.track.y_m, "y_m", false);
    const auto psi = fit(cs.track.heading_rad, "heading_deg", true);
    seg.x0_m = x.first;
    seg.y0_m = y.first;
    seg.setup.initial_heading_rad = psi.first;
    // [9]: the earth-frame velocity of G turned into the ship frame (roll and pitch small).
    const double c = std::cos(psi.first), sn = std::sin(psi.first);
    seg.setup.initial_u_m_s = cs.track.u_m_s.empty() ? x.second * c + y.second * sn : fit(cs.track.u_m_s, "u_m_s", false).first;
    seg.setup.initial_v_m_s = cs.track.v_m_s.empty() ? -x.second * sn + y.second * c : fit(cs.track.v_m_s, "v_m_s", false).first;
    seg.setup.initial_r_rad_s = cs.track.r_rad_s.empty() ? psi.second : fit(cs.track.r_rad_s, "yaw_rate_deg_s", false).first;
    // The roll: its local mean (a straight line over the window, which spans about a roll
    // period: the heel about which the ship rolls), at rest (p = 0). A derivative of a
    // measured roll over a window near its period is no roll rate; the roll mode is fast
    // and damped, so the start's roll error dies out within a few periods.
    if (!cs.track.roll_rad.empty()) {
      seg.setup.initial_roll_rad = fit(cs.track.roll_rad, "roll_deg", false, 1).first;
      seg.setup.initial_roll_rate_rad_s = 0.0;
    }
    for (int j = a; j <= b; ++j) {
      seg.time_s.push_back(time[std::size_t(j)] - t0);
      seg.rudder_rad.push_back(cs.history_rudder_rad[std::size_t(j)]);
    }
    // The samples after its start up to its end (the first segment: from 0).
    const bool last = b == n - 1;
    seg.first = plan.segments.empty() ? 0 : plan.segments.back().last;
    seg.last = seg.first;
    while (seg.last < cs.sample_time_s.size() && (last || cs.sample_time_s[seg.last] <= t1 + 1e-9)) ++seg.last;
    bool reach[3] = {false, false, false}, roll = false;
    for (std::size_t k = seg.first; k < seg.last; ++k) {
      const std::string key = cs.quantities[k].key.substr(0, cs.quantities[k].key.find('@'));
      seg.kind.push_back(key == "x_m" ? 0 : key == "y_m" ? 1 : key == "heading_deg" ? 2 : 3);
      if (seg.kind.back() < 3) reach[seg.kind.back()] = true;
      roll = roll || key == "roll_deg";
    }
    seg.aligned = true;
    seg.unknowns = start_unknowns(seg.setup, roll, model);
    seg.moves = {reach[0], reach[1], reach[2] || (reach[0] && reach[1])};
    if (seg.last > seg.first) plan.nuisance += seg.nuisance();
    plan.segments.push_back(std::move(seg));
    a = b;
  }
  plan.note = "time series " + cs.dataset + ": " + std::to_string(plan.segments.size()) + " segments of about " +
              format_number(length) + " s (" +
              (cs.segment_s ? std::string("segment_s")
                            : format_number(kSegmentYawTimeConstants) + " yaw time constants of " +
                                  format_number(ls.yaw_time_constant_s) + " s, the default") +
              "), each from the state of local quadratic fits over +-" + format_number(half_window) +
              " s of the measured track, its start position, heading and velocities fitted (" + std::to_string(plan.nuisance) +
              " nuisance parameters)" +
              (cs.track.propeller_rps.empty()
                   ? std::string()
                   : "; the propeller rate held at each segment's mean of the column propeller_rps (the largest swing "
                     "within a segment " + format_number(100.0 * rps_swing) + " % of its mean)") +
              ". The errors of one segment's samples are taken as correlated: the "
              "constants' covariance is the cluster-robust sandwich over the segments (on a twin its 95 % intervals "
              "held the truth in 91-94 % of 100 trials; docs/calibration.md, \"Segments\")";
  return plan;
}

double interpolate_record(const SimulationResult& r, double t, const std::function<double(const SimulationRecord&)>& f) {
  const auto& rec = r.records;
  if (rec.empty()) return kNan;
  if (t <= rec.front().time_s) return f(rec.front());
  for (std::size_t i = 1; i < rec.size(); ++i)
    if (rec[i].time_s >= t) {
      const double a = (t - rec[i - 1].time_s) / (rec[i].time_s - rec[i - 1].time_s);
      return (1 - a) * f(rec[i - 1]) + a * f(rec[i]);
    }
  return t <= rec.back().time_s + 1e-9 ? f(rec.back()) : kNan;
}

// The segment's predictions of its quantities from a run from its start (positions at the
// segment's start position, unaligned), quantity k into out[k - seg.first].
void segment_predictions(const CaseSpec& cs, const SeriesSegment& seg, const SimulationResult& run, double* out) {
  for (std::size_t k = seg.first; k < seg.last; ++k) {
    const std::string key = cs.quantities[k].key.substr(0, cs.quantities[k].key.find('@'));
    std::function<double(const SimulationRecord&)> f;
    if (key == "heading_deg") f = [](const SimulationRecord& r) { return r.state(kYaw) / kDeg; };
    if (key == "roll_deg") f = [](const SimulationRecord& r) { return r.state(kRoll) / kDeg; };
    if (key == "yaw_rate_deg_s") f = [](const SimulationRecord& r) { return r.state(kR) / kDeg; };
    if (key == "drift_deg") f = [](const SimulationRecord& r) { return drift_angle(r.state) / kDeg; };
    if (key == "speed_m_s") f = [](const SimulationRecord& r) { return std::hypot(r.state(kU), r.state(kV)); };
    if (key == "x_m") f = [&seg](const SimulationRecord& r) { return seg.x0_m + r.state(kX); };
    if (key == "y_m") f = [&seg](const SimulationRecord& r) { return seg.y0_m + r.state(kY); };
    out[k - seg.first] = interpolate_record(run, cs.sample_time_s[k] - seg.start_s, f);
  }
}

// A run of a segment from `setup`: per quantity its value and the simulated position from
// the start (ax, ay). Returns why the run failed, or "".
std::string segment_columns(const CaseSpec& cs, const SeriesSegment& seg, const SimulationModel& model,
                            const ModelParameters<double>& params, const ManoeuvreSetup& setup, Eigen::VectorXd& value,
                            Eigen::VectorXd& ax, Eigen::VectorXd& ay) {
  const std::size_t m = seg.last - seg.first;
  const ManoeuvreRun run = run_rudder_history(model, params, setup, seg.time_s, seg.rudder_rad);
  if (!run.result.completed) return "the run from " + format_number(seg.start_s) + " s did not finish: " + run.result.message;
  value.resize(Eigen::Index(m));
  segment_predictions(cs, seg, run.result, value.data());
  // The simulated position from the start, for the position channels (the others: 0).
  ax = Eigen::VectorXd::Zero(Eigen::Index(m));
  ay = Eigen::VectorXd::Zero(Eigen::Index(m));
  for (std::size_t i = 0; i < m; ++i) {
    if (seg.kind[i] > 1) continue;
    const double t = cs.sample_time_s[seg.first + i] - seg.start_s;
    ax(Eigen::Index(i)) = interpolate_record(run.result, t, [](const SimulationRecord& r) { return r.state(kX); });
    ay(Eigen::Index(i)) = interpolate_record(run.result, t, [](const SimulationRecord& r) { return r.state(kY); });
  }
  return "";
}

ManoeuvreSetup stepped_start(const ManoeuvreSetup& s0, const StartUnknowns& u, int which) {
  ManoeuvreSetup s = s0;
  if (which == 0) s.initial_u_m_s = *s.initial_u_m_s + u.step[0];
  if (which == 1) s.initial_v_m_s = *s.initial_v_m_s + u.step[1];
  if (which == 2) s.initial_r_rad_s = *s.initial_r_rad_s + u.step[2];
  if (which == 3) s.initial_roll_rad = s.initial_roll_rad.value_or(0.0) + u.step[3];
  if (which == 4) s.initial_roll_rate_rad_s = s.initial_roll_rate_rad_s.value_or(0.0) + u.step[4];
  return s;
}

// The sensitivities of a segment's predictions to its start unknowns (forward differences),
// once, on the model as declared: they change little with the constants, and computing them
// at every evaluation would multiply its cost. Throws InputError naming the file where the
// declared ship cannot run the segment.
void freeze_sensitivities(const CaseSpec& cs, SeriesSegment& seg, const SimulationModel& model) {
  if (seg.last == seg.first) return;
  const StartUnknowns& unknowns = seg.unknowns;
  Eigen::VectorXd value, ax, ay;
  auto run = [&](const ManoeuvreSetup& setup, Eigen::VectorXd& v, Eigen::VectorXd& a, Eigen::VectorXd& b) {
    const std::string failed = segment_columns(cs, seg, model, model.parameters, setup, v, a, b);
    if (!failed.empty())
      throw InputError(cs.file, "the segment from " + format_number(seg.start_s) + " s",
                       "a segment that the declared ship can run from the track's state", failed);
  };
  run(seg.setup, value, ax, ay);
  const Eigen::Index m = value.size();
  seg.d_value.resize(m, unknowns.count);
  seg.d_ax.resize(m, unknowns.count);
  seg.d_ay.resize(m, unknowns.count);
  for (int u = 0; u < unknowns.count; ++u) {
    Eigen::VectorXd v, a, b;
    run(stepped_start(seg.setup, unknowns, u), v, a, b);
    seg.d_value.col(u) = v - value;
    seg.d_ax.col(u) = a - ax;
    seg.d_ay.col(u) = b - ay;
  }
}

// The predictions of an aligned segment, out[first..last): the run from the track's state
// with the constants being tried, corrected to first order in the start unknowns (u, v, r,
// and the roll and its rate where measured) on the frozen sensitivities
// (freeze_sensitivities), and moved and turned by the start position and heading (exact: in
// calm water a run moved and turned about its start is the run from the moved start, so they
// cost no run); all fitted to the segment's measurements by Gauss-Newton on this model, with
// the priors of start_unknowns. One run per segment. Returns why the run failed, or "".
std::string fit_start_velocities(const CaseSpec& cs, const SeriesSegment& seg, const SimulationModel& model,
                                 const ModelParameters<double>& params, double* out) {
  const std::size_t m = seg.last - seg.first;
  if (m == 0) return "";
  Eigen::VectorXd value, ax, ay;
  const std::string failed = segment_columns(cs, seg, model, params, seg.setup, value, ax, ay);
  if (!failed.empty()) return failed;
  const StartUnknowns& unknowns = seg.unknowns;
  const std::vector<int>& kind = seg.kind;
  const int nv = unknowns.count, n = nv + 3, ix = nv, iy = nv + 1, ipsi = nv + 2;
  std::vector<bool> on(std::size_t(n), true);
  for (int k = 0; k < 3; ++k) on[std::size_t(nv + k)] = seg.moves[std::size_t(k)];
  // Unknowns: the start-state steps (in units of their step), then dx, dy [m], dpsi [rad].
  Eigen::VectorXd p = Eigen::VectorXd::Zero(n);
  // The prediction of quantity i at p, and its gradient.
  auto predict = [&](std::size_t i, const Eigen::VectorXd& x, Eigen::VectorXd* jac) {
    const Eigen::Index r = Eigen::Index(i);
    const Eigen::VectorXd sv = x.head(nv);
    const double c = std::cos(x(ipsi)), sn = std::sin(x(ipsi));
    double pred = 0.0;
    if (jac) jac->setZero(n);
    if (kind[i] < 2) {
      const double a0 = ax(r) + seg.d_ax.row(r).dot(sv), b0 = ay(r) + seg.d_ay.row(r).dot(sv);
      if (kind[i] == 0) {
        pred = seg.x0_m + c * a0 - sn * b0 + x(ix);
        if (jac) {
          jac->head(nv) = c * seg.d_ax.row(r).transpose() - sn * seg.d_ay.row(r).transpose();
          (*jac)(ix) = 1.0;
          (*jac)(ipsi) = -sn * a0 - c * b0;
        }
      } else {
        pred = seg.y0_m + sn * a0 + c * b0 + x(iy);
        if (jac) {
          jac->head(nv) = sn * seg.d_ax.row(r).transpose() + c * seg.d_ay.row(r).transpose();
          (*jac)(iy) = 1.0;
          (*jac)(ipsi) = c * a0 - sn * b0;
        }
      }
    } else {
      pred = value(r) + seg.d_value.row(r).dot(sv) + (kind[i] == 2 ? x(ipsi) / kDeg : 0.0);
      if (jac) {
        jac->head(nv) = seg.d_value.row(r).transpose();
        if (kind[i] == 2) (*jac)(ipsi) = 1.0 / kDeg;
      }
    }
    return pred;
  };
  for (int it = 0; it < 10; ++it) {
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n), j(n);
    for (std::size_t i = 0; i < m; ++i) {
      const QuantitySpec& q = cs.quantities[seg.first + i];
      const double w = q.weight / q.uncertainty;
      const double pred = predict(i, p, &j);
      if (!std::isfinite(pred) || !j.allFinite()) continue;
      j *= w;
      h += j * j.transpose();
      g += j * (w * (pred - q.measured));
    }
    // The track's values are a measurement of the start state: the priors.
    for (int u = 0; u < nv; ++u) {
      const double w2 = 1.0 / (unknowns.prior_steps[std::size_t(u)] * unknowns.prior_steps[std::size_t(u)]);
      h(u, u) += w2;
      g(u) += w2 * p(u);
    }
    for (int u = 0; u < n; ++u)
      if (!on[std::size_t(u)]) {
        h.row(u).setZero();
        h.col(u).setZero();
        h(u, u) = 1.0;
        g(u) = 0.0;
      }
    const Eigen::VectorXd step = -h.ldlt().solve(g);
    if (!step.allFinite()) break;
    p += step;
    if (step.head(nv).cwiseAbs().maxCoeff() < 1e-6 && std::abs(step(ipsi)) < 1e-12) break;
  }
  for (std::size_t i = 0; i < m; ++i) out[seg.first + i] = predict(i, p, nullptr);
  return "";
}

// Predictions of one case into out[offset...]; returns an empty string or why it failed.
std::string evaluate_case(const CaseSpec& cs, const std::vector<SeriesSegment>* segments, const SimulationModel& model,
                          const ModelParameters<double>& params, double* out) {
  const double lpp = model.ship.particulars.length_pp_m;
  const std::string where = cs.dataset + " " + cs.name;
  switch (cs.type) {
    case CaseSpec::Type::kCaptive: {
      const CaptiveForces f = captive_forces(model, params, cs.captive);
      const std::array<double, 4> file = captive_components_to_file(f.hydrodynamic);
      for (std::size_t k = 0; k < cs.quantities.size(); ++k) {
        const auto& comps = captive_components();
        const auto idx = std::size_t(std::find(comps.begin(), comps.end(), cs.quantities[k].key) - comps.begin());
        out[k] = file[idx];
      }
      return "";
    }
    case CaseSpec::Type::kTurning: {
      // A case that asks only for measures taken by 180 deg of heading change (advance,
      // transfer, tactical diameter, times to 90 and 180 deg) stops a little after 180 deg:
      // the records up to there, and so those measures, are exactly the full run's.
      ManoeuvreSetup setup = cs.setup;
      const bool early = std::all_of(cs.quantities.begin(), cs.quantities.end(), [](const QuantitySpec& q) {
        return q.key.rfind("advance_", 0) == 0 || q.key.rfind("transfer_", 0) == 0 ||
               q.key.rfind("tactical_diameter_", 0) == 0 || q.key == "time_to_90_s" || q.key == "time_to_180_s";
      });
      if (early) setup.stop_after_heading_change_rad = 190.0 * kDeg;
      const ManoeuvreRun run = run_turning(model, params, setup, cs.rudder_rad);
      if (!run.result.completed) return where + ": the run did not finish: " + run.result.message;
      const TurningMeasures m = turning_measures(track_samples(run.result), run.execute_time_s, where);
      for (std::size_t k = 0; k < cs.quantities.size(); ++k) {
        for (const auto& q : turning_quantities())
          if (cs.quantities[k].key == q.key) {
            const auto v = q.get(m, lpp);
            if (!v) return where + ": the run does not reach " + q.key + " (" + (m.warnings.empty() ? std::string("no turn") : m.warnings.front()) + ")";
            out[k] = *v;
          }
      }
      return "";
    }
    case CaseSpec::Type::kZigzag: {
      const ManoeuvreRun run = run_zigzag(model, params, cs.setup, cs.rudder_rad, cs.check_rad);
      if (!run.result.completed) return where + ": the run did not finish: " + run.result.message;
      const ZigzagMeasures m = zigzag_measures(track_samples(run.result), run.execute_time_s, cs.rudder_rad, cs.check_rad, where);
      for (std::size_t k = 0; k < cs.quantities.size(); ++k)
        for (const auto& q : zigzag_quantities())
          if (cs.quantities[k].key == q.key) {
            const auto v = q.get(m);
            if (!v) return where + ": the run does not reach " + q.key;
            out[k] = *v;
          }
      return "";
    }
    case CaseSpec::Type::kTimeSeries: {
      if (!segments || segments->empty()) return where + ": the series has no segments";
      for (const SeriesSegment& seg : *segments) {
        if (seg.aligned) {
          // The start position, heading and velocities are nuisance parameters fitted with
          // the constants: one run from the track's state, corrected to first order in the
          // start velocities on the frozen sensitivities, the position and heading exact.
          const std::string failed = fit_start_velocities(cs, seg, model, params, out);
          if (!failed.empty()) return where + ": " + failed;
          continue;
        }
        const ManoeuvreRun run = run_rudder_history(model, params, seg.setup, seg.time_s, seg.rudder_rad);
        if (!run.result.completed)
          return where + ": the run from " + format_number(seg.start_s) + " s did not finish: " + run.result.message;
        segment_predictions(cs, seg, run.result, out + seg.first);
      }
      return "";
    }
  }
  return "unknown case";
}

}  // namespace

Problem make_problem(const Campaign& c) {
  Problem p;
  p.constants = c.constants;
  p.fingerprint = c.fingerprint;
  std::vector<std::size_t> offsets;
  for (const DatasetOffset& d : c.offsets) p.offsets.push_back(OffsetSpec{d.name(), d.unit, {}, d.pointer});
  for (const CaseSpec& cs : c.cases) {
    offsets.push_back(p.measurements.size());
    p.groups.push_back(cs.dataset + "/" + cs.name);
    for (const QuantitySpec& q : cs.quantities) {
      Measurement m;
      m.dataset = cs.dataset;
      m.case_name = cs.name;
      m.quantity = q.key;
      m.measured = q.measured;
      m.uncertainty = q.uncertainty;
      m.weight = q.weight;
      m.group = int(p.groups.size() - 1);
      p.measurements.push_back(m);
      for (std::size_t k = 0; k < c.offsets.size(); ++k) {
        const DatasetOffset& d = c.offsets[k];
        double a = 0.0;
        if (cs.type == CaseSpec::Type::kCaptive && d.dataset == cs.dataset && d.component == q.key)
          a = d.scaling == DatasetOffset::Scaling::kConstant
                  ? 1.0
                  : (cs.captive.speed_m_s / d.reference_speed_m_s) * (cs.captive.speed_m_s / d.reference_speed_m_s);
        p.offsets[k].coefficients.push_back(a);
      }
    }
  }
  // The model without pointer constants is built once; with them, once per evaluation.
  auto base = std::make_shared<const SimulationModel>(build_simulation_model(c.ship));
  // A time series shorter than the ship's slower sway-yaw time constant at its speed cannot
  // show the ship's response to its rudder: refused, naming the file.
  for (const CaseSpec& cs : c.cases) {
    if (cs.type != CaseSpec::Type::kTimeSeries) continue;
    const double v = cs.setup.approach_speed_m_s;
    const double rps = cs.setup.propeller_rps ? *cs.setup.propeller_rps
                                              : (base->ship.propellers.empty() ? 0.0 : self_propulsion_rps(*base, base->parameters, v));
    const double tc = linearised_scales(*base, base->parameters, v, rps).yaw_time_constant_s;
    if (cs.setup.duration_s < tc)
      throw InputError(cs.file, "column time_s",
                       "a run at least as long as the ship's yaw time constant at " + format_number(v) + " m/s (" +
                           format_number(tc) + " s)",
                       "a run of " + format_number(cs.setup.duration_s) + " s");
  }
  const std::size_t n = p.measurements.size();
  // The series' segments, each from the state measured at its start (docs/calibration.md,
  // "Segments"), planned once on the model as declared.
  auto plans = std::make_shared<std::vector<SeriesPlan>>(c.cases.size());
  int next_cluster = 0;
  for (std::size_t i = 0; i < c.cases.size(); ++i) {
    const CaseSpec& cs = c.cases[i];
    if (cs.type != CaseSpec::Type::kTimeSeries) continue;
    (*plans)[i] = plan_segments(cs, *base);
    for (SeriesSegment& seg : (*plans)[i].segments)
      if (seg.aligned) freeze_sensitivities(cs, seg, *base);
    p.notes.push_back((*plans)[i].note);
    p.nuisance_parameters += (*plans)[i].nuisance;
    // The samples of one segment share its errors (the rudder's noise and the model's error
    // carry along the run): one cluster each, for the cluster-robust covariance of fit().
    if ((*plans)[i].segments.size() >= 2)
      for (const SeriesSegment& seg : (*plans)[i].segments) {
        for (std::size_t k = seg.first; k < seg.last; ++k) p.measurements[offsets[i] + k].cluster = next_cluster;
        ++next_cluster;
      }
  }
  p.predict = [&c, base, offsets, n, plans](const std::vector<double>& theta) {
    Prediction pr;
    pr.values.assign(n, kNan);
    std::shared_ptr<const SimulationModel> model = base;
    const Ship ship = ship_with_constants(c, theta);
    if (has_pointer_targets(c)) {
      try {
        model = std::make_shared<const SimulationModel>(build_simulation_model(ship));
      } catch (const std::exception& e) {
        pr.message = std::string("the ship with these constants cannot be built: ") + e.what();
        return pr;
      }
    }
    // The fitted constants of ModelParameters, over the model's own.
    SimulationModel const& m = *model;
    const ModelParameters<double> params = parameters_with_constants(c, m.parameters, theta);
    std::vector<std::string> failures(c.cases.size());
    parallel_for(c.cases.size(), c.threads, [&](std::size_t i) {
      try {
        failures[i] = evaluate_case(c.cases[i], &(*plans)[i].segments, m, params, pr.values.data() + offsets[i]);
      } catch (const std::exception& e) {
        failures[i] = c.cases[i].dataset + " " + c.cases[i].name + ": " + e.what();
      }
    });
    pr.ok = true;
    for (const std::string& f : failures)
      if (!f.empty()) {
        pr.ok = false;
        pr.message = f;
        break;
      }
    return pr;
  };
  return p;
}

namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json number_or_null(const std::optional<double>& v) { return v ? number_or_null(*v) : nlohmann::json(nullptr); }

std::optional<double> error_pct(double measured, double predicted) {
  if (measured == 0.0 || !std::isfinite(predicted)) return std::nullopt;
  return (measured - predicted) / measured * 100.0;
}

std::string csv_cell(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", *v);
  return buf;
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// The fitted value of measurement i: the model at the optimum plus its data-set offsets.
double fitted_value(const FitResult& r, std::size_t i) {
  if (i >= r.fit_prediction.values.size()) return kNan;
  return r.fit_prediction.values[i] + (i < r.fit_offset.size() ? r.fit_offset[i] : 0.0);
}

bool is_blocking(const ConstantTarget& t) {
  return t.kind == ConstantTarget::Kind::kHullBlocking || t.kind == ConstantTarget::Kind::kRudderBlocking;
}

}  // namespace

nlohmann::json summary_json(const Campaign& c, const Problem& p, const FitResult& r) {
  nlohmann::json j;
  j["campaign"] = c.source;
  j["name"] = c.name;
  j["ship_file"] = c.ship_path;
  j["ship"] = c.ship.name;
  j["hull_model"] = c.ship.forces.hull.model;
  j["rudder_model"] = name_of(c.ship.forces.rudder.model);
  j["status"] = r.status;
  j["message"] = r.message;
  // How each time series is simulated: its segments, their length and where it came from.
  if (!p.notes.empty()) j["time_series_segments"] = p.notes;
  j["warnings"] = r.warnings;
  j["accept_budget_exhausted"] = c.fit.accept_budget_exhausted;
  j["optimizer"] = {{"global", c.fit.global_algorithm}, {"global_evaluations", c.fit.global_evaluations},
                    {"local", c.fit.local_algorithm}, {"local_evaluations", c.fit.local_evaluations},
                    {"multistart", c.fit.multistart}, {"seed", c.fit.seed}, {"threads", c.threads}};
  // The constants: value is the optimiser's; calibrated_value is what ship-calibrated.json
  // holds (the start for a constant with no effect on these data).
  const std::vector<double> written = calibrated_theta(r);
  nlohmann::json constants = nlohmann::json::array();
  for (std::size_t k = 0; k < r.constants.size(); ++k) {
    const ConstantResult& x = r.constants[k];
    constants.push_back({{"name", x.name}, {"start", x.start}, {"value", number_or_null(x.value)},
                         {"calibrated_value", number_or_null(k < written.size() ? written[k] : kNan)},
                         {"lower", x.lower}, {"upper", x.upper}, {"at_bound", x.at_bound},
                         {"identifiable", x.identifiable}, {"no_effect", x.no_effect},
                         {"standard_error", number_or_null(x.standard_error)},
                         {"ci95_low", number_or_null(x.interval_low)}, {"ci95_high", number_or_null(x.interval_high)}});
  }
  j["constants"] = constants;
  // The data-set offsets: fitted with the constants, reported here, never written into the ship.
  nlohmann::json offsets = nlohmann::json::array();
  for (std::size_t k = 0; k < c.offsets.size() && k < r.offsets.size(); ++k) {
    const DatasetOffset& d = c.offsets[k];
    const ConstantResult& x = r.offsets[k];
    const bool dynamic = d.scaling == DatasetOffset::Scaling::kDynamic;
    offsets.push_back({{"name", x.name}, {"dataset", d.dataset}, {"component", d.component}, {"unit", d.unit},
                       {"scaling", dynamic ? "dynamic" : "constant"},
                       {"reference_speed_kn", dynamic ? number_or_null(d.reference_speed_m_s / kCaptiveFileKnot) : nlohmann::json(nullptr)},
                       {"value", number_or_null(x.value)}, {"identifiable", x.identifiable},
                       {"standard_error", number_or_null(x.standard_error)},
                       {"ci95_low", number_or_null(x.interval_low)}, {"ci95_high", number_or_null(x.interval_high)}});
  }
  j["offsets"] = offsets;
  // "correlation": the constants among themselves (p x p); "parameter_correlation": the
  // constants and the offsets, named.
  const std::size_t p_constants = r.constants.size();
  nlohmann::json corr = nlohmann::json::array(), corr_all = nlohmann::json::array();
  for (std::size_t a = 0; a < r.correlation.size(); ++a) {
    nlohmann::json row = nlohmann::json::array(), row_all = nlohmann::json::array();
    for (std::size_t b = 0; b < r.correlation[a].size(); ++b) {
      row_all.push_back(number_or_null(r.correlation[a][b]));
      if (b < p_constants) row.push_back(number_or_null(r.correlation[a][b]));
    }
    if (a < p_constants) corr.push_back(row);
    corr_all.push_back(row_all);
  }
  j["correlation"] = corr;
  nlohmann::json parameter_names = nlohmann::json::array();
  for (const ConstantResult& x : r.constants) parameter_names.push_back(x.name);
  for (const ConstantResult& x : r.offsets) parameter_names.push_back(x.name);
  j["parameter_correlation"] = {{"parameters", parameter_names}, {"matrix", corr_all}};
  j["statistics"] = {{"measurements", r.measurements}, {"constants", r.constants.size()}, {"offsets", r.offsets.size()},
                     {"degrees_of_freedom", r.degrees_of_freedom},
                     {"chi2_start", number_or_null(r.objective_start)},
                     {"chi2_start_offsets_fitted", number_or_null(r.objective_start_offsets)},
                     {"chi2_fit", number_or_null(r.objective_fit)},
                     {"reduced_chi2", number_or_null(r.reduced_chi2)}, {"interval_basis", r.interval_basis},
                     {"interval_quantile", number_or_null(r.interval_quantile)}, {"confidence", 0.95}};
  if (r.interval_basis == "clustered") j["statistics"]["clusters"] = r.clusters;
  // Identifiability, with the reason captive data cannot fix a blocking constant (spec §4).
  nlohmann::json id;
  id["condition_number"] = number_or_null(r.identifiability.condition_number);
  nlohmann::json vif = nlohmann::json::object();
  for (std::size_t k = 0; k < r.constants.size() && k < r.identifiability.vif.size(); ++k)
    vif[r.constants[k].name] = number_or_null(r.identifiability.vif[k]);
  for (std::size_t k = 0; k < r.offsets.size() && p_constants + k < r.identifiability.vif.size(); ++k)
    vif[r.offsets[k].name] = number_or_null(r.identifiability.vif[p_constants + k]);
  id["vif"] = vif;
  id["singular_values"] = r.identifiability.singular_values;
  id["no_effect"] = r.identifiability.no_effect;
  id["inseparable"] = r.identifiability.inseparable;
  std::vector<std::string> warnings = r.identifiability.warnings;
  const bool captive_only = std::all_of(c.cases.begin(), c.cases.end(), [](const CaseSpec& cs) { return cs.type == CaseSpec::Type::kCaptive; });
  for (std::size_t k = 0; k < c.targets.size(); ++k) {
    const bool none = std::find(r.identifiability.no_effect.begin(), r.identifiability.no_effect.end(), c.constants[k].name) !=
                      r.identifiability.no_effect.end();
    if (none && is_blocking(c.targets[k]) && captive_only)
      warnings.push_back(c.constants[k].name +
                         ": captive tests hold the ship without yaw rate, so omega_turn = 0 and [BK4] gives no blocked "
                         "area (spec section 4): only free-running data (turning, zigzag, time series) can calibrate it");
    if (none && c.targets[k].kind == ConstantTarget::Kind::kSlipstream && c.ship.forces.rudder.model == RudderModel::kMmg)
      warnings.push_back(c.constants[k].name + ": the MMG rudder model takes its inflow from epsilon and kappa, not from k_s");
    if (none && c.targets[k].kind == ConstantTarget::Kind::kCrossFlow && c.ship.forces.hull.model != "dissel")
      warnings.push_back(c.constants[k].name + ": only the dissel hull model has a cross-flow drag term");
    if (none && c.targets[k].kind == ConstantTarget::Kind::kLiftFraction &&
        (c.ship.forces.hull.model != "dissel" || !c.ship.forces.hull.dissel.lift))
      warnings.push_back(c.constants[k].name + ": only the dissel hull model with \"lift\": true has a lift fraction");
    if (none && c.targets[k].kind == ConstantTarget::Kind::kRudderBlocking && c.ship.forces.rudder.model != RudderModel::kBlocking)
      warnings.push_back(c.constants[k].name + ": the rudder model \"" + name_of(c.ship.forces.rudder.model) + "\" has no blocking term");
  }
  id["warnings"] = warnings;
  j["identifiability"] = id;
  nlohmann::json stages = nlohmann::json::array();
  for (const StageResult& s : r.stages) {
    nlohmann::json th = nlohmann::json::array();
    for (double v : s.theta) th.push_back(number_or_null(v));
    stages.push_back({{"stage", s.stage}, {"label", s.label}, {"algorithm", s.algorithm}, {"evaluations", s.evaluations},
                      {"chi2", number_or_null(s.objective)}, {"theta", th}, {"outcome", s.outcome},
                      {"converged", s.stage == "global" ? nlohmann::json(nullptr) : nlohmann::json(s.converged)}});
  }
  j["stages"] = stages;
  j["evaluations"] = {{"model", r.evaluations}, {"from_checkpoint", r.cached_evaluations}, {"failed", r.failed_evaluations},
                      {"wall_time_s", r.wall_time_s}};
  // Per quantity, before and after: the RMS of E% over the measurements whose |D| is at least
  // kErrorPctMinUncertainties times their uncertainty (E% of a value near zero says nothing: a
  // yaw moment of 1 % of the range "worsened" the RMS from 56 to 99 %), and the RMS of the
  // normalised residual (S - D)/sigma over all of them, which stays meaningful near zero.
  using Sums = std::map<std::string, std::pair<double, int>>;
  Sums before, after, z_before, z_after;
  std::map<std::string, int> left_out;
  auto add = [](Sums& s, const std::string& k, double v) {
    if (!std::isfinite(v)) return;
    s[k].first += v * v;
    ++s[k].second;
  };
  for (std::size_t i = 0; i < p.measurements.size(); ++i) {
    const Measurement& m = p.measurements[i];
    const std::string key = m.dataset + "/" + m.quantity.substr(0, m.quantity.find('@'));
    const bool e_ok = std::abs(m.measured) >= kErrorPctMinUncertainties * m.uncertainty;
    if (!e_ok) ++left_out[key];
    if (r.start_prediction.values.size() == p.measurements.size()) {
      const double sv = r.start_prediction.values[i];
      if (auto e = error_pct(m.measured, sv); e && e_ok) add(before, key, *e);
      add(z_before, key, (sv - m.measured) / m.uncertainty);
    }
    if (r.fit_prediction.values.size() == p.measurements.size()) {
      const double fv = fitted_value(r, i);
      if (auto e = error_pct(m.measured, fv); e && e_ok) add(after, key, *e);
      add(z_after, key, (fv - m.measured) / m.uncertainty);
    }
  }
  nlohmann::json rms = nlohmann::json::object(), rms_z = nlohmann::json::object();
  std::set<std::string> keys;
  for (const Sums* s : {&before, &after, &z_before, &z_after})
    for (const auto& [k, v] : *s) keys.insert(k);
  for (const std::string& k : keys) {
    auto val = [&](const Sums& m) {
      auto it = m.find(k);
      return it == m.end() || it->second.second == 0 ? nlohmann::json(nullptr) : number_or_null(std::sqrt(it->second.first / it->second.second));
    };
    rms[k] = {{"quantity", k}, {"start", val(before)}, {"fit", val(after)}, {"left_out", left_out.count(k) ? left_out[k] : 0}};
    rms_z[k] = {{"start", val(z_before)}, {"fit", val(z_after)}};
  }
  j["rms_error_pct"] = rms;
  j["rms_error_pct_rule"] = "over the measurements with |measured| >= 5 uncertainties; left_out counts the others";
  j["rms_normalised_residual"] = rms_z;
  nlohmann::json cv = nlohmann::json::array();
  for (const CrossValidationCase& x : r.cross_validation) {
    nlohmann::json ms = nlohmann::json::array();
    for (std::size_t k = 0; k < x.measurements.size(); ++k) {
      const Measurement& m = p.measurements[x.measurements[k]];
      const double pred = k < x.predicted.size() ? x.predicted[k] : kNan;
      // E% only where |D| is at least kErrorPctMinUncertainties uncertainties (as for rms_error_pct).
      const bool e_ok = std::abs(m.measured) >= kErrorPctMinUncertainties * m.uncertainty;
      ms.push_back({{"quantity", m.quantity}, {"measured", m.measured}, {"predicted", number_or_null(pred)},
                    {"error_pct", e_ok ? number_or_null(error_pct(m.measured, pred)) : nlohmann::json(nullptr)},
                    {"normalised_residual", number_or_null(m.weight * (pred - m.measured) / m.uncertainty)}});
    }
    nlohmann::json th = nlohmann::json::array(), off = nlohmann::json::array();
    for (double v : x.theta) th.push_back(number_or_null(v));
    for (double v : x.offsets) off.push_back(number_or_null(v));
    cv.push_back({{"left_out", x.group}, {"ok", x.ok}, {"message", x.message}, {"theta", th}, {"offsets", off}, {"measurements", ms}});
  }
  j["cross_validation"] = {{"method", r.cross_validation_method}, {"cases", cv}};
  return j;
}

std::string residuals_csv(const Campaign& c, const Problem& p, const FitResult& r) {
  std::ostringstream o;
  o << "# dissel calibrate: residuals of " << c.source << " (ship " << c.ship.name << ", hull model "
    << c.ship.forces.hull.model << ")\n"
    << "# Values in the unit of each quantity's name; captive components in the signs of the 5514 data"
       " file (docs/captive.md). normalised residual = weight (predicted - measured) / uncertainty;"
       " error_pct = (measured - predicted) / measured * 100 (empty for a zero measurement)."
       " loo_* = predicted with the case left out of the fit. predicted_start is the model as declared, without"
       " data-set offsets; predicted_fit and predicted_loo include the fitted data-set offset of the row's data set"
       " and component, offset_fit and offset_loo (in the quantity's unit; 0 without one).\n";
  o << "dataset,case,quantity,measured,uncertainty,weight,predicted_start,predicted_fit,residual_start,residual_fit,"
       "error_pct_start,error_pct_fit,predicted_loo,error_pct_loo,offset_fit,offset_loo\n";
  std::vector<std::optional<double>> loo(p.measurements.size()), loo_offset(p.measurements.size());
  for (const CrossValidationCase& x : r.cross_validation)
    for (std::size_t k = 0; k < x.measurements.size() && k < x.predicted.size(); ++k) {
      const std::size_t i = x.measurements[k];
      if (std::isfinite(x.predicted[k])) loo[i] = x.predicted[k];
      if (!p.offsets.empty() && x.offsets.size() == p.offsets.size()) {
        double t = 0.0;
        for (std::size_t q = 0; q < p.offsets.size(); ++q) t += p.offsets[q].coefficients[i] * x.offsets[q];
        if (loo[i] && std::isfinite(t)) loo_offset[i] = t;  // only beside a left-out prediction
      }
    }
  auto at = [](const Prediction& pr, std::size_t i) -> std::optional<double> {
    if (i >= pr.values.size() || !std::isfinite(pr.values[i])) return std::nullopt;
    return pr.values[i];
  };
  for (std::size_t i = 0; i < p.measurements.size(); ++i) {
    const Measurement& m = p.measurements[i];
    const auto s0 = at(r.start_prediction, i);
    std::optional<double> s1 = at(r.fit_prediction, i), offset_fit;
    if (s1 && i < r.fit_offset.size()) {
      offset_fit = r.fit_offset[i];
      *s1 += r.fit_offset[i];
    }
    if (p.offsets.empty()) {
      if (s1) offset_fit = 0.0;
      if (loo[i]) loo_offset[i] = 0.0;
    }
    auto res = [&](const std::optional<double>& s) -> std::optional<double> {
      if (!s) return std::nullopt;
      return m.weight * (*s - m.measured) / m.uncertainty;
    };
    auto err = [&](const std::optional<double>& s) -> std::optional<double> {
      if (!s) return std::nullopt;
      return error_pct(m.measured, *s);
    };
    o << csv_text(m.dataset) << "," << csv_text(m.case_name) << "," << csv_text(m.quantity) << "," << csv_cell(m.measured) << ","
      << csv_cell(m.uncertainty) << "," << csv_cell(m.weight) << "," << csv_cell(s0) << "," << csv_cell(s1) << ","
      << csv_cell(res(s0)) << "," << csv_cell(res(s1)) << "," << csv_cell(err(s0)) << "," << csv_cell(err(s1)) << ","
      << csv_cell(loo[i]) << "," << csv_cell(err(loo[i])) << "," << csv_cell(offset_fit) << "," << csv_cell(loo_offset[i]) << "\n";
  }
  return o.str();
}

}  // namespace dissel::calibration
