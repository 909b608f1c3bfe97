#!/usr/bin/env bash
# regress.sh FRAMES SEED [--coverage]: the long random co-simulation regression: FRAMES random
# frames through the Verilated blinkspot_top and its C++ model in lockstep (every output pin
# every clock; complete records also against the fast path), in runs of 250 frames seeded from
# SEED. A failure prints the frame, clock, pin, both values and the FST trace of the window.
# --coverage uses the line-coverage build of the RTL and prints verilator_coverage's total
# (annotated sources in $BUILD/coverage/annotated).
# BUILD (default ./build) is the CMake build directory to use.
set -euo pipefail
frames=${1:?usage: regress.sh FRAMES SEED [--coverage]}
seed=${2:?usage: regress.sh FRAMES SEED [--coverage]}
root=$(cd "$(dirname "$0")/.." && pwd)
# Absolute, so that a BUILD relative to the caller still names it after the cd below.
build=$(realpath -m "${BUILD:-$root/build}")
[ -f "$build/CMakeCache.txt" ] || cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
mkdir -p "$build/regress"
cd "$build/regress"
if [ "${3:-}" = "--coverage" ]; then
  cmake --build "$build" --target cosim_regress_cov -j2 >/dev/null
  cov="$build/coverage"
  rm -rf "$cov" && mkdir -p "$cov/parts"
  BLINKSPOT_COVERAGE_DIR="$cov/parts" "$build/testbenches/cosim/cosim_regress_cov" "$frames" "$seed"
  verilator_coverage --write "$cov/merged.dat" "$cov"/parts/*.dat
  verilator_coverage --annotate "$cov/annotated" --annotate-min 1 "$cov/merged.dat" | tail -3
else
  cmake --build "$build" --target cosim_regress -j2 >/dev/null
  "$build/testbenches/cosim/cosim_regress" "$frames" "$seed"
fi
