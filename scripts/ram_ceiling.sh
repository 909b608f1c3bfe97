#!/usr/bin/env bash
# ram_ceiling.sh: the Fmax that an inferred block RAM allows on ECP5 (LFE5U-85F, speed 8) with
# the open tools, for the two path shapes of testbenches/synth/ram_ceiling.v (read data into a
# register; read data through a 2:1 multiplexer into another RAM's address), three placement
# seeds each. Out of context, like `OOC=... scripts/synth.sh`. About a minute (Debian's Yosys).
#
# Four variants: `register` and `address_mux` as Yosys maps them (DP16KD REGMODE NOREG, the
# flow of scripts/synth.sh); `register_outreg` and `address_mux_outreg` with SECOND_REGISTER
# (every read data registered once more in the RTL, one clock later) and the netlist put
# through scripts/ecp5_outreg.py, which moves that second register into the DP16KD's output
# register (REGMODE OUTREG; Yosys cannot, YosysHQ/yosys#5814). The script stops unless the
# pass absorbed the second register on both RAMs, and unless the changed netlist, simulated at
# gate level (Icarus, testbenches/synth/dp16kd_sim.v and Yosys's ECP5 cells_sim.v without its
# DP16KD, as scripts/gatesim.sh does), gives the RTL's data_o for CLOCKS clocks (default 5000)
# of testbenches/synth/ram_ceiling_tb.v's random stimulus.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$root/build-synth/ram-ceiling
mkdir -p "$work"
cd "$work"
# shellcheck source=scripts/ecp5_flow.sh
. "$root/scripts/ecp5_flow.sh"
lib=/usr/share/yosys/ecp5
clocks=${CLOCKS:-5000}
srcs=("$root/testbenches/synth/ram_ceiling.v" "$root/rtl/bs_sdp_ram.v")
awk '/^module DP16KD[ (]/{skip=1} !skip{print} skip && /^endmodule/{skip=0}' "$lib/cells_sim.v" \
  > cells_sim_nodp16kd.v
for variant in register address_mux register_outreg address_mux_outreg; do
  defines=()
  case $variant in address_mux*) defines+=(-DADDRESS_MUX) ;; esac
  case $variant in *_outreg) defines+=(-DSECOND_REGISTER) ;; esac
  "${YOSYS[@]}" -q -l "yosys_$variant.log" -p "read_verilog ${defines[*]} -I$root/rtl/include ${srcs[*]}; \
    synth_ecp5 -top ram_ceiling -json $variant.json; tee -q -o stat_$variant.txt stat"
  rams=$(awk '/DP16KD/ {print $2}' "stat_$variant.txt" | tail -1)
  json=$variant.json
  note=""
  if [[ $variant == *_outreg ]]; then
    mv "$variant.json" "${variant}_noreg.json"
    python3 "$root/scripts/ecp5_outreg.py" "${variant}_noreg.json" "$variant.json" > "outreg_$variant.txt"
    nabs=$(grep -c ': absorbed 18 flip-flop' "outreg_$variant.txt" || true)
    if [ "$nabs" -ne 2 ]; then
      cat "outreg_$variant.txt"
      echo "ram_ceiling.sh: $variant: ecp5_outreg.py absorbed $nabs of the 2 second registers" >&2
      exit 1
    fi
    # the changed netlist against the RTL, clock by clock
    "${YOSYS[@]}" -q -p "read_json $variant.json; write_verilog -noattr net_$variant.v"
    iverilog -g2005 "${defines[@]}" -I"$root/rtl/include" -s ram_ceiling_tb -o "rtl_$variant.vvp" \
      "$root/testbenches/synth/ram_ceiling_tb.v" "${srcs[@]}"
    iverilog -g2005 -I"$lib" -s ram_ceiling_tb -o "net_$variant.vvp" \
      "$root/testbenches/synth/ram_ceiling_tb.v" "net_$variant.v" cells_sim_nodp16kd.v \
      "$root/testbenches/synth/dp16kd_sim.v"
    vvp -n "rtl_$variant.vvp" +clocks="$clocks" +out="rtl_$variant.txt" >/dev/null
    vvp -n "net_$variant.vvp" +clocks="$clocks" +out="net_$variant.txt" > "vvp_$variant.log"
    if ! cmp -s "rtl_$variant.txt" "net_$variant.txt" || [ -s "vvp_$variant.log" ] ||
      [ "$(wc -l < "net_$variant.txt")" -ne "$clocks" ]; then
      echo "ram_ceiling.sh: $variant: the netlist after ecp5_outreg.py differs from the RTL" \
        "(build-synth/ram-ceiling/)" >&2
      exit 1
    fi
    note=" (2 second registers in REGMODE OUTREG; gate level = RTL for $clocks clocks)"
  fi
  for seed in 1 2 3; do
    "$NEXTPNR" "${ECP5_PART[@]}" --speed "$ECP5_SPEED" --freq "$ECP5_TARGET_MHZ" --out-of-context \
      --json "$json" --log "nextpnr_${variant}_$seed.log" --seed "$seed" \
      --timing-allow-fail >/dev/null 2>&1
    fmax=$(grep "Max frequency" "nextpnr_${variant}_$seed.log" | tail -1 | sed 's/.*: \([0-9.]*\) MHz.*/\1/')
    from=$(grep -A3 "Critical path report" "nextpnr_${variant}_$seed.log" | grep "clk-to-q" |
      head -1 | awk '{print $3 " ns clock-to-output of " $6}')
    split=$(grep -E "ns logic, .* ns routing" "nextpnr_${variant}_$seed.log" | tail -1 | sed 's/Info: //')
    echo "$variant seed $seed: ${rams:-0} DP16KD, Fmax $fmax MHz; worst path $split, from $from$note"
  done
done
