#include "dissel/io/case_file.h"
#include "dissel/core/units.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/csv.h"
#include "dissel/io/json_reader.h"

namespace dissel {
namespace {


// A case file needs 3 levels of nesting; its messages list keys with commas alone
// (docs/case-file.md quotes one).
JsonReadOptions case_reading() {
  JsonReadOptions o;
  o.max_depth = 32;
  o.key_list = JsonReadOptions::KeyList::kCommas;
  return o;
}

std::string number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

// ---------------------------------------------------------------------------------------
// The rudder order history, from a CSV file or a case file's table, with the same checks.

// Names the i-th point in messages: "line 5, column time_s", "/rudder/table/time_s/3".
using Locate = std::function<std::string(std::size_t)>;

RudderHistory checked_history(const std::string& source, const std::vector<double>& time_s,
                              const std::vector<double>& angle_deg, const Locate& where_time,
                              const Locate& where_angle, const std::string& whole) {
  if (time_s.size() < 2)
    throw InputError(source, whole, "at least 2 points (time, rudder order)",
                     std::to_string(time_s.size()));
  RudderHistory h;
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (i == 0 && !(time_s[0] >= 0.0))
      throw InputError(source, where_time(0), "a time >= 0 s (the run starts at t = 0 s)",
                       number_text(time_s[0]));
    if (i > 0 && !(time_s[i] > time_s[i - 1]))
      throw InputError(source, where_time(i),
                       "a time after the previous one (" + number_text(time_s[i - 1]) +
                           " s), times strictly increasing",
                       number_text(time_s[i]));
    if (!(std::abs(angle_deg[i]) <= kMaxRudderOrderDeg))
      throw InputError(source, where_angle(i), "a rudder order with |angle| <= 90 deg",
                       number_text(angle_deg[i]));
    h.time_s.push_back(time_s[i]);
    h.angle_rad.push_back(angle_deg[i] * kDeg);
    h.angle_where.push_back(where_angle(i));
  }
  h.source = source;
  return h;
}

// ---------------------------------------------------------------------------------------
// The case file (docs/case-file.md).

// |v| in (0, limit]: a rudder or check angle with its sign.
double signed_angle(const JsonValue& v, double limit, const std::string& expected) {
  const double x = v.number(expected);
  if (!(x != 0.0 && std::abs(x) <= limit)) v.fail(expected);
  return x;
}

std::string resolve(const std::string& case_path, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(case_path).parent_path() / p).lexically_normal().string();
}

void read_initial(const JsonValue& value, SimulationCase& c) {
  const JsonObject initial =
      value.object({"speed_m_s", "speed_kn", "heading_deg", "propeller_rps"});
  const bool ms = initial.has("speed_m_s"), kn = initial.has("speed_kn");
  if (ms == kn)
    throw InputError(c.path, initial.pointer(), "exactly one of \"speed_m_s\" and \"speed_kn\"",
                     ms ? "both" : "neither");
  c.speed_m_s = ms ? initial["speed_m_s"].positive("a positive speed in m/s")
                   : initial["speed_kn"].positive("a positive speed in kn") * kKnot;
  if (auto h = initial.optional("heading_deg"))
    c.heading_rad = h->number("a heading in deg") * kDeg;
  if (auto n = initial.optional("propeller_rps"))
    c.propeller_rps = n->non_negative("a propeller rate >= 0 in 1/s (omit it for self-propulsion)");
}

