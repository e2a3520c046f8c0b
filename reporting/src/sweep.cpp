#include "dissel/report/sweep.h"
#include "dissel/core/units.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "dissel/core/content_hash.h"
#include "dissel/core/error.h"
#include "dissel/dynamics/model.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/json_reader.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/measures.h"
#include "dissel/manoeuvres/results_json.h"
#include "dissel/report/report.h"

namespace dissel {
namespace {

namespace fs = std::filesystem;
using OrderedJson = nlohmann::ordered_json;

constexpr double kDegree = std::numbers::pi / 180.0;
// The longest run after the execute, as the program's manoeuvre commands take it: a day.
constexpr double kMaxDurationS = 86400.0;

// The manoeuvre settings a sweep may fix in "settings" or vary along an axis.
constexpr const char* kCaseSettings[] = {"speed_kn", "speed_m_s", "rudder_deg", "check_deg", "propeller_rps"};
constexpr const char* kSettingsKeys[] = {"speed_kn",   "speed_m_s",         "rudder_deg",  "check_deg",
                                         "propeller_rps", "duration_s",     "output_interval_s",
                                         "time_step_s", "integrator",       "tolerance"};

bool is_case_setting(const std::string& name) {
  return std::find_if(std::begin(kCaseSettings), std::end(kCaseSettings),
                      [&](const char* s) { return name == s; }) != std::end(kCaseSettings);
}

// A case setting's value, checked: what it must be, in the user's words.
double case_setting_value(const JsonValue& v, const std::string& name) {
  if (name == "speed_kn") return v.positive("a positive approach speed in kn");
  if (name == "speed_m_s") return v.positive("a positive approach speed in m/s");
  if (name == "propeller_rps") return v.positive("a positive propeller rate in 1/s");
  if (name == "check_deg") {
    const double c = v.number("a non-zero check angle in deg (the heading change that reverses the rudder)");
    if (c == 0.0) v.fail("a non-zero check angle in deg (the heading change that reverses the rudder)");
    return c;
  }
  return v.number("a rudder angle in deg, positive turns to starboard");
}

// A value of the tables: numbers as JSON writes them (the shortest text that reads back
// the same double), strings quoted where CSV needs it, null empty.
std::string csv_field(const nlohmann::json& v) {
  if (v.is_null()) return "";
  std::string text = v.is_string() ? v.get<std::string>() : v.dump();
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// The axes of a case as "name value, name value".
std::string case_label(const SweepPlan& plan, const SweepCase& c) {
  std::string s;
  for (std::size_t a = 0; a < plan.axes.size(); ++a)
    s += (a ? ", " : "") + plan.axes[a].name + " " + plan.axes[a].values[c.value_index[a]].dump();
  return s;
}

OrderedJson case_axes_json(const SweepPlan& plan, const SweepCase& c) {
  OrderedJson j = OrderedJson::object();
  for (std::size_t a = 0; a < plan.axes.size(); ++a)
    j[plan.axes[a].name] = OrderedJson::parse(plan.axes[a].values[c.value_index[a]].dump());
  return j;
}

// The hull file's bytes as a hash (the key of a stored case follows the hull file's content,
// not its name); "" for a generated hull.
std::string hull_file_hash(const Ship& ship, std::map<std::string, std::string>& known) {
  if (ship.hull_source.kind != HullSource::Kind::kStl && ship.hull_source.kind != HullSource::Kind::kOffsets)
    return "";
  auto [it, fresh] = known.try_emplace(ship.hull_source.path);
  if (fresh) it->second = hash_hex(read_file(ship.hull_source.path));
  return it->second;
}

// The result JSON of a case (turning_result_json or zigzag_result_json); throws for a run
// that did not finish.
nlohmann::json run_case(const SweepPlan& plan, const SweepCase& c, const SimulationModel& model) {
  ManoeuvreSetup setup = plan.setup;
  setup.approach_speed_m_s = c.approach_speed_m_s;
  setup.propeller_rps = c.propeller_rps;
  const Ship& ship = plan.ships[c.ship_variant];
  const std::string source = plan.source + " case " + std::to_string(c.index);
  if (plan.manoeuvre == "turning") {
    const ManoeuvreRun run = run_turning(model, model.parameters, setup, c.rudder_deg * kDegree);
    if (!run.result.completed) throw std::runtime_error(run.result.message);
    const TurningMeasures m = turning_measures(track_samples(run.result), run.execute_time_s, source);
    return turning_result_json(ship, c.rudder_deg, setup, run, m);
  }
  const ManoeuvreRun run = run_zigzag(model, model.parameters, setup, c.rudder_deg * kDegree, c.check_deg * kDegree);
  if (!run.result.completed) throw std::runtime_error(run.result.message);
  const ZigzagMeasures m = zigzag_measures(track_samples(run.result), run.execute_time_s,
                                           std::abs(c.rudder_deg) * kDegree, std::abs(c.check_deg) * kDegree, source);
  return zigzag_result_json(ship, c.rudder_deg, c.check_deg, setup, run, m);
}

// A report sweep's case: the campaign run on the case's ship into its own folder; its result
// is the report's report.json. Throws where the report cannot be made.
nlohmann::json run_report_case(const SweepPlan& plan, const SweepCase& c, const std::string& out_dir) {
  report::RunOptions o;
  o.out_dir = sweep_report_path(out_dir, c.index);
  o.out_source = plan.source;
  o.out_field = "case " + std::to_string(c.index);
  o.command_line = "dissel sweep " + plan.source + " (case " + std::to_string(c.index) + ")";
  o.pdf = false;
  o.ship_patches = {plan.ship_patches[c.ship_variant], "the sweep " + plan.source + " (case " + std::to_string(c.index) + ")"};
  return report::run_report(*plan.campaign, o).report;
}

// An output of a stored result: a key of a manoeuvre's JSON, or a report's JSON pointer
// (null where that report has no such value).
nlohmann::json output_value(const SweepPlan& plan, const nlohmann::json& result, const std::string& key) {
  if (plan.manoeuvre != "report") return result.at(key);
  const nlohmann::json::json_pointer p(key);
  return result.contains(p) ? result.at(p) : nlohmann::json();
}

// The simulation models of the ships, built on first use by the thread that asks first (the
// others wait for it), and dropped once the cases are handed out past their ship: cases come
// grouped by ship (SweepPlan::dispatch_order), and a case still running holds its own
// reference.
class Models {
 public:
  explicit Models(const SweepPlan& plan) : plan_(plan), slots_(plan.ships.size()) {}

  std::shared_ptr<const SimulationModel> get(std::size_t variant) {
    std::shared_future<std::shared_ptr<const SimulationModel>> future;
    std::promise<std::shared_ptr<const SimulationModel>> promise;
    bool build = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t w = 0; w < variant; ++w) slots_[w] = {};
      if (!slots_[variant].valid()) {
        slots_[variant] = promise.get_future().share();
        build = true;
      }
      future = slots_[variant];
    }
    if (build) {
      try {
        promise.set_value(std::make_shared<const SimulationModel>(build_simulation_model(plan_.ships[variant])));
      } catch (...) {
        promise.set_exception(std::current_exception());
      }
    }
    return future.get();
  }

