#!/usr/bin/env bash
# pnr_options.sh [JSON]: places one ECP5 netlist of blinkspot_top with nextpnr-ecp5 under several
# sets of placer / router options, over several seeds each, and prints a Markdown table of the
# Fmax per seed, the median per option set and the worst path's endpoints, so that a flow option
# is judged against the placement noise (13-16 MHz between seeds: docs/results/synth.md) and not
# on one seed.
#
# JSON: a Yosys synth_ecp5 netlist (default build-synth/ecp5.json, written by scripts/synth.sh).
# SEEDS (default "1 2 3 4 5 6 7 8 9 10"): the placement seeds, the same for every option set.
# VARIANTS (default below): option sets separated by ';', each "tag:nextpnr options" (the tag
#   names the logs). Every placement uses the flow of synth.sh otherwise (--85k --package CABGA381
#   --speed 8 --freq 200 --timing-allow-fail).
# JOBS (default 1): placements run at once (each nextpnr is single-threaded; 1 keeps a benchmark
#   core free on a 2-core machine).
# REPORT_ONLY=1: no placement, the table from the logs already in build-pnr/ (e.g. after option
#   sets were placed by separate runs of this script, one per CPU).
# Logs: build-pnr/<tag>_s<seed>.log; the table is also written to build-pnr/table.md.
# About one minute per placement on the project's machine, two to five with --tmg-ripup
# (docs/results/synth.md, Session 11).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
case "${1:-}" in
  -h | --help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  -*) echo "pnr_options.sh: unknown option $1 (usage: pnr_options.sh [JSON])" >&2; exit 2 ;;
esac
[ $# -le 1 ] || { echo "pnr_options.sh: one netlist at most (usage: pnr_options.sh [JSON])" >&2; exit 2; }
json=$(realpath -m "${1:-$root/build-synth/ecp5.json}")
[ -f "$json" ] || { echo "pnr_options.sh: no netlist $json (run scripts/synth.sh first)" >&2; exit 2; }
# shellcheck source=scripts/ecp5_flow.sh
. "$root/scripts/ecp5_flow.sh"
[ -x "$NEXTPNR" ] || { echo "pnr_options.sh: $NEXTPNR missing (run scripts/setup.sh)" >&2; exit 2; }
# shellcheck disable=SC2206  # SEEDS is a space-separated list
seeds=(${SEEDS:-1 2 3 4 5 6 7 8 9 10})
variants=${VARIANTS:-"default:;tmg-ripup:--tmg-ripup;timingweight30:--placer-heap-timingweight 30;critexp4:--placer-heap-critexp 4"}
jobs=${JOBS:-1}
case "$jobs" in '' | *[!0-9]* | 0) echo "pnr_options.sh: JOBS must be a count >= 1" >&2; exit 2 ;; esac
work=$root/build-pnr
mkdir -p "$work"
cd "$work"

# place TAG SEED OPTIONS...: one placement; its Fmax is read from the log afterwards.
place() {
  local tag=$1 seed=$2
  shift 2
  # shellcheck disable=SC2068  # the options are meant to split into words
  "$NEXTPNR" "${ECP5_PART[@]}" --speed "$ECP5_SPEED" --freq "$ECP5_TARGET_MHZ" --json "$json" --seed "$seed" \
    --timing-allow-fail --log "${tag}_s$seed.log" $@ >/dev/null 2>&1 ||
    echo "pnr_options.sh: nextpnr failed (see build-pnr/${tag}_s$seed.log)" >&2
}

IFS=';' read -r -a sets <<<"$variants"
[ -n "${REPORT_ONLY:-}" ] && sets=()
for set in "${sets[@]}"; do
  tag=${set%%:*}
  opts=${set#*:}
  echo "pnr_options.sh: $tag (${opts:-no options}), seeds ${seeds[*]}" >&2
  for seed in "${seeds[@]}"; do
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
    place "$tag" "$seed" "$opts" &
  done
done
wait

python3 - "$json" "$variants" "${ECP5_PART[*]} --speed $ECP5_SPEED --freq $ECP5_TARGET_MHZ" "${seeds[@]}" <<'PY' | tee table.md
import re, statistics, sys
json_path, variants, flow, seeds = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
print("Netlist `%s`; nextpnr-ecp5 %s, seeds %s.\n" % (json_path, flow, " ".join(seeds)))
print("| option set | nextpnr options | " + " | ".join("seed %s" % s for s in seeds)
      + " | median MHz | worst path of the median seed |")
print("| --- | --- | " + " | ".join("---" for _ in seeds) + " | --- | --- |")
for entry in variants.split(";"):
    tag, _, opts = entry.partition(":")
    fmax, paths = {}, {}
    for s in seeds:
        try:
            log = open("%s_s%s.log" % (tag, s)).read()
        except OSError:
            continue
        # nextpnr prints estimates while it places; only a finished run's last figure counts.
        m = re.findall(r"Max frequency for clock.*?: ([0-9.]+) MHz", log)
        if m and "Program finished normally" in log:
            fmax[s] = float(m[-1])
        crit = log.split("Critical path report for clock")[-1].split("Critical path report for cross")[0]
        ends = re.findall(r"(?:Source|Sink) (\S+)", crit)
        if ends:
            paths[s] = "%s -> %s" % (ends[0].rsplit(".", 1)[0], ends[-1].rsplit(".", 1)[0])
    row = ["%.2f" % fmax[s] if s in fmax else "failed" for s in seeds]
    med = statistics.median(fmax.values()) if fmax else float("nan")
    # the seed whose Fmax is nearest the median names the typical worst path
    near = min(fmax, key=lambda s: abs(fmax[s] - med)) if fmax else None
    print("| %s | `%s` | %s | **%.2f** | %s |" % (tag, opts or "(none)", " | ".join(row), med,
                                                paths.get(near, "?")))
PY
