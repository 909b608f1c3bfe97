#!/usr/bin/env bash
# synth_modules.sh [OUT_MD]: every module of blinkspot_top synthesized and placed alone, out of
# context (`OOC=<module> scripts/synth.sh`: Yosys synth_ecp5 with the report's flags, nextpnr-ecp5
# LFE5U-85F CABGA381 speed 8 --freq 200 --out-of-context, seeds 1-3), as Yosys maps it and, where
# scripts/ecp5_outreg.py finds a second read register to move into a DP16KD, with that netlist
# too; the median Fmax, the worst path and the resources of each go to OUT_MD (default
# docs/results/synth_modules.md). It tells which modules stand between the design and the 200 MHz
# target on their own, before placement in the whole chip adds its routing. About 5 minutes.
# MODULES overrides the list; SEEDS (default "1 2 3") the placement seeds.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/docs/results/synth_modules.md}
# shellcheck disable=SC2206  # space-separated lists
modules=(${MODULES:-bs_frame_sync bs_binarize bs_cell_accumulator bs_labeler bs_crc32 bs_record_builder bs_data_selector bs_axil_regs})
# shellcheck disable=SC2206
seeds=(${SEEDS:-1 2 3})
work=$root/build-synth
# shellcheck source=scripts/ecp5_flow.sh
. "$root/scripts/ecp5_flow.sh"
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
start=$(date +%s)

# place DIR JSON TAG: nextpnr on DIR/JSON for every seed, logs DIR/nextpnr_TAGseedN.log
place() {
  local dir=$1 json=$2 tag=$3 seed
  for seed in "${seeds[@]}"; do
    "$NEXTPNR" "${ECP5_PART[@]}" --speed "$ECP5_SPEED" --freq "$ECP5_TARGET_MHZ" --out-of-context \
      --json "$dir/$json" --log "$dir/nextpnr_${tag}seed$seed.log" --seed "$seed" \
      --timing-allow-fail >/dev/null 2>&1 || true
  done
}

for m in "${modules[@]}"; do
  echo "synth_modules.sh: $m" >&2
  dir=$work/ooc-$m
  rm -f "$dir/ecp5.json" "$dir"/nextpnr_*seed*.log
  # (synth.sh's OOC mode exits non-zero when nextpnr reports no Fmax: a module without
  # register-to-register paths; the netlist is what counts here)
  OUTREG=0 OOC=$m "$root/scripts/synth.sh" >/dev/null 2>&1 || true
  [ -s "$dir/ecp5.json" ] || { echo "synth_modules.sh: $m did not synthesize (see $dir/ecp5.log)" >&2; exit 1; }
  place "$dir" ecp5.json ""
  python3 "$root/scripts/ecp5_outreg.py" "$dir/ecp5.json" "$dir/ecp5_outreg.json" > "$dir/ecp5_outreg.txt" 2>&1
  if ! grep -q "^ecp5_outreg: 0 of" "$dir/ecp5_outreg.txt"; then place "$dir" ecp5_outreg.json outreg_; fi
  python3 - "$m" "$dir" "${seeds[@]}" >> "$rows" <<'PY'
import os, re, statistics, sys
m, d, seeds = sys.argv[1], sys.argv[2], sys.argv[3:]

def figures(tag):
    """(median, sorted values, critical path of the seed nearest the median) or None."""
    fmax = {}
    for s in seeds:
        log = f"{d}/nextpnr_{tag}seed{s}.log"
        if not os.path.exists(log):
            return None
        text = open(log).read()
        hits = re.findall(r"Max frequency for clock +'clk': ([0-9.]+) MHz", text)
        if hits:
            fmax[s] = (float(hits[-1]), text)
    if not fmax:
        return None
    values = sorted(v for v, _ in fmax.values())
    med = statistics.median(values)
    seed = min(fmax, key=lambda s: abs(fmax[s][0] - med))
    rep = fmax[seed][1].split("Critical path report for clock")[-1]
    src = re.search(r"clk-to-q\s+[0-9.]+\s+[0-9.]+ Source (\S+)", rep)
    sinks = re.findall(r"setup\s+[0-9.]+\s+([0-9.]+) Source (\S+)", rep)
    split = re.findall(r"([0-9.]+) ns logic, ([0-9.]+) ns routing", rep)
    path = ""
    if src and sinks:
        path = "%s -> %s, %s ns" % (src.group(1), sinks[-1][1], sinks[-1][0])
        if split:
            path += " (%s ns logic, %s ns routing)" % split[-1]
    return med, values, path

