// The Python module `dissel` (docs/python.md): the library, not the command-line program.
// Ships from a file or a dict; hydrostatics, the equilibrium and the GZ curve with the dicts of
// `dissel hydrostatics|equilibrium|gz --json` (geometry/hydrostatics_results.h); captive forces in
// dissel's frame (manoeuvres/manoeuvres.h, captive_forces); turning circles
// and zigzags that return the same dict as `dissel turning|zigzag --json` (both are built by
// manoeuvres/results_json.h), plus the time series as numpy arrays. Bad input raises ValueError with the message the program prints;
// the runs release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "dissel/core/error.h"
#include "dissel/dynamics/model.h"
#include "dissel/geometry/hydrostatics_results.h"
#include "dissel/hydro/double_body_cache.h"
#include "dissel/io/case_file.h"
#include "dissel/io/ship_file.h"
#include "dissel/io/text.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "dissel/manoeuvres/measures.h"
#include "dissel/manoeuvres/results_json.h"
#include "dissel/inverse/inverse.h"
#include "dissel/inverse/results_json.h"
#include "dissel/inverse/track.h"
#include "dissel/calibration/campaign.h"
#include "dissel/calibration/fit.h"
#include "dissel/report/report.h"

namespace py = pybind11;

namespace dissel {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr const char* kSource = "python";
constexpr double kMaxDurationS = 86400.0;  // a day, as the program's --duration-s

py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// A path as a string (str or os.PathLike); InputError naming `what` for anything else.
std::string path_of(const py::object& source, const std::string& what, const std::string& expected) {
  try {
    return py::module_::import("os").attr("fspath")(source).cast<std::string>();
  } catch (const py::error_already_set&) {
    throw InputError(kSource, what, expected, py::str(py::type::of(source).attr("__name__")).cast<std::string>());
  }
}

// A dict (a ship or a campaign given in Python) as JSON text for the strict readers.
std::string json_text(const py::object& dict) {
  return py::module_::import("json").attr("dumps")(dict).cast<std::string>();
}

// A ship from a path (str or os.PathLike) or from a dict in the ship-file schema
// (docs/ship-file.md); a dict's hull path is resolved against base_dir (default: the
// current folder).
Ship load(const py::object& source, const std::optional<std::string>& base_dir) {
  if (py::isinstance<py::dict>(source)) {
    const std::string text = json_text(source);
    const std::filesystem::path base = base_dir ? std::filesystem::path(*base_dir) : std::filesystem::current_path();
    return parse_ship_text(text, "ship dict", base);
  }
  return load_ship(path_of(source, "load_ship(source)", "a path (str or os.PathLike) or a dict in the ship-file schema"));
}

double positive(double v, const char* name, const char* what) {
  if (!(std::isfinite(v) && v > 0.0)) throw InputError(kSource, name, what, format_number(v));
  return v;
}

// The approach speed in m/s from exactly one of the two keywords.
double approach_speed_m_s(std::optional<double> speed_m_s, std::optional<double> speed_kn) {
  if (speed_m_s.has_value() == speed_kn.has_value())
    throw InputError(kSource, "speed_m_s, speed_kn", "exactly one of the two", speed_m_s ? "both" : "neither");
  return speed_m_s ? positive(*speed_m_s, "speed_m_s", "a positive, finite speed [m/s]")
                   : positive(*speed_kn, "speed_kn", "a positive, finite speed [kn]") * 1852.0 / 3600.0;
}

ManoeuvreSetup setup_of(std::optional<double> speed_m_s, std::optional<double> speed_kn, double duration_s,
                        std::optional<double> propeller_rps, double heading_deg, const std::string& integrator,
                        double time_step_s, double output_interval_s, std::optional<double> tolerance) {
  ManoeuvreSetup s;
  s.approach_speed_m_s = approach_speed_m_s(speed_m_s, speed_kn);
  if (!(std::isfinite(duration_s) && duration_s > 0.0 && duration_s <= kMaxDurationS))
    throw InputError(kSource, "duration_s", "a positive duration of at most 86400 s (a day)", format_number(duration_s));
  s.duration_s = duration_s;
  if (propeller_rps) s.propeller_rps = positive(*propeller_rps, "propeller_rps", "a positive, finite rate [1/s]");
  if (!std::isfinite(heading_deg)) throw InputError(kSource, "initial_heading_deg", "a finite heading [deg]", format_number(heading_deg));
  s.initial_heading_rad = heading_deg * kDegree;
  const auto method = enum_from_name<Integrator>(integrator);
  if (!method) throw InputError(kSource, "integrator", "\"rk4\" or \"dopri5\"", "\"" + integrator + "\"");
  s.integrator.method = *method;
  s.integrator.time_step_s = positive(time_step_s, "time_step_s", "a positive step [s]");
  s.output_interval_s = positive(output_interval_s, "output_interval_s", "a positive interval [s]");
  if (tolerance)
    apply_tolerance(s.integrator, *tolerance, kSource, "tolerance", "integrator=\"" + integrator + "\"",
                    "integrator=\"dopri5\"");
  return s;
}

// The run's samples as numpy arrays, in the units of timeseries.csv (docs/frames.md).
py::dict time_series(const ManoeuvreRun& run) {
  const std::vector<TrackSample> s = track_samples(run.result);
  auto column = [&](auto&& get, double scale) {
    py::array_t<double> a(static_cast<py::ssize_t>(s.size()));
    auto m = a.mutable_unchecked<1>();
    for (std::size_t i = 0; i < s.size(); ++i) m(static_cast<py::ssize_t>(i)) = get(s[i]) * scale;
    return a;
  };
  py::dict d;
  d["time_s"] = column([](const TrackSample& t) { return t.time_s; }, 1.0);
  d["x_m"] = column([](const TrackSample& t) { return t.x_m; }, 1.0);
  d["y_m"] = column([](const TrackSample& t) { return t.y_m; }, 1.0);
  d["heading_deg"] = column([](const TrackSample& t) { return t.heading_rad; }, 1.0 / kDegree);
  d["drift_deg"] = column([](const TrackSample& t) { return t.drift_rad; }, 1.0 / kDegree);
  d["roll_deg"] = column([](const TrackSample& t) { return t.roll_rad; }, 1.0 / kDegree);
  d["u_m_s"] = column([](const TrackSample& t) { return t.u_m_s; }, 1.0);
  d["v_m_s"] = column([](const TrackSample& t) { return t.v_m_s; }, 1.0);
  d["yaw_rate_deg_s"] = column([](const TrackSample& t) { return t.yaw_rate_rad_s; }, 1.0 / kDegree);
  d["rudder_deg"] = column([](const TrackSample& t) { return t.rudder_rad; }, 1.0 / kDegree);
  return d;
}

// Builds the model and runs the manoeuvre without the GIL; `run_of(model)` gives the run and
// `result_of(run)` its result JSON (no Python objects in either). The result dict, with the
// run's time series.
template <typename RunOf, typename ResultOf>
py::dict run_manoeuvre(const Ship& ship, RunOf&& run_of, ResultOf&& result_of) {
  ManoeuvreRun run;
  nlohmann::json result;
  {
    py::gil_scoped_release release;
    const SimulationModel model = build_simulation_model(ship);
    run = run_of(model);
    if (!run.result.completed) throw std::runtime_error("the simulation stopped: " + run.result.message);
    result = result_of(run);
  }
  py::dict out = to_python(result);
  out["timeseries"] = time_series(run);
  return out;
}

// A track from a CSV path, or from a dict of columns (array-likes): time_s, x_m, y_m and
// optionally heading_deg, speed_m_s, as the CSV's columns (inverse/track.h).
Track track_of(const py::object& source) {
  if (!py::isinstance<py::dict>(source))
    return read_track_csv(path_of(source, "track", "a track CSV's path (str or os.PathLike) or a dict of columns"));
  const py::dict d = source.cast<py::dict>();
  std::map<std::string, std::vector<double>> columns;
  for (const auto& [key, value] : d) {
    const std::string k = py::str(key).cast<std::string>();
    if (k != "time_s" && k != "x_m" && k != "y_m" && k != "heading_deg" && k != "speed_m_s")
      throw InputError(kSource, "track[\"" + k + "\"]", "one of the columns time_s, x_m, y_m, heading_deg, speed_m_s",
                       "the unknown key \"" + k + "\"");
    try {
      columns[k] = value.cast<std::vector<double>>();
    } catch (const py::cast_error&) {
      throw InputError(kSource, "track[\"" + k + "\"]", "a sequence of numbers",
                       py::str(py::type::of(value).attr("__name__")).cast<std::string>());
    }
  }
  for (const char* k : {"time_s", "x_m", "y_m"})
    if (!columns.count(k)) throw InputError(kSource, std::string("track[\"") + k + "\"]", "the required column", "no such key");
  return make_track(columns["time_s"], columns["x_m"], columns["y_m"], columns["heading_deg"], columns["speed_m_s"],
                    "track dict");
}

template <typename Get>
py::array_t<double> array_of(std::size_t n, Get&& get) {
  py::array_t<double> a(static_cast<py::ssize_t>(n));
  auto m = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < n; ++i) m(static_cast<py::ssize_t>(i)) = get(i);
  return a;
}

}  // namespace
}  // namespace dissel

