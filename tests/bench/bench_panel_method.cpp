// Benchmark of the closed-body radiation solve (solve_radiation: the influence passes on both
// cores, OpenBLAS's LU) on the meshes of docs/convergence.md: the latitude-longitude sphere on
// its quadrilaterals (the direct formulation, the default) and the same facets as triangles,
// the icosphere, and the source formulation on the same meshes for the ratio.
// Run: build/bin/bench_panel_method --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "dissel/hydro/panel_method.h"
#include "support/test_bodies.h"

namespace {

dissel::PanelOptions options(int formulation, bool merge) {
  dissel::PanelOptions o;
  o.formulation = formulation == 0 ? dissel::PanelFormulation::kDirect : dissel::PanelFormulation::kSource;
  o.merge_coplanar_pairs = merge;
  return o;
}

// Arguments: bands, sectors, formulation (0 direct, 1 source), merge (0, 1).
void BM_UvSphere(benchmark::State& state) {
  const dissel::TriangleMesh mesh = dissel::test::make_uv_sphere(1.0, int(state.range(0)), int(state.range(1)));
  const dissel::PanelOptions o = options(int(state.range(2)), state.range(3) != 0);
  int unknowns = 0;
  for (auto _ : state) {
    const dissel::PanelSolution s = dissel::solve_radiation(mesh, Eigen::Vector3d::Zero(), o);
    unknowns = s.unknowns;
    benchmark::DoNotOptimize(s.potential.data());
  }
  state.counters["unknowns"] = unknowns;
}
BENCHMARK(BM_UvSphere)
    ->Args({32, 64, 0, 1})
    ->Args({45, 90, 0, 1})
    ->Args({32, 64, 0, 0})
    ->Args({32, 64, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Arguments: level, formulation.
void BM_Icosphere(benchmark::State& state) {
  const dissel::TriangleMesh mesh = dissel::test::make_icosphere(1.0, int(state.range(0)));
  const dissel::PanelOptions o = options(int(state.range(1)), true);
  for (auto _ : state) {
    const dissel::PanelSolution s = dissel::solve_radiation(mesh, Eigen::Vector3d::Zero(), o);
    benchmark::DoNotOptimize(s.potential.data());
  }
  state.counters["unknowns"] = double(mesh.triangles.size());
}
BENCHMARK(BM_Icosphere)->Args({3, 0})->Args({4, 0})->Args({4, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