def cell(f):
    if f is None:
        return "", ""
    med, values, path = f
    status = "meets" if values[0] >= 200 else ("median meets" if med >= 200 else "misses")
    return "%.1f MHz (%s), %s 200 MHz" % (med, ", ".join("%.1f" % v for v in values), status), path

stat = open(f"{d}/ecp5_stat.txt").read()
def count(name):
    hits = re.findall(r"^\s+%s\s+(\d+)" % name, stat, re.M)
    return int(hits[-1]) if hits else 0
res = "%d LUT4, %d CCU2C, %d FF, %d DP16KD" % (count("LUT4"), count("CCU2C"), count("TRELLIS_FF"), count("DP16KD"))
plain = figures("")
absorbed = figures("outreg_")
summary = open(f"{d}/ecp5_outreg.txt").read().strip().splitlines()[-1].replace("ecp5_outreg: ", "")
p_fmax, p_path = cell(plain)
if plain is None:
    p_fmax = "no register-to-register path"
if absorbed is None:
    a_fmax, a_path = "(nothing absorbed: %s)" % summary if count("DP16KD") else "(no DP16KD)", ""
else:
    a_fmax, a_path = cell(absorbed)
    a_fmax += "; %s" % summary
print("| `%s` | %s | %s | %s | %s | %s |" % (m, p_fmax, p_path, a_fmax, a_path, res))
PY
done
secs=$(($(date +%s) - start))
cpu_field() { awk -F': ' -v k="$1" '$1 ~ "^"k"[ \t]*$" {print $2; exit}' /proc/cpuinfo; }
machine="$(uname -m), $(nproc --all) cores, $(cpu_field 'model name') (family $(cpu_field 'cpu family') model $(cpu_field model))"
{
  echo "# Modules out of context (ECP5)"
  echo
  echo "Written by \`scripts/synth_modules.sh\` (do not edit by hand), $(date -u '+%Y-%m-%d %H:%M UTC'),"
  echo "commit $(git -C "$root" rev-parse --short HEAD)$(git -C "$root" diff --quiet -- rtl || echo ' with uncommitted rtl/ changes')."
  echo "Each module of blinkspot_top (default parameters) alone: \`OOC=<module> scripts/synth.sh\`"
  echo "(Yosys \`synth_ecp5 ${ECP5_FLAGS--abc9}\`), then nextpnr-ecp5 \`${ECP5_PART[*]} --speed $ECP5_SPEED --freq $ECP5_TARGET_MHZ --out-of-context\`"
  echo "with seeds ${seeds[*]}: the median Fmax, the critical path of the seed nearest it, the cells"
  echo "(before the pass). Where \`scripts/ecp5_outreg.py\` moves a second read register into a DP16KD's"
  echo "output register (synth.sh \`OUTREG=1\`), that netlist is placed with the same seeds too."
  echo "Out of context the ports are not pins and the clock is not on a global net; in the whole"
  echo "chip routing adds to every path (docs/results/synth.md has the full design's figure)."
  echo
  echo "| module | Fmax as Yosys maps it: median (seeds) | its critical path | Fmax after ecp5_outreg.py | its critical path | cells |"
  echo "| --- | --- | --- | --- | --- | --- |"
  cat "$rows"
  echo
  echo "Tools: $("${YOSYS[@]}" -V 2>/dev/null | head -1); $("$NEXTPNR" --version 2>&1 | head -1). Machine: $machine. Time $secs s."
  echo
  echo "Command: \`scripts/synth_modules.sh\`."
} > "$out"
echo "synth_modules.sh: wrote $out" >&2
