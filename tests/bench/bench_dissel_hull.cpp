// Cost of the potential-flow hull model (docs/dissel-hull.md): the once-per-geometry double-
// body solve on the 5415 STL (3436 facets) and on the offsets hull (5892 facets), and the
// per-step pressure integration over the instantaneous wetted surface, in double and with
// ceres::Jet derivatives (13 wide, as the inverse uses): the fast path (precomputed quadratic
// forms, docs/dissel-hull.md "Speed") against the reference full loop, in the same run.
// Run: build/bin/bench_dissel_hull --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <ceres/jet.h>

#include <filesystem>
#include <map>
#include <memory>

#include "dissel/dynamics/model.h"
#include "dissel/hydro/double_body.h"
#include "dissel/io/offsets.h"
#include "dissel/io/ship_file.h"
#include "dissel/io/stl.h"

namespace {

const std::string kData = std::string(DISSEL_SOURCE_DIR) + "/data/ships/";

void solve(benchmark::State& state, const dissel::TriangleMesh& hull, double draft, double x_ref) {
  const auto rest = dissel::placement_at_draft<double>(draft, 0.0, 0.0, x_ref);
  int panels = 0;
  for (auto _ : state) {
    const dissel::DoubleBody body = dissel::solve_double_body(hull, rest, Eigen::Vector3d(x_ref, 0, 8.55), 1026.0);
    panels = int(body.panels.size());
    benchmark::DoNotOptimize(body.added_mass(0, 0));
  }
  state.counters["facets"] = double(hull.triangles.size());
  state.counters["wetted_panels"] = panels;
}

void BM_DoubleBody5415Stl(benchmark::State& state) {
  const std::string stl = std::string(DISSEL_SOURCE_DIR) + "/../shared/data/hulls/dtmb5415.stl";
  if (!std::filesystem::exists(stl)) {
    state.SkipWithError("../shared/data/hulls/dtmb5415.stl not found");
    return;
  }
  solve(state, dissel::load_stl_mesh(stl), 6.15, 71.0);
}
BENCHMARK(BM_DoubleBody5415Stl)->Unit(benchmark::kSecond)->UseRealTime();

void BM_DoubleBody5514Offsets(benchmark::State& state) {
  solve(state, dissel::load_ship(kData + "5514.json").hull, 6.585, 71.0);
}
BENCHMARK(BM_DoubleBody5514Offsets)->Unit(benchmark::kSecond)->UseRealTime();

// The 5514 with the potential-flow hull, on its own offsets hull (girth points 25: 5892
// facets; 13 and 37 for the growth with the facet count) or on the 5415 STL (3436 facets).
const dissel::SimulationModel& model_for(const std::string& hull) {
  static std::map<std::string, std::unique_ptr<dissel::SimulationModel>> models;
  auto& slot = models[hull];
  if (!slot) {
    dissel::Ship ship = dissel::load_ship(kData + "5514.json");
    if (hull == "stl") {
      ship.hull = dissel::load_stl_mesh(std::string(DISSEL_SOURCE_DIR) + "/../shared/data/hulls/dtmb5415.stl");
    } else if (hull != "offsets25") {
      const int girth = std::stoi(hull.substr(7));
      ship.hull = dissel::mesh_from_offsets(
          dissel::read_offsets_csv(std::string(DISSEL_SOURCE_DIR) + "/data/hulls/dtmb5415_offsets.csv"), girth);
    }
    slot = std::make_unique<dissel::SimulationModel>(dissel::build_simulation_model(ship));
  }
  return *slot;
}

// One right-hand-side evaluation of the hull force at 9 m/s, v = 0.6 m/s, r = -0.01 rad/s,
// heeled `heel` (the rest trim and sinkage), with the fast path or the reference full loop.
// With Jets, every one of the 13 state variables carries a derivative, as in the inverse.
template <typename T>
void pressure(benchmark::State& state, const std::string& hull_name, bool reference, double heel = 0.08,
              const dissel::DisselHullModel* other = nullptr) {
  if (hull_name == "stl" && !std::filesystem::exists(std::string(DISSEL_SOURCE_DIR) + "/../shared/data/hulls/dtmb5415.stl")) {
    state.SkipWithError("../shared/data/hulls/dtmb5415.stl not found");
    return;
  }
  const dissel::SimulationModel& model = model_for(hull_name);
  const auto& hull = other ? *other : std::get<dissel::DisselHullModel>(model.hull_model);
  dissel::StateVector<double> x = dissel::rest_state(model, 9.0, 0.0);
  x(dissel::kV) = 0.6;
  x(dissel::kR) = -0.01;
  x(dissel::kRoll) += heel;
  dissel::StateVector<T> xt;
  for (int i = 0; i < dissel::kStateSize; ++i) xt(i) = T(x(i));
  if constexpr (!std::is_same_v<T, double>)
    for (int i = 0; i < dissel::kStateSize; ++i) xt(i).v[i] = 1.0;
  dissel::ModelParameters<T> params;
  const dissel::KinematicState<T> k = dissel::kinematic_state(xt);
  dissel::DisselHullBreakdown<T> bd;
  for (auto _ : state) {
    const dissel::Wrench<T> w = reference ? hull.evaluate_reference(k, params, &bd) : hull.evaluate_detailed(k, params, &bd);
    benchmark::DoNotOptimize(w.force.x());
  }
  // The wet facets (any vertex below the waterline), as the reference loop counts them.
  const dissel::KinematicState<double> kd = dissel::kinematic_state(x);
  const Eigen::Vector3d up(kd.rotation(2, 0), kd.rotation(2, 1), kd.rotation(2, 2));
  int wet = 0;
  for (const auto& t : hull.data->hull.triangles) {
    bool any = false;
    for (int v = 0; v < 3; ++v)
      any = any || up.dot(hull.data->hull.vertices[t[v]] - hull.data->cog_hull_m) + kd.cog_earth.z() < 0.0;
    wet += any;
  }
  state.counters["facets"] = double(hull.data->hull.triangles.size());
  state.counters["wet_facets"] = wet;
}
void BM_Pressure5514Double(benchmark::State& state) { pressure<double>(state, "offsets25", false); }
void BM_Pressure5514DoubleReference(benchmark::State& state) { pressure<double>(state, "offsets25", true); }
void BM_Pressure5514Jet13(benchmark::State& state) { pressure<ceres::Jet<double, 13>>(state, "offsets25", false); }
void BM_Pressure5514Jet13Reference(benchmark::State& state) {
  pressure<ceres::Jet<double, 13>>(state, "offsets25", true);
}
BENCHMARK(BM_Pressure5514Double)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Pressure5514DoubleReference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Pressure5514Jet13)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Pressure5514Jet13Reference)->Unit(benchmark::kMicrosecond);

