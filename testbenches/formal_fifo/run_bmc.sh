#!/usr/bin/env bash
# run_bmc.sh RTL_DIR WORK: bounded model check (20 clocks, z3) of bs_fifo's FORMAL properties
# (count + free = DEPTH, count <= DEPTH, the output stable while the consumer stalls), with the
# producer's contract (no push into a full RAM) assumed. DEPTH 4, 3-bit words.
set -euo pipefail
rtl=${1:?RTL_DIR}; work=${2:?WORK}
mkdir -p "$work" && cd "$work"
yosys -q -p "read_verilog -formal -DFORMAL -DBS_FIFO_STANDALONE -I$rtl/include $rtl/bs_sdp_ram.v $rtl/bs_fifo.v; \
  chparam -set DEPTH 4 -set DATA_WIDTH 3 bs_fifo; prep -top bs_fifo; async2sync; dffunmap; \
  write_smt2 -wires fifo.smt2"
yosys-smtbmc -s z3 -t 20 fifo.smt2 | tail -1
