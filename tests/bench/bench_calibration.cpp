// The calibration's speed target (issue 6): 7 captive runs plus 6 turning circles of the
// 5514 in one objective, fitted end to end (global DIRECT-L, BOBYQA polish, Jacobian,
// linearised leave-one-out) on every core. The captive rows are the published ones; the
// turning circles (the six conditions of 5514_turning.csv, whose measured diameters are not
// tabulated) get twin targets: the model's own tactical diameters at k_s = 1.6, c1 = 1.
// The hull model is whatever data/ships/5514.json names when it runs (docs/calibration.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dissel/calibration/campaign.h"
#include "dissel/io/csv.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "support/test_util.h"

namespace {

using namespace dissel;
using namespace dissel::calibration;

std::string campaign_text() {
  const CsvTable t = read_csv(test::shared_data_path("5514_turning.csv"));
  std::string runs;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (i) runs += ",";
    runs += R"({"run": ")" + t.rows[i].cells[std::size_t(t.column("run"))] + R"(", "rudder_deg": )" +
            t.rows[i].cells[std::size_t(t.column("rudder_deg"))] + R"(, "speed_m_s": )" +
            t.rows[i].cells[std::size_t(t.column("approach_speed_m_s"))] +
            R"(, "measured": {"tactical_diameter_m": 1000}, "uncertainty": {"tactical_diameter_m": 10}})";
  }
  return R"({"ship": ")" + test::project_path("data/ships/5514.json") + R"(",
    "constants": [{"name": "k_s", "lower": 0.8, "upper": 3.0, "start": 1.2},
                  {"name": "rudder_blocking.c1", "lower": 0.0, "upper": 5.0, "start": 0.0}],
    "data": [{"type": "captive", "name": "captive", "file": ")" + test::shared_data_path("5514_captive.csv") + R"(",
              "components": ["sway_kN", "yaw_kNm", "roll_kNm"], "max_rudder_deg": 40,
              "relative_uncertainty": 0.02, "uncertainty_floor": {"sway_kN": 39, "yaw_kNm": 2180, "roll_kNm": 225}},
             {"type": "turning", "name": "turning", "approach_time_s": 10, "duration_s": 400, "time_step_s": 0.5,
              "output_interval_s": 2, "runs": [)" + runs + R"(]}],
    "optimizer": {"global": "GN_DIRECT_L", "global_evaluations": 30, "local": "LN_BOBYQA", "local_evaluations": 40,
                  "threads": 0},
    "statistics": {"cross_validation": "linearized"}})";
}

void BM_Calibrate5514CaptivePlusTurning(benchmark::State& state) {
  const Campaign c = parse_campaign_text(campaign_text(), "bench_calibration", {});
  Problem p = make_problem(c);
  const Prediction truth = p.predict({1.6, 1.0});
  if (!truth.ok) {
    state.SkipWithError(("the twin targets could not be made: " + truth.message).c_str());
    return;
  }
  for (std::size_t i = 0; i < p.measurements.size(); ++i)
    if (p.measurements[i].dataset == "turning") p.measurements[i].measured = truth.values[i];
  FitResult r;
  for (auto _ : state) {
    r = fit(p, c.fit, c.source);
    benchmark::DoNotOptimize(r);
  }
  state.counters["evaluations"] = r.evaluations;
  state.counters["k_s"] = r.theta.empty() ? 0.0 : r.theta[0];
  state.SetLabel(r.status + ", hull model \"" + c.ship.forces.hull.model + "\"");
}
BENCHMARK(BM_Calibrate5514CaptivePlusTurning)->Unit(benchmark::kSecond)->Iterations(1);

