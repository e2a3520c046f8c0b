// dissel simulate: the forward model under a rudder order history, from command-line flags
// and a rudder CSV, or from a case file (docs/case-file.md) that holds the whole run. Both
// write OUT/timeseries.csv, and only after the run has finished.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/csv.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "manoeuvre_common.h"

namespace dissel::cli {
namespace {

using Json = nlohmann::json;

// A rudder order beyond 90 deg is no rudder angle at all (radians typed as degrees, or a
// typo); orders between the stop and 90 deg are held at the stop by the steering gear.
constexpr double kMaxOrderDeg = 90.0;
// The time series is held in memory: more samples than this is a mistyped interval.
constexpr double kMaxSamples = 1e6;
constexpr int kMaxDepth = 32;  // nesting; a case file needs 3 levels

std::string number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

// ---------------------------------------------------------------------------------------
// The rudder order history, from a CSV file or a case file's table, with the same checks.

struct RudderHistory {
  std::vector<double> time_s, angle_rad;
};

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
    if (!(std::abs(angle_deg[i]) <= kMaxOrderDeg))
      throw InputError(source, where_angle(i), "a rudder order with |angle| <= 90 deg",
                       number_text(angle_deg[i]));
    h.time_s.push_back(time_s[i]);
    h.angle_rad.push_back(angle_deg[i] * kDeg);
  }
  return h;
}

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

// ---------------------------------------------------------------------------------------
// JSON: a syntax pass that reports the line and column of an error and rejects a key given
// twice (nlohmann's DOM would silently keep the last), then a schema pass that knows the
// JSON pointer of every value.

std::string show(const Json& value) {
  std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  if (text.size() > 80) text = text.substr(0, 77) + "...";
  return text;
}

std::string line_and_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return out;
}

class SyntaxCheck : public nlohmann::json_sax<Json> {
 public:
  SyntaxCheck(std::string_view text, const std::string& source) : text_(text), source_(source) {}
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& key) override {
    Frame& f = frames_.back();
    f.current = pointer_token(key);
    if (!f.keys.insert(key).second)
      throw InputError(source_, pointer() + "/" + f.current, "each key once in an object",
                       show(Json(key)) + " a second time");
    return true;
  }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& error) override {
    // nlohmann's message repeats the position; keep what went wrong.
    std::string what = error.what();
    if (const auto colon = what.rfind(": "); colon != std::string::npos)
      what = what.substr(colon + 2);
    throw InputError(source_, line_and_column(text_, position > 0 ? position - 1 : 0), "valid JSON",
                     what);
  }

 private:
  struct Frame {
    bool array = false;
    std::string token, current;
    int next_index = 0;
    std::set<std::string> keys;
  };
  std::string pointer() const {
    std::string p;
    for (std::size_t i = 1; i < frames_.size(); ++i) p += "/" + frames_[i].token;
    return p;
  }
  std::string child_token() {
    if (frames_.empty()) return "";
    Frame& f = frames_.back();
    return f.array ? std::to_string(f.next_index++) : f.current;
  }
  bool value() {
    child_token();
    return true;
  }
  bool open(bool array) {
    Frame f;
    f.array = array;
    f.token = child_token();
    if (int(frames_.size()) >= kMaxDepth)
      throw InputError(source_, pointer(), "objects and arrays nested at most 32 deep",
                       "deeper nesting");
    frames_.push_back(std::move(f));
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }
  std::string_view text_;
  const std::string& source_;
  std::vector<Frame> frames_;
};

Json parse_json_file(const std::string& path) {
  const std::string text = read_file(path);
  SyntaxCheck check(text, path);
  Json::sax_parse(text, &check);
  return Json::parse(text);
}

// A value of the case file that knows where it is.
class Node {
 public:
  Node(const Json& json, std::string pointer, const std::string& source)
      : json_(&json), pointer_(std::move(pointer)), source_(&source) {}

