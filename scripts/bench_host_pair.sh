#!/usr/bin/env bash
# bench_host_pair.sh [--rounds N] [--frames F] [--spots S] [--cpu C] BENCH_A BENCH_B [BENCH...]:
# the per-frame CPU-time medians of two (or more) bench_host binaries, run alternately on one
# CPU, so that the machine's drift (shared hosts change speed by up to 1.5 x within minutes)
# falls on all of them alike. Prints each run's median, then per binary the median of its runs,
# the lowest run, and its ratios to the first binary: of the medians, of the lowest runs, and the
# median of the rounds' ratios. Defaults: 15 rounds of 1000 frames at 16 x 16 spots on CPU 1.
set -euo pipefail
rounds=15 frames=1000 spots=16 cpu=1
usage() { sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --spots) spots=$2; shift 2 ;;
    --cpu) cpu=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    --*) echo "bench_host_pair.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) break ;;
  esac
done
if [ $# -lt 2 ]; then usage >&2; exit 2; fi
for v in "$rounds" "$frames" "$spots" "$cpu"; do
  case "$v" in ''|*[!0-9]*) echo "bench_host_pair.sh: not a number: $v" >&2; exit 2 ;; esac
done
for b in "$@"; do
  [ -x "$b" ] || { echo "bench_host_pair.sh: not an executable: $b" >&2; exit 2; }
done
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
echo "# $(date -u '+%Y-%m-%d %H:%M:%S UTC'), $rounds rounds of $frames frames at ${spots}x$spots, CPU $cpu, load $(cut -d' ' -f1-3 /proc/loadavg)"
for ((r = 1; r <= rounds; ++r)); do
  line="round $r:"
  for ((j = 1; j <= $#; ++j)); do
    b=${!j}
    m=$(taskset -c "$cpu" "$b" "$frames" "$spots" | awk -v s="${spots}x$spots" '$1 == s {print $3}')
    [ -n "$m" ] || { echo "bench_host_pair.sh: no result from $b" >&2; exit 1; }
    echo "$j $m" >> "$tmp"
    line="$line $m"
  done
  echo "$line"
done
python3 - "$tmp" "$@" <<'PY'
import statistics, sys
runs = {}
for line in open(sys.argv[1]):
    j, m = line.split()
    runs.setdefault(int(j), []).append(float(m))
names = sys.argv[2:]
med0, low0 = statistics.median(runs[1]), min(runs[1])
for j, name in enumerate(names, 1):
    med, low = statistics.median(runs[j]), min(runs[j])
    # The runs of one round are neighbours in time: their ratio is the least touched by drift.
    pair = statistics.median(b / a for a, b in zip(runs[1], runs[j]))
    print(f"{name}: median of runs {med:.2f} us, lowest {low:.2f} us, ratio to the first: "
          f"{med / med0:.3f} (medians), {low / low0:.3f} (lowest), {pair:.3f} (median of the "
          f"rounds' ratios)")
PY
