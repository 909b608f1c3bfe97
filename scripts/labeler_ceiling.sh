#!/usr/bin/env bash
# labeler_ceiling.sh [OUT_MD]: the Fmax of the labeler's own logic on ECP5 once every block RAM
# is fully pipelined, measured without redesigning it: a scratch copy of rtl/ whose
# bs_sdp_ram is testbenches/synth/bs_sdp_ram_pipelined.v (every read registered once more, so
# that scripts/ecp5_outreg.py puts that register into the DP16KD and the labeler's own read
# registers become a fabric stage after it; in the second variant every write port registered
# once more too). Timing only: the netlists are not functional (the labeler's forwarding
# expects the real RAM). Each variant goes through `MODULES=bs_labeler scripts/synth_modules.sh`
# (Yosys synth_ecp5, nextpnr-ecp5 LFE5U-85F speed 8 --freq 200 --out-of-context, SEEDS default
# "1 2 3", as Yosys maps it and with OUTREG); the rows go to OUT_MD (default
# build-synth/labeler-ceiling/ceiling.md). About 8 minutes with Debian's Yosys.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$root/build-synth/labeler-ceiling
out=${1:-$work/ceiling.md}
mkdir -p "$work" "$(dirname "$out")"
commit=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
if [ "$commit" != unknown ] && ! git -C "$root" diff --quiet -- rtl; then
  commit="$commit (with uncommitted rtl/ changes)"
fi
{
  echo "# Labeler ceiling (scripts/labeler_ceiling.sh, timing-only netlists)"
  echo
  echo "$(date -u '+%Y-%m-%d %H:%M UTC'), commit $commit, seeds ${SEEDS:-1 2 3}."
  echo
} > "$out"
for variant in read_pipelined read_write_pipelined; do
  tree=$work/$variant
  rm -rf "$tree"
  mkdir -p "$tree"
  cp -r "$root/rtl" "$root/scripts" "$tree/"
  ln -s "$root/.venv" "$tree/.venv"
  {
    if [ "$variant" = read_write_pipelined ]; then echo '`define BS_CEILING_WRITE_REGISTER'; fi
    cat "$root/testbenches/synth/bs_sdp_ram_pipelined.v"
  } > "$tree/rtl/bs_sdp_ram.v"
  echo "labeler_ceiling.sh: $variant" >&2
  if ! MODULES=bs_labeler "$tree/scripts/synth_modules.sh" "$tree/modules.md" > "$tree/synth_modules.log" 2>&1; then
    echo "labeler_ceiling.sh: $variant failed, see $tree/synth_modules.log" >&2
    exit 1
  fi
  {
    echo "## $variant"
    echo
    sed -n '/^| module/,/^$/p' "$tree/modules.md"
  } >> "$out"
done
cat "$out"
