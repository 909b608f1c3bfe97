#!/usr/bin/env bash
# test.sh: set up, build, then run every test through CTest, then the co-simulation tests again
# built by a second compiler (scripts/test_clang.sh: clang++ -O3 from a snapshot, about 4 min; skip it
# with BLINKSPOT_SKIP_CLANG=1). Exit status non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh "$@"
ctest --test-dir build --output-on-failure -j"$(nproc)"
if [ "${BLINKSPOT_SKIP_CLANG:-0}" != 1 ]; then scripts/test_clang.sh; fi
