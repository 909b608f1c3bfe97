#!/usr/bin/env bash
# demo.sh: set up, build, then run the whole chain on the built-in default input and print a
# short summary:
#   scene (b), the oblique cuboid, with the module passing over it at 0.6 m/s, 16x16 blink spots
#   -> rendered 512x512 camera frames (sim/scene)
#   -> frame records from the Verilated RTL and from the fast path, checked byte-identical
#   -> tracking, ID decoding, triangulation (host) -> points.csv, points.ply
#   -> accuracy against ground truth for BSP, MSP and GS, with PNG plots.
# Everything lands in out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh

bin=${BLINKSPOT_BIN:-build/host/cli/blinkspot}
out=out/demo
scene=cuboid_moving
rm -rf "$out"
mkdir -p "$out"
start=$(date +%s)

echo "== render: scene $scene"
"$bin" render --scene "$scene" --out "$out/frames" --format raw --quiet
size=$(python3 -c "
import re, sys
t = open(sys.argv[1]).read()
m = re.search(r'camera_image_size:.*?data:\s*\[\s*([0-9.]+)\s*,\s*([0-9.]+)', t, re.S)
print(int(float(m.group(1))), int(float(m.group(2))))" "$out/frames/calibration.yaml")
read -r width height <<<"$size"
frames=$(( $(stat -c %s "$out/frames/frames.raw") / (width * height) ))
echo "   $frames frames of ${width}x${height}"

engines=(fast)
# The rtl engine exists when the build has the Verilated RTL (BLINKSPOT_WITH_RTL=ON).
head -c $((16 * 4)) /dev/zero > "$out/probe.raw"
if "$bin" extract --engine rtl --raw 16x4 --out /dev/null "$out/probe.raw" 2>/dev/null; then
  engines+=(rtl)
fi
rm -f "$out/probe.raw"
for e in "${engines[@]}"; do
  echo "== extract: engine $e"
  t0=$(date +%s.%N)
  "$bin" extract --engine "$e" --raw "${width}x${height}" --out "$out/$e.records" "$out/frames/frames.raw"
  t1=$(date +%s.%N)
  printf '   %s: %d bytes in %.1f s\n' "$e" "$(stat -c %s "$out/$e.records")" "$(echo "$t1 - $t0" | bc)"
done
if [ -f "$out/rtl.records" ]; then
  if cmp -s "$out/fast.records" "$out/rtl.records"; then
    echo "   Verilated RTL and fast path records are byte-identical"
  else
    echo "demo.sh: RTL and fast path records differ" >&2
    exit 1
  fi
else
  echo "   (the rtl engine was not built: BLINKSPOT_WITH_RTL=OFF)"
fi

echo "== reconstruct"
"$bin" reconstruct --records "$out/fast.records" --calib "$out/frames/calibration.yaml" \
  --out "$out/recon" --quiet
points=$(($(wc -l < "$out/recon/points.csv") - 1))
echo "   $points identified spot points -> $out/recon/points.csv, $out/recon/points.ply"

echo "== eval: BSP, MSP, GS against ground truth"
"$bin" eval --scene "$scene" --methods bsp,msp,gs --json "$out/eval.json" \
  --profile-png "$out/profile.png" --speed-png "$out/inaccurate_vs_speed.png" --quiet

echo "== summary: $frames frames rendered, extracted (${engines[*]}), reconstructed and scored in $(( $(date +%s) - start )) s"
echo "   outputs in $out/: recon/points.ply, eval.json, profile.png, inaccurate_vs_speed.png"
