#!/usr/bin/env bash
# Configures and builds dissel into build/ (Release). Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
# A new tree uses Ninja, which compiles each target's units without waiting for the libraries
# it links to be linked (the Makefile generator waits); an existing tree keeps its generator.
generator=()
if [ ! -f build/CMakeCache.txt ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
cmake "${generator[@]}" -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$(nproc)"