 private:
  const SweepPlan& plan_;
  std::mutex mutex_;
  std::vector<std::shared_future<std::shared_ptr<const SimulationModel>>> slots_;
};

}  // namespace

std::vector<std::string> sweep_output_keys(const std::string& manoeuvre) {
  Ship ship;
  ship.particulars.length_pp_m = 1.0;
  const nlohmann::json j = manoeuvre == "turning"
                               ? turning_result_json(ship, 0.0, ManoeuvreSetup{}, ManoeuvreRun{}, TurningMeasures{})
                               : zigzag_result_json(ship, 0.0, 1.0, ManoeuvreSetup{}, ManoeuvreRun{}, ZigzagMeasures{});
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items())
    if (!v.is_structured() && k != "ship") keys.push_back(k);
  return keys;
}

SweepPlan read_sweep(const std::string& path) {
  const std::string text = read_file(path);
  const JsonDocument doc(text, path);
  const JsonObject top = doc.root().object({"ship", "campaign", "manoeuvre", "settings", "axes", "outputs", "notes"});
  SweepPlan plan;
  plan.source = path;
  if (auto notes = top.optional("notes"))
    for (const JsonValue& n : notes->array("an array of strings")) n.string("a string");

  // The base ship, resolved against the sweep file's folder, read and checked whole; for a
  // report campaign, the campaign (read and checked whole) names it.
  plan.manoeuvre = top["manoeuvre"].choice({"turning", "zigzag", "report"});
  const bool is_report = plan.manoeuvre == "report";
  auto relative_to_sweep = [&](const fs::path& rel) {
    return (rel.is_absolute() ? rel : fs::path(path).parent_path() / rel).lexically_normal().string();
  };
  if (is_report) {
    if (auto v = top.optional("ship")) v->fail("no ship for a report campaign (the campaign names its ship)", "a ship");
    if (auto v = top.optional("settings"))
      v->fail("no settings for a report campaign (the campaign holds its own)", "settings");
    plan.campaign = report::load_report_campaign(
        relative_to_sweep(top["campaign"].non_empty_string("the report campaign's path, relative to the sweep file's folder")));
    report::require_report_tools();
    plan.ship_path = report::report_ship_file(*plan.campaign);
  } else {
    if (auto v = top.optional("campaign")) v->fail("a campaign only with \"manoeuvre\": \"report\"", "a campaign");
    plan.ship_path = relative_to_sweep(top["ship"].non_empty_string("the ship file's path, relative to the sweep file's folder"));
  }
  const std::string ship_text = read_file(plan.ship_path);
  const JsonDocument ship_doc(ship_text, plan.ship_path);
  const Ship base = load_ship(plan.ship_path);

  // Settings common to every case.
  std::map<std::string, JsonValue> fixed;  // case settings given once
  plan.setup.duration_s = plan.manoeuvre == "turning" ? 600.0 : 300.0;
  plan.setup.output_interval_s = 0.5;
  plan.setup.integrator.method = Integrator::kDopri5;
  plan.setup.integrator.time_step_s = 0.05;
  if (auto settings = top.optional("settings")) {
    const JsonObject s = settings->object(kSettingsKeys);
    for (const char* k : kCaseSettings)
      if (auto v = s.optional(k)) {
        case_setting_value(*v, k);
        fixed.emplace(k, *v);
      }
    if (auto v = s.optional("duration_s"))
      plan.setup.duration_s = v->in_range(0.0, kMaxDurationS, "a positive duration after the execute in s, at most a day");
    if (auto v = s.optional("output_interval_s")) plan.setup.output_interval_s = v->positive("a positive interval in s");
    if (auto v = s.optional("time_step_s")) plan.setup.integrator.time_step_s = v->positive("a positive step in s");
    if (auto v = s.optional("integrator")) plan.setup.integrator.method = choice_of<Integrator>(*v);
    if (auto v = s.optional("tolerance"))
      apply_tolerance(plan.setup.integrator, v->number("a tolerance"), path, v->pointer(),
                      "\"integrator\": \"" + name_of(plan.setup.integrator.method) + "\"", "\"integrator\": \"dopri5\"");
  }

  // The axes, in the file's order (the JSON reader keeps objects sorted, so the order is
  // read again from the text, which has passed the syntax checks).
  const JsonValue axes_value = top["axes"];
  if (!axes_value.json().is_object() || axes_value.json().empty())
    axes_value.fail("an object of at least one axis, each a name and its list of values");
  const OrderedJson ordered = OrderedJson::parse(text);
  for (const auto& item : ordered["axes"].items()) {
    const std::string name = item.key();
    const JsonValue v(doc, axes_value.json()[name], "/axes/" + json_pointer_token(name));
    SweepAxis axis;
    axis.name = name;
    axis.ship_pointer = !name.empty() && name[0] == '/';
    if (is_report && !axis.ship_pointer)
      v.fail("a JSON pointer into the ship file of the campaign (\"/rudders/0/area_m2\"): a report campaign sets its "
             "own speeds and rudder angles",
             "the axis \"" + name + "\"");
    if (!axis.ship_pointer && !is_case_setting(name))
      v.fail("an axis named speed_kn, speed_m_s, rudder_deg, check_deg, propeller_rps or a JSON pointer into the "
             "ship file (\"/rudders/0/area_m2\")",
             "the axis \"" + name + "\"");
    if (fixed.count(name))
      v.fail("each setting either in \"settings\" or in \"axes\"", "\"" + name + "\" in both");
    const std::vector<JsonValue> values = v.array("a non-empty array of values");
    if (values.empty()) v.fail("a non-empty array of values");
    for (const JsonValue& e : values) {
      if (!axis.ship_pointer) case_setting_value(e, name);
      axis.values.push_back(e.json());
    }
    if (axis.ship_pointer) {
      nlohmann::json::json_pointer pointer;
      try {
        pointer = nlohmann::json::json_pointer(name);
      } catch (const std::exception&) {
        v.fail("a JSON pointer into the ship file (RFC 6901: \"/key/0/key\")", "\"" + name + "\"");
      }
      const nlohmann::json& ship_json = ship_doc.json();
      const auto parent = pointer.parent_pointer();
      const bool parent_ok = ship_json.contains(parent) &&
                             (ship_json.at(parent).is_object() ||
                              (ship_json.at(parent).is_array() && ship_json.contains(pointer)));
      if (!parent_ok)
        v.fail("a pointer to a value of " + plan.ship_path + " (an existing value, or a new key of an existing object)",
               "\"" + name + "\"");
    }
    plan.axes.push_back(std::move(axis));
  }
  auto given = [&](const char* k) {
    return fixed.count(k) || std::any_of(plan.axes.begin(), plan.axes.end(), [&](const SweepAxis& a) { return a.name == k; });
  };
  if (!is_report && given("speed_kn") == given("speed_m_s"))
    throw InputError(path, "/axes", "the approach speed once: speed_kn or speed_m_s, in settings or axes",
                     given("speed_kn") ? "both" : "neither");
  if (!is_report && !given("rudder_deg")) throw InputError(path, "/axes", "rudder_deg in settings or axes", "neither");
  if (plan.manoeuvre == "zigzag" && !given("check_deg"))
    throw InputError(path, "/axes", "check_deg in settings or axes for a zigzag", "neither");
  if (plan.manoeuvre == "turning" && given("check_deg"))
    throw InputError(path, "/manoeuvre", "check_deg only for a zigzag", "turning");

  // The outputs.
  if (is_report) {
    const JsonValue o = top["outputs"];
    const std::string expected = "a non-empty array of JSON pointers into report.json (\"/summary/imo/overall\")";
    const std::vector<JsonValue> outputs = o.array(expected);
    if (outputs.empty()) o.fail(expected);
    for (const JsonValue& e : outputs) {
      const std::string k = e.string("a JSON pointer into report.json");
      try {
        if (k.empty()) throw std::invalid_argument("empty");
        (void)nlohmann::json::json_pointer(k);
      } catch (const std::exception&) {
        e.fail("a JSON pointer into report.json (RFC 6901: \"/summary/imo/overall\")");
      }
      if (std::find(plan.outputs.begin(), plan.outputs.end(), k) != plan.outputs.end()) e.fail("each output once");
      plan.outputs.push_back(k);
    }
  } else if (auto o = top.optional("outputs")) {
    const std::vector<std::string> known = sweep_output_keys(plan.manoeuvre);
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    const std::vector<JsonValue> outputs = o->array("a non-empty array of keys of the manoeuvre's result");
    if (outputs.empty()) o->fail("a non-empty array of keys of the manoeuvre's result");
    for (const JsonValue& e : outputs) {
      const std::string k = e.string("a key of the " + plan.manoeuvre + " result");
      if (std::find(known.begin(), known.end(), k) == known.end())
        e.fail("a key of the " + plan.manoeuvre + " result (" + list + ")");
      if (std::find(plan.outputs.begin(), plan.outputs.end(), k) != plan.outputs.end()) e.fail("each output once");
      plan.outputs.push_back(k);
    }
  } else {
    plan.outputs = sweep_output_keys(plan.manoeuvre);
  }

  // The ships: one per combination of the ship-file axes' values (the last axis fastest).
  std::vector<std::size_t> pointer_axes;
  std::size_t variants = 1, cases = 1;
  for (std::size_t a = 0; a < plan.axes.size(); ++a) {
    const std::size_t n = plan.axes[a].values.size();
    if (cases > kMaxSweepCases / n)
      throw InputError(path, "/axes", "at most " + std::to_string(kMaxSweepCases) + " cases (the product of the axes' lengths)",
                       "more");
    cases *= n;
    if (plan.axes[a].ship_pointer) {
      pointer_axes.push_back(a);
      variants *= n;
    }
  }
  std::vector<std::string> ship_texts(variants);
  std::map<std::string, std::string> hull_hashes;
  std::vector<std::string> ship_hashes(variants);
  const fs::path ship_dir = fs::path(plan.ship_path).parent_path();
  for (std::size_t v = 0; v < variants; ++v) {
    nlohmann::json patched = ship_doc.json();
    std::string assignments;
    std::size_t rest = v;
    std::vector<std::size_t> index(pointer_axes.size());
    std::vector<std::pair<std::string, nlohmann::json>> patches;
    for (std::size_t k = pointer_axes.size(); k-- > 0;) {
      index[k] = rest % plan.axes[pointer_axes[k]].values.size();
      rest /= plan.axes[pointer_axes[k]].values.size();
    }
    for (std::size_t k = 0; k < pointer_axes.size(); ++k) {
      const SweepAxis& axis = plan.axes[pointer_axes[k]];
      patched[nlohmann::json::json_pointer(axis.name)] = axis.values[index[k]];
      patches.emplace_back(axis.name, axis.values[index[k]]);
      assignments += (k ? ", " : "") + axis.name + " = " + axis.values[index[k]].dump();
    }
    ship_texts[v] = patched.dump();
    plan.ship_patches.push_back(std::move(patches));
    if (pointer_axes.empty()) {
      plan.ships.push_back(base);
    } else {
      const std::string label = plan.ship_path + " as the sweep " + path + " sets it (" + assignments + ")";
      const nlohmann::json no_hull;
      const bool same_hull = patched.value("hull", no_hull) == ship_doc.json().value("hull", no_hull);
      ShipParseOptions options;
      options.build_hull = !same_hull;
      Ship ship = parse_ship_text(ship_texts[v], label, ship_dir, options);
      if (same_hull) ship.hull = base.hull;
      plan.ships.push_back(std::move(ship));
    }
    ship_hashes[v] = hull_file_hash(plan.ships.back(), hull_hashes);
  }

  // The cases (the first axis slowest, the last fastest), each with its values checked
  // against its ship and its key.
  const std::string& program = program_identity();
  // A report campaign: every file it reads, by content (the hull's is in ship_hashes), and
  // every rudder order it gives within each ship's stop, as `dissel report` checks them.
  nlohmann::json campaign_hashes = nlohmann::json::array();
  if (is_report) {
    for (const std::string& file : report::report_input_files(*plan.campaign)) campaign_hashes.push_back(hash_hex(read_file(file)));
    const report::ReportCampaign& rc = *plan.campaign;
    for (const Ship& ship : plan.ships) try {
      for (const report::ReportManoeuvre& m : rc.manoeuvres) check_rudder_order(ship, m.rudder_deg, m.source, "rudder_deg (" + m.label + ")");
      if (rc.imo.enabled) check_rudder_order(ship, rc.imo.rudder_deg, rc.source, "/imo/rudder_deg");
      for (const report::ReportInverse& inv : rc.inverse) {
        if (inv.synthetic) check_rudder_order(ship, inv.synthetic_rudder_deg, rc.source, inv.pointer + "/synthetic/rudder_deg");
        if (inv.initial_rudder_deg) check_rudder_order(ship, *inv.initial_rudder_deg, rc.source, inv.pointer + "/initial_rudder_deg");
      }
    } catch (const InputError& e) {
      throw InputError(e.source() + " on the ship " + ship.source_file, e.location(), e.expected(), e.found());
    }
  }
  nlohmann::json setup_json = {{"approach_time_s", plan.setup.approach_time_s},
                               {"duration_s", plan.setup.duration_s},
                               {"output_interval_s", plan.setup.output_interval_s},
                               {"integrator", name_of(plan.setup.integrator.method)},
                               {"time_step_s", plan.setup.integrator.time_step_s},
                               {"relative_tolerance", plan.setup.integrator.relative_tolerance},
                               {"absolute_tolerance", plan.setup.integrator.absolute_tolerance},
                               {"max_step_s", plan.setup.integrator.max_step_s}};
  auto fixed_value = [&](const char* k) -> std::optional<double> {
    auto it = fixed.find(k);
    if (it == fixed.end()) return std::nullopt;
    return it->second.json().get<double>();
  };
  plan.cases.resize(cases);
  for (std::size_t i = 0; i < cases; ++i) {
    SweepCase& c = plan.cases[i];
    c.index = i;
    c.value_index.resize(plan.axes.size());
    std::size_t rest = i, variant = 0, radix = 1;
    for (std::size_t a = plan.axes.size(); a-- > 0;) {
      c.value_index[a] = rest % plan.axes[a].values.size();
      rest /= plan.axes[a].values.size();
    }
    for (std::size_t k = pointer_axes.size(); k-- > 0;) {
      variant += c.value_index[pointer_axes[k]] * radix;
      radix *= plan.axes[pointer_axes[k]].values.size();
    }
    c.ship_variant = variant;
    if (is_report) {
      if (!program.empty())
        c.key = hash_hex(nlohmann::json{{"program", program},
                                        {"manoeuvre", "report"},
                                        {"campaign_files", campaign_hashes},
                                        {"ship", ship_texts[variant]},
                                        {"hull_file", ship_hashes[variant]}}
                             .dump());
      continue;
    }
    std::optional<double> speed_kn = fixed_value("speed_kn"), speed_m_s = fixed_value("speed_m_s"),
                          rudder = fixed_value("rudder_deg"), check = fixed_value("check_deg"),
                          rps = fixed_value("propeller_rps");
    std::string rudder_where = "/settings/rudder_deg";
    for (std::size_t a = 0; a < plan.axes.size(); ++a) {
      const SweepAxis& axis = plan.axes[a];
      if (axis.ship_pointer) continue;
      const double value = axis.values[c.value_index[a]].get<double>();
      if (axis.name == "speed_kn") speed_kn = value;
      if (axis.name == "speed_m_s") speed_m_s = value;
      if (axis.name == "rudder_deg") {
        rudder = value;
        rudder_where = "/axes/rudder_deg/" + std::to_string(c.value_index[a]);
      }
      if (axis.name == "check_deg") check = value;
      if (axis.name == "propeller_rps") rps = value;
    }
    c.approach_speed_m_s = speed_m_s ? *speed_m_s : *speed_kn * kKnot;
    c.rudder_deg = *rudder;
    c.check_deg = check.value_or(0.0);
    c.propeller_rps = rps;
    check_rudder_order(plan.ships[variant], c.rudder_deg, path, rudder_where);
    if (!program.empty()) {
      const nlohmann::json key = {{"program", program},
                                  {"manoeuvre", plan.manoeuvre},
                                  {"setup", setup_json},
                                  {"ship", ship_texts[variant]},
                                  {"hull_file", ship_hashes[variant]},
                                  {"approach_speed_m_s", c.approach_speed_m_s},
                                  {"rudder_deg", c.rudder_deg},
                                  {"check_deg", c.check_deg},
                                  {"propeller_rps", c.propeller_rps ? nlohmann::json(*c.propeller_rps) : nlohmann::json()}};
      c.key = hash_hex(key.dump());
    }
  }
  plan.dispatch_order.resize(cases);
  for (std::size_t i = 0; i < cases; ++i) plan.dispatch_order[i] = i;
  std::stable_sort(plan.dispatch_order.begin(), plan.dispatch_order.end(),
                   [&](std::size_t a, std::size_t b) { return plan.cases[a].ship_variant < plan.cases[b].ship_variant; });
  return plan;
}

