#!/usr/bin/env bash
# run.sh CHECK RTL_DIR WORK [DEPTH] [bmc|induction|cover]: one formal check of blinkspot's `ifdef FORMAL
# properties with Yosys (read_verilog -formal, bit-blasted with techmap and abc -g AND, then
# write_smt2: z3 4.8.12 stalls on the word-level SMT2 of bs_axil_regs) and yosys-smtbmc with z3.
#   bmc        bounded model check of DEPTH clocks from reset
#   induction  the inductive step of k-induction of length DEPTH (yosys-smtbmc -i); with a
#              passing bmc of at least DEPTH clocks (the base case) a proof for every depth
#   cover      every cover() statement reached within DEPTH clocks (yosys-smtbmc -c): what the
#              bounded check's depth reaches
# The checks (the design, its parameters and the STANDALONE macros that turn a module's input
# contract into assumptions) are the cases below; docs/results/verification.md "Formal checks"
# lists what each proves. On a failure the counterexample is WORK/CHECK/trace.vcd.
set -euo pipefail
check=${1:?usage: run.sh CHECK RTL_DIR WORK [DEPTH] [bmc|induction|cover]}
rtl=${2:?RTL_DIR}
work=${3:?WORK}
here=$(cd "$(dirname "$0")" && pwd)
defines=""
flatten=""
case "$check" in
  fifo)
    files="bs_sdp_ram.v bs_fifo.v"; top=bs_fifo; depth=20
    defines="-DBS_FIFO_STANDALONE"; params="-set DEPTH 4 -set DATA_WIDTH 3" ;;
  axil_regs)
    files="bs_axil_regs.v"; top=bs_axil_regs; depth=40
    params="-set MAX_WIDTH 32 -set MAX_HEIGHT 16 -set MAX_LABELS 4" ;;
  frame_sync)
    files="bs_frame_sync.v"; top=bs_frame_sync; depth=30
    defines="-DBS_FRAME_SYNC_STANDALONE"; params="-set COL_WIDTH 3" ;;
  cell_accumulator|cell_accumulator_proof)
    # the front end as wired in blinkspot_top: frame_sync -> binarize -> cell_accumulator;
    # cell_accumulator_proof adds the cross-stage invariants that k-induction needs
    # (BS_FORMAL_FRONT_END: the trackers on formal-only ports, bs_formal_front_end.v); they
    # make a bounded run about four times slower (22 clocks: 239 s instead of 57 s), hence two
    # cases: the bounded check without them, the proof (base case and induction step, k = 4)
    # with them
    files="bs_sdp_ram.v bs_frame_sync.v bs_binarize.v bs_cell_accumulator.v $here/bs_formal_front_end.v $here/bs_formal_cell_stream.v"
    top=bs_formal_front_end; depth=22
    defines="-DBS_FRAME_SYNC_STANDALONE"; params="-set COL_WIDTH 2"
    if [ "$check" = cell_accumulator_proof ]; then
      defines="$defines -DBS_FORMAL_FRONT_END -DBS_FORMAL_RAM_PEEK"; depth=4
    fi ;;
  data_selector)
    files="bs_data_selector.v"; top=bs_data_selector; depth=24
    defines="-DBS_DATA_SELECTOR_STANDALONE"; params="-set FREE_WIDTH 5" ;;
  record_builder|record_builder_fifo8|record_builder_proof|record_builder_fifo8_proof)
    # the output path as wired in blinkspot_top: record_builder -> data_selector -> output FIFO,
    # at blinkspot_top's smallest output FIFO (16 words) or at the record builder's own smallest
    # (8 words, FREE_WIDTH 4: room for exactly a header and its trailer), which fills within the
    # reachable depth, so that the drop policy's room checks are exercised
    files="bs_sdp_ram.v bs_fifo.v bs_crc32.v bs_record_builder.v bs_data_selector.v $here/bs_formal_output_path.v"
    top=bs_formal_output_path; depth=17
    defines="-DBS_RECORD_BUILDER_STANDALONE"; params="-set OUT_FIFO_DEPTH 16"
    case "$check" in *fifo8*) params="-set OUT_FIFO_DEPTH 8" ;; esac
    # *_proof: the same check with the cross-stage invariants that k-induction needs
    # (BS_FORMAL_OUTPUT_PATH, BS_FORMAL_RAM_PEEK: trackers and the item FIFO's storage on
    # formal-only ports); base case and induction step at k = 4
    case "$check" in
      *_proof) defines="$defines -DBS_FORMAL_OUTPUT_PATH -DBS_FORMAL_RAM_PEEK"; depth=4 ;;
    esac ;;
  labeler|labeler_frame|labeler_w32|labeler_recycle)
    # bs_labeler alone (flattened: z3 is about 2.5 times faster on it), its input contract assumed: 16 pixels (4 cells) wide, 2 cell rows, 4 labels, any frames (labeler);
    # the same with one frame right after reset (labeler_frame: deep enough for a REGION); one
    # frame 32 pixels (8 cells) wide, where 4 labels can run out (labeler_w32); one frame of
    # three cell rows, where a label is reused within the frame (labeler_recycle)
    files="bs_sdp_ram.v $(cd "$rtl" && ls bs_labeler*.v) $here/bs_formal_cell_stream.v"; top=bs_labeler; depth=14
    defines="-DBS_LABELER_STANDALONE"; flatten="flatten;"
    params="-set MAX_WIDTH 16 -set MAX_HEIGHT 8 -set MAX_LABELS 4"
    if [ "$check" = labeler_frame ]; then
      defines="$defines -DBS_LABELER_FORMAL_ONE_FRAME"; depth=33
    fi
    if [ "$check" = labeler_recycle ]; then
      # one frame of three cell rows: a region of row 0 completes and its label is freed, and
      # row 2 takes it back from the free FIFO (label reuse within a frame)
      params="-set MAX_WIDTH 16 -set MAX_HEIGHT 12 -set MAX_LABELS 4"
      defines="$defines -DBS_LABELER_FORMAL_ONE_FRAME -DBS_LABELER_RECYCLE_COVER"; depth=58
    fi
    if [ "$check" = labeler_w32 ]; then
      params="-set MAX_WIDTH 32 -set MAX_HEIGHT 8 -set MAX_LABELS 4"
      defines="$defines -DBS_LABELER_FORMAL_ONE_FRAME -DBS_LABELER_DEEP_COVER"; depth=41
    fi ;;
  top)
    files="bs_sdp_ram.v bs_fifo.v bs_crc32.v bs_axil_regs.v bs_frame_sync.v bs_binarize.v bs_cell_accumulator.v $(cd "$rtl" && ls bs_labeler*.v) bs_record_builder.v bs_data_selector.v blinkspot_top.v $here/bs_formal_cell_stream.v"
    top=blinkspot_top; depth=12
    params="-set MAX_WIDTH 16 -set MAX_HEIGHT 16 -set MAX_LABELS 4 -set OUT_FIFO_DEPTH 16 -set ITEM_FIFO_DEPTH 4" ;;
  *) echo "run.sh: unknown check $check" >&2; exit 2 ;;
