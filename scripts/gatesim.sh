#!/usr/bin/env bash
# gatesim.sh [JSON...]: gate-level simulation of the ECP5 netlist of blinkspot_top, checked clock
# by clock against the C++ model. For each Yosys synth_ecp5 netlist JSON (default: the current
# RTL synthesized here twice, with the default mapping and with -abc9, into build-gate/default.json
# and build-gate/abc9.json), writes the netlist as Verilog, compiles it under Icarus Verilog with
# testbenches/cosim/icarus/tb_blinkspot.v (-DBS_GATE_LEVEL: no parameters, the default build),
# Yosys's ECP5 cell library (cells_sim.v without its DP16KD stub) and the block models of
# testbenches/synth/ (dp16kd_sim.v, mult18x18d_sim.v), runs the stimulus of icarus_gen and compares
# the output pins with the model's expected file as run_icarus.sh does. Prints PASS or the first
# difference per netlist; exits non-zero if any netlist differs.
#
# ICARUS_GEN: the icarus_gen binary (default build/testbenches/cosim/icarus_gen, built with CMake
#   if missing). GEN_ARGS: extra icarus_gen arguments, e.g. "512 512" for frames of the full
#   default size (the netlist is the default build, so only 512 512 is meaningful there).
#   CLOCKS: simulate and compare only the first CLOCKS clocks of the stimulus (Icarus runs the
#   netlist at about 140 clocks/s; GEN_ARGS="512 512" alone is 471951 clocks).
# COLLISION_X=1: dp16kd_sim.v with DP16KD_COLLISION_X (a read of a cell that the other port
#   writes in the same clock gives x; the number of blocks where that happened is printed):
#   shows whether the output depends on what such a read returns.
# Before the netlists, the DP16KD model itself is checked: testbenches/synth/dp16kd_check.v (RAMs
#   of every width Yosys maps to DP16KD, non-zero initial contents, read/write collisions) is
#   synthesized with synth_ecp5 and its netlist must give the RTL's read data for 20000 clocks;
#   the netlist is first put through scripts/ecp5_outreg.py, which must move the second read
#   register of exactly two of its RAMs (x18 with a clock enable, x4 without) into the DP16KD
#   (REGMODE OUTREG) and leave the third (x9, a register with a reset) alone, so the OUTREG part
#   of the model is checked against the RTL too.
# A netlist JSON given as an argument may have been through scripts/ecp5_outreg.py (REGMODE
#   OUTREG on some DP16KD ports; `OUTREG=1 scripts/synth.sh` writes build-synth/ecp5_outreg.json).
# FAULT (self-test of the check; both must FAIL): FAULT=expected flips one output bit in the
#   expected file; FAULT=ram compiles dp16kd_sim.v with DP16KD_FAULT (byte enable 1 of the x18
#   mode ignored: the upper byte is never written).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$root/build-gate
mkdir -p "$work"
lib=/usr/share/yosys/ecp5
# shellcheck source=scripts/ecp5_flow.sh
. "$root/scripts/ecp5_flow.sh"

gen=$(realpath -m "${ICARUS_GEN:-$root/build/testbenches/cosim/icarus_gen}")
if [ ! -x "$gen" ]; then
  echo "gatesim.sh: building icarus_gen in $root/build" >&2
  cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$root/build" -j2 --target icarus_gen >/dev/null
fi

