#!/usr/bin/env bash
# Quick start, command 2: installs what is missing, builds and runs every test.
#   1. Release build, the whole ctest suite;
#   2. ASan+UBSan build (-DDISSEL_SANITIZE=ON) of the libraries and their tests, without the
#      command-line program and its process-level tests, the ctest suite again (the
#      potential-flow hull tests on coarser meshes of the same hulls, less a few 5514 tests
#      named below);
#   3. each libFuzzer target for a bounded time (scripts/fuzz.sh).
# --quick runs step 1 only. FUZZ_SECONDS (default 10) sets the time per fuzz target.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
[ "${1:-}" = "--quick" ] && quick=1
bash scripts/install-deps.sh
jobs=$(nproc)

echo "== Release build and tests"
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$jobs"
[ $quick -eq 1 ] && exit 0

echo "== Sanitizer build (ASan + UBSan, clang) and tests"
# -O1 without debug information: the sanitizers need no more, and the build is about a third
# shorter than RelWithDebInfo (CI budget, docs/performance.md). Clang (installed for the fuzz
# stage) compiles this tree in about three quarters of GCC's CPU time (inverse.cpp in half),
# and a second compiler's warnings and sanitizer come with it. An existing tree keeps its
# compiler and generator.
generator=()  # Ninja for a new tree, as in scripts/build.sh
if [ ! -f build-sanitize/CMakeCache.txt ]; then
  if command -v ninja >/dev/null; then generator=(-G Ninja); fi
  if command -v clang++ >/dev/null; then generator+=(-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang); fi
fi
# The driver code (the test programs' own units) at -O0: mostly template instantiation
# (gtest, nlohmann/json, Eigen), it compiles in about half the time,
# while the libraries it drives stay at -O1 (docs/performance.md). Linked by lld where it is
# installed (a third of ld.bfd's time for these instrumented programs).
linker=()
if [ ! -f build-sanitize/CMakeCache.txt ] && command -v ld.lld >/dev/null; then linker=(-DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld); fi
# The command-line program is not built here (-DDISSEL_BUILD_CLI=OFF), nor the CLI and report
# tests that run it as a process: the sanitizers check the libraries (the readers, the
# solvers, the models), which every other test drives directly, and the fuzzers drive the
# readers. The CLI's own code (flag parsing and the writing of results) is covered by the
# Release stage's CLI tests. That saves a third of this stage's compilation
# (docs/performance.md).
cmake "${generator[@]}" "${linker[@]}" -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O1 \
  -DDISSEL_SANITIZE=ON -DDISSEL_BUILD_BENCHMARKS=OFF -DDISSEL_BUILD_CLI=OFF -DDISSEL_BUILD_PYTHON=OFF -DDISSEL_DRIVER_CXX_FLAGS=-O0 >/dev/null
cmake --build build-sanitize -j"$jobs"
# The tests that build a potential-flow hull from a ship file of data/ships/ (the Wigley, the
# 5514) run here on a coarser mesh of the same hull (tests/support/hull_test_ships.h): the
# double-body precompute of the full meshes, 1-3 s in Release, takes 100-150 s under ASan at
# -O1, near or past the 300 s per-test limit on a loaded machine. Left out here (they run in
# the Release stage above): the tests that read the campaign files, which name the full 5514
# mesh, and the 5514 inverse round trips (a least-squares fit with Jet
# derivatives through every step, minutes under ASan); the code they exercise is the same as
# that of the hull, captive and inverse tests that do run here. Also left out: the tests
# named *Flow5514* (symmetry, energy and step convergence of the full 5514 hull, 600 s runs
# and whole-versus-half solves: their point is the full mesh). And the two repeated-trial
# statistics (InverseCoverage: 50 inversions; Twin.Kvlcc2*: 60 fits;
# TimeSeries.SegmentIntervalsCover*: 24 fits of time series in segments): their point is the
# count of draws, and the code they run is that of the single inversions and fits here. And
# the KVLCC2 potential-flow hull's self-propulsion (its full mesh's precompute, the 5514's code).
slow_under_asan='Flow5514|Kvlcc2Flow\.|CampaignFiles\.|inverse_roundtrip_5514_test\.|InverseCoverage\.|Twin\.Kvlcc2|TimeSeries\.SegmentIntervalsCover'
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-sanitize --output-on-failure -j"$jobs" -E "$slow_under_asan"

echo "== Fuzzing every reader for ${FUZZ_SECONDS:-10} s each"
bash scripts/fuzz.sh "${FUZZ_SECONDS:-10}"