PYBIND11_MODULE(dissel, m) {
  using namespace dissel;
  m.doc() = "dissel: ship manoeuvring prediction on a potential-flow hull (docs/python.md)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  // The potential-flow hull's precompute, cached on disk as the program does
  // (hydro/double_body_cache.h): $DISSEL_CACHE_DIR, else $XDG_CACHE_HOME/dissel, else ~/.cache/dissel.
  {
    HullCacheSettings cache;
    cache.directory = default_hull_cache_directory();
    cache.enabled = !cache.directory.empty();
    set_hull_cache(cache);
  }

  py::class_<Ship>(m, "Ship", "A ship as read from a ship file (docs/ship-file.md)")
      .def_property_readonly("name", [](const Ship& s) { return s.name; })
      .def_property_readonly("length_pp_m", [](const Ship& s) { return s.particulars.length_pp_m; })
      .def_property_readonly("mass_kg", [](const Ship& s) { return s.mass_kg; })
      .def("to_dict", [](const Ship& s) { return to_python(nlohmann::json::parse(ship_to_json(s))); },
           "The ship in the ship-file schema (SI values in the file's units)")
      .def("__repr__", [](const Ship& s) { return "<dissel.Ship '" + s.name + "'>"; });

  m.def("load_ship", &load, py::arg("source"), py::arg("base_dir") = py::none(),
        "A ship from a ship file's path, or from a dict in the same schema (hull paths relative to "
        "base_dir, default the current folder). ValueError names the file or dict and the field.");

  // Hydrostatics: the dicts of `dissel hydrostatics | equilibrium | gz --json`, built by
  // geometry/hydrostatics_results.h; the argument names in ValueError are the keywords'.
  ArgumentNames names;
  names.source = kSource;
  names.draft = "draft_m", names.heel = "heel_deg", names.trim = "trim_deg", names.kg = "kg_m";
  names.displacement = "displacement_t", names.lcg = "lcg_m", names.angles = "angles_deg";
  m.def(
      "hydrostatics",
      [names](const Ship& ship, std::optional<double> draft_m, double heel_deg, double trim_deg,
              std::optional<double> kg_m) {
        nlohmann::json j;
        {
          py::gil_scoped_release release;
          j = hydrostatics_result(ship, {draft_m, heel_deg, trim_deg, kg_m}, names);
        }
        return to_python(j);
      },
      py::arg("ship"), py::kw_only(), py::arg("draft_m") = py::none(), py::arg("heel_deg") = 0.0,
      py::arg("trim_deg") = 0.0, py::arg("kg_m") = py::none(),
      "Hydrostatic particulars at a draft at midships (default: the ship's), heel (+ starboard down) "
      "and trim (+ bow down): the dict of `dissel hydrostatics --json`, GM from kg_m (default: the ship's KG).");
  m.def(
      "equilibrium",
      [](const Ship& ship) {
        nlohmann::json j;
        {
          py::gil_scoped_release release;
          j = equilibrium_result(ship);
        }
        return to_python(j);
      },
      py::arg("ship"),
      "The free-floating sinkage, heel and trim at the ship's mass and centre of gravity: the dict of "
      "`dissel equilibrium --json`; 'converged' is False where Newton did not meet its tolerance "
      "(the program exits 3 there).");
  m.def(
      "gz",
      [names](const Ship& ship, const std::vector<double>& angles_deg, std::optional<double> displacement_t,
              std::optional<double> kg_m, std::optional<double> lcg_m) {
        nlohmann::json j;
        {
          py::gil_scoped_release release;
          j = gz_result(ship, {angles_deg, displacement_t, kg_m, lcg_m}, names);
        }
        return to_python(j);
      },
      py::arg("ship"), py::kw_only(), py::arg("angles_deg") = std::vector<double>{0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60},
      py::arg("displacement_t") = py::none(), py::arg("kg_m") = py::none(), py::arg("lcg_m") = py::none(),
      "The GZ curve at constant displacement (default: the ship's mass), free to sink and trim: the dict of "
      "`dissel gz --json`, one point per heel angle (default 0 to 60 deg by 5), each with its 'converged'.");

  // Captive (towed) forces in dissel's own frame and SI units, not the 5514 data's file
  // conventions that `dissel captive` prints (docs/captive.md).
  m.def(
      "captive",
      [](const Ship& ship, std::optional<double> speed_m_s, std::optional<double> speed_kn, double drift_deg,
         double rudder_deg, double heel_deg, double yaw_rate_deg_s, std::optional<double> propeller_rps) {
        CaptiveCondition c;
        c.speed_m_s = approach_speed_m_s(speed_m_s, speed_kn);
        auto angle = [](double v, const char* name, double limit, const char* what) {
          if (!(std::isfinite(v) && std::abs(v) < limit)) throw InputError(kSource, name, what, format_number(v));
          return v * kDegree;
        };
        c.drift_rad = angle(drift_deg, "drift_deg", 90.0, "a drift angle within +-90 deg (exclusive)");
        c.heel_rad = angle(heel_deg, "heel_deg", 90.0, "a heel angle within +-90 deg (exclusive)");
        check_rudder_order(ship, rudder_deg, kSource, "rudder_deg");
        c.rudder_rad = rudder_deg * kDegree;
        if (!std::isfinite(yaw_rate_deg_s))
          throw InputError(kSource, "yaw_rate_deg_s", "a finite yaw rate [deg/s]", format_number(yaw_rate_deg_s));
        c.yaw_rate_rad_s = yaw_rate_deg_s * kDegree;
        if (propeller_rps) {
          if (!(std::isfinite(*propeller_rps) && *propeller_rps >= 0.0))
            throw InputError(kSource, "propeller_rps", "a finite rate >= 0 [1/s]", format_number(*propeller_rps));
          c.propeller_rps = *propeller_rps;
        }
        nlohmann::json j;
        {
          py::gil_scoped_release release;
          const SimulationModel model = build_simulation_model(ship);
          const CaptiveForces f = captive_forces(model, model.parameters, c);
          auto wrench = [](const Wrench<double>& w) {
            return nlohmann::json{{"force_n", {w.force.x(), w.force.y(), w.force.z()}},
                                  {"moment_nm", {w.moment.x(), w.moment.y(), w.moment.z()}}};
          };
          j = wrench(f.hydrodynamic);
          j["ship"] = ship.name;
          j["frame"] =
              "dissel's body frame (docs/frames.md): x forward, y to port, z up; moments about the centre of "
              "gravity; SI units (N, N m); hydrodynamic forces only (no gravity or hydrostatics)";
          j["speed_m_s"] = c.speed_m_s;
          j["drift_deg"] = drift_deg;
          j["rudder_deg"] = rudder_deg;
          j["heel_deg"] = heel_deg;
          j["yaw_rate_deg_s"] = yaw_rate_deg_s;
          j["propeller_rps"] = f.propeller_rps;
          j["hull"] = wrench(f.hull);
          j["rudders"] = wrench(f.rudders);
          j["propellers"] = wrench(f.propellers);
        }
        return to_python(j);
      },
      py::arg("ship"), py::kw_only(), py::arg("speed_m_s") = py::none(), py::arg("speed_kn") = py::none(),
      py::arg("drift_deg") = 0.0, py::arg("rudder_deg") = 0.0, py::arg("heel_deg") = 0.0,
      py::arg("yaw_rate_deg_s") = 0.0, py::arg("propeller_rps") = py::none(),
      "Steady captive (towed) forces at a speed, drift angle (atan2(v, u): positive moving to port), rudder "
      "(positive to starboard), heel (positive starboard down) and yaw rate (positive bow to port: a "
      "rotating-arm test), at the rest sinkage and trim: a dict with 'force_n' [X, Y, Z] and 'moment_nm' "
      "[K, M, N] of the hull, rudders and propellers together, in dissel's frame about G, SI, and each part "
      "('hull', 'rudders', 'propellers'). The propeller at self-propulsion at the speed unless propeller_rps "
      "is given (0: stopped).");

  m.def(
      "simulate",
      [](const Ship& ship, const std::vector<double>& rudder_time_s, const std::vector<double>& rudder_deg,
         std::optional<double> speed_m_s, std::optional<double> speed_kn, std::optional<double> duration_s,
         std::optional<double> propeller_rps, double initial_heading_deg, const std::string& integrator,
         double time_step_s, double output_interval_s, std::optional<double> tolerance) {
        const RudderHistory h = checked_rudder_history(kSource, rudder_time_s, rudder_deg, "rudder_time_s", "rudder_deg");
        for (std::size_t i = 0; i < rudder_deg.size(); ++i)
          check_rudder_order(ship, rudder_deg[i], kSource, "rudder_deg[" + std::to_string(i) + "]");
        const ManoeuvreSetup setup = setup_of(speed_m_s, speed_kn, duration_s.value_or(h.time_s.back()), propeller_rps,
                                              initial_heading_deg, integrator, time_step_s, output_interval_s, tolerance);
        if (setup.duration_s / setup.output_interval_s > kMaxOutputSamples)
          throw InputError(kSource, "output_interval_s", "at most 1e6 output samples",
                           format_number(setup.duration_s / setup.output_interval_s));
        return run_manoeuvre(
            ship,
            [&](const SimulationModel& model) {
              return run_rudder_history(model, model.parameters, setup, h.time_s, h.angle_rad);
            },
            [&](const ManoeuvreRun& run) { return simulation_result_json(ship, setup, run); });
      },
      py::arg("ship"), py::kw_only(), py::arg("rudder_time_s"), py::arg("rudder_deg"), py::arg("speed_m_s") = py::none(),
      py::arg("speed_kn") = py::none(), py::arg("duration_s") = py::none(), py::arg("propeller_rps") = py::none(),
      py::arg("initial_heading_deg") = 0.0, py::arg("integrator") = "dopri5", py::arg("time_step_s") = 0.05,
      py::arg("output_interval_s") = 0.5, py::arg("tolerance") = py::none(),
      "A run under rudder orders to the steering gear (times from t = 0 strictly increasing, angles in deg, "
      "positive to starboard; the rudder starts at the first angle): the dict of `dissel simulate --json` "
      "without its files' keys, and 'timeseries'. duration_s defaults to the last time.");

  m.def(
      "turning",
      [](const Ship& ship, double rudder_deg, std::optional<double> speed_m_s, std::optional<double> speed_kn,
         double duration_s, std::optional<double> propeller_rps, double initial_heading_deg, const std::string& integrator,
         double time_step_s, double output_interval_s, std::optional<double> tolerance) {
        check_rudder_order(ship, rudder_deg, kSource, "rudder_deg");
        const ManoeuvreSetup setup = setup_of(speed_m_s, speed_kn, duration_s, propeller_rps, initial_heading_deg,
                                              integrator, time_step_s, output_interval_s, tolerance);
        return run_manoeuvre(
            ship, [&](const SimulationModel& model) { return run_turning(model, model.parameters, setup, rudder_deg * kDegree); },
            [&](const ManoeuvreRun& run) {
              const TurningMeasures measures = turning_measures(track_samples(run.result), run.execute_time_s, ship.source_file);
              return turning_result_json(ship, rudder_deg, setup, run, measures);
            });
      },
      py::arg("ship"), py::kw_only(), py::arg("rudder_deg"), py::arg("speed_m_s") = py::none(),
      py::arg("speed_kn") = py::none(), py::arg("duration_s") = 600.0, py::arg("propeller_rps") = py::none(),
      py::arg("initial_heading_deg") = 0.0, py::arg("integrator") = "dopri5", py::arg("time_step_s") = 0.05,
      py::arg("output_interval_s") = 0.5, py::arg("tolerance") = py::none(),
      "Turning circle: the dict of `dissel turning --json` (advance, transfer, tactical and steady "
      "diameter, steady heel, drift, speed loss, warnings), and 'timeseries': numpy arrays. "
      "The propeller at self-propulsion unless propeller_rps is given.");

  m.def(
      "zigzag",
      [](const Ship& ship, double rudder_deg, double heading_deg, std::optional<double> speed_m_s,
         std::optional<double> speed_kn, double duration_s, std::optional<double> propeller_rps,
         double initial_heading_deg, const std::string& integrator, double time_step_s, double output_interval_s,
         std::optional<double> tolerance) {
        check_rudder_order(ship, rudder_deg, kSource, "rudder_deg");
        if (!(std::isfinite(heading_deg) && std::abs(heading_deg) > 0.0))
          throw InputError(kSource, "heading_deg", "a non-zero, finite check angle [deg]", format_number(heading_deg));
        const ManoeuvreSetup setup = setup_of(speed_m_s, speed_kn, duration_s, propeller_rps, initial_heading_deg,
                                              integrator, time_step_s, output_interval_s, tolerance);
        return run_manoeuvre(
            ship,
            [&](const SimulationModel& model) {
              return run_zigzag(model, model.parameters, setup, rudder_deg * kDegree, heading_deg * kDegree);
            },
            [&](const ManoeuvreRun& run) {
              const ZigzagMeasures measures =
                  zigzag_measures(track_samples(run.result), run.execute_time_s, std::abs(rudder_deg) * kDegree,
                                  std::abs(heading_deg) * kDegree, ship.source_file);
              return zigzag_result_json(ship, rudder_deg, heading_deg, setup, run, measures);
            });
      },
      py::arg("ship"), py::kw_only(), py::arg("rudder_deg"), py::arg("heading_deg"), py::arg("speed_m_s") = py::none(),
      py::arg("speed_kn") = py::none(), py::arg("duration_s") = 300.0, py::arg("propeller_rps") = py::none(),
      py::arg("initial_heading_deg") = 0.0, py::arg("integrator") = "dopri5", py::arg("time_step_s") = 0.05,
      py::arg("output_interval_s") = 0.5, py::arg("tolerance") = py::none(),
      "Zigzag rudder_deg/heading_deg (positive: first turn to starboard): the dict of `dissel zigzag "
      "--json` (first and second overshoot, time to the second execute, warnings) and 'timeseries'.");

  // The inverse (docs/inverse.md): the summary of `dissel invert --json` without its files'
  // keys, with the rudder history, the re-simulated track and the residuals as numpy arrays.
  m.def(
      "invert",
      [](const Ship& ship, const py::object& track_source, std::optional<double> speed_m_s, std::optional<double> speed_kn,
         std::optional<double> propeller_rps, std::optional<double> noise_m, const std::string& method,
         std::optional<double> knot_spacing_s, std::optional<double> segment_s, std::optional<double> time_step_s,
         std::optional<double> smoothing_weight, const std::string& smoothing_rule, const std::string& rudder_prior,
         std::optional<double> initial_rudder_deg, bool unsteady_start, double heading_noise_deg, double speed_noise_m_s,
         int threads, double function_tolerance, double stall_chi2) {
        const Track track = track_of(track_source);
        InverseOptions io;
        io.approach_speed_m_s = approach_speed_m_s(speed_m_s, speed_kn);
        if (method != "least-squares" && method != "quasi-steady")
          throw InputError(kSource, "method", "\"least-squares\" or \"quasi-steady\"", "\"" + method + "\"");
        io.method = method == "quasi-steady" ? InverseOptions::Method::kQuasiSteady : InverseOptions::Method::kLeastSquares;
        if (smoothing_rule != "evidence" && smoothing_rule != "discrepancy")
          throw InputError(kSource, "smoothing_rule", "\"evidence\" or \"discrepancy\"", "\"" + smoothing_rule + "\"");
        io.smoothing_rule = smoothing_rule == "discrepancy" ? InverseOptions::SmoothingRule::kDiscrepancy
                                                            : InverseOptions::SmoothingRule::kEvidence;
        try {
          io.rudder_prior = rudder_prior_from_name(rudder_prior);
        } catch (const std::invalid_argument&) {
          throw InputError(kSource, "rudder_prior", "\"smooth\" or \"held\"", "\"" + rudder_prior + "\"");
        }
        if (propeller_rps) io.propeller_rps = positive(*propeller_rps, "propeller_rps", "a positive, finite rate [1/s]");
        if (noise_m) io.noise_m = positive(*noise_m, "noise_m", "a positive noise [m]");
        if (knot_spacing_s) io.knot_spacing_s = positive(*knot_spacing_s, "knot_spacing_s", "a positive spacing [s]");
        if (segment_s) io.segment_s = positive(*segment_s, "segment_s", "a positive length [s]");
        if (time_step_s) io.time_step_s = positive(*time_step_s, "time_step_s", "a positive step [s]");
        if (smoothing_weight) io.smoothing_weight = positive(*smoothing_weight, "smoothing_weight", "a positive weight [1/rad]");
        io.steady_start = !unsteady_start;
        if (initial_rudder_deg) io.initial_rudder_rad = *initial_rudder_deg * kDegree;
        io.heading_noise_rad = heading_noise_deg * kDegree;
        io.speed_noise_m_s = speed_noise_m_s;
        io.num_threads = threads;
        io.function_tolerance = function_tolerance;
        io.stall_chi2 = stall_chi2;
        InverseArgumentNames names;
        names.source = kSource, names.speed_kn = "speed_kn", names.speed_m_s = "speed_m_s", names.threads = "threads";
        names.function_tolerance = "function_tolerance", names.stall_chi2 = "stall_chi2";
        names.heading_noise = "heading_noise_deg", names.speed_noise = "speed_noise_m_s";
        names.initial_rudder = "initial_rudder_deg";
        check_inverse_options(io, ship, names);
        InverseResult r;
        nlohmann::json summary;
        {
          py::gil_scoped_release release;
          const SimulationModel model = build_simulation_model(ship);
          r = invert_track(model, model.parameters, track, io);
          summary = inverse_result_json(ship, io, r);
        }
        py::dict out = to_python(summary);
        const std::size_t k = r.knot_time_s.size(), n = track.size();
        py::dict rudder;
        rudder["time_s"] = array_of(k, [&](std::size_t i) { return r.knot_time_s[i]; });
        rudder["rudder_deg"] = array_of(k, [&](std::size_t i) { return r.rudder_rad[i] / kDegree; });
        rudder["rudder_lo_deg"] = array_of(k, [&](std::size_t i) { return r.rudder_lo_rad[i] / kDegree; });
        rudder["rudder_hi_deg"] = array_of(k, [&](std::size_t i) { return r.rudder_hi_rad[i] / kDegree; });
        rudder["sigma_deg"] = array_of(k, [&](std::size_t i) { return i < r.rudder_sigma_rad.size() ? r.rudder_sigma_rad[i] / kDegree : 0.0; });
        rudder["bias_deg"] = array_of(k, [&](std::size_t i) { return i < r.rudder_bias_rad.size() ? r.rudder_bias_rad[i] / kDegree : 0.0; });
        out["rudder"] = rudder;
        py::dict sim;
        sim["time_s"] = array_of(n, [&](std::size_t i) { return track.time_s[i]; });
        sim["x_m"] = array_of(n, [&](std::size_t i) { return r.sim_x_m[i]; });
        sim["y_m"] = array_of(n, [&](std::size_t i) { return r.sim_y_m[i]; });
        sim["heading_deg"] = array_of(n, [&](std::size_t i) { return r.sim_heading_rad[i] / kDegree; });
        sim["u_m_s"] = array_of(n, [&](std::size_t i) { return r.sim_u_m_s[i]; });
        sim["v_m_s"] = array_of(n, [&](std::size_t i) { return r.sim_v_m_s[i]; });
        sim["r_deg_s"] = array_of(n, [&](std::size_t i) { return r.sim_r_rad_s[i] / kDegree; });
        sim["roll_deg"] = array_of(n, [&](std::size_t i) { return r.sim_roll_rad[i] / kDegree; });
        sim["rudder_deg"] = array_of(n, [&](std::size_t i) { return r.sim_rudder_rad[i] / kDegree; });
        sim["residual_x_m"] = array_of(n, [&](std::size_t i) { return r.residual_x_m[i]; });
        sim["residual_y_m"] = array_of(n, [&](std::size_t i) { return r.residual_y_m[i]; });
        sim["outlier"] = array_of(n, [&](std::size_t i) { return r.outlier[i] ? 1.0 : 0.0; });
        out["track"] = sim;
        return out;
      },
      py::arg("ship"), py::kw_only(), py::arg("track"), py::arg("speed_m_s") = py::none(), py::arg("speed_kn") = py::none(),
      py::arg("propeller_rps") = py::none(), py::arg("noise_m") = py::none(), py::arg("method") = "least-squares",
      py::arg("knot_spacing_s") = py::none(), py::arg("segment_s") = py::none(), py::arg("time_step_s") = py::none(),
      py::arg("smoothing_weight") = py::none(), py::arg("smoothing_rule") = "evidence", py::arg("rudder_prior") = "smooth",
      py::arg("initial_rudder_deg") = py::none(), py::arg("unsteady_start") = false, py::arg("heading_noise_deg") = 1.0,
      py::arg("speed_noise_m_s") = 0.05, py::arg("threads") = 0, py::arg("function_tolerance") = 1e-8,
      py::arg("stall_chi2") = 1.0,
      "The rudder history that makes the ship follow a track (a CSV path, or a dict of columns time_s, x_m, y_m and "
      "optionally heading_deg, speed_m_s): the dict of `dissel invert --json` without its files' keys, plus "
      "'rudder' (the knots with the 95 % band) and 'track' (the re-simulated track and its residuals), numpy arrays.");

  // The calibration (docs/calibration.md): the summary.json of `dissel calibrate`, plus the
  // calibrated ship where the fit may be used.
  m.def(
      "calibrate",
      [](const py::object& source, const std::optional<std::string>& base_dir, std::optional<int> threads) {
        calibration::Campaign c;
        if (py::isinstance<py::dict>(source)) {
          const std::string text = json_text(source);
          c = calibration::parse_campaign_text(
              text, "campaign dict", base_dir ? std::filesystem::path(*base_dir) : std::filesystem::current_path());
        } else {
          c = calibration::load_campaign(
              path_of(source, "calibrate(campaign)", "a campaign file's path (str or os.PathLike) or a dict"));
        }
        if (threads) {
          if (*threads < 0) throw InputError(kSource, "threads", "0 (every core) or a positive count", std::to_string(*threads));
          c.threads = *threads;
        }
        nlohmann::json summary;
        std::optional<Ship> calibrated;
        {
          py::gil_scoped_release release;
          const calibration::Problem problem = calibration::make_problem(c);
          const calibration::FitResult r = calibration::fit(problem, c.fit, c.source);
          summary = calibration::summary_json(c, problem, r);
          if (calibration::constants_usable(r.status, c.fit.accept_budget_exhausted))
            calibrated = calibration::calibrated_ship(c, r, "dissel.calibrate " + c.source, "the summary of dissel.calibrate");
        }
        py::dict out = to_python(summary);
        out["calibrated_ship"] = calibrated ? py::cast(*calibrated) : py::none();
        return out;
      },
      py::arg("campaign"), py::kw_only(), py::arg("base_dir") = py::none(), py::arg("threads") = py::none(),
      "Fits the constants a calibration campaign names (a file's path, or a dict in the same schema, its paths "
      "relative to base_dir) to its data sets: the dict of `dissel calibrate`'s summary.json, plus "
      "'calibrated_ship' (a dissel.Ship, or None where the fit did not converge).");

  // The validation report (docs/report.md): the folder of `dissel report`, and its report.json.
  m.def(
      "report",
      [](const py::object& campaign, const py::object& out_dir, bool pdf, bool progress) {
        const std::string path = path_of(campaign, "report(campaign)", "a report campaign file's path (str or os.PathLike)");
        report::RunOptions o;
        o.out_dir = path_of(out_dir, "report(out_dir)", "a folder's path (str or os.PathLike)");
        o.out_source = kSource;
        o.out_field = "report(out_dir)";
        o.pdf = pdf;
        o.progress = progress ? &std::cerr : nullptr;
        o.command_line = "python: dissel.report(" + py::repr(py::str(path)).cast<std::string>() + ", " +
                         py::repr(py::str(o.out_dir)).cast<std::string>() + (pdf ? "" : ", pdf=False") + ")";
        nlohmann::json j;
        {
          const report::ReportCampaign c = report::load_report_campaign(path);
          py::gil_scoped_release release;
          j = report::run_report(c, o).report;
        }
        return to_python(j);
      },
      py::arg("campaign"), py::arg("out_dir"), py::kw_only(), py::arg("pdf") = true, py::arg("progress") = false,
      "Runs a report campaign (a file's path; docs/report.md) and writes its folder out_dir as `dissel report "
      "CAMPAIGN --out OUT_DIR` does (report.html, report.json, plots/, timeseries/, and report.pdf where Chromium is "
      "installed and pdf is true). Returns report.json as a dict. progress=True prints the steps on stderr.");
}