std::string sweep_case_path(const std::string& out_dir, std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%05zu.json", index);
  return (fs::path(out_dir) / "cases" / name).string();
}

std::string sweep_report_path(const std::string& out_dir, std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%05zu", index);
  return (fs::path(out_dir) / "reports" / name).string();
}

std::optional<nlohmann::json> read_sweep_case(const SweepPlan& plan, const std::string& out_dir, std::size_t index,
                                              std::string* why) {
  auto fail = [&](const std::string& reason) -> std::optional<nlohmann::json> {
    if (why) *why = reason;
    return std::nullopt;
  };
  const std::string file = sweep_case_path(out_dir, index);
  std::error_code ec;
  if (!fs::exists(file, ec)) return fail("");
  const SweepCase& c = plan.cases.at(index);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(file));
  } catch (const std::exception&) {
    return fail("not valid JSON");
  }
  if (!j.is_object() || j.value("case", nlohmann::json()) != nlohmann::json(index)) return fail("another case's file");
  if (c.key.empty() || j.value("sweep_key", nlohmann::json()) != nlohmann::json(c.key))
    return fail("made by another program, sweep, ship or hull file");
  const std::string status = j.value("status", std::string());
  if (status == "failed" && j.contains("error") && j["error"].is_string()) return j;
  if (status != "ok" || !j.contains("result") || !j["result"].is_object()) return fail("no result");
  if (plan.manoeuvre == "report") {
    // A report sweep's case also needs its report folder (a missing pointer is a null output).
    if (!fs::is_regular_file(fs::path(sweep_report_path(out_dir, index)) / "report.json", ec)) return fail("without its report folder");
  } else {
    for (const std::string& k : plan.outputs)
      if (!j["result"].contains(k)) return fail("no output " + k);
  }
  return j;
}

