// dissel plot DIR: the figures of `dissel report` for the output folder of one command
// (docs/report.md, "dissel plot"): `turning` and `zigzag` (timeseries.csv with manoeuvre.json),
// `simulate` (timeseries.csv), `captive` (captive.json) and `invert` (rudder.csv, track.csv,
// residuals.csv). Everything is read and checked before anything is drawn; the figures are
// drawn into a staging folder and moved into place only when all of them succeeded.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <memory>
#include <sstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/csv.h"
#include "dissel/manoeuvres/measures.h"
#include "manoeuvre_common.h"
#include "dissel/report/plots.h"

namespace dissel::cli {

using namespace dissel::report;  // the report's plots
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

struct PlotOptions {
  std::string dir, out;
};

std::string text_of(double v) {
  std::ostringstream s;
  s << std::setprecision(4) << v;
  return s.str();
}

Json read_json_file(const fs::path& path) {
  const std::string text = read_file(path.string());
  Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw InputError(path.string(), "", "a JSON object as dissel writes it", "text that is not one");
  return j;
}

// A number of a file dissel wrote, or an InputError naming the file and the key.
double number_at(const Json& j, const std::string& key, const fs::path& file) {
  if (!j.contains(key) || !j.at(key).is_number())
    throw InputError(file.string(), "/" + key, "a number", j.contains(key) ? j.at(key).dump() : "no such key");
  return j.at(key).get<double>();
}

// The samples of a timeseries.csv (docs/manoeuvres.md) for the figures.
ManoeuvrePlotData read_timeseries(const fs::path& path) {
  const CsvTable t = read_csv(path.string());
  const int time = t.column("time_s"), x = t.column("x_m"), y = t.column("y_m"), heading = t.column("heading_deg"),
            drift = t.column("drift_deg"), roll = t.column("roll_deg"), u = t.column("u_m_s"), v = t.column("v_m_s"),
            r = t.column("r_deg_s"), rudder = t.column("rudder_deg"), order = t.column("rudder_order_deg");
  ManoeuvrePlotData d;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    TrackSample s;
    s.time_s = t.number(i, time);
    if (!d.track.empty() && !(s.time_s > d.track.back().time_s))
      throw InputError(path.string(), "line " + std::to_string(t.rows[i].line) + ", column time_s",
                       "times that increase", std::to_string(s.time_s));
    s.x_m = t.number(i, x);
    s.y_m = t.number(i, y);
    s.heading_rad = t.number(i, heading) * kDeg;
    s.drift_rad = t.number(i, drift) * kDeg;
    s.roll_rad = t.number(i, roll) * kDeg;
    s.u_m_s = t.number(i, u);
    s.v_m_s = t.number(i, v);
    s.yaw_rate_rad_s = t.number(i, r) * kDeg;
    s.rudder_rad = t.number(i, rudder) * kDeg;
    d.track.push_back(s);
    d.order_deg.push_back(t.number(i, order));
  }
  if (d.track.size() < 2) throw InputError(path.string(), "", "at least two samples", std::to_string(d.track.size()));
  return d;
}

// The named columns of a CSV file, each into its vector (InputError for a missing column or
// a cell that is not a finite number, naming the file, line and column).
void read_columns(const fs::path& file, std::initializer_list<std::pair<const char*, std::vector<double>*>> columns) {
  const CsvTable t = read_csv(file.string());
  for (const auto& [name, into] : columns) {
    const int col = t.column(name);
    for (std::size_t i = 0; i < t.rows.size(); ++i) into->push_back(t.number(i, col));
  }
}

// One figure to draw, once everything has been read.
struct Figure {
  std::string file;  // name in the output folder
  std::function<void(const fs::path&)> draw;
};

