#!/usr/bin/env bash
# fuzz.sh [--reconstruct] [RUNS] [extra libFuzzer args...]
# Builds the record reader's libFuzzer target (testbenches/fuzz/fuzz_record_reader.cpp) with
# clang++ -fsanitize=fuzzer,address,undefined in build-fuzz/ and runs it for RUNS executions
# (default 10,000,000) from the generated seed corpus. --reconstruct builds the variant that
# also feeds every accepted record through the reconstruction pipeline (slower; needs OpenCV).
# Exit status non-zero on any finding (the crashing input is left in build-fuzz/artifacts/).
set -euo pipefail
cd "$(dirname "$0")/.."
variant=reader
if [ "${1:-}" = "--reconstruct" ]; then variant=reconstruct; shift; fi
runs=${1:-10000000}
shift || true
out=build-fuzz
mkdir -p "$out/corpus-$variant" "$out/artifacts"
common=(-std=c++17 -O2 -g -fno-omit-frame-pointer -Icmodel/include -Ihost/include)
src=(host/src/record_reader.cpp cmodel/src/record.cpp)
libs=()
if [ "$variant" = reconstruct ]; then
  common+=(-DBLINKSPOT_FUZZ_RECONSTRUCT -I/usr/include/opencv4 -I/usr/include/eigen3)
  src+=(host/src/reconstruct.cpp host/src/decode.cpp host/src/patterns.cpp
    host/src/triangulation.cpp host/src/calibration.cpp host/src/config.cpp)
  libs=(-lopencv_core -lopencv_imgproc -lopencv_imgcodecs)
fi
bin="$out/fuzz_$variant"
if [ ! -x "$bin" ] || [ -n "$(find host/src cmodel/src testbenches/fuzz host/include cmodel/include \
    -newer "$bin" -name '*.[ch]pp' | head -1)" ]; then
  echo "fuzz.sh: building $bin"
  clang++ "${common[@]}" -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    testbenches/fuzz/fuzz_record_reader.cpp "${src[@]}" -o "$bin" "${libs[@]}"
  # The seed writer: the replay main() of the CTest smoke run, without sanitizers.
  clang++ "${common[@]}" testbenches/fuzz/replay_main.cpp testbenches/fuzz/fuzz_record_reader.cpp \
    "${src[@]}" -o "$out/write_corpus_$variant" "${libs[@]}"
fi
"$out/write_corpus_$variant" --write-corpus "$out/corpus-$variant"
echo "fuzz.sh: $variant, $runs executions"
"$bin" -runs="$runs" -max_len=512 -timeout=10 -print_final_stats=1 \
  -artifact_prefix="$out/artifacts/" "$@" "$out/corpus-$variant"
