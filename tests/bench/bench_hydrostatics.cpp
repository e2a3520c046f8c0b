// Benchmark of the per-step hot path: exact clipping plus integration of the submerged
// hull at random attitudes, on the 5415 STL mesh (3436 facets) and the embedded offsets mesh
// (5892 facets): integrate_submerged (every facet, earth coordinates; double and, as the
// right-hand side used to run it under the inverse, Jet<13>), and the right-hand side's
// path, submerged_body (geometry/submerged_body.h: tree of surface moments, only the cut
// facets clipped, derivatives in the 4 inputs chained once).
// Run: build/bin/bench_hydrostatics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <type_traits>

#include "dissel/geometry/submerged.h"
#include "dissel/geometry/submerged_body.h"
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

const TriangleMesh& offsets_mesh() {
  static const TriangleMesh mesh = dissel::mesh_from_offsets(
      dissel::read_offsets_csv(std::string(DISSEL_SOURCE_DIR) + "/data/hulls/dtmb5415_offsets.csv"), 25);
  return mesh;
}
// The 5514's centre of gravity (data/ships/5514.json).
const Eigen::Vector3d kCog5514(69.67, 0.0, 8.55);

using Jet13 = ceres::Jet<double, 13>;

// integrate_submerged with a Jet<13> through every vertex: the 12 states' and the rudder's
// derivatives, as hydrostatic_wrench carried them before submerged_body.
void BM_SubmergedOffsets5415Jet13(benchmark::State& state) {
  const TriangleMesh& mesh = offsets_mesh();
  const auto placements = random_placements(64);
  dissel::SubmergedWorkspace<Jet13> workspace;
  std::size_t i = 0;
  double sink = 0.0;
  for (auto _ : state) {
    const auto& p = placements[i++ % placements.size()];
    dissel::Placement<Jet13> pj;
    for (int r = 0; r < 3; ++r) {
      pj.translation[r] = Jet13(p.translation[r], r);
      for (int c = 0; c < 3; ++c) pj.rotation(r, c) = Jet13(p.rotation(r, c), 3 + (3 * r + c) % 9);
    }
    const auto s = dissel::integrate_submerged(mesh, pj, workspace);
    sink += s.volume.v[2];
    benchmark::DoNotOptimize(sink);
  }
  state.counters["facets"] = double(mesh.triangles.size());
}
BENCHMARK(BM_SubmergedOffsets5415Jet13)->Unit(benchmark::kMicrosecond);

template <typename T>
void submerged_body_run(benchmark::State& state) {
  const auto tables = dissel::submerged_body_tables(offsets_mesh(), kCog5514);
  const auto placements = random_placements(256);
  std::size_t i = 0;
  double sink = 0.0;
  for (auto _ : state) {
    const auto& p = placements[i++ % placements.size()];
    dissel::Vector3<T> up;
    for (int c = 0; c < 3; ++c) up[c] = T(p.rotation(2, c));
    T z = T(p.to_earth(kCog5514).z());
    if constexpr (!std::is_same_v<T, double>) {
      for (int c = 0; c < 3; ++c) up[c].v[3 + c] = 1.0;
      z.v[2] = 1.0;
    }
    const dissel::SubmergedBody<T> s = dissel::submerged_body<T>(*tables, up, z);
    sink += dissel::value_of(s.volume);
    benchmark::DoNotOptimize(sink);
  }
  state.counters["facets"] = double(offsets_mesh().triangles.size());
}
void BM_SubmergedBodyOffsets5415(benchmark::State& state) { submerged_body_run<double>(state); }
void BM_SubmergedBodyOffsets5415Jet13(benchmark::State& state) { submerged_body_run<Jet13>(state); }
BENCHMARK(BM_SubmergedBodyOffsets5415)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SubmergedBodyOffsets5415Jet13)->Unit(benchmark::kMicrosecond);

void BM_SubmergedStl5415(benchmark::State& state) {
  static const TriangleMesh mesh =
      dissel::load_stl_mesh(std::string(DISSEL_SHARED_DATA_DIR) + "/hulls/dtmb5415.stl");
  run(state, mesh);
}
BENCHMARK(BM_SubmergedStl5415)->Unit(benchmark::kMicrosecond);

void BM_SubmergedOffsets5415(benchmark::State& state) { run(state, offsets_mesh()); }
BENCHMARK(BM_SubmergedOffsets5415)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