std::vector<Figure> manoeuvre_figures(const fs::path& dir) {
  std::vector<Figure> figures;
  const fs::path csv = dir / "timeseries.csv", meta = dir / "manoeuvre.json";
  if (!fs::exists(csv)) {
    if (fs::exists(meta))
      throw InputError(csv.string(), "", "the time series that manoeuvre.json describes", "no such file");
    return figures;
  }
  auto d = std::make_shared<ManoeuvrePlotData>(read_timeseries(csv));
  if (!fs::exists(meta)) {  // dissel simulate
    const std::string title = "dissel simulate: " + dir.string();
    figures.push_back({"timeseries.png", [d, title](const fs::path& out) { plot_timeseries(title, *d, out); }});
    return figures;
  }
  const Json j = read_json_file(meta);
  const std::string kind = j.value("kind", "");
  if (kind != "turning" && kind != "zigzag")
    throw InputError(meta.string(), "/kind", "\"turning\" or \"zigzag\"", j.contains("kind") ? j.at("kind").dump() : "no such key");
  d->execute_time_s = number_at(j, "execute_time_s", meta);
  const double rudder_deg = number_at(j, "rudder_deg", meta), lpp = number_at(j, "length_pp_m", meta);
  if (d->execute_time_s < d->track.front().time_s || d->execute_time_s >= d->track.back().time_s)
    throw InputError(meta.string(), "/execute_time_s", "a time within the record of timeseries.csv",
                     std::to_string(d->execute_time_s));
  const std::string ship = j.value("ship", std::string("the ship"));
  if (kind == "turning") {
    auto t = std::make_shared<TurningMeasures>(turning_measures(d->track, d->execute_time_s, csv.string()));
    const std::string title = ship + ": turning circle, rudder " + text_of(rudder_deg) + " deg";
    figures.push_back({"turning.png", [=](const fs::path& out) { plot_turning(title, *d, t.get(), lpp, false, out); }});
  } else {
    const double check_deg = number_at(j, "heading_deg", meta);
    auto z = std::make_shared<ZigzagMeasures>(
        zigzag_measures(d->track, d->execute_time_s, std::abs(rudder_deg) * kDeg, std::abs(check_deg) * kDeg, csv.string()));
    const std::string title = ship + ": zigzag " + text_of(rudder_deg) + "/" + text_of(check_deg);
    figures.push_back({"zigzag.png", [=](const fs::path& out) { plot_zigzag(title, *d, z.get(), std::abs(check_deg), out); }});
  }
  return figures;
}

std::vector<Figure> captive_figures(const fs::path& dir) {
  std::vector<Figure> figures;
  const fs::path meta = dir / "captive.json";
  if (!fs::exists(meta)) return figures;
  const Json j = read_json_file(meta);
  CaptivePlotScale scale;
  scale.density_kg_m3 = number_at(j, "density_kg_m3", meta);
  scale.length_m = number_at(j, "length_pp_m", meta);
  scale.draft_m = number_at(j, "draft_m", meta);
  scale.comparable[0] = j.value("propeller_rps_given", false);
  if (!j.contains("runs") || !j.at("runs").is_array() || j.at("runs").empty())
    throw InputError(meta.string(), "/runs", "a non-empty array of runs", j.contains("runs") ? "an empty one" : "no such key");
  static const char* columns[4] = {"surge_kN", "sway_kN", "yaw_kNm", "roll_kNm"};
  static const char* measured[4] = {"surge_measured_kN", "sway_measured_kN", "yaw_measured_kNm", "roll_measured_kNm"};
  auto points = std::make_shared<std::vector<CaptivePlotPoint>>();
  bool any_measured = false;
  for (std::size_t i = 0; i < j.at("runs").size(); ++i) {
    const Json& r = j.at("runs")[i];
    const std::string at = "/runs/" + std::to_string(i);
    auto num = [&](const char* key) {
      if (!r.contains(key) || !r.at(key).is_number()) throw InputError(meta.string(), at + "/" + key, "a number", r.contains(key) ? r.at(key).dump() : "no such key");
      return r.at(key).get<double>();
    };
    CaptivePlotPoint p;
    p.run = r.value("run", std::to_string(i));
    p.beta_deg = num("beta_deg");
    p.delta_deg = num("delta_deg");
    p.speed_kn = num("speed_kn");
    for (int k = 0; k < 4; ++k) {
      p.predicted[std::size_t(k)] = num(columns[k]);
      if (r.contains(measured[k]) && r.at(measured[k]).is_number()) {
        p.measured[std::size_t(k)] = r.at(measured[k]).get<double>();
        any_measured = true;
      }
    }
    points->push_back(p);
  }
  const std::string title = j.value("ship", std::string("the ship")) + ": captive " + j.value("cases_file", std::string());
  if (any_measured)
    figures.push_back({"captive-parity.png", [=](const fs::path& out) { plot_captive_parity(title, *points, scale, out); }});
  // A sweep with no run in it draws nothing; known before anything is drawn.
  auto in_sweep = [&](bool rudder) {
    return std::any_of(points->begin(), points->end(),
                       [&](const CaptivePlotPoint& p) { return std::abs(rudder ? p.beta_deg : p.delta_deg) <= 1.0; });
  };
  if (in_sweep(false))
    figures.push_back({"captive-drift.png", [=](const fs::path& out) { plot_captive_sweep(title, *points, scale, false, out); }});
  if (in_sweep(true))
    figures.push_back({"captive-rudder.png", [=](const fs::path& out) { plot_captive_sweep(title, *points, scale, true, out); }});
  return figures;
}

