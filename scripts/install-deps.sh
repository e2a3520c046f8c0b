#!/usr/bin/env bash
# Installs the Debian 12 packages dissel needs, only those that are missing.
# Run as root (or with sudo available). Used by scripts/run.sh and scripts/test.sh.
# lld: the sanitizer stage of scripts/test.sh links with it (a third of ld.bfd's time there).
# chromium: dissel report prints report.pdf with it; poppler-utils: the report test reads that PDF.
# chromium: the report test opens the HTML report in headless Chromium (docs/report.md).
# pybind11-dev, python3-dev, python3-numpy, python3-pytest: the Python module and its tests (docs/python.md).
# libopenmpi-dev, openmpi-bin: dissel sweep on MPI ranks, and its test on two (docs/sweep.md).
# python3-jsonschema: the test of the input files' JSON Schemas (docs/schema/README.md).
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config
          libeigen3-dev libfftw3-dev libceres-dev libnlopt-cxx-dev nlohmann-json3-dev
          libgtest-dev libcli11-dev libbenchmark-dev libopenblas-dev
          clang libclang-rt-14-dev lld gnuplot-nox chromium poppler-utils
          pybind11-dev python3-dev python3-numpy python3-pytest
          libopenmpi-dev openmpi-bin python3-jsonschema)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "dissel: installing missing packages: ${missing[*]}" >&2
if [ "$(id -u)" -eq 0 ]; then sudo=""; elif command -v sudo >/dev/null; then sudo="sudo"; else
  echo "dissel: not root and no sudo; install these packages first: ${missing[*]}" >&2; exit 1
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
