// Cost of the inverse: a 600 s track at 1 Hz with knots every 2 s, 0.5 m noise and three
// 20 m outliers, least squares with the discrepancy search and the covariance, on
//  - the KVLCC2 Froude-scaled to full scale (MMG hull model, linear restoring), a 20/20 zigzag;
//  - the 5514 as its ship file is (data/ships/5514.json: the potential-flow hull "dissel",
//    body-exact hydrostatics on the offsets hull at every right-hand-side evaluation), a
//    smooth random 10 deg history; with the defaults, on one thread, and without the stall
//    rule (docs/inverse.md, Speed).
// The counters give the work: Jacobian and residual passes over the whole track (segment
// propagations divided by the segments), right-hand-side evaluations with and without Jets.
// Run: build/bin/bench_inverse --benchmark_filter=Kvlcc2 --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <string>

#include "dissel/inverse/inverse.h"
#include "inverse/inverse_cases.h"

namespace {

using namespace dissel;

void invert(benchmark::State& state, const SimulationModel& model, const test::RoundTripCase& c, double speed,
            InverseOptions o = {}) {
  o.approach_speed_m_s = speed;
  o.noise_m = 0.5;
  o.knot_spacing_s = 2.0;
  o.propeller_rps = c.propeller_rps;
  InverseResult r;
  for (auto _ : state) {
    r = invert_track(model, model.parameters, c.track, o);
    benchmark::DoNotOptimize(r.rudder_rad.data());
  }
  state.counters["rudder_rms_error_deg"] = test::rms_rudder_error(r, c, 20) / test::kInvDeg;
  state.counters["track_rms_m"] = r.rms_track_error_m;
  state.counters["solves"] = r.solves;
  state.counters["iterations"] = r.iterations;
  state.counters["knots"] = double(r.knot_time_s.size());
  state.counters["time_step_s"] = r.time_step_s;
  state.counters["segments"] = r.segments;
  state.counters["jacobian_passes"] = double(r.segment_jacobian_evaluations) / std::max(1, r.segments);
  state.counters["residual_passes"] = double(r.segment_evaluations) / std::max(1, r.segments);
  state.counters["rhs_jet"] = double(r.rhs_jet_evaluations);
  state.counters["rhs_double"] = double(r.rhs_evaluations);
  state.SetLabel(model.ship.forces.hull.model + " hull model, status " + r.status);
}

void BM_InvertKvlcc2Zigzag600s(benchmark::State& state) {
  static const SimulationModel model = build_simulation_model(test::kvlcc2_full_scale());
  static const test::RoundTripCase c = test::sample_track(
      test::zigzag_run(model, test::kKvlcc2SpeedMs, 20, 20, 600, 1.0, 10), 0.5, 3, 20.0, 7);
  invert(state, model, c, test::kKvlcc2SpeedMs);
}
BENCHMARK(BM_InvertKvlcc2Zigzag600s)->Unit(benchmark::kSecond)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime();

const SimulationModel& model5514() {
  static const SimulationModel model =
      build_simulation_model(load_ship(std::string(DISSEL_SOURCE_DIR) + "/data/ships/5514.json"));
  return model;
}
constexpr double kSpeed5514 = 9.26;  // 18 kn
const test::RoundTripCase& case5514() {
  static const test::RoundTripCase c =
      test::sample_track(test::smooth_random_run(model5514(), kSpeed5514, 10.0, 600, 1.0, 5), 0.5, 3, 20.0, 9);
  return c;
}

// The defaults: RK4 step bound 1/|lambda|max (one step per 1 s fix here), the stall rule
// (chi^2 gain below 1 over three iterations), the linearised discrepancy search, all cores.
void BM_Invert5514Smooth600s(benchmark::State& state) { invert(state, model5514(), case5514(), kSpeed5514); }
BENCHMARK(BM_Invert5514Smooth600s)->Unit(benchmark::kSecond)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime();

// The same on one thread (the CPU cost of the defaults).
void BM_Invert5514Smooth600sOneThread(benchmark::State& state) {
  InverseOptions o;
  o.num_threads = 1;
  invert(state, model5514(), case5514(), kSpeed5514, o);
}
BENCHMARK(BM_Invert5514Smooth600sOneThread)->Unit(benchmark::kSecond)->Iterations(1)->MeasureProcessCPUTime();

// Without the stall rule: each solve runs to Ceres' relative tolerance of 1e-8 (what the
// stall rule saves, and how little the answer moves).
void BM_Invert5514Smooth600sNoStall(benchmark::State& state) {
  InverseOptions o;
  o.stall_chi2 = 0;
  invert(state, model5514(), case5514(), kSpeed5514, o);
}
BENCHMARK(BM_Invert5514Smooth600sNoStall)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// One 10 s segment (10 RK4 steps of 1 s, 40 right-hand-side evaluations) with and without
// the sensitivities: the per-evaluation cost of the Jet right-hand side against the double.
void segment(benchmark::State& state, const char* file, double speed, bool sensitivity) {
  static std::map<std::string, SimulationModel> models;
  auto it = models.find(file);
  if (it == models.end())
    it = models.emplace(file, build_simulation_model(load_ship(std::string(DISSEL_SOURCE_DIR) + "/data/ships/" + file))).first;
  const SimulationModel& model = it->second;
  const StateVector<double> x0 = rest_state(model, speed, 0.0);
  RudderKnots r;
  r.spacing = 2.0;
  r.angle_rad = {0.0, 0.05, 0.1, 0.1, 0.05, 0.0};
  const std::vector<double> times = {0, 2, 4, 6, 8, 10};
  SegmentPropagation p;
  for (auto _ : state) {
    propagate_segment(model, model.parameters, 1.0, times, 1.0, x0, r, 0, 6, sensitivity, p);
    benchmark::DoNotOptimize(p.states.back()(0));
  }
  state.counters["per_rhs_evaluation"] = benchmark::Counter(40.0 * double(state.iterations()),
                                                            benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void BM_Segment5514Jet(benchmark::State& s) { segment(s, "5514.json", 9.26, true); }
void BM_Segment5514Double(benchmark::State& s) { segment(s, "5514.json", 9.26, false); }
BENCHMARK(BM_Segment5514Jet)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Segment5514Double)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
