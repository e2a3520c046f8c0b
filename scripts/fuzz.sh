#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer + UBSan) and runs each one for a
# fixed time (JOBS targets side by side) on a scratch copy of its seed corpus, so the
# repository is never modified.
# Exits non-zero if any target crashes, and prints where the crashing input was saved.
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
#   SECONDS_PER_TARGET  default 20
#   TARGET              stl csv offsets ship_json (default: all four)
# Environment: DISSEL_FUZZ_BUILD_DIR (default <repo>/build-fuzz), JOBS (default 2).
#
# After fixing a crash, keep its input under tests/fuzz/regressions/<target>/ with a
# descriptive name, so that the ordinary test build replays it.
set -euo pipefail

seconds="${1:-20}"
[[ $# -gt 0 ]] && shift
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [[ "$seconds" -lt 1 ]]; then
  echo "usage: $0 [SECONDS_PER_TARGET] [stl|csv|offsets|ship_json ...]" >&2
  exit 2
fi
targets=("$@")
[[ ${#targets[@]} -eq 0 ]] && targets=(stl csv offsets ship_json)

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DISSEL_FUZZ_BUILD_DIR:-$repo/build-fuzz}"
fuzz_dir="$repo/tests/fuzz"

for t in "${targets[@]}"; do
  if [[ ! -f "$fuzz_dir/fuzz_$t.cpp" ]]; then
    echo "unknown fuzz target '$t' (no tests/fuzz/fuzz_$t.cpp)" >&2
    exit 2
  fi
done

# A tree configured earlier with another compiler cannot be switched to clang in place.
if [[ -f "$build/CMakeCache.txt" ]] &&
   ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang' "$build/CMakeCache.txt"; then
  echo "$build was configured without clang; remove it or set DISSEL_FUZZ_BUILD_DIR" >&2
  exit 2
fi

echo "== configuring and building $build"
CXX="${CXX:-clang++}" cmake -S "$repo" -B "$build" -DDISSEL_BUILD_FUZZERS=ON \
  -DDISSEL_BUILD_TESTS=OFF -DDISSEL_BUILD_BENCHMARKS=OFF -DDISSEL_BUILD_PYTHON=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "${JOBS:-2}" --target "${targets[@]/#/fuzz_}"

scratch="$(mktemp -d "${TMPDIR:-/tmp}/dissel-fuzz.XXXXXX")"
# One target: seeds and past regressions start the run, new inputs go to the scratch corpus.
# Its report goes to $scratch/$t.report, its exit code to $scratch/$t.rc.
run_target() {
  local t="$1"
  local corpus="$scratch/corpus/$t" artifacts="$scratch/artifacts/$t" log="$scratch/$t.log" report="$scratch/$t.report"
  mkdir -p "$corpus" "$artifacts"
  for seeds in "$fuzz_dir/corpus/$t" "$fuzz_dir/regressions/$t"; do
    if [[ -d "$seeds" ]]; then cp -R "$seeds/." "$corpus/"; fi
  done
  local dict=()
  [[ -f "$fuzz_dir/dict/$t.dict" ]] && dict=("-dict=$fuzz_dir/dict/$t.dict")
  echo "== fuzz_$t for ${seconds}s (log: $log)" >"$report"
  local rc=0
  "$build/bin/fuzz_$t" "$corpus" "${dict[@]}" -max_total_time="$seconds" -rss_limit_mb=2048 \
    -timeout=10 -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/" >"$log" 2>&1 || rc=$?
  if [[ $rc -ne 0 ]]; then
    {
      echo "!! fuzz_$t failed (exit $rc); last lines of the log:"
      tail -n 40 "$log" | sed 's/^/   /'
      echo "!! crashing input(s) saved in $artifacts:"
      ls -1 "$artifacts" | sed "s|^|   $artifacts/|"
      echo "!! reproduce with: $build/bin/fuzz_$t <input>"
    } >>"$report"
  else
    { grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb)' "$log" | sed 's/^/   /' || true
      echo "   corpus now $(ls -1 "$corpus" | wc -l) inputs"; } >>"$report"
  fi
  echo "$rc" >"$scratch/$t.rc"
}
# The targets run side by side, JOBS at a time (each fuzzer is one process on one core); the
# reports are printed in the targets' order.
running=0
for t in "${targets[@]}"; do
  run_target "$t" &
  running=$((running + 1))
  if [[ $running -ge "${JOBS:-2}" ]]; then wait -n || true; running=$((running - 1)); fi
done
wait
failed=()
for t in "${targets[@]}"; do
  cat "$scratch/$t.report"
  [[ "$(cat "$scratch/$t.rc" 2>/dev/null)" == 0 ]] || failed+=("$t")
done

if [[ ${#failed[@]} -gt 0 ]]; then
  echo "== FAILED: ${failed[*]} (scratch folder kept: $scratch)"
  exit 1
fi
rm -rf "$scratch"
echo "== all ${#targets[@]} target(s) ran ${seconds}s without a crash"