  const std::string& pointer() const { return pointer_; }
  [[noreturn]] void fail(const std::string& expected) const {
    throw InputError(*source_, pointer_, expected, show(*json_));
  }
  double number(const std::string& expected) const {
    if (!json_->is_number() || !std::isfinite(json_->get<double>())) fail(expected);
    return json_->get<double>();
  }
  double positive(const std::string& expected) const {
    const double v = number(expected);
    if (!(v > 0.0)) fail(expected);
    return v;
  }
  double non_negative(const std::string& expected) const {
    const double v = number(expected);
    if (!(v >= 0.0)) fail(expected);
    return v;
  }
  // |v| in (0, limit]: a rudder or check angle with its sign.
  double signed_angle(double limit, const std::string& expected) const {
    const double v = number(expected);
    if (!(v != 0.0 && std::abs(v) <= limit)) fail(expected);
    return v;
  }
  std::string non_empty_string(const std::string& expected) const {
    if (!json_->is_string() || json_->get<std::string>().empty()) fail(expected);
    return json_->get<std::string>();
  }
  std::vector<Node> array(const std::string& expected) const {
    if (!json_->is_array()) fail(expected);
    std::vector<Node> out;
    for (std::size_t i = 0; i < json_->size(); ++i)
      out.emplace_back((*json_)[i], pointer_ + "/" + std::to_string(i), *source_);
    return out;
  }
  std::vector<double> numbers(const std::string& element) const {
    std::vector<double> out;
    for (const Node& n : array("an array of numbers (" + element + ")"))
      out.push_back(n.number(element));
    return out;
  }
  // Requires an object whose keys are all in `keys`, so a misspelt key is named as such.
  const Node& object(std::initializer_list<const char*> keys) const {
    std::string list;
    for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
    if (!json_->is_object()) fail("an object with the keys " + list);
    for (const auto& item : json_->items()) {
      if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return item.key() == k; }))
        throw InputError(*source_, pointer_ + "/" + pointer_token(item.key()),
                         "one of the keys " + list, "the unknown key " + show(Json(item.key())));
    }
    return *this;
  }
  bool has(const char* key) const { return json_->contains(key); }
  bool is_string() const { return json_->is_string(); }
  Node operator[](const char* key) const {
    if (!has(key))
      throw InputError(*source_, pointer_ + "/" + key,
                       "the required key \"" + std::string(key) + "\"", "no such key");
    return Node(json_->at(key), pointer_ + "/" + key, *source_);
  }
  std::optional<Node> optional(const char* key) const {
    if (!has(key)) return std::nullopt;
    return (*this)[key];
  }

 private:
  const Json* json_;
  std::string pointer_;
  const std::string* source_;
};

// ---------------------------------------------------------------------------------------
// The case file (docs/case-file.md).

struct CaseFile {
  std::string path, ship_path;  // ship_path resolved against the case file's folder
  double speed_m_s = 0, heading_rad = 0;
  std::optional<double> propeller_rps;
  enum class Rudder { kCsv, kTable, kTurning, kZigzag } rudder = Rudder::kTable;
  std::string rudder_csv;                              // resolved
  RudderHistory history;                               // csv, table
  double angle_rad = 0, check_rad = 0, execute_s = 0;  // turning, zigzag
  double duration_s = 0, output_interval_s = 0.5;
  IntegratorOptions integrator;
};

const char* rudder_name(CaseFile::Rudder r) {
  switch (r) {
    case CaseFile::Rudder::kCsv:
      return "csv";
    case CaseFile::Rudder::kTable:
      return "table";
    case CaseFile::Rudder::kTurning:
      return "turning";
    case CaseFile::Rudder::kZigzag:
      return "zigzag";
  }
  return "";
}

std::string resolve(const std::string& case_path, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(case_path).parent_path() / p).lexically_normal().string();
}