esac
depth=${4:-$depth}
mode=${5:-bmc}
srcs=""
for f in $files; do
  case "$f" in /*) srcs="$srcs $f" ;; *) srcs="$srcs $rtl/$f" ;; esac
done
mkdir -p "$work/$check" && cd "$work/$check"
chparam=""
[ -n "$params" ] && chparam="chparam $params $top;"
yosys -q -l yosys.log -p "read_verilog -formal -DFORMAL $defines -I$rtl/include $srcs; \
  $chparam prep -top $top; $flatten async2sync; memory_map; opt -fast; techmap; opt -fast; abc -g AND; \
  opt_clean; dffunmap; write_smt2 -wires $check.smt2"
flag=""
[ "$mode" = induction ] && flag="-i"
[ "$mode" = cover ] && flag="-c"
echo "run.sh: $check, $mode, $depth clocks"
rc=0
yosys-smtbmc -s z3 $flag -t "$depth" --dump-vcd trace.vcd "$check.smt2" > smtbmc.log 2>&1 || rc=$?
tr '\r' '\n' < smtbmc.log | sed 's/##/\n##/g' | grep '^##' | sed 's/^## *//' > summary.log
grep -E 'step' summary.log | tail -1
grep -E 'failed|unsatisfiable|Assert|successful|Reached|Unreached|Status' summary.log
exit $rc