void read_rudder(const JsonValue& value, SimulationCase& c) {
  const JsonObject rudder = value.object({"csv", "table", "turning", "zigzag"});
  const int forms =
      int(rudder.has("csv")) + rudder.has("table") + rudder.has("turning") + rudder.has("zigzag");
  if (forms != 1)
    throw InputError(c.path, rudder.pointer(),
                     "exactly one of \"csv\", \"table\", \"turning\", \"zigzag\"",
                     std::to_string(forms) + " of them");
  const std::string angle_expected =
      "a non-zero rudder angle in deg, |angle| <= 90 (positive turns to starboard)";
  if (auto csv = rudder.optional("csv")) {
    c.rudder = SimulationCase::Rudder::kCsv;
    c.rudder_csv = resolve(
        c.path,
        csv->non_empty_string("a CSV file name (time_s,rudder_deg), relative to the case file"));
    c.history = read_rudder_csv(c.rudder_csv);
  } else if (auto table_value = rudder.optional("table")) {
    c.rudder = SimulationCase::Rudder::kTable;
    const JsonObject table = table_value->object({"time_s", "angle_deg"});
    const JsonValue t = table["time_s"], a = table["angle_deg"];
    const std::vector<double> times = t.numbers("a time in s"),
                              angles = a.numbers("a rudder order in deg");
    if (times.size() != angles.size())
      throw InputError(c.path, a.pointer(), std::to_string(times.size()) + " angles, one per time",
                       std::to_string(angles.size()));
    auto at = [](const JsonValue& n) {
      return Locate([p = n.pointer()](std::size_t i) { return p + "/" + std::to_string(i); });
    };
    c.history = checked_history(c.path, times, angles, at(t), at(a), t.pointer());
  } else if (auto turning_value = rudder.optional("turning")) {
    c.rudder = SimulationCase::Rudder::kTurning;
    const JsonObject turning = turning_value->object({"angle_deg", "execute_s"});
    c.angle_rad = signed_angle(turning["angle_deg"], kMaxRudderOrderDeg, angle_expected) * kDeg;
    c.execute_s = turning["execute_s"].non_negative("an execute time >= 0 s");
  } else {
    c.rudder = SimulationCase::Rudder::kZigzag;
    const JsonObject z = rudder["zigzag"].object({"angle_deg", "check_deg", "execute_s"});
    c.angle_rad =
        signed_angle(z["angle_deg"], kMaxRudderOrderDeg, angle_expected + ", the first order") *
        kDeg;
    const double check = z["check_deg"].number("a heading check angle in (0, 180) deg");
    if (!(check > 0.0 && check < 180.0))
      z["check_deg"].fail("a heading check angle in (0, 180) deg");
    c.check_rad = check * kDeg;
    c.execute_s = z["execute_s"].non_negative("an execute time >= 0 s");
  }
}

void read_integrator(const JsonValue& value, SimulationCase& c) {
  const JsonObject n = value.object(
      {"method", "time_step_s", "relative_tolerance", "absolute_tolerance", "max_step_s"});
  if (auto m = n.optional("method")) {
    const auto method = enum_from_name<Integrator>(m->non_empty_string("\"rk4\" or \"dopri5\""));
    if (!method) m->fail("\"rk4\" or \"dopri5\"");
    c.integrator.method = *method;
  }
  if (auto h = n.optional("time_step_s"))
    c.integrator.time_step_s =
        h->positive("a positive step in s (rk4: the step; dopri5: the first step)");
  // Tolerances mean nothing to a fixed step: reject them rather than ignore them.
  for (const char* key : {"relative_tolerance", "absolute_tolerance", "max_step_s"}) {
    const auto v = n.optional(key);
    if (!v) continue;
    if (c.integrator.method != Integrator::kDopri5)
      v->fail("no \"" + std::string(key) + "\" with the fixed-step method rk4");
    const double x = v->positive(std::string("a positive ") +
                                 (std::string(key) == "max_step_s" ? "step in s" : "tolerance"));
    if (std::string(key) == "relative_tolerance") c.integrator.relative_tolerance = x;
    if (std::string(key) == "absolute_tolerance") c.integrator.absolute_tolerance = x;
    if (std::string(key) == "max_step_s") c.integrator.max_step_s = x;
  }
}

