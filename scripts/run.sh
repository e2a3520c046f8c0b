#!/usr/bin/env bash
# Quick start, command 1: installs what is missing, builds, and runs the main job on the
# embedded default ship (data/ships/5514.json): its free-floating equilibrium and its
# hydrostatics there.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ship=data/ships/5514.json
build/bin/dissel equilibrium "$ship"
echo
build/bin/dissel gz "$ship" --angles-deg 0:10:60
