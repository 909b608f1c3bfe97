#!/usr/bin/env bash
# formal_deep.sh [WORK_DIR]: the formal checks too long for the CI run (BLINKSPOT_WITH_DEEP_FORMAL,
# testbenches/formal/CMakeLists.txt), one after the other:
#   - bs_labeler's properties through the exhaustion of its 4 labels, one frame 32 pixels wide,
#     41 clocks from reset (35 before session 15's three pipeline stages: about 10 minutes of one
#     core on the Zen 1 machine then);
#   - label reuse within a frame, one frame of three cell rows 16 pixels wide: the cover that
#     reaches a label taken back from the free FIFO (clock 55; 43 before session 15), then the
#     properties through it, 58 clocks (docs/results/verification.md, "Formal checks", for the
#     times).
# Prints yosys-smtbmc's "Status: PASSED" or the failing assertion and the counterexample's path
# for each; exits non-zero if any fails. WORK_DIR defaults to build-formal-deep/.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(realpath -m "${1:-$root/build-formal-deep}")
status=0
run() { "$root/testbenches/formal/run.sh" "$1" "$root/rtl" "$work" "$2" "$3" || status=1; }
run labeler_w32 41 bmc
run labeler_recycle 56 cover
run labeler_recycle 58 bmc
exit $status
