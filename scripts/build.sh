#!/usr/bin/env bash
# build.sh [CMAKE_ARGS...]: configure and build blinkspot in ./build (Release).
# In CI (CI=true) warnings are errors.
set -euo pipefail
cd "$(dirname "$0")/.."
args=(-DCMAKE_BUILD_TYPE=Release)
if [ "${CI:-}" = "true" ]; then args+=(-DBLINKSPOT_WERROR=ON); fi
cmake -S . -B build "${args[@]}" "$@" >/dev/null
cmake --build build -j"$(nproc)"
