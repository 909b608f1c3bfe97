#!/usr/bin/env bash
# formal_deep.sh [WORK_DIR]: the formal checks too long for the CI run (BLINKSPOT_WITH_DEEP_FORMAL,
# testbenches/formal/CMakeLists.txt): bs_labeler's properties through the exhaustion of its 4
# labels, one frame 32 pixels wide, 35 clocks from reset (about 10 minutes of one core on the
# project's machine). Prints yosys-smtbmc's "Status: PASSED" or the failing assertion and the
# counterexample's path. WORK_DIR defaults to build-formal-deep/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(realpath -m "${1:-$root/build-formal-deep}")
"$root/testbenches/formal/run.sh" labeler_w32 "$root/rtl" "$work" 35 bmc
