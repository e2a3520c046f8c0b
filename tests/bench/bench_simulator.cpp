// Cost of whole manoeuvres: a 600 s full-scale turning circle of the 5514 with body-exact
// hydrostatics on every right-hand-side evaluation (offsets hull, about 5200 facets), and
// an MMG-only turning circle of the KVLCC2 L7 model (linear restoring), at RK4 and at the
// commands' default dopri5. The real-time factor
// is simulated time over wall time.
// Run: build/bin/bench_simulator --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>

#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/manoeuvres.h"

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// step > 0: RK4 at that step, 1 s output; step = 0: dopri5 at the commands' defaults
// (tolerances 1e-6, 0.5 s output, which bounds its steps).
void turning(benchmark::State& state, const char* ship_file, double speed, double rudder_deg,
             double duration, double step, double tolerance = dissel::IntegratorOptions{}.relative_tolerance) {
  const dissel::SimulationModel model = dissel::build_simulation_model(
      dissel::load_ship(std::string(DISSEL_SOURCE_DIR) + "/data/ships/" + ship_file));
  dissel::ManoeuvreSetup setup;
  setup.approach_speed_m_s = speed;
  setup.approach_time_s = 0.0;
  setup.duration_s = duration;
  setup.output_interval_s = step > 0.0 ? 1.0 : 0.5;
  if (step > 0.0) {
    setup.integrator.method = dissel::Integrator::kRk4;
    setup.integrator.time_step_s = step;
  } else {
    setup.integrator.method = dissel::Integrator::kDopri5;
    setup.integrator.time_step_s = 0.05;
    setup.integrator.relative_tolerance = setup.integrator.absolute_tolerance = tolerance;
  }
  setup.propeller_rps = 1.0;  // the solve is set-up cost, not the time loop's
  int evaluations = 0;
  for (auto _ : state) {
    const auto run = dissel::run_turning(model, model.parameters, setup, rudder_deg * kDeg);
    evaluations = run.result.rhs_evaluations;
    benchmark::DoNotOptimize(run.result.records.back().state(0));
  }
  state.counters["rhs_evaluations"] = evaluations;
  state.counters["real_time_factor"] =
      benchmark::Counter(duration * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Turning5514BodyExact600s(benchmark::State& state) {
  turning(state, "5514.json", 9.26, 35.0, 600.0, 0.5);
}
BENCHMARK(BM_Turning5514BodyExact600s)->Unit(benchmark::kMillisecond);

void BM_TurningKvlcc2Mmg(benchmark::State& state) {
  // Model scale: 1.1725 m/s, about 100 s (about 1.5 turns) with a 0.05 s step.
  turning(state, "kvlcc2-l7.json", 1.1725, -35.0, 100.0, 0.05);
}
BENCHMARK(BM_TurningKvlcc2Mmg)->Unit(benchmark::kMillisecond);

// Issue 20's case: the 200 s turn at the commands' default integrator; the argument is the
// tolerance's negative decimal exponent (0: the default).
double tolerance_of(const benchmark::State& state) {
  return state.range(0) > 0 ? std::pow(10.0, -double(state.range(0))) : dissel::IntegratorOptions{}.relative_tolerance;
}
void BM_TurningKvlcc2MmgDopri5_200s(benchmark::State& state) {
  turning(state, "kvlcc2-l7.json", 1.1725, -35.0, 200.0, 0.0, tolerance_of(state));
}
BENCHMARK(BM_TurningKvlcc2MmgDopri5_200s)->Arg(0)->Arg(6)->Arg(5)->Unit(benchmark::kMillisecond);

// The 5514's 600 s turn on the potential-flow hull (18 kn), after its precompute.
void BM_Turning5514FlowDopri5_600s(benchmark::State& state) {
  turning(state, "5514.json", 9.26, 35.0, 600.0, 0.0, tolerance_of(state));
}
BENCHMARK(BM_Turning5514FlowDopri5_600s)->Arg(0)->Arg(6)->Arg(5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
