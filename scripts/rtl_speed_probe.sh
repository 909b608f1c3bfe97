#!/usr/bin/env bash
# rtl_speed_probe.sh [--callgrind] [--runs N] [--work DIR] [RTL_DIR]: the Verilated blinkspot_top's
# clock rate on one core behind the thinnest harness there is
# (testbenches/bench/rtl_speed_probe.cpp), built in about 15 s straight from RTL_DIR (default:
# rtl/ of this checkout), so that an RTL change can be measured without the project build. The
# Verilator flags are the project's (sim/verilator_flags.vc, which its CMake builds read) and the
# C++ is compiled at -O3 as in a Release build; no trace is compiled in (that costs about 2 %).
#
# Prints the median of N runs (default 5, `taskset -c 1`) of 20 frames of 512 x 512; fails when a
# run does not return one record per frame. Builds in DIR/obj (DIR default build-speed-probe/).
# --callgrind also counts instructions (valgrind, 5 frames): per clock in total, in Verilator's
# nba_sequent (the design's next state) and, from the generated code's line table, per RTL
# instance (a generated statement is charged to the first instance its text names; continuation
# lines to their statement). Needs verilator, g++, python3 and, for --callgrind, valgrind.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
callgrind=0
runs=5
work=$root/build-speed-probe
while [ $# -gt 0 ]; do
  case "$1" in
    --callgrind) callgrind=1; shift ;;
    --runs) runs=${2:?--runs N}; shift 2 ;;
    --work) work=${2:?--work DIR}; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "rtl_speed_probe.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
die() { echo "rtl_speed_probe.sh: $*" >&2; exit 2; }
rtl=$(cd "${1:-$root/rtl}" && pwd)
[ -f "$rtl/blinkspot_top.v" ] || die "no blinkspot_top.v in $rtl"
case "$runs" in '' | *[!0-9]* | 0) die "--runs needs a count >= 1" ;; esac
mkdir -p "$work"
rm -rf "$work/obj"
frames=20
clocks_per_frame=$((512 * 512 / 4 + 1200))  # rtl_speed_probe.cpp: the beats and kFrameGap

echo "building from $rtl (log: $work/build.log)"
verilator --cc --exe --build -j 2 --top-module blinkspot_top -I"$rtl/include" -y "$rtl" \
  -f "$root/sim/verilator_flags.vc" \
  "$rtl/blinkspot_top.v" "$root/testbenches/bench/rtl_speed_probe.cpp" \
  -CFLAGS "-g -std=c++17 -I$root/cmodel/include" \
  -MAKEFLAGS "OPT_FAST=-O3 OPT_SLOW=-O1 OPT_GLOBAL=-O3" \
  -Mdir "$work/obj" -o rtl_speed_probe >"$work/build.log" 2>&1 ||
  { tail -20 "$work/build.log" >&2; exit 1; }
probe=$work/obj/rtl_speed_probe

pin=()
taskset -c 1 true 2>/dev/null && pin=(taskset -c 1)
rates=()
for ((i = 0; i < runs; i++)); do
  line=$("${pin[@]}" "$probe" "$frames")
  echo "run $((i + 1)): $line"
  rates+=("$(echo "$line" | sed 's/.*: \([0-9.]*\) M clocks.*/\1/')")
done
median=$(printf '%s\n' "${rates[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR + 1) / 2)]}')
echo "median of $runs runs: $median M clocks per CPU second"

if [ "$callgrind" = 1 ]; then
  cg_frames=5
  valgrind --tool=callgrind --callgrind-out-file="$work/callgrind.out" "$probe" "$cg_frames" \
    >"$work/callgrind.log" 2>&1
  callgrind_annotate --auto=yes --show-percs=no "$work/callgrind.out" \
    >"$work/annotate.txt" 2>/dev/null
  python3 - "$work/annotate.txt" "$((cg_frames * clocks_per_frame))" "$work/callgrind.log" <<'PY'
import collections, re, sys
text = open(sys.argv[1]).read().split("\n")
clocks = float(sys.argv[2])
total = int(re.search(r"I\s+refs:\s+([\d,]+)", open(sys.argv[3]).read()).group(1).replace(",", ""))
nba_head = "void Vblinkspot_top___024root___nba_sequent__TOP__0"
begin = next(i for i, l in enumerate(text) if nba_head in l)
function_head = re.compile(r"^\s*(\.|[\d,]+)\s+(VL_\w+ )*void ")
end = next(i for i in range(begin + 1, len(text)) if function_head.search(text[i]))
per_instance = collections.Counter()
statement_start = re.compile(r"^\s*(vlSelf->\w+(\[[^\]]*\])* =|if \(|\}|VL_|__V|\w+ = )")
current = "(top)"
for line in text[begin:end]:
    m = re.match(r"\s*([\d,]+|\.)\s\s(.*)$", line)
    if not m:
        continue
    count = 0 if m.group(1) == "." else int(m.group(1).replace(",", ""))
    code = m.group(2)
    names = re.findall(r"__DOT__(u_\w+?)__DOT__", code)
    if names:
        current = names[0]
    elif statement_start.match(code):
        current = "(top)" if "blinkspot_top__DOT__" in code or "vlSelf->" in code else current
    per_instance[current] += count
nba = sum(per_instance.values())
print(f"instructions per clock: {total / clocks:.0f} in total, {nba / clocks:.0f} in nba_sequent")
for name, count in per_instance.most_common():
    if count / clocks >= 1:
        print(f"  {name:24s} {count / clocks:7.0f}")
PY
fi