void read_initial(const Node& initial, CaseFile& c) {
  initial.object({"speed_m_s", "speed_kn", "heading_deg", "propeller_rps"});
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

void read_rudder(const Node& rudder, CaseFile& c) {
  rudder.object({"csv", "table", "turning", "zigzag"});
  const int forms =
      int(rudder.has("csv")) + rudder.has("table") + rudder.has("turning") + rudder.has("zigzag");
  if (forms != 1)
    throw InputError(c.path, rudder.pointer(),
                     "exactly one of \"csv\", \"table\", \"turning\", \"zigzag\"",
                     std::to_string(forms) + " of them");
  const std::string angle_expected =
      "a non-zero rudder angle in deg, |angle| <= 90 (positive turns to starboard)";
  if (auto csv = rudder.optional("csv")) {
    c.rudder = CaseFile::Rudder::kCsv;
    c.rudder_csv = resolve(
        c.path,
        csv->non_empty_string("a CSV file name (time_s,rudder_deg), relative to the case file"));
    c.history = read_rudder_csv(c.rudder_csv);
  } else if (auto table = rudder.optional("table")) {
    c.rudder = CaseFile::Rudder::kTable;
    table->object({"time_s", "angle_deg"});
    const Node t = (*table)["time_s"], a = (*table)["angle_deg"];
    const std::vector<double> times = t.numbers("a time in s"),
                              angles = a.numbers("a rudder order in deg");
    if (times.size() != angles.size())
      throw InputError(c.path, a.pointer(), std::to_string(times.size()) + " angles, one per time",
                       std::to_string(angles.size()));
    auto at = [](const Node& n) {
      return Locate([p = n.pointer()](std::size_t i) { return p + "/" + std::to_string(i); });
    };
    c.history = checked_history(c.path, times, angles, at(t), at(a), t.pointer());
  } else if (auto turning = rudder.optional("turning")) {
    c.rudder = CaseFile::Rudder::kTurning;
    turning->object({"angle_deg", "execute_s"});
    c.angle_rad = (*turning)["angle_deg"].signed_angle(kMaxOrderDeg, angle_expected) * kDeg;
    c.execute_s = (*turning)["execute_s"].non_negative("an execute time >= 0 s");
  } else {
    const Node z = *rudder.optional("zigzag");
    c.rudder = CaseFile::Rudder::kZigzag;
    z.object({"angle_deg", "check_deg", "execute_s"});
    c.angle_rad =
        z["angle_deg"].signed_angle(kMaxOrderDeg, angle_expected + ", the first order") * kDeg;
    const double check = z["check_deg"].number("a heading check angle in (0, 180) deg");
    if (!(check > 0.0 && check < 180.0))
      z["check_deg"].fail("a heading check angle in (0, 180) deg");
    c.check_rad = check * kDeg;
    c.execute_s = z["execute_s"].non_negative("an execute time >= 0 s");
  }
}

void read_integrator(const Node& n, CaseFile& c) {
  n.object({"method", "time_step_s", "relative_tolerance", "absolute_tolerance", "max_step_s"});
  if (auto m = n.optional("method")) {
    c.integrator.method = m->non_empty_string("\"rk4\" or \"dopri5\"");
    if (c.integrator.method != "rk4" && c.integrator.method != "dopri5")
      m->fail("\"rk4\" or \"dopri5\"");
  }
  if (auto h = n.optional("time_step_s"))
    c.integrator.time_step_s =
        h->positive("a positive step in s (rk4: the step; dopri5: the first step)");
  // Tolerances mean nothing to a fixed step: reject them rather than ignore them.
  for (const char* key : {"relative_tolerance", "absolute_tolerance", "max_step_s"}) {
    const auto v = n.optional(key);
    if (!v) continue;
    if (c.integrator.method != "dopri5")
      v->fail("no \"" + std::string(key) + "\" with the fixed-step method rk4");
    const double x = v->positive(std::string("a positive ") +
                                 (std::string(key) == "max_step_s" ? "step in s" : "tolerance"));
    if (std::string(key) == "relative_tolerance") c.integrator.relative_tolerance = x;
    if (std::string(key) == "absolute_tolerance") c.integrator.absolute_tolerance = x;
    if (std::string(key) == "max_step_s") c.integrator.max_step_s = x;
  }
}

CaseFile read_case(const std::string& path, const Json& json) {
  CaseFile c;
  c.path = path;
  c.integrator.time_step_s = CommonOptions{}.time_step_s;  // the same default as the flags
  const Node root(json, "", path);
  root.object(
      {"notes", "ship", "initial", "rudder", "duration_s", "integrator", "output_interval_s"});
  // Notes are for people (JSON has no comments): checked for type, otherwise unused.
  if (auto notes = root.optional("notes"); notes && !notes->is_string())
    for (const Node& line : notes->array("a string or an array of strings"))
      line.non_empty_string("a line of text");
  c.ship_path =
      resolve(path, root["ship"].non_empty_string("a ship file name, relative to the case file"));
  read_initial(root["initial"], c);
  read_rudder(root["rudder"], c);
  const bool step_programme =
      c.rudder == CaseFile::Rudder::kTurning || c.rudder == CaseFile::Rudder::kZigzag;
  if (auto d = root.optional("duration_s")) {
    c.duration_s = d->positive("a positive duration in s, from t = 0");
    if (step_programme && !(c.duration_s > c.execute_s))
      d->fail("a duration after the execute time (" + number_text(c.execute_s) + " s)");
  } else if (step_programme) {
    throw InputError(path, "/duration_s",
                     "the required key \"duration_s\" with a turning or zigzag", "no such key");
  } else {
    c.duration_s = c.history.time_s.back();
  }
  if (auto i = root.optional("integrator")) read_integrator(*i, c);
  if (auto o = root.optional("output_interval_s"))
    c.output_interval_s = o->positive("a positive interval in s");
  if (c.duration_s / c.output_interval_s > kMaxSamples)
    root["output_interval_s"].fail("at most 1e6 output samples over " + number_text(c.duration_s) +
                                   " s");
  return c;
}

// A case file has at least one of its own top-level keys; a ship file has none of them.
bool is_case_file(const Json& json) {
  return json.is_object() &&
         (json.contains("ship") || json.contains("initial") || json.contains("rudder"));
}

// ---------------------------------------------------------------------------------------
// Running and reporting.

struct Outcome {
  std::string ship_file, case_file, rudder_kind;
  std::optional<TurningMeasures> turning;
  std::optional<ZigzagMeasures> zigzag;
};

Json optional_json(const std::optional<double>& v, double scale = 1.0) {
  return v ? Json(*v * scale) : Json(nullptr);
}

std::string shown(const std::optional<double>& v, double scale, const std::string& unit) {
  if (!v) return "not reached";
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << *v * scale << " " << unit;
  return s.str();
}

void report(const Ship& ship, const ManoeuvreSetup& setup, const ManoeuvreRun& run,
            const Outcome& what, const std::string& out_dir, bool json) {
  const SimulationRecord& last = run.result.records.back();
  const auto& x = last.state;
  const std::string csv = out_dir + "/timeseries.csv";
  if (json) {
    Json j = {{"ship", ship.name},
              {"ship_file", what.ship_file},
              {"case_file", what.case_file.empty() ? Json(nullptr) : Json(what.case_file)},
              {"rudder", what.rudder_kind},
              {"approach_speed_m_s", setup.approach_speed_m_s},
              {"propeller_rps", run.propeller_rps},
              {"propeller_rps_solved", run.propeller_rps_solved},
              {"integrator", setup.integrator.method},
              {"duration_s", last.time_s},
              {"samples", run.result.records.size()},
              {"steps", run.result.steps},
              {"rejected_steps", run.result.rejected_steps},
              {"rhs_evaluations", run.result.rhs_evaluations},
              {"timeseries_csv", csv},
              {"final",
               {{"time_s", last.time_s},
                {"x_m", x(kX)},
                {"y_m", x(kY)},
                {"heading_deg", x(kYaw) / kDeg},
                {"u_m_s", x(kU)},
                {"v_m_s", x(kV)},
                {"r_deg_s", x(kR) / kDeg},
                {"roll_deg", x(kRoll) / kDeg},
                {"rudder_deg", x(kRudder) / kDeg}}}};
    if (what.turning) {
      const TurningMeasures& m = *what.turning;
      j["turning"] = {{"advance_m", optional_json(m.advance_m)},
                      {"transfer_m", optional_json(m.transfer_m)},
                      {"tactical_diameter_m", optional_json(m.tactical_diameter_m)},
                      {"steady_turning_diameter_m", optional_json(m.steady_diameter_m)},
                      {"steady_heel_deg", optional_json(m.steady_heel_rad, 1 / kDeg)},
                      {"warnings", m.warnings}};
    }
    if (what.zigzag) {
      const ZigzagMeasures& m = *what.zigzag;
      j["zigzag"] = {{"first_overshoot_deg", optional_json(m.first_overshoot_rad, 1 / kDeg)},
                     {"second_overshoot_deg", optional_json(m.second_overshoot_rad, 1 / kDeg)},
                     {"warnings", m.warnings}};
    }
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "Simulated " << ship.name << " (" << what.rudder_kind << " rudder orders) for "
            << last.time_s << " s at " << setup.approach_speed_m_s << " m/s, propeller "
            << std::setprecision(4) << run.propeller_rps << " rps"
            << (ship.propellers.empty()    ? " (no propeller)"
                : run.propeller_rps_solved ? " (self-propulsion)"
                                           : "")
            << ", " << setup.integrator.method << ": " << run.result.steps << " steps, "
            << run.result.records.size() << " samples\n"
            << std::setprecision(6) << "  final: x = " << x(kX) << " m, y = " << x(kY)
            << " m, heading = " << x(kYaw) / kDeg << " deg, u = " << x(kU) << " m/s, v = " << x(kV)
            << " m/s, roll = " << x(kRoll) / kDeg << " deg\n";
  if (what.turning) {
    const auto& m = *what.turning;
    std::cout << "  advance " << shown(m.advance_m, 1, "m") << ", tactical diameter "
              << shown(m.tactical_diameter_m, 1, "m") << ", steady turning diameter "
              << shown(m.steady_diameter_m, 1, "m") << "\n";
    for (const auto& w : m.warnings) std::cout << "  warning: " << w << "\n";
  }
  if (what.zigzag) {
    const auto& m = *what.zigzag;
    std::cout << "  first overshoot " << shown(m.first_overshoot_rad, 1 / kDeg, "deg")
              << ", second overshoot " << shown(m.second_overshoot_rad, 1 / kDeg, "deg") << "\n";
    for (const auto& w : m.warnings) std::cout << "  warning: " << w << "\n";
  }
  std::cout << "  wrote " << csv << "\n";
}

int run_case(const std::string& path, const Json& json, const std::string& out_dir, bool as_json) {
  const CaseFile c = read_case(path, json);
  const Ship ship = load_ship(c.ship_path);
  const SimulationModel model = build_simulation_model(ship);
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = c.speed_m_s;
  setup.propeller_rps = c.propeller_rps;
  setup.initial_heading_rad = c.heading_rad;
  setup.output_interval_s = c.output_interval_s;
  setup.integrator = c.integrator;
  Outcome what{c.ship_path, c.path, rudder_name(c.rudder), {}, {}};
  ManoeuvreRun run;
  switch (c.rudder) {
    case CaseFile::Rudder::kCsv:
    case CaseFile::Rudder::kTable:
      setup.duration_s = c.duration_s;
      run =
          run_rudder_history(model, model.parameters, setup, c.history.time_s, c.history.angle_rad);
      break;
    case CaseFile::Rudder::kTurning:
    case CaseFile::Rudder::kZigzag:
      // The case's times run from t = 0; the manoeuvre's duration is counted from the execute.
      setup.approach_time_s = c.execute_s;
      setup.duration_s = c.duration_s - c.execute_s;
      run = c.rudder == CaseFile::Rudder::kTurning
                ? run_turning(model, model.parameters, setup, c.angle_rad)
                : run_zigzag(model, model.parameters, setup, c.angle_rad, c.check_rad);
      break;
  }
  require_completed(run);
  if (c.rudder == CaseFile::Rudder::kTurning)
    what.turning = turning_measures(track_samples(run.result), run.execute_time_s, c.path);
  if (c.rudder == CaseFile::Rudder::kZigzag)
    what.zigzag = zigzag_measures(track_samples(run.result), run.execute_time_s,
                                  std::abs(c.angle_rad), c.check_rad, c.path);
  write_timeseries(out_dir, model, run);
  report(ship, setup, run, what, out_dir, as_json);
  return 0;
}

}  // namespace

void register_simulate_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  auto* sub = app.add_subcommand(
      "simulate",
      "Time-domain run under a rudder order history (ship file and flags, or a case file)");
  auto o = std::make_shared<CommonOptions>();
  auto rudder_csv = std::make_shared<std::string>();
  add_common(
      sub, *o, false, "FILE",
      "Ship file (JSON), or a case file (JSON with a top-level \"ship\"; docs/case-file.md)");
  sub->get_option("--duration-s")
      ->description("Duration from t = 0 [s] (default: the last time of the rudder CSV)");
  sub->get_option("--out")->required();
  sub->add_option(
      "--rudder-csv", *rudder_csv,
      "Rudder orders to the steering gear: CSV time_s,rudder_deg, times strictly increasing");
  // Flags that a case file sets itself; with one they would be ambiguous.
  const std::vector<std::string> run_flags = {
      "--speed-kn",    "--speed-m-s",           "--propeller-rps",
      "--duration-s",  "--initial-heading-deg", "--output-interval-s",
      "--time-step-s", "--integrator",          "--rudder-csv"};
  actions.emplace_back(sub, [=]() {
    const Json json = parse_json_file(o->ship_path);
    if (is_case_file(json)) {
      for (const std::string& flag : run_flags)
        if (sub->get_option(flag)->count() > 0)
          throw InputError("command line", flag,
                           "only --out and --json with a case file (it sets the run)",
                           flag + " as well");
      return run_case(o->ship_path, json, o->out_dir, o->json);
    }
    if (o->speed_kn.has_value() == o->speed_m_s.has_value())
      throw InputError("command line", "--speed-kn", "--speed-kn or --speed-m-s with a ship file",
                       "neither");
    if (rudder_csv->empty())
      throw InputError("command line", "--rudder-csv",
                       "a rudder CSV (time_s,rudder_deg) with a ship file", "none");
    const RudderHistory h = read_rudder_csv(*rudder_csv);
    const ManoeuvreSetup setup = setup_from(*o, h.time_s.back());
    if (setup.duration_s / setup.output_interval_s > kMaxSamples)
      throw InputError("command line", "--output-interval-s", "at most 1e6 output samples",
                       number_text(setup.duration_s / setup.output_interval_s));
    const Ship ship = load_ship(o->ship_path);
    const SimulationModel model = build_simulation_model(ship);
    const ManoeuvreRun run =
        run_rudder_history(model, model.parameters, setup, h.time_s, h.angle_rad);
    require_completed(run);
    write_outputs(*o, model, run);
    report(ship, setup, run, Outcome{o->ship_path, "", "csv", {}, {}}, o->out_dir, o->json);
    return 0;
  });
}

}  // namespace dissel::cli
