#!/usr/bin/env bash
# test.sh: set up, build, then run every test through CTest. Exit status non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh "$@"
ctest --test-dir build --output-on-failure -j"$(nproc)"
