// Benchmark of the per-step hot path: exact clipping plus integration of the submerged
// hull at random attitudes, on the 5415 STL mesh (3436 facets) and the embedded offsets mesh.
// Run: build/bin/bench_hydrostatics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>

#include "dissel/geometry/submerged.h"
#include "dissel/io/offsets.h"
#include "dissel/io/stl.h"

namespace {

using dissel::Placement;
using dissel::TriangleMesh;

std::vector<Placement<double>> random_placements(int n) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> heel(-0.35, 0.35), trim(-0.02, 0.02),
      yaw(-3.14, 3.14), draft(5.5, 7.0);
  std::vector<Placement<double>> out;
  for (int i = 0; i < n; ++i) {
    auto p = dissel::placement_at_draft<double>(draft(rng), heel(rng), trim(rng), 71.0);
    const auto yaw_rotation = dissel::rotation_from_euler<double>(0.0, 0.0, yaw(rng));
    p.rotation = yaw_rotation * p.rotation;
    p.translation = yaw_rotation * p.translation;
    out.push_back(p);
  }
  return out;
}

void run(benchmark::State& state, const TriangleMesh& mesh) {
  const auto placements = random_placements(256);
  dissel::SubmergedWorkspace<double> workspace;
  std::size_t i = 0;
  double sink = 0.0;
  for (auto _ : state) {
    const auto s = dissel::integrate_submerged(mesh, placements[i++ % placements.size()], workspace);
    sink += s.volume;
    benchmark::DoNotOptimize(sink);
  }
  state.counters["facets"] = double(mesh.triangles.size());
  state.counters["us_per_1000_facets"] = benchmark::Counter(
      double(state.iterations()) * double(mesh.triangles.size()) / 1000.0,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["us_per_1000_facets"] = state.counters["us_per_1000_facets"];
}

void BM_SubmergedStl5415(benchmark::State& state) {
  static const TriangleMesh mesh =
      dissel::load_stl_mesh(std::string(DISSEL_SHARED_DATA_DIR) + "/hulls/dtmb5415.stl");
  run(state, mesh);
}
BENCHMARK(BM_SubmergedStl5415)->Unit(benchmark::kMicrosecond);

void BM_SubmergedOffsets5415(benchmark::State& state) {
  static const TriangleMesh mesh = dissel::mesh_from_offsets(
      dissel::read_offsets_csv(std::string(DISSEL_SOURCE_DIR) + "/data/hulls/dtmb5415_offsets.csv"),
      25);
  run(state, mesh);
}
BENCHMARK(BM_SubmergedOffsets5415)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