SweepCounts run_sweep_cases(const SweepPlan& plan, const std::string& out_dir, const SweepRunOptions& options) {
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "cases", ec);
  if (ec) throw InputError(out_dir, "", "a folder that can be created", ec.message());
  std::mutex mutex;  // the counter, the progress and the counts
  std::size_t local_next = 0;
  SweepCounts counts;
  std::exception_ptr error;
  std::atomic<bool> stop{false};
  Models models(plan);
  const std::size_t n = plan.cases.size();
  auto next = [&]() -> std::size_t {
    std::lock_guard<std::mutex> lock(mutex);
    if (stop) return n;
    return options.next ? options.next() : local_next++;
  };
  auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  auto worker = [&]() {
    try {
      for (std::size_t position = next(); position < n; position = next()) {
        const SweepCase& c = plan.cases[plan.dispatch_order[position]];
        const std::string head =
            "case " + std::to_string(c.index) + " of " + std::to_string(n) + " (" + case_label(plan, c) + "): ";
        std::string why;
        if (read_sweep_case(plan, out_dir, c.index, &why)) {
          std::lock_guard<std::mutex> lock(mutex);
          ++counts.reused;
          say(head + "stored, reused");
          continue;
        }
        const auto start = std::chrono::steady_clock::now();
        OrderedJson j = {{"case", c.index}, {"sweep_key", c.key}, {"axes", case_axes_json(plan, c)}};
        try {
          j["status"] = "ok";
          if (plan.manoeuvre == "report") {
            j["result"] = OrderedJson::parse(run_report_case(plan, c, out_dir).dump());
          } else {
            const std::shared_ptr<const SimulationModel> model = models.get(c.ship_variant);
            j["result"] = OrderedJson::parse(run_case(plan, c, *model).dump());
          }
        } catch (const std::exception& e) {
          j["status"] = "failed";
          j["error"] = e.what();
          j.erase("result");
        }
        write_file_atomic(sweep_case_path(out_dir, c.index), j.dump(2) + "\n");
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::lock_guard<std::mutex> lock(mutex);
        ++counts.computed;
        const bool failed = j["status"] == "failed";
        if (failed) ++counts.failed;
        char took[32];
        std::snprintf(took, sizeof took, "%.2f s", seconds);
        say(head + (failed ? "failed: " + j["error"].get<std::string>() : std::string("done")) + " in " + took +
            (why.empty() ? "" : " (the stored file was " + why + ")"));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(std::max<std::size_t>(n, 1))));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return counts;
}