std::vector<Figure> inverse_figures(const fs::path& dir) {
  std::vector<Figure> figures;
  const fs::path rudder = dir / "rudder.csv", track = dir / "track.csv", residuals = dir / "residuals.csv";
  if (!fs::exists(rudder)) return figures;
  for (const fs::path& f : {track, residuals})
    if (!fs::exists(f)) throw InputError(f.string(), "", "the file dissel invert writes beside rudder.csv", "no such file");
  auto d = std::make_shared<InversePlotData>();
  read_columns(rudder, {{"time_s", &d->knot_time_s}, {"rudder_deg", &d->rudder_deg}, {"rudder_lo_deg", &d->lo_deg},
                        {"rudder_hi_deg", &d->hi_deg}});
  read_columns(track, {{"x_m", &d->sim_x_m}, {"y_m", &d->sim_y_m}});
  read_columns(residuals, {{"time_s", &d->residual_time_s}, {"x_m", &d->track_x_m}, {"y_m", &d->track_y_m},
                           {"residual_m", &d->residual_m}});
  if (d->knot_time_s.empty()) throw InputError(rudder.string(), "", "at least one knot", "none");
  figures.push_back({"inverse.png", [d, dir](const fs::path& out) { plot_inverse("dissel invert: " + dir.string(), *d, out); }});
  return figures;
}

int run_plot(const PlotOptions& o) {
  const fs::path dir = o.dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("command line", "DIR", "an output folder of a dissel command", "'" + o.dir + "'");
  std::vector<Figure> figures = manoeuvre_figures(dir);
  for (auto* more : {&captive_figures, &inverse_figures})
    for (auto& f : more(dir)) figures.push_back(std::move(f));
  if (figures.empty())
    throw InputError(dir.string(), "",
                     "the output of dissel turning, zigzag or simulate (timeseries.csv, with manoeuvre.json for a manoeuvre), "
                     "captive (captive.json) or invert (rudder.csv, track.csv, residuals.csv)",
                     "none of these files");
  require_gnuplot();
  const fs::path out = o.out.empty() ? dir / "plots" : fs::path(o.out);
  fs::create_directories(out, ec);
  if (ec) throw InputError("command line", "--out", "a folder that can be created", ec.message());
  // Drawn into a staging folder beside the figures, moved into place only when all are drawn.
  const fs::path staging = out / (".plot-tmp-" + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  fs::create_directories(staging, ec);
  if (ec) throw InputError(out.string(), "", "a folder that can be written", ec.message());
  try {
    for (const Figure& f : figures) f.draw(staging / f.file);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  for (const Figure& f : figures) {
    fs::rename(staging / f.file, out / f.file, ec);
    if (ec) throw InputError((out / f.file).string(), "", "a file that can be written", ec.message());
    std::cout << (out / f.file).string() << "\n";
  }
  fs::remove_all(staging, ec);
  return 0;
}

}  // namespace

void register_plot_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  auto* sub = app.add_subcommand(
      "plot", "Draw the report's figures for the output folder of turning, zigzag, simulate, captive or invert");
  auto o = std::make_shared<PlotOptions>();
  sub->add_option("DIR", o->dir, "A folder written by --out of dissel turning, zigzag, simulate, captive or invert")->required();
  sub->add_option("--out", o->out, "Folder for the PNG files (default DIR/plots)");
  actions.emplace_back(sub, [o]() { return run_plot(*o); });
}

}  // namespace dissel::cli
