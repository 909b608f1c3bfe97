#!/usr/bin/env bash
# ram_ceiling.sh: the Fmax that an inferred block RAM allows on ECP5 (LFE5U-85F, speed 8) with
# the open tools, for the two path shapes of testbenches/synth/ram_ceiling.v (read data into a
# register; read data through a 2:1 multiplexer into another RAM's address), three placement
# seeds each. Out of context, like `OOC=... scripts/synth.sh`. About 20 s (Debian's Yosys).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$root/build-synth/ram-ceiling
mkdir -p "$work"
cd "$work"
# shellcheck source=scripts/ecp5_flow.sh
. "$root/scripts/ecp5_flow.sh"
srcs="$root/testbenches/synth/ram_ceiling.v $root/rtl/bs_sdp_ram.v"
for variant in register address_mux; do
  define=""
  [ "$variant" = address_mux ] && define="-DADDRESS_MUX"
  "${YOSYS[@]}" -q -l "yosys_$variant.log" -p "read_verilog $define -I$root/rtl/include $srcs; \
    synth_ecp5 -top ram_ceiling -json $variant.json; tee -q -o stat_$variant.txt stat"
  rams=$(awk '/DP16KD/ {print $2}' "stat_$variant.txt" | tail -1)
  for seed in 1 2 3; do
    "$NEXTPNR" "${ECP5_PART[@]}" --speed "$ECP5_SPEED" --freq "$ECP5_TARGET_MHZ" --out-of-context \
      --json "$variant.json" --log "nextpnr_${variant}_$seed.log" --seed "$seed" \
      --timing-allow-fail >/dev/null 2>&1
    fmax=$(grep "Max frequency" "nextpnr_${variant}_$seed.log" | tail -1 | sed 's/.*: \([0-9.]*\) MHz.*/\1/')
    from=$(grep -A3 "Critical path report" "nextpnr_${variant}_$seed.log" | grep "clk-to-q" |
      head -1 | awk '{print $3 " ns clock-to-output of " $6}')
    split=$(grep -E "ns logic, .* ns routing" "nextpnr_${variant}_$seed.log" | tail -1 | sed 's/Info: //')
    echo "$variant seed $seed: ${rams:-0} DP16KD, Fmax $fmax MHz; worst path $split, from $from"
  done
done
# What the output register would give: the register variant's netlist with REGMODE set to OUTREG
# on both DP16KDs (timing only: the read data then arrives one clock later, which is what a
# design would see after its second read register had been absorbed into the RAM; Yosys cannot
# do that absorption from inferred RTL, YosysHQ/yosys#5814).
python3 - register.json register_outreg.json <<'PY'
import json, sys
netlist = json.load(open(sys.argv[1]))
for module in netlist["modules"].values():
    for cell in module.get("cells", {}).values():
        if cell["type"] == "DP16KD":
            for key in ("REGMODE_A", "REGMODE_B"):
                cell["parameters"][key] = "OUTREG"
json.dump(netlist, open(sys.argv[2], "w"))
PY
"$NEXTPNR" "${ECP5_PART[@]}" --speed "$ECP5_SPEED" --freq "$ECP5_TARGET_MHZ" --out-of-context \
  --json register_outreg.json --log nextpnr_outreg.log --seed 1 --timing-allow-fail >/dev/null 2>&1
fmax=$(grep "Max frequency" nextpnr_outreg.log | tail -1 | sed 's/.*: \([0-9.]*\) MHz.*/\1/')
echo "register with REGMODE OUTREG (netlist patched, timing only) seed 1: Fmax $fmax MHz"