// Heeled 10 degrees more (the rest-relative deep sum partly taken apart).
void BM_Pressure5514Heel10Double(benchmark::State& state) { pressure<double>(state, "offsets25", false, 0.1745); }
void BM_Pressure5514Heel10Jet13(benchmark::State& state) {
  pressure<ceres::Jet<double, 13>>(state, "offsets25", false, 0.1745);
}
BENCHMARK(BM_Pressure5514Heel10Double)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Pressure5514Heel10Jet13)->Unit(benchmark::kMicrosecond);

// Growth with the facet count: the 5415 STL, and the offsets hull with 13 and 37 girth points.
void BM_Pressure5415StlDouble(benchmark::State& state) { pressure<double>(state, "stl", false); }
void BM_Pressure5415StlDoubleReference(benchmark::State& state) { pressure<double>(state, "stl", true); }
void BM_Pressure5415StlJet13(benchmark::State& state) { pressure<ceres::Jet<double, 13>>(state, "stl", false); }
void BM_PressureGirth13Double(benchmark::State& state) { pressure<double>(state, "offsets13", false); }
void BM_PressureGirth13DoubleReference(benchmark::State& state) { pressure<double>(state, "offsets13", true); }
void BM_PressureGirth37Double(benchmark::State& state) { pressure<double>(state, "offsets37", false); }
void BM_PressureGirth37DoubleReference(benchmark::State& state) { pressure<double>(state, "offsets37", true); }
BENCHMARK(BM_Pressure5415StlDouble)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Pressure5415StlDoubleReference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Pressure5415StlJet13)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PressureGirth13Double)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PressureGirth13DoubleReference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PressureGirth37Double)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PressureGirth37DoubleReference)->Unit(benchmark::kMicrosecond);

// The tables' shape (speed only, never the result): deep margin in cm (the default 0) and
// leaf size (the default 8), at the bench attitude and heeled 10 degrees more.
void BM_Pressure5514Tables(benchmark::State& state) {
  const dissel::SimulationModel& model = model_for("offsets25");
  const auto& hull = std::get<dissel::DisselHullModel>(model.hull_model);
  auto copy = std::make_shared<dissel::DisselHullData>(*hull.data);
  dissel::build_pressure_tables(*copy, dissel::rest_placement(model), 0.01 * double(state.range(0)),
                                int(state.range(1)));
  const dissel::DisselHullModel other{copy};
  pressure<double>(state, "offsets25", false, state.range(2) ? 0.1745 : 0.08, &other);
  state.counters["margin_m"] = copy->fast.margin_m;
}
BENCHMARK(BM_Pressure5514Tables)
    ->ArgsProduct({{0, 100, 240, 400}, {4, 8, 16}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

// The whole once-per-geometry precompute of the KVLCC2 L7 on the potential-flow hull
// (data/ships/kvlcc2-l7-dissel.json: the full-scale table scaled, 25 girth points): double
// body, lattice, Kirchhoff anchor and pressure tables, as build_simulation_model does it.
// Issue 15's target: within 5 s. Each iteration changes the viscosity by a relative 1e-12
// so that the process's geometry cache misses (it would return the first build).
void BM_Kvlcc2DisselPrecompute(benchmark::State& state) {
  const dissel::Ship base = dissel::load_ship(kData + "kvlcc2-l7-dissel.json");
  static int n = 0;  // across repetitions too
  for (auto _ : state) {
    dissel::Ship ship = base;
    ship.water.kinematic_viscosity_m2_s *= 1.0 + 1e-12 * ++n;
    const dissel::SimulationModel model = dissel::build_simulation_model(ship);
    benchmark::DoNotOptimize(model.added_mass(1, 1));
  }
  state.counters["facets"] = double(base.hull.triangles.size());
}
BENCHMARK(BM_Kvlcc2DisselPrecompute)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
