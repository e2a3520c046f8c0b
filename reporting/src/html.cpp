#include "dissel/report/html.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "dissel/io/json_reader.h"

namespace dissel::report {
namespace {

using Json = nlohmann::json;

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

const char* kStyle = R"(
body{font-family:'DejaVu Sans',Arial,sans-serif;margin:0 auto;max-width:1300px;padding:0 1.5em 3em;color:#1a1a1a;line-height:1.4}
h1{border-bottom:3px solid #1f4e79;padding-bottom:.3em}h2{color:#1f4e79;border-bottom:1px solid #bbb;margin-top:2em}
h3{color:#333;margin-top:1.5em}table{border-collapse:collapse;margin:.6em 0 1em;font-size:.9em}
th,td{border:1px solid #ccc;padding:.25em .55em;text-align:right;vertical-align:top}th{background:#eef3f8}
td.t,th.t{text-align:left}tr:nth-child(even) td{background:#fafafa}
.pass{color:#11691c;font-weight:bold}.fail{color:#b00000;font-weight:bold}.na{color:#888}
.warn{background:#fff4d6;border-left:4px solid #e0a800;padding:.4em .8em;margin:.5em 0}
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:.85em;color:#555}
code{background:#f3f3f3;padding:0 .2em;word-break:break-all}nav a{margin-right:1em}
tr.na td{color:#888}td.na{background:#f2f2f2 !important}
@page{size:A4;margin:12mm 10mm}
@media print{body{max-width:none;padding:0;font-size:9pt}nav{display:none}h2{break-before:page}h2#summary{break-before:avoid}
table{font-size:7.5pt;max-width:100%}th,td{padding:.15em .3em;overflow-wrap:anywhere}tr,figure,.warn{break-inside:avoid}
figure img{max-height:24cm}}
)";

class Page {
 public:
  Page(const Json& report, const std::map<std::string, std::string>& images) : r_(report), images_(images) {}

  const Json& at(const std::string& ptr) const { return r_.at(Json::json_pointer(ptr)); }
  bool has(const std::string& ptr) const { return r_.contains(Json::json_pointer(ptr)); }

  // A number (or null, shown as a dash) with its pointer.
  std::string num(const std::string& ptr) const {
    const Json& v = at(ptr);
    if (v.is_null()) return "<span class=\"na\" data-key=\"" + escape(ptr) + "\">—</span>";
    if (!v.is_number()) throw std::logic_error("report: " + ptr + " is not a number");
    return "<span class=\"num\" data-key=\"" + escape(ptr) + "\">" + report_number(v.get<double>()) + "</span>";
  }
  // A string from the report with its pointer.
  std::string str(const std::string& ptr) const {
    const Json& v = at(ptr);
    if (v.is_null()) return "<span class=\"na\" data-key=\"" + escape(ptr) + "\">—</span>";
    if (!v.is_string()) throw std::logic_error("report: " + ptr + " is not a string");
    return "<span data-key=\"" + escape(ptr) + "\">" + escape(v.get<std::string>()) + "</span>";
  }
  std::string pass(const std::string& ptr) const {
    const Json& v = at(ptr);
    const std::string s = v.get<std::string>();
    const char* cls = s == "pass" ? "pass" : s == "fail" ? "fail" : "na";
    return "<span class=\"" + std::string(cls) + "\" data-key=\"" + escape(ptr) + "\">" + escape(s) + "</span>";
  }
  std::string figure(const std::string& ptr, const std::string& alt) const {
    const Json& v = at(ptr);
    if (v.is_null()) return "<p class=\"na\">No plot.</p>";
    const std::string rel = v.get<std::string>();
    const auto it = images_.find(rel);
    if (it == images_.end()) throw std::logic_error("report: no image for " + rel);
    return "<figure><img alt=\"" + escape(alt) + "\" src=\"data:image/png;base64," + base64(it->second) +
           "\"><figcaption>File " + str(ptr) + "</figcaption></figure>\n";
  }

 private:
  const Json& r_;
  const std::map<std::string, std::string>& images_;
};

void warnings(std::ostringstream& h, const Page& p, const std::string& ptr) {
  if (!p.has(ptr)) return;
  const Json& w = p.at(ptr);
  for (std::size_t i = 0; i < w.size(); ++i) h << "<div class=\"warn\">" << p.str(ptr + "/" + std::to_string(i)) << "</div>\n";
}

void kv_table(std::ostringstream& h, const Page& p, const std::string& ptr,
              const std::vector<std::pair<std::string, std::string>>& rows) {
  h << "<table>\n";
  for (const auto& [key, label] : rows) {
    if (!p.has(ptr + "/" + key)) continue;
    const Json& v = p.at(ptr + "/" + key);
    h << "<tr><th class=\"t\">" << escape(label) << "</th><td>"
      << (v.is_string() ? p.str(ptr + "/" + key) : p.num(ptr + "/" + key)) << "</td></tr>\n";
  }
  h << "</table>\n";
}

void summary_section(std::ostringstream& h, const Page& p) {
  h << "<h2 id=\"summary\">Summary</h2>\n<p>" << p.str("/summary/ship/name") << ": L = " << p.num("/summary/ship/length_pp_m")
    << " m, draft " << p.num("/summary/ship/draft_m") << " m, displacement " << p.num("/summary/ship/displacement_t")
    << " t; hull force model " << p.str("/summary/ship/hull_model") << ", rudder model " << p.str("/summary/ship/rudder_model")
    << "; the ship " << p.str("/summary/ship/origin") << ".</p>\n";
  if (p.at("/summary/imo").is_null()) {
    h << "<p class=\"na\">No IMO check in this campaign.</p>\n";
  } else {
    h << "<h3>IMO manoeuvring standards (MSC.137(76)): " << p.pass("/summary/imo/overall") << "</h3>\n<p>At "
      << p.num("/summary/imo/speed_kn") << " kn (" << p.str("/summary/imo/speed_basis") << ") with "
      << p.num("/summary/imo/rudder_deg") << " deg of rudder for the turns. " << p.str("/summary/imo/margin_rule")
      << ".</p>\n<table><tr><th class=\"t\">criterion</th><th>value</th><th>limit</th><th class=\"t\">unit</th><th>margin</th>"
         "<th>margin (% of the limit)</th><th class=\"t\">result</th></tr>\n";
    for (std::size_t i = 0; i < p.at("/summary/imo/criteria").size(); ++i) {
      const std::string b = "/summary/imo/criteria/" + std::to_string(i);
      h << "<tr><td class=\"t\">" << p.str(b + "/name") << "</td><td>" << p.num(b + "/value") << "</td><td>" << p.num(b + "/limit")
        << "</td><td class=\"t\">" << p.str(b + "/unit") << "</td><td>" << p.num(b + "/margin") << "</td><td>"
        << p.num(b + "/margin_pct") << "</td><td class=\"t\">" << p.pass(b + "/result") << " " << p.str(b + "/reason") << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "<h3>Agreement with measurement</h3>\n<table><tr><th class=\"t\">data set</th><th class=\"t\">quantity</th>"
       "<th class=\"t\">metric</th><th>value</th><th class=\"t\">unit</th><th class=\"t\">note</th></tr>\n";
  for (std::size_t i = 0; i < p.at("/summary/agreement").size(); ++i) {
    const std::string b = "/summary/agreement/" + std::to_string(i);
    const bool na = p.at(b + "/value").is_null();
    h << "<tr" << (na ? " class=\"na\"" : "") << "><td class=\"t\">" << p.str(b + "/data_set") << "</td><td class=\"t\">"
      << p.str(b + "/quantity") << "</td><td class=\"t\">" << p.str(b + "/metric") << "</td><td>" << p.num(b + "/value")
      << "</td><td class=\"t\">" << p.str(b + "/unit") << "</td><td class=\"t\">" << p.str(b + "/note") << "</td></tr>\n";
  }
  h << "</table>\n";
  if (!p.at("/summary/constants").empty()) {
    h << "<h3>Calibrated constants</h3>\n<p>Intervals at confidence " << p.num("/calibration/statistics/confidence") << " from "
      << p.str("/summary/interval_basis")
      << ": the constants' uncertainty given the data and the model, not the model's own error.</p>\n"
         "<table><tr><th class=\"t\">constant</th><th>value</th><th>interval low</th><th>interval high</th><th class=\"t\">status</th></tr>\n";
    for (std::size_t i = 0; i < p.at("/summary/constants").size(); ++i) {
      const std::string b = "/summary/constants/" + std::to_string(i);
      h << "<tr><td class=\"t\">" << p.str(b + "/name") << "</td><td>" << p.num(b + "/value") << "</td><td>" << p.num(b + "/ci95_low")
        << "</td><td>" << p.num(b + "/ci95_high") << "</td><td class=\"t\">" << p.str(b + "/determination") << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "<h3>Warnings</h3>\n";
  if (p.at("/summary/warnings").empty()) h << "<p>None.</p>\n";
  warnings(h, p, "/summary/warnings");
}

void ship_section(std::ostringstream& h, const Page& p) {
  h << "<h2 id=\"ship\">The ship and the model</h2>\n<p>" << p.str("/ship/name") << ", ship file <code>"
    << p.str("/ship/file") << "</code> (" << p.str("/ship/origin") << "). Hull force model " << p.str("/ship/hull_model")
    << ", rudder model " << p.str("/ship/rudder_model") << ".</p>\n<h3>Particulars</h3>\n";
  kv_table(h, p, "/ship/particulars",
           {{"length_pp_m", "length between perpendiculars L (m)"}, {"beam_m", "beam (m)"}, {"draft_m", "draft (m)"},
            {"depth_m", "depth (m)"}, {"displacement_t", "displacement (t)"}, {"lcg_m", "LCG from the AP (m)"},
            {"tcg_m", "TCG to port (m)"}, {"kg_m", "KG above the baseline (m)"},
            {"roll_gyradius_m", "roll radius of gyration (m)"}, {"pitch_gyradius_m", "pitch radius of gyration (m)"},
            {"yaw_gyradius_m", "yaw radius of gyration (m)"}});
  h << "<h3>Hydrostatics at the free-floating equilibrium</h3>\n<p>Status: " << p.str("/ship/equilibrium/message") << "</p>\n";
  kv_table(h, p, "/ship/equilibrium",
           {{"draft_m", "draft at midships (m)"}, {"heel_deg", "heel (deg, starboard down +)"},
            {"trim_deg", "trim (deg, bow down +)"}, {"volume_m3", "volume (m³)"}, {"displacement_t", "displacement (t)"},
            {"lcb_m", "LCB from the AP (m)"}, {"kb_m", "KB (m)"}, {"wetted_area_m2", "wetted area (m²)"},
            {"waterplane_area_m2", "waterplane area (m²)"}, {"lcf_m", "LCF from the AP (m)"},
            {"bm_transverse_m", "BM transverse (m)"}, {"km_transverse_m", "KM transverse (m)"},
            {"gm_transverse_m", "GM transverse (m)"}, {"gm_longitudinal_m", "GM longitudinal (m)"}});
  h << "<h3>Rudders and propellers</h3>\n<table><tr><th class=\"t\">rudder</th><th>area (m²)</th><th>stop (deg)</th><th>rate (deg/s)</th></tr>\n";
  for (std::size_t i = 0; i < p.at("/ship/rudders").size(); ++i) {
    const std::string b = "/ship/rudders/" + std::to_string(i);
    h << "<tr><td class=\"t\">" << p.str(b + "/name") << "</td><td>" << p.num(b + "/area_m2") << "</td><td>"
      << p.num(b + "/max_angle_deg") << "</td><td>" << p.num(b + "/max_rate_deg_s") << "</td></tr>\n";
  }
  h << "</table>\n<table><tr><th class=\"t\">propeller</th><th>diameter (m)</th></tr>\n";
  for (std::size_t i = 0; i < p.at("/ship/propellers").size(); ++i) {
    const std::string b = "/ship/propellers/" + std::to_string(i);
    h << "<tr><td class=\"t\">" << p.str(b + "/name") << "</td><td>" << p.num(b + "/diameter_m") << "</td></tr>\n";
  }
  h << "</table>\n<h3>Hull mesh</h3>\n<p>Source <code>" << p.str("/ship/hull/source") << "</code>: "
    << p.num("/ship/hull/vertices") << " vertices, " << p.num("/ship/hull/triangles") << " triangles.</p>\n"
    << p.figure("/ship/hull/plot", "hull mesh");
  h << "<h3>Model constants and where each came from</h3>\n<table><tr><th class=\"t\">constant</th><th>value</th><th class=\"t\">unit</th><th class=\"t\">source</th></tr>\n";
  for (std::size_t i = 0; i < p.at("/ship/constants").size(); ++i) {
    const std::string b = "/ship/constants/" + std::to_string(i);
    h << "<tr><td class=\"t\">" << p.str(b + "/name") << "</td><td>" << p.num(b + "/value") << "</td><td class=\"t\">"
      << p.str(b + "/unit") << "</td><td class=\"t\">" << p.str(b + "/source") << "</td></tr>\n";
  }
  // The notes are the lines of one text (ship files break them at ~100 characters).
  h << "</table>\n<h3>Notes of the ship file</h3>\n<p class=\"notes\">";
  for (std::size_t i = 0; i < p.at("/ship/notes").size(); ++i) h << p.str("/ship/notes/" + std::to_string(i)) << "\n";
  h << "</p>\n";
}

void captive_section(std::ostringstream& h, const Page& p) {
  h << "<h2 id=\"captive\">Captive comparison</h2>\n<p>Measured D against predicted S for each run and component. Signs and "
       "units of the data file (docs/captive.md): drift positive with the ship moving to starboard, sway to port, yaw bow "
       "to port, roll = −M<sub>x</sub> (hydrodynamic only). Two errors: (D − S)/(range of D over the runs), which stays "
       "meaningful where D is near zero, and E% = (D − S)/D, given only where |D| is well above its uncertainty (at least "
       "the stated multiple of the floor). A component the data cannot compare with the model is greyed, with the reason.</p>\n";
  const Json& sets = p.at("/captive");
  if (sets.empty()) h << "<p class=\"na\">The campaign names no captive data.</p>\n";
  static const char* comps[4][2] = {{"surge_kN", "X (kN)"}, {"sway_kN", "Y (kN)"}, {"yaw_kNm", "N (kN·m)"}, {"roll_kNm", "K (kN·m)"}};
  for (std::size_t s = 0; s < sets.size(); ++s) {
    const std::string b = "/captive/" + std::to_string(s);
    h << "<h3>" << p.str(b + "/name") << "</h3>\n<p>File <code>" << p.str(b + "/file") << "</code>; " << p.str(b + "/propeller")
      << ".</p>\n<table><tr><th class=\"t\">run</th><th>β (deg)</th><th>δ (deg)</th><th>heel (deg)</th><th>V (kn)</th><th>n (rev/s)</th>";
    for (const auto& c : comps) h << "<th>" << c[1] << " D</th><th>S</th>";
    h << "</tr>\n";
    for (std::size_t i = 0; i < p.at(b + "/runs").size(); ++i) {
      const std::string rb = b + "/runs/" + std::to_string(i);
      h << "<tr><td class=\"t\">" << p.str(rb + "/run") << "</td><td>" << p.num(rb + "/beta_deg") << "</td><td>"
        << p.num(rb + "/delta_deg") << "</td><td>" << p.num(rb + "/heel_deg") << "</td><td>" << p.num(rb + "/speed_kn")
        << "</td><td>" << p.num(rb + "/propeller_rps") << "</td>";
      for (const auto& c : comps) h << "<td>" << p.num(rb + "/" + c[0] + "/measured") << "</td><td>" << p.num(rb + "/" + c[0] + "/predicted") << "</td>";
      h << "</tr>\n";
    }
    h << "</table>\n<table><tr><th class=\"t\">run</th>";
    for (const auto& c : comps) h << "<th>" << c[1] << ": (D − S)/range, %</th><th>E%</th>";
    h << "</tr>\n";
    for (std::size_t i = 0; i < p.at(b + "/runs").size(); ++i) {
      const std::string rb = b + "/runs/" + std::to_string(i);
      h << "<tr><td class=\"t\">" << p.str(rb + "/run") << "</td>";
      for (const auto& c : comps) {
        const std::string cb = rb + "/" + c[0];
        if (!p.at(b + "/components/" + c[0] + "/comparable").get<bool>()) {
          h << "<td class=\"na\" colspan=\"2\">not compared</td>";
          continue;
        }
        h << "<td>" << p.num(cb + "/error_range_pct") << "</td>";
        if (p.at(cb + "/error_pct").is_null() && p.has(cb + "/error_note"))
          h << "<td class=\"na\" title=\"" << escape(p.at(cb + "/error_note").get<std::string>()) << "\">" << p.num(cb + "/error_pct") << "</td>";
        else
          h << "<td>" << p.num(cb + "/error_pct") << "</td>";
      }
      h << "</tr>\n";
    }
    h << "<tr><th class=\"t\">RMS</th>";
    for (const auto& c : comps) {
      if (!p.at(b + "/components/" + c[0] + "/comparable").get<bool>()) {
        h << "<td class=\"na\" colspan=\"2\">not compared</td>";
        continue;
      }
      h << "<td>" << p.num(b + "/rms_error_range_pct/" + c[0]) << "</td><td>" << p.num(b + "/rms_error_pct/" + c[0]) << "</td>";
    }
    h << "</tr></table>\n<table><tr><th class=\"t\">component</th><th>range of D</th><th>uncertainty floor</th><th class=\"t\">"
         "floor from</th><th>runs with E%</th><th class=\"t\">note</th></tr>\n";
    for (const auto& c : comps) {
      const std::string cb = b + "/components/" + c[0];
      h << "<tr><td class=\"t\">" << c[1] << "</td><td>" << p.num(cb + "/measured_range") << "</td><td>" << p.num(cb + "/uncertainty_floor")
        << "</td><td class=\"t\">" << p.str(cb + "/uncertainty_floor_source") << "</td><td>" << p.num(cb + "/error_pct_runs")
        << "</td><td class=\"t\">" << p.str(cb + "/reason") << "</td></tr>\n";
    }
    h << "</table>\n<p>E% is given where |D| ≥ " << p.num(b + "/error_pct_floor_factor")
      << " × the uncertainty floor; a dash in grey: below it (the cell's tooltip says by how much).</p>\n";
    h << p.figure(b + "/plots/parity", "captive: measured against predicted");
    if (!p.at(b + "/plots/drift").is_null()) h << p.figure(b + "/plots/drift", "captive: against drift");
    if (!p.at(b + "/plots/rudder").is_null()) h << p.figure(b + "/plots/rudder", "captive: against rudder");
  }
}

// The turning measures in two tables that fit an A4 page: the track measures, then the
// steady values.
const std::vector<std::pair<std::string, std::string>> kTurnCols = {
    {"advance_m", "advance (m)"}, {"advance_lpp", "advance / L"}, {"transfer_m", "transfer (m)"},
    {"tactical_diameter_m", "tactical diameter (m)"}, {"tactical_diameter_lpp", "tactical diameter / L"},
    {"time_to_90_s", "time to 90° (s)"}, {"time_to_180_s", "time to 180° (s)"},
    {"max_heading_change_deg", "largest heading change (deg)"}, {"max_heel_deg", "largest heel (deg)"}};
const std::vector<std::pair<std::string, std::string>> kSteadyCols = {
    {"steady_diameter_m", "steady diameter (m)"}, {"steady_diameter_lpp", "steady diameter / L"},
    {"steady_heel_deg", "steady heel (deg, outward +)"}, {"steady_drift_deg", "steady drift (deg)"},
    {"steady_yaw_rate_deg_s", "steady yaw rate (deg/s)"}, {"speed_loss_ratio", "speed loss (V₀ − V)/V₀"}};
const std::vector<std::pair<std::string, std::string>> kZigCols = {
    {"first_overshoot_deg", "first overshoot (deg)"}, {"second_overshoot_deg", "second overshoot (deg)"},
    {"initial_turning_time_s", "initial turning time (s)"}, {"time_to_second_execute_s", "time to second execute (s)"},
    {"first_cycle_period_s", "period of the first cycle (s)"}, {"initial_turning_distance_m", "initial turning distance (m)"},
    {"max_heel_deg", "largest heel (deg)"}};

void manoeuvre_table(std::ostringstream& h, const Page& p, const std::string& kind, bool steady = false) {
  const Json& all = p.at("/manoeuvres");
  const auto& cols = kind == "turning" ? (steady ? kSteadyCols : kTurnCols) : kZigCols;
  if (steady) {
    h << "<table><tr><th class=\"t\">case</th>";
    for (const auto& c : cols) h << "<th>" << escape(c.second) << "</th>";
    h << "</tr>\n";
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all[i].at("kind") != kind) continue;
      const std::string b = "/manoeuvres/" + std::to_string(i);
      h << "<tr><td class=\"t\">" << p.str(b + "/label") << "</td>";
      for (const auto& c : cols) h << "<td>" << (p.has(b + "/measures/" + c.first) ? p.num(b + "/measures/" + c.first) : "") << "</td>";
      h << "</tr>\n";
    }
    h << "</table>\n";
    return;
  }
  h << "<table><tr><th class=\"t\">case</th><th>δ (deg)</th>" << (kind == "zigzag" ? "<th>ψ (deg)</th>" : "")
    << "<th>V (kn)</th><th>V (m/s)</th><th>n (rev/s)</th><th class=\"t\">status</th>";
  for (const auto& c : cols) h << "<th>" << escape(c.second) << "</th>";
  h << "</tr>\n";
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].at("kind") != kind) continue;
    const std::string b = "/manoeuvres/" + std::to_string(i);
    h << "<tr><td class=\"t\">" << p.str(b + "/label") << "</td><td>" << p.num(b + "/rudder_deg") << "</td>"
      << (kind == "zigzag" ? "<td>" + p.num(b + "/check_deg") + "</td>" : "") << "<td>" << p.num(b + "/speed_kn")
      << "</td><td>" << p.num(b + "/speed_m_s") << "</td><td>" << p.num(b + "/propeller_rps") << "</td><td class=\"t\">"
      << p.str(b + "/status") << "</td>";
    for (const auto& c : cols) h << "<td>" << (p.has(b + "/measures/" + c.first) ? p.num(b + "/measures/" + c.first) : "") << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n";
}

void manoeuvre_details(std::ostringstream& h, const Page& p, const std::string& kind) {
  const Json& all = p.at("/manoeuvres");
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].at("kind") != kind) continue;
    const std::string b = "/manoeuvres/" + std::to_string(i);
    h << "<h3>" << p.str(b + "/label") << "</h3>\n<p>Case " << p.str(b + "/id") << " from " << p.str(b + "/source")
      << "; run time " << p.num(b + "/seconds") << " s.</p>\n";
    if (!p.at(b + "/message").get<std::string>().empty()) h << "<div class=\"warn\">" << p.str(b + "/message") << "</div>\n";
    warnings(h, p, b + "/warnings");
    const Json& cmp = p.at(b + "/comparison");
    if (!cmp.empty()) {
      h << "<table><tr><th class=\"t\">quantity</th><th>measured D</th><th>predicted S</th><th>E% = (D − S)/D in percent</th></tr>\n";
      for (auto it = cmp.begin(); it != cmp.end(); ++it) {
        const std::string q = b + "/comparison/" + it.key();
        h << "<tr><td class=\"t\">" << escape(it.key()) << "</td><td>" << p.num(q + "/measured") << "</td><td>"
          << p.num(q + "/predicted") << "</td><td>" << p.num(q + "/error_pct") << "</td></tr>\n";
      }
      h << "</table>\n";
    } else {
      h << "<p class=\"na\">No measurement for this case: predicted values only.</p>\n";
    }
    h << p.figure(b + "/plot", kind == "turning" ? "turning circle: track with its measures, heading, speed and heel"
                                                 : "zigzag: heading and rudder, track and heel");
  }
}

void imo_section(std::ostringstream& h, const Page& p) {
  h << "<h2 id=\"imo\">IMO manoeuvring standards (MSC.137(76))</h2>\n";
  if (p.at("/imo").is_null()) {
    h << "<p class=\"na\">The campaign asks for no IMO check.</p>\n";
    return;
  }
  h << "<p>Approach speed " << p.num("/imo/speed_kn") << " kn (" << p.num("/imo/speed_m_s") << " m/s: "
    << p.str("/summary/imo/speed_basis") << "), L = "
    << p.num("/imo/length_pp_m") << " m, L/V = " << p.num("/imo/length_over_speed_s")
    << " s (selects the zigzag limits). Turning circles with " << p.num("/imo/rudder_deg")
    << " deg of rudder to both sides (the larger value is checked); zigzags to starboard first. Overall: "
    << p.pass("/imo/overall") << " (" << p.str("/imo/overall_rule") << ").</p>\n<table><tr><th class=\"t\">criterion</th><th class=\"t\">case</th><th>value</th><th>limit</th>"
    << "<th class=\"t\">unit</th><th class=\"t\">rule</th><th class=\"t\">result</th></tr>\n";
  for (std::size_t i = 0; i < p.at("/imo/criteria").size(); ++i) {
    const std::string b = "/imo/criteria/" + std::to_string(i);
    h << "<tr><td class=\"t\">" << p.str(b + "/name") << "</td><td class=\"t\">" << p.str(b + "/case") << "</td><td>"
      << p.num(b + "/value") << "</td><td>" << p.num(b + "/limit") << "</td><td class=\"t\">" << p.str(b + "/unit")
      << "</td><td class=\"t\">" << p.str(b + "/rule") << "</td><td class=\"t\">" << p.pass(b + "/result") << " "
      << p.str(b + "/reason") << "</td></tr>\n";
  }
  h << "</table>\n";
}

void inverse_section(std::ostringstream& h, const Page& p) {
  h << "<h2 id=\"inverse\">Inverse cases</h2>\n";
  const Json& all = p.at("/inverse");
  if (all.empty()) h << "<p class=\"na\">The campaign names no inverse case.</p>\n";
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::string b = "/inverse/" + std::to_string(i);
    h << "<h3>" << p.str(b + "/name") << "</h3>\n<p>Track: " << p.str(b + "/track") << ". Method " << p.str(b + "/method");
    if (p.has(b + "/rudder_prior")) h << ", rudder prior " << p.str(b + "/rudder_prior");
    if (p.has(b + "/initial_rudder_deg") && !p.at(b + "/initial_rudder_deg").is_null())
      h << ", rudder at the first fix given (" << p.num(b + "/initial_rudder_deg") << " deg)";
    h << ", status " << p.str(b + "/status") << ", run time " << p.num(b + "/seconds") << " s. The band: " << p.str(b + "/band")
      << ".</p>\n";
    warnings(h, p, b + "/warnings");
    kv_table(h, p, b,
             {{"fixes", "fixes"}, {"speed_m_s", "approach speed (m/s)"}, {"noise_m", "position noise (m)"},
              {"knots", "rudder knots"}, {"knot_spacing_s", "knot spacing (s)"}, {"rms_track_error_m", "re-simulated track RMS error (m)"},
              {"outliers", "outlier fixes"}, {"max_rudder_sigma_deg", "largest rudder standard deviation (deg)"},
              {"reference_compared_until_s", "compared with the reference up to (s; the last twenty seconds of the track are left out)"},
              {"reference_rms_error_deg", "rudder RMS error against the reference (deg)"},
              {"reference_max_error_deg", "largest rudder error against the reference (deg)"},
              {"band_coverage", "share of knots whose band holds the reference"},
              {"reference_rms_error_all_knots_deg", "rudder RMS error, every knot, the end of the track included (deg)"},
              {"reference_max_error_all_knots_deg", "largest rudder error, every knot (deg)"},
              {"band_coverage_all_knots", "share of every knot whose band holds the reference"}});
    h << p.figure(b + "/plot", "recovered rudder with band");
  }
}

// The calibration's time series (free-running data sets), each measured against one run over
// the whole series before and after the fit. Absent from reports made without any.
void series_section(std::ostringstream& h, const Page& p) {
  if (!p.has("/time_series") || p.at("/time_series").empty()) return;
  h << "<h2 id=\"time-series\">Time series of the calibration</h2>\n<p>Each free-running data set of the calibration, "
       "measured against one run over the whole series from its first state under the measured rudder, with the "
       "constants at their start and as fitted. The fit itself compares shorter segments, each from the measured state "
       "at its start (docs/calibration.md); one run over the whole series also shows how far the model drifts from "
       "the measurement when nothing resets it.</p>\n";
  const Json& all = p.at("/time_series");
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::string b = "/time_series/" + std::to_string(i);
    h << "<h3>" << p.str(b + "/data_set") << "</h3>\n<p>File " << p.str(b + "/file") << ": " << p.num(b + "/rows")
      << " rows over " << p.num(b + "/duration_s") << " s. Start: " << p.str(b + "/start") << ".</p>\n";
    h << "<table><tr><th class=\"t\">constants</th><th class=\"t\">run</th><th>heading samples</th>"
         "<th>RMS heading error (deg)</th><th>largest heading error (deg)</th><th>position samples</th>"
         "<th>RMS position error (m)</th><th>position error at the end (m)</th></tr>\n";
    for (const char* when : {"before", "after"}) {
      const std::string w = b + "/" + when;
      h << "<tr><td class=\"t\">" << (std::string(when) == "before" ? "at their start" : "fitted") << "</td>";
      if (p.at(w).is_null()) {
        h << "<td class=\"t na\" colspan=\"7\">no usable fit</td></tr>\n";
        continue;
      }
      h << "<td class=\"t\">" << p.str(w + "/status") << "</td><td>" << p.num(w + "/heading_samples") << "</td><td>"
        << p.num(w + "/rms_heading_error_deg") << "</td><td>" << p.num(w + "/max_heading_error_deg") << "</td><td>"
        << p.num(w + "/position_samples") << "</td><td>" << p.num(w + "/rms_position_error_m") << "</td><td>"
        << p.num(w + "/final_position_error_m") << "</td></tr>\n";
    }
    h << "</table>\n<p>The rows: " << p.str(b + "/csv") << ".</p>\n" << p.figure(b + "/plot", "measured and predicted time series");
  }
}

void calibration_section(std::ostringstream& h, const Page& p) {
  h << "<h2 id=\"calibration\">Calibration</h2>\n";
  if (p.at("/calibration").is_null()) {
    h << "<p class=\"na\">The campaign uses a given ship file; no calibration was run.</p>\n";
    return;
  }
  h << "<p>Campaign <code>" << p.str("/calibration/campaign") << "</code> (" << p.str("/calibration/name") << "): status "
    << p.str("/calibration/status") << ". " << p.str("/calibration/message") << "</p>\n<p>χ² "
    << p.num("/calibration/statistics/chi2_start") << " → " << p.num("/calibration/statistics/chi2_fit") << " over "
    << p.num("/calibration/statistics/measurements") << " measurements, " << p.num("/calibration/statistics/degrees_of_freedom")
    << " degrees of freedom, reduced χ² " << p.num("/calibration/statistics/reduced_chi2") << "; intervals from "
    << p.str("/calibration/statistics/interval_basis") << " (quantile " << p.num("/calibration/statistics/interval_quantile")
    << ", confidence " << p.num("/calibration/statistics/confidence") << "); " << p.num("/calibration/evaluations/model")
    << " model evaluations, " << p.num("/calibration/evaluations/failed") << " failed, "
    << p.num("/calibration/evaluations/wall_time_s") << " s.</p>\n";
  h << "<table><tr><th class=\"t\">constant</th><th>start</th><th>fitted</th><th>lower</th><th>upper</th><th>standard error</th>"
       "<th>interval low</th><th>interval high</th><th class=\"t\">flags</th></tr>\n";
  const Json& k = p.at("/calibration/constants");
  for (std::size_t i = 0; i < k.size(); ++i) {
    const std::string b = "/calibration/constants/" + std::to_string(i);
    // The value the calibrated ship got: the start for a constant with no effect on the data.
    const bool no_effect = k[i].value("no_effect", false);
    h << "<tr><td class=\"t\">" << p.str(b + "/name") << "</td><td>" << p.num(b + "/start") << "</td><td>"
      << p.num(b + (k[i].contains("calibrated_value") ? "/calibrated_value" : "/value"))
      << "</td><td>" << p.num(b + "/lower") << "</td><td>" << p.num(b + "/upper") << "</td><td>" << p.num(b + "/standard_error")
      << "</td><td>" << p.num(b + "/ci95_low") << "</td><td>" << p.num(b + "/ci95_high") << "</td><td class=\"t\">"
      << (k[i].value("at_bound", false) ? "at a bound " : "")
      << (no_effect ? "no effect on these data: kept at its start"
                    : (k[i].value("identifiable", true) ? "" : "not identifiable"))
      << "</td></tr>\n";
  }
  h << "</table>\n";
  // The data-set offsets (of the data, not of the ship), when the campaign fitted any.
  if (p.has("/calibration/offsets") && p.at("/calibration/offsets").is_array() && !p.at("/calibration/offsets").empty()) {
    const Json* offsets = &p.at("/calibration/offsets");
    h << "<p>Data-set offsets, fitted with the constants; they belong to the data and are not written into the "
         "ship. The calibration's fitted predictions (its χ² and its residual table) include them; "
         "the ship's own predictions elsewhere in this report do not.</p>\n<table><tr><th class=\"t\">offset</th><th class=\"t\">unit</th>"
         "<th class=\"t\">scaling</th><th>value</th><th>standard error</th><th>interval low</th><th>interval high</th></tr>\n";
    for (std::size_t i = 0; i < offsets->size(); ++i) {
      const std::string b = "/calibration/offsets/" + std::to_string(i);
      h << "<tr><td class=\"t\">" << p.str(b + "/name") << "</td><td class=\"t\">" << p.str(b + "/unit")
        << "</td><td class=\"t\">" << p.str(b + "/scaling") << "</td><td>" << p.num(b + "/value") << "</td><td>"
        << p.num(b + "/standard_error") << "</td><td>" << p.num(b + "/ci95_low") << "</td><td>" << p.num(b + "/ci95_high")
        << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "<h3>Correlations</h3>\n<table><tr><th></th>";
  for (std::size_t i = 0; i < k.size(); ++i) h << "<th>" << p.str("/calibration/constants/" + std::to_string(i) + "/name") << "</th>";
  h << "</tr>\n";
  const Json& corr = p.at("/calibration/correlation");
  for (std::size_t i = 0; i < corr.size(); ++i) {
    h << "<tr><th class=\"t\">" << p.str("/calibration/constants/" + std::to_string(i) + "/name") << "</th>";
    for (std::size_t j = 0; j < corr[i].size(); ++j)
      h << "<td>" << p.num("/calibration/correlation/" + std::to_string(i) + "/" + std::to_string(j)) << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n<h3>Identifiability</h3>\n<p>Condition number " << p.num("/calibration/identifiability/condition_number")
    << ".</p>\n";
  warnings(h, p, "/calibration/identifiability/warnings");
  const Json& ne = p.at("/calibration/identifiability/no_effect");
  if (!ne.empty()) {
    h << "<p>No effect on any measurement:";
    for (std::size_t i = 0; i < ne.size(); ++i) h << " " << p.str("/calibration/identifiability/no_effect/" + std::to_string(i));
    h << "</p>\n";
  }
  h << "<h3>Agreement per data set and quantity, before and after the fit</h3>\n<p>The RMS of the normalised residual "
       "(S − D)/σ over every measurement, which stays meaningful near zero, and the RMS of E% "
       << p.str("/calibration/rms_error_pct_rule") << ".</p>\n<table><tr><th class=\"t\">quantity</th><th>(S − D)/σ before</th>"
       "<th>after</th><th>E% before</th><th>after</th><th>left out of E%</th></tr>\n";
  const Json& rms = p.at("/calibration/rms_error_pct");
  for (auto it = rms.begin(); it != rms.end(); ++it) {
    const std::string q = "/calibration/rms_error_pct/" + json_pointer_token(it.key());
    const std::string z = "/calibration/rms_normalised_residual/" + json_pointer_token(it.key());
    h << "<tr><td class=\"t\">" << p.str(q + "/quantity") << "</td><td>" << p.num(z + "/start") << "</td><td>" << p.num(z + "/fit")
      << "</td><td>" << p.num(q + "/start") << "</td><td>" << p.num(q + "/fit") << "</td><td>" << p.num(q + "/left_out")
      << "</td></tr>\n";
  }
  h << "</table>\n<h3>Cross-validation (" << p.str("/calibration/cross_validation/method") << ", each case left out)</h3>\n";
  const Json& cv = p.at("/calibration/cross_validation/cases");
  if (cv.empty()) h << "<p class=\"na\">No cross-validation.</p>\n";
  else {
    h << "<p>E% only where |measured| is at least five uncertainties (a dash otherwise); the normalised residual "
         "(S − D)/σ for every measurement.</p>\n<table><tr><th class=\"t\">left out</th><th class=\"t\">quantity</th>"
         "<th>measured</th><th>predicted without it</th><th>E%</th><th>(S − D)/σ</th></tr>\n";
    for (std::size_t i = 0; i < cv.size(); ++i) {
      const std::string b = "/calibration/cross_validation/cases/" + std::to_string(i);
      for (std::size_t m = 0; m < cv[i].at("measurements").size(); ++m) {
        const std::string mb = b + "/measurements/" + std::to_string(m);
        h << "<tr><td class=\"t\">" << p.str(b + "/left_out") << "</td><td class=\"t\">" << p.str(mb + "/quantity") << "</td><td>"
          << p.num(mb + "/measured") << "</td><td>" << p.num(mb + "/predicted") << "</td><td>" << p.num(mb + "/error_pct")
          << "</td><td>" << p.num(mb + "/normalised_residual") << "</td></tr>\n";
      }
    }
    h << "</table>\n";
  }
}

void reproducibility_section(std::ostringstream& h, const Page& p) {
  h << "<h2 id=\"reproducibility\">Reproducibility</h2>\n";
  kv_table(h, p, "/reproducibility",
           {{"toolkit", "toolkit"}, {"version", "version"}, {"git_commit", "git commit (at build)"},
            {"git_tree", "working tree at build"}, {"command_line", "command line"},
            {"working_directory", "working directory"}, {"started_utc", "started (UTC)"}, {"run_time_s", "run time (s)"},
            {"gnuplot", "plots drawn by"}, {"checksum", "checksums"}});
  h << "<h3>Steps</h3>\n<table><tr><th class=\"t\">step</th><th>time (s)</th></tr>\n";
  for (std::size_t i = 0; i < p.at("/reproducibility/steps").size(); ++i) {
    const std::string b = "/reproducibility/steps/" + std::to_string(i);
    h << "<tr><td class=\"t\">" << p.str(b + "/step") << "</td><td>" << p.num(b + "/seconds") << "</td></tr>\n";
  }
  h << "</table>\n<h3>Inputs</h3>\n<table><tr><th class=\"t\">file</th><th>bytes</th><th class=\"t\">SHA-256</th></tr>\n";
  for (std::size_t i = 0; i < p.at("/reproducibility/inputs").size(); ++i) {
    const std::string b = "/reproducibility/inputs/" + std::to_string(i);
    h << "<tr><td class=\"t\"><code>" << p.str(b + "/path") << "</code></td><td>" << p.num(b + "/bytes") << "</td><td class=\"t\"><code>"
      << p.str(b + "/sha256") << "</code></td></tr>\n";
  }
  h << "</table>\n";
}

}  // namespace

std::string report_number(double v) {
  if (!std::isfinite(v)) throw std::logic_error("report_number: non-finite value");
  // Round-off of a converged solver (a heel of 1e-16 deg) is shown as the zero it is.
  if (std::abs(v) < 1e-12) return "0";
  char buf[64];
  const double a = std::abs(v);
  if (a >= 1e15 || a < 1e-4) {
    std::snprintf(buf, sizeof buf, "%.3e", v);
    return buf;
  }
  if (std::floor(v) == v && a < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  int decimals = 0;
  if (a < 1000.0) decimals = std::max(0, 3 - static_cast<int>(std::floor(std::log10(a))));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos) s = "0";  // rounded to zero: no "-0"
  if (s == "-0") s = "0";
  return s;
}

std::string base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned n = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8 | (unsigned char)bytes[i + 2];
    out += t[n >> 18 & 63];
    out += t[n >> 12 & 63];
    out += t[n >> 6 & 63];
    out += t[n & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned n = (unsigned char)bytes[i] << 16;
    out += t[n >> 18 & 63];
    out += t[n >> 12 & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned n = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8;
    out += t[n >> 18 & 63];
    out += t[n >> 12 & 63];
    out += t[n >> 6 & 63];
    out += '=';
  }
  return out;
}

std::string render_report_html(const Json& report, const std::map<std::string, std::string>& images) {
  const Page p(report, images);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << escape(report.at("title").get<std::string>())
    << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>" << p.str("/title") << "</h1>\n"
    << "<p>Validation report of the campaign <code>" << p.str("/campaign_file") << "</code>, made by "
    << p.str("/reproducibility/toolkit") << " " << p.str("/reproducibility/version") << " on " << p.str("/reproducibility/started_utc")
    << ". Every number on this page is in <code>report.json</code> at the JSON pointer given by its data-key attribute.</p>\n"
    << "<nav><a href=\"#summary\">summary</a><a href=\"#ship\">ship and model</a><a href=\"#captive\">captive</a><a href=\"#turning\">turning circles</a>"
       "<a href=\"#zigzag\">zigzags</a><a href=\"#imo\">IMO check</a><a href=\"#inverse\">inverse</a>"
       "<a href=\"#calibration\">calibration</a><a href=\"#reproducibility\">reproducibility</a></nav>\n";
  summary_section(h, p);
  const Json& notes = report.at("notes");
  if (!notes.empty()) {
    h << "<h2 id=\"campaign\">The campaign</h2>\n<p class=\"notes\">";
    for (std::size_t i = 0; i < notes.size(); ++i) h << p.str("/notes/" + std::to_string(i)) << "\n";
    h << "</p>\n";
  }
  ship_section(h, p);
  captive_section(h, p);
  h << "<h2 id=\"turning\">Turning circles</h2>\n<p>ITTC measures from the execute (docs/manoeuvres.md); a dash: not reached "
       "in the run or not defined. Rudder positive to starboard.</p>\n";
  manoeuvre_table(h, p, "turning");
  h << "<p>Steady values: over the fitted steady circle, given only where the run is steady over it (docs/manoeuvres.md); "
       "a dash otherwise, with a warning under the case.</p>\n";
  manoeuvre_table(h, p, "turning", true);
  manoeuvre_details(h, p, "turning");
  h << "<h2 id=\"zigzag\">Zigzags</h2>\n<p>δ/ψ zigzags, first order to starboard.</p>\n";
  manoeuvre_table(h, p, "zigzag");
  manoeuvre_details(h, p, "zigzag");
  imo_section(h, p);
  inverse_section(h, p);
  series_section(h, p);
  calibration_section(h, p);
  reproducibility_section(h, p);
  h << "</body>\n</html>\n";
  return h.str();
}

}  // namespace dissel::report