// The free-running target (issue 16): 5 constants fitted to three 300 s free-running runs of
// the 5514 on the potential-flow hull, as time series in segments (docs/calibration.md,
// "Segments"): a 20/20 zigzag, a 10/10 zigzag to port and a 35 deg turn at 18 kn, made by the
// same ship with other constants (k_s 2.0, C_D 0.6, lift fraction 0.9, rudder blocking c1 0.4,
// c3 0.2), sampled at 1 Hz with noise (position 0.5 m, heading 0.1 deg, yaw rate 0.02 deg/s,
// roll 0.1 deg, rudder 0.1 deg). Global DIRECT-L (60), BOBYQA polish (up to 500), Jacobian, on
// every core. The hull's precompute is done before the timing.
std::string series_campaign_text(const std::vector<std::string>& files) {
  std::string data;
  const char* names[] = {"zz20", "zz10", "turn35"};
  for (std::size_t i = 0; i < files.size(); ++i)
    data += std::string(i ? "," : "") + R"({"type": "time_series", "name": ")" + names[i] + R"(", "file": ")" + files[i] +
            R"(", "speed_kn": 18, "time_step_s": 0.5, "output_interval_s": 1,
               "channels": {"heading_deg": 0.1, "x_m": 0.5, "y_m": 0.5, "yaw_rate_deg_s": 0.02, "roll_deg": 0.1}})";
  return R"({"ship": ")" + test::project_path("data/ships/5514.json") + R"(",
    "constants": [{"name": "k_s", "lower": 1.0, "upper": 3.0, "start": 1.6},
                  {"name": "cross_flow_drag", "lower": 0.1, "upper": 1.5},
                  {"name": "lift_fraction", "lower": 0.5, "upper": 1.0},
                  {"name": "rudder_blocking.c1", "lower": 0.0, "upper": 2.0, "start": 0.0},
                  {"name": "rudder_blocking.c3", "lower": 0.0, "upper": 2.0, "start": 0.0}],
    "data": [)" + data + R"(],
    "optimizer": {"global": "GN_DIRECT_L", "global_evaluations": 60, "local": "LN_BOBYQA", "local_evaluations": 500,
                  "threads": 0},
    "statistics": {"interval_basis": "stated", "cross_validation": "none"}})";
}

std::vector<std::string> series_twin_files() {
  // The truth: the campaign's ship with the twin's constants (parsed with a stand-in series).
  const auto dir = std::filesystem::temp_directory_path() / "dissel_bench_series";
  std::filesystem::create_directories(dir);
  const std::string stand_in = (dir / "stand_in.csv").string();
  std::ofstream(stand_in) << "time_s,rudder_deg,heading_deg,x_m,y_m,yaw_rate_deg_s,roll_deg\n0,0,0,0,0,0,0\n1,0,0,9,0,0,0\n";
  const Campaign c0 = parse_campaign_text(series_campaign_text({stand_in}), "bench_series", {});
  const SimulationModel model = build_simulation_model(c0.ship);
  const ModelParameters<double> truth = parameters_with_constants(c0, model.parameters, {2.0, 0.6, 0.9, 0.4, 0.2});
  std::mt19937_64 rng(5514);
  auto normal = [&]() {
    const double u = (double(rng() >> 11) + 0.5) * 0x1.0p-53, v = (double(rng() >> 11) + 0.5) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * 3.14159265358979323846 * v);
  };
  const double deg = 3.14159265358979323846 / 180.0;
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = 18 * 1852.0 / 3600.0;
  setup.approach_time_s = 10;
  setup.duration_s = 290;
  setup.integrator.time_step_s = 0.5;
  setup.output_interval_s = 1.0;
  std::vector<std::string> files;
  for (int k = 0; k < 3; ++k) {
    const ManoeuvreRun run = k == 0   ? run_zigzag(model, truth, setup, 20 * deg, 20 * deg)
                             : k == 1 ? run_zigzag(model, truth, setup, -10 * deg, 10 * deg)
                                      : run_turning(model, truth, setup, 35 * deg);
    std::ostringstream o;
    o << "time_s,rudder_deg,heading_deg,x_m,y_m,yaw_rate_deg_s,roll_deg\n" << std::setprecision(10);
    for (const SimulationRecord& r : run.result.records)
      o << r.time_s << "," << r.state(kRudder) / deg + 0.1 * normal() << "," << r.state(kYaw) / deg + 0.1 * normal() << ","
        << r.state(kX) + 0.5 * normal() << "," << r.state(kY) + 0.5 * normal() << "," << r.state(kR) / deg + 0.02 * normal()
        << "," << r.state(kRoll) / deg + 0.1 * normal() << "\n";
    files.push_back((dir / ("run" + std::to_string(k) + ".csv")).string());
    std::ofstream(files.back()) << o.str();
  }
  return files;
}

void BM_Calibrate5514FiveConstantsToThreeFreeRunningSeries(benchmark::State& state) {
  const Campaign c = parse_campaign_text(series_campaign_text(series_twin_files()), "bench_series", {});
  const Problem p = make_problem(c);
  FitResult r;
  for (auto _ : state) {
    r = fit(p, c.fit, c.source);
    benchmark::DoNotOptimize(r);
  }
  state.counters["evaluations"] = r.evaluations;
  const char* names[] = {"k_s", "C_D", "kappa", "c1", "c3"};
  for (std::size_t k = 0; k < r.theta.size() && k < 5; ++k) state.counters[names[k]] = r.theta[k];
  state.counters["reduced_chi2"] = r.reduced_chi2;
  state.SetLabel(r.status + "; " + (p.notes.empty() ? std::string() : p.notes.front()));
}
BENCHMARK(BM_Calibrate5514FiveConstantsToThreeFreeRunningSeries)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
