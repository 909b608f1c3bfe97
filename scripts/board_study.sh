#!/usr/bin/env bash
# board_study.sh [BUILD_DIR] [-- board_study args]: the virtual board's FIFO sizing study and
# latency distribution (sim/board/tools/board_study.cpp) -> docs/results/board.md and its PNGs.
# board_study args: --pixel-clock-mhz F, --line-blanking N, --fps LIST (e.g. the ECP5's clock:
# -- --pixel-clock-mhz 128 --fps 500,1700), --quick, --jobs N (default 2 here; board_study --help).
# BUILD_DIR (default build; `board_study.sh -- ARGS` uses it too) is configured with the board if
# needed; only board_study is built. Takes 6-30 minutes on the project's 2-CPU machine (the
# committed run: 351 s with --jobs 1).
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
if [ $# -gt 0 ] && [ "$1" != "--" ]; then
  build=$1
  shift
fi
[ "${1:-}" = "--" ] && shift
extra=("$@")
[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target board_study >/dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cmd="$build/sim/board/board_study $out --dut rtl --jobs 2 --scene cuboid --latency-frames 200 ${extra[*]:-}"
# The tree's state is taken before the run: the run itself rewrites the PNGs under docs/results.
commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' plus uncommitted changes')"
start=$(date -u '+%Y-%m-%d %H:%M UTC')
t0=$(date +%s)
# shellcheck disable=SC2086
$cmd
t1=$(date +%s)
load=$(cut -d' ' -f1-3 /proc/loadavg)
cp "$out/board_fifo_depth.png" docs/results/board_fifo_depth.png
cp "$out/board_latency.png" docs/results/board_latency.png
read -r readout thesis < "$out/latency_readout_us.txt"
# The camera head of the runs (board_study --pixel-clock-mhz, --line-blanking, --fps).
read -r mhz blanking fps_list < "$out/camera.txt"
fps_first=${fps_list%%,*}
fps_last=${fps_list##*,}
{
cat <<MD
# Virtual board: FIFO sizing and end-to-end latency

Produced by \`scripts/board_study.sh\` (design of the board: [docs/board.md](../board.md)).

**Command**: \`$cmd\` (OUTDIR a temporary folder), started $start, $((t1 - t0)) s wall.

**Machine**: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) CPUs, shared with other
engineers' jobs (load average at the end: $load); g++ $(g++ -dumpversion), Verilator
$(verilator --version | cut -d' ' -f2), SystemC 2.3.4 (Debian). Commit $commit.

## What is measured

The board (docs/board.md): camera head at $mhz MHz pixel clock, 4 pixels per clock, 512 × 512
frames at $(echo "$fps_list" | sed 's/,/, /g') fps, $blanking clocks of line blanking and the rest of the frame period as frame blanking; the
**Verilated RTL** as DUT (its output FIFO \`OUT_FIFO_DEPTH\` = 1024 words, item FIFO 256
items); the board FIFO; DMA at 800 MB/s in 256-byte bursts with 1 µs latency; the host
consumer at 256 ns per region.

**FIFO depth** means the *board* FIFO between the core's \`m_axis\` and the DMA engine, in
32-bit words. The pipeline's own output FIFO (\`OUT_FIFO_DEPTH\` = 1024 words) sits in front of
it and is not counted. When the board FIFO is full it holds \`m_axis_tready\` low; the core's own
FIFO then fills and the record builder drops entries (\`REGIONS_DROPPED\`) or whole records
(\`RECORD_DROPPED\`) by the policy of docs/interfaces.md 2.1. Its 256-item queue does not add
buffering here: under output backpressure the builder takes items from the queue at one per clock
and drops those that find no room (docs/pipeline.md, "Drop policy"). The measured minimum is
accordingly the words produced while the host sleeps minus about 1026 (the core's FIFO and its
output registers): a board FIFO of depth D holds about D + 1026 words of records in all.

**Input**: the synthetic grid \`grid:LxL\` (one 2 × 2-pixel spot in every other cell, one
region per spot, every frame identical), 256, 1024 and 4096 spots, i.e. 1288, 5128 and 20488
record words per frame.

**Stall**: one stall of the given length in which the host does not service the DMA (no burst
starts) and does not compute, beginning with the first beat of frame 1, so that all of frame 1's
record is produced while the host sleeps (the worst phase for a stall shorter than a frame). Each
run streams the fewest frames that cover it: one steady frame, the frames the stall overlaps, two
frames of recovery. **Zero loss**: every frame's record arrives complete and equal to the fast
path's record of the frame.

**Search**: one run with a 2^20-word board FIFO gives its high-water mark H; then a binary search
on the depth below H (a deeper FIFO never loses more), each step a full board simulation. The
"at min − 1" columns show the loss one word below the minimum: how many records arrived truncated
(\`REGIONS_DROPPED\`, entries exact) and how many were lost whole (\`RECORD_DROPPED\`, a gap in
\`frame_index\`), and whether the host noticed every one (flags, frame_index gaps, and the
\`DROPPED_RECORDS\` / \`DROPPED_REGIONS\` / \`RECORD_COUNT\` registers read over AXI4-Lite agreeing
with what it saw).

## Minimum board FIFO depth for zero loss (words), RTL DUT

MD
cat "$out/sizing_table.md"
cat <<MD

![minimum FIFO depth](board_fifo_depth.png)

Dashed: $fps_first fps, solid: the other rates.

Detail per point:

MD
cat "$out/sizing_detail.md"
cat <<MD

## End-to-end latency at the default settings

\`blinkspot board\` at $fps_last fps and the clock above, its defaults otherwise (board FIFO 4096 words, 800 MB/s DMA, steady host), on
the built-in scene \`cuboid\` (16 × 16 blink spots, the thesis's geometry), 200 frames rendered
in process, then the same with a host that stalls for 100 µs every 4.3 ms (a period that is no
multiple of the frame period, so that the stalls fall on every phase of the frame). Latency is from the end
of a frame's exposure (global shutter, readout starts at once) to its record's last byte visible
in host memory, and to the host library's results for the frame (record reader +
\`host::Reconstructor\` with K_f = 0, its compute time modelled at 256 ns per region).

MD
cat "$out/latency_table.md"
cat <<MD

The readout of a 512 × 512 frame takes ${readout} µs at this clock (512 lines of 128 beats and
$blanking clocks of blanking), and most of the latency is that: the pipeline emits each region within
a bounded number of clocks after the cell row below its last one, and the trailer within
429 + 5 R clocks after the last pixel at this width, R being the regions that end in the last two
cell rows, while m_axis is ready (docs/pipeline.md, "Latency bound"). The
thesis's pipeline reads a frame's results out during the *next* frame (seed §4.2.2): its
latency to the record is at least the readout plus one frame period, ${thesis} µs at $fps_last fps
(the black line in the plot).

![latency per frame](board_latency.png)

Summaries of the two runs as \`blinkspot board\` prints them:

\`\`\`
MD
cat "$out/latency_summary.txt"
echo '```'
} > docs/results/board.md
echo "board_study.sh: wrote docs/results/board.md ($((t1 - t0)) s)"