SweepCounts write_sweep_tables(const SweepPlan& plan, const std::string& out_dir) {
  SweepCounts counts;
  std::ostringstream csv;
  csv << "# dissel sweep " << plan.source << ": "
      << (plan.campaign ? "the report campaign " + plan.campaign->source + " on " : plan.manoeuvre + " of ") << plan.ship_path << ", "
      << plan.cases.size() << " cases\n"
      << "# One row per case: its number (cases/NNNNN.json), the axes, the outputs, the status (ok or failed)\n"
      << "# and the message (the error of a failed case, the warnings of another). Units are in the names;\n"
      << "# a ship-file axis is named by its JSON pointer, in that file's units (docs/ship-file.md).\n"
      << "# Empty: not reached (a measure the run did not reach) or failed.\n";
  csv << "case";
  for (const SweepAxis& a : plan.axes) csv << "," << csv_field(a.name);
  for (const std::string& k : plan.outputs) csv << "," << k;
  csv << ",status,message\n";
  OrderedJson rows = OrderedJson::array();
  for (const SweepCase& c : plan.cases) {
    std::string why;
    const std::optional<nlohmann::json> stored = read_sweep_case(plan, out_dir, c.index, &why);
    if (!stored)
      throw std::runtime_error(sweep_case_path(out_dir, c.index) + ": " + (why.empty() ? "missing" : why) +
                               " after every case has run");
    const bool ok = (*stored)["status"] == "ok";
    if (!ok) ++counts.failed;
    const nlohmann::json warnings = ok ? stored->at("result").value("warnings", nlohmann::json::array()) : nlohmann::json();
    std::string message = ok ? std::string() : (*stored)["error"].get<std::string>();
    if (ok)
      for (const auto& w : warnings)
        message += (message.empty() ? "" : "; ") + (w.is_string() ? w.get<std::string>() : w.dump());
    csv << c.index;
    for (std::size_t a = 0; a < plan.axes.size(); ++a) csv << "," << csv_field(plan.axes[a].values[c.value_index[a]]);
    OrderedJson outputs = OrderedJson::object();
    for (const std::string& k : plan.outputs) {
      const nlohmann::json v = ok ? output_value(plan, stored->at("result"), k) : nlohmann::json();
      csv << "," << csv_field(v);
      outputs[k] = OrderedJson::parse(v.dump());
    }
    csv << "," << (ok ? "ok" : "failed") << "," << csv_field(message) << "\n";
    OrderedJson row = {{"case", c.index}, {"axes", case_axes_json(plan, c)}, {"status", ok ? "ok" : "failed"}};
    row["outputs"] = outputs;
    if (ok) row["warnings"] = OrderedJson::parse(warnings.dump());
    else row["error"] = message;
    row["file"] = fs::relative(sweep_case_path(out_dir, c.index), out_dir).string();
    if (plan.campaign) row["report"] = fs::relative(sweep_report_path(out_dir, c.index), out_dir).string() + "/report.html";
    rows.push_back(std::move(row));
  }
  OrderedJson axes = OrderedJson::array();
  for (const SweepAxis& a : plan.axes) {
    OrderedJson values = OrderedJson::array();
    for (const auto& v : a.values) values.push_back(OrderedJson::parse(v.dump()));
    axes.push_back({{"name", a.name}, {"ship_pointer", a.ship_pointer}, {"values", values}});
  }
  OrderedJson summary = {{"sweep", plan.source},
                         {"ship", plan.ship_path},
                         {"manoeuvre", plan.manoeuvre},
                         {"campaign", plan.campaign ? OrderedJson(plan.campaign->source) : OrderedJson()},
                         {"axes", axes},
                         {"outputs", plan.outputs},
                         {"cases_total", plan.cases.size()},
                         {"cases_ok", plan.cases.size() - counts.failed},
                         {"cases_failed", counts.failed},
                         {"table", "sweep.csv"},
                         {"cases", rows}};
  write_file_atomic((fs::path(out_dir) / "sweep.csv").string(), csv.str());
  write_file_atomic((fs::path(out_dir) / "sweep.json").string(), summary.dump(2) + "\n");
  return counts;
}

}  // namespace dissel