SimulationCase read_case(const JsonDocument& document) {
  SimulationCase c;
  c.path = document.source();
  c.integrator.time_step_s = kDefaultCaseTimeStepS;
  const JsonObject root = document.root().object(
      {"notes", "ship", "initial", "rudder", "duration_s", "integrator", "output_interval_s"});
  // Notes are for people (JSON has no comments): checked for type, otherwise unused.
  if (auto notes = root.optional("notes"); notes && !notes->json().is_string())
    for (const JsonValue& line : notes->array("a string or an array of strings"))
      line.non_empty_string("a line of text");
  c.ship_path =
      resolve(c.path, root["ship"].non_empty_string("a ship file name, relative to the case file"));
  read_initial(root["initial"], c);
  read_rudder(root["rudder"], c);
  const bool step_programme =
      c.rudder == SimulationCase::Rudder::kTurning || c.rudder == SimulationCase::Rudder::kZigzag;
  if (auto d = root.optional("duration_s")) {
    c.duration_s = d->positive("a positive duration in s, from t = 0");
    if (step_programme && !(c.duration_s > c.execute_s))
      d->fail("a duration after the execute time (" + number_text(c.execute_s) + " s)");
  } else if (step_programme) {
    throw InputError(c.path, "/duration_s",
                     "the required key \"duration_s\" with a turning or zigzag", "no such key");
  } else {
    c.duration_s = c.history.time_s.back();
  }
  if (auto i = root.optional("integrator")) read_integrator(*i, c);
  if (auto o = root.optional("output_interval_s"))
    c.output_interval_s = o->positive("a positive interval in s");
  if (c.duration_s / c.output_interval_s > kMaxOutputSamples)
    root["output_interval_s"].fail("at most 1e6 output samples over " + number_text(c.duration_s) +
                                   " s");
  return c;
}

}  // namespace

RudderHistory read_rudder_csv(const std::string& path) {
  const CsvTable table = read_csv(path);
  const int t_col = table.column("time_s");
  const int a_col = table.column("rudder_deg");
  std::vector<double> t, a;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    t.push_back(table.number(i, t_col));
    a.push_back(table.number(i, a_col));
  }
  auto at = [&](const char* column) {
    return [&table, column](std::size_t i) {
      return "line " + std::to_string(table.rows[i].line) + ", column " + column;
    };
  };
  return checked_history(path, t, a, at("time_s"), at("rudder_deg"), "");
}

RudderHistory checked_rudder_history(const std::string& source, const std::vector<double>& time_s,
                                     const std::vector<double>& angle_deg, const std::string& time_name,
                                     const std::string& angle_name) {
  if (time_s.size() != angle_deg.size())
    throw InputError(source, angle_name, "one angle per time (" + std::to_string(time_s.size()) + ")",
                     std::to_string(angle_deg.size()) + " angles");
  auto at = [](const std::string& name) {
    return [name](std::size_t i) { return name + "[" + std::to_string(i) + "]"; };
  };
  return checked_history(source, time_s, angle_deg, at(time_name), at(angle_name), time_name);
}

const char* rudder_name(SimulationCase::Rudder rudder) {
  switch (rudder) {
    case SimulationCase::Rudder::kCsv:
      return "csv";
    case SimulationCase::Rudder::kTable:
      return "table";
    case SimulationCase::Rudder::kTurning:
      return "turning";
    case SimulationCase::Rudder::kZigzag:
      return "zigzag";
  }
  return "";
}

bool is_case_file(const std::string& path) {
  const JsonDocument document = read_json_document(path, case_reading());
  const nlohmann::json& json = document.json();
  return json.is_object() &&
         (json.contains("ship") || json.contains("initial") || json.contains("rudder"));
}

SimulationCase load_case(const std::string& path) {
  return read_case(read_json_document(path, case_reading()));
}

SimulationCase parse_case(std::string_view text, const std::string& path) {
  return read_case(JsonDocument(text, path, case_reading()));
}

}  // namespace dissel