jsons=("$@")
if [ ${#jsons[@]} -eq 0 ]; then
  mapfile -t srcs < <(ls "$root"/rtl/*.v)
  for flavour in default abc9; do
    flags=""
    [ "$flavour" = abc9 ] && flags=-abc9
    echo "gatesim.sh: synth_ecp5 $flags -> build-gate/$flavour.json" >&2
    "${YOSYS[@]}" -q -l "$work/$flavour.log" -p "read_verilog -I$root/rtl/include ${srcs[*]}; \
      hierarchy -check -top blinkspot_top; synth_ecp5 $flags -top blinkspot_top -json $work/$flavour.json"
    jsons+=("$work/$flavour.json")
  done
fi

# Yosys's cell library without its behaviourless DP16KD (replaced by dp16kd_sim.v)
awk '/^module DP16KD[ (]/{skip=1} !skip{print} skip && /^endmodule/{skip=0}' "$lib/cells_sim.v" \
  > "$work/cells_sim_nodp16kd.v"

# the DP16KD model against Yosys's own view of the block (RTL of dp16kd_check vs its netlist)
chk=$work/dp16kd_check
mkdir -p "$chk"
"${YOSYS[@]}" -q -l "$chk/synth.log" -p "read_verilog $root/testbenches/synth/dp16kd_check.v; \
  hierarchy -check -top dp16kd_check; synth_ecp5 -top dp16kd_check -json $chk/net_noreg.json"
python3 "$root/scripts/ecp5_outreg.py" "$chk/net_noreg.json" "$chk/net.json" > "$chk/outreg.txt"
"${YOSYS[@]}" -q -p "read_json $chk/net.json; write_verilog -noattr $chk/net.v"
iverilog -g2005 -s dp16kd_check_tb -o "$chk/rtl.vvp" "$root/testbenches/synth/dp16kd_check.v"
iverilog -g2005 -DDP16KD_CHECK_NETLIST -I "$lib" -s dp16kd_check_tb -o "$chk/net.vvp" \
  "$root/testbenches/synth/dp16kd_check.v" "$chk/net.v" "$work/cells_sim_nodp16kd.v" \
  "$root/testbenches/synth/dp16kd_sim.v"
vvp -n "$chk/rtl.vvp" +out="$chk/rtl.txt" >/dev/null
vvp -n "$chk/net.vvp" +out="$chk/net.txt" > "$chk/vvp.log"
nram=$(grep -c '^mapping memory' "$chk/synth.log" || true)
nabs=$(grep -c ': absorbed ' "$chk/outreg.txt" || true)
if [ "$nram" -ne 9 ] || [ "$nabs" -ne 2 ] || ! grep -q 'u18o\..*: absorbed 18 ' "$chk/outreg.txt" ||
  ! grep -q 'u4o\..*: absorbed 4 ' "$chk/outreg.txt" || grep -q 'u9r\..*: absorbed' "$chk/outreg.txt" ||
  ! cmp -s "$chk/rtl.txt" "$chk/net.txt" || [ -s "$chk/vvp.log" ]; then
  echo "gatesim.sh: the DP16KD model check failed (build-gate/dp16kd_check/)"
  exit 1
fi
echo "gatesim.sh: DP16KD model check: 9 RAMs (x1 x2 x4 x9 x18 36-bit NOREG; x18 and x4 with" \
  "REGMODE OUTREG from ecp5_outreg.py, x9 refused by it), 20000 clocks, netlist = RTL" >&2

# shellcheck disable=SC2086  # GEN_ARGS is a list of words
"$gen" "$work/stim.txt" "$work/expected.txt" ${GEN_ARGS:-} >&2
if [ -n "${CLOCKS:-}" ]; then  # the first CLOCKS clocks only (the comparison is per clock)
  for f in stim expected; do
    head -n "$CLOCKS" "$work/$f.txt" > "$work/$f.cut" && mv "$work/$f.cut" "$work/$f.txt"
  done
fi
defs=()
case "${FAULT:-}" in
  "") ;;
  expected)
    # flip the lowest data bit of the first clock with m_axis_tvalid = 1
    line=$(grep -n -m1 '^1 ' "$work/expected.txt" | cut -d: -f1)
    awk -v l="$line" 'NR == l { v = index("0123456789abcdef", substr($2, 8, 1)) - 1
      $2 = substr($2, 1, 7) sprintf("%x", v % 2 ? v - 1 : v + 1) } { print }' "$work/expected.txt" \
      > "$work/expected.fault" && mv "$work/expected.fault" "$work/expected.txt"
    echo "gatesim.sh: FAULT=expected: clock $line of the expected file altered" >&2 ;;
  ram) defs=(-DDP16KD_FAULT); echo "gatesim.sh: FAULT=ram: DP16KD x18 byte enable 1 ignored" >&2 ;;
  *) echo "gatesim.sh: FAULT must be expected or ram" >&2; exit 2 ;;
esac
[ -n "${COLLISION_X:-}" ] && defs+=(-DDP16KD_COLLISION_X)

status=0
for json in "${jsons[@]}"; do
  name=$(basename "$json" .json)
  out=$work/$name
  mkdir -p "$out"
  "${YOSYS[@]}" -q -p "read_json $json; write_verilog -noattr $out/net.v"
  iverilog -g2005 -DBS_GATE_LEVEL ${defs[@]+"${defs[@]}"} -I "$lib" -s tb_blinkspot -o "$out/tb.vvp" \
    "$root/testbenches/cosim/icarus/tb_blinkspot.v" "$out/net.v" "$work/cells_sim_nodp16kd.v" \
    "$root/testbenches/synth/dp16kd_sim.v" "$root/testbenches/synth/mult18x18d_sim.v"
  start=$(date +%s)
  vvp -n "$out/tb.vvp" +stim="$work/stim.txt" +out="$out/actual.txt" > "$out/vvp.log"
  secs=$(( $(date +%s) - start ))
  ncoll=$(grep -c DP16KD_COLLISION_X "$out/vvp.log" || true)
  note=""
  [ -n "${COLLISION_X:-}" ] && note=", $ncoll DP16KD with a cross-port read-during-write read as x"
  if grep -v DP16KD_COLLISION_X "$out/vvp.log" | grep -q "DP16KD\|MULT18X18D"; then
    cat "$out/vvp.log"
    echo "gatesim.sh: $name: FAIL (a block model stopped or warned)"
    status=1
  elif ! cmp -s "$work/expected.txt" "$out/actual.txt"; then
    line=$( (cmp "$work/expected.txt" "$out/actual.txt" 2>&1 || true) | sed -n 's/.*line \([0-9]*\).*/\1/p')
    [ -n "$line" ] || line=$(( $(wc -l < "$out/actual.txt") + 1 ))  # one file ends early
    echo "gatesim.sh: $name: FAIL, first difference at clock $line of $(wc -l < "$work/expected.txt"):"
    echo "  model : $(sed -n "${line}p" "$work/expected.txt")"
    echo "  netlist: $(sed -n "${line}p" "$out/actual.txt")"
    status=1
  else
    echo "gatesim.sh: $name: PASS, $(wc -l < "$out/actual.txt") clocks equal the C++ model ($secs s$note)"
  fi
done
exit $status
