#!/usr/bin/env bash
# test_clang.sh [--head] [--keep] [--all-labeler]: builds the co-simulation tests (Verilated RTL,
# C++ model, fast path) with clang++ in Release (-O3) in a fresh build directory, from a snapshot
# of the sources taken once, and runs them: test_cosim_directed, test_cosim_random, test_engines,
# test_fastpath, test_labeler through CTest, then cosim_regress on 1000 frames (one run on the
# small-FIFO build) and cosim_regress --speed (which must exit cleanly). About 4 minutes on 2
# cores. Exit status non-zero on any failure.
#
# Why a snapshot and a fresh directory: objects compiled from different versions of a header
# (a file edited while a build runs, or a shared build directory in which different targets were
# rebuilt at different times) link into binaries that fail in ways that look like a compiler
# bug (a stale fast_path.o in one test, a blinkspot_top layout that differs between objects in
# another). Results of this script come from one version of every file.
#
#   --head         snapshot HEAD (git archive) instead of the working tree (tracked and untracked,
#                  not ignored, files as they are now); needs a git checkout
#   --keep         keep the snapshot and build directory (printed at the end)
#   --all-labeler  also build and run test_labeler_small / test_labeler_wide
# Environment: BLINKSPOT_CLANG_WORKDIR (default: a new directory under ${TMPDIR:-/tmp}),
# CXX / CC (default clang++ / clang), JOBS (default nproc).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

head=0
keep=0
labeler_targets=(test_labeler)
for a in "$@"; do
  case "$a" in
    --head) head=1 ;;
    --keep) keep=1 ;;
    --all-labeler) labeler_targets=(test_labeler test_labeler_small test_labeler_wide) ;;
    *) echo "test_clang.sh: unknown argument $a" >&2; exit 2 ;;
  esac
done

cxx="${CXX:-clang++}"
cc="${CC:-clang}"
jobs="${JOBS:-$(nproc)}"
command -v "$cxx" >/dev/null || { echo "test_clang.sh: $cxx not found (scripts/setup.sh)" >&2; exit 1; }
echo "test_clang.sh: $("$cxx" --version | head -n 1)"

work="${BLINKSPOT_CLANG_WORKDIR:-$(mktemp -d "${TMPDIR:-/tmp}/blinkspot-clang.XXXXXX")}"
src="$work/src"
build="$work/build"
cleanup() { if [ "$keep" -eq 0 ]; then rm -rf "$work"; fi; }
trap cleanup EXIT
rm -rf "$src" "$build"
mkdir -p "$src"

# One snapshot of the sources, taken before anything is compiled.
if [ "$head" -eq 1 ]; then
  git -C "$root" archive HEAD | tar -x -C "$src"
  echo "test_clang.sh: sources: HEAD $(git -C "$root" rev-parse --short HEAD)"
elif git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  (cd "$root" && git ls-files -z --cached --others --exclude-standard |
     xargs -0 sh -c 'for f; do [ -f "$f" ] && printf "%s\0" "$f"; done' sh |
     tar --null -T - -cf -) | tar -x -C "$src"
  echo "test_clang.sh: sources: working tree of $root (HEAD $(git -C "$root" rev-parse --short HEAD)$(
    git -C "$root" diff --quiet HEAD -- 2>/dev/null || echo ' + uncommitted changes'))"
else
  (cd "$root" && tar --exclude='./build*' --exclude=./.git --exclude=./.venv --exclude=./out \
     -cf - .) | tar -x -C "$src"
  echo "test_clang.sh: sources: $root (not a git checkout)"
fi

targets=(test_cosim_directed test_cosim_random test_engines cosim_regress test_fastpath
         "${labeler_targets[@]}")
start=$SECONDS
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_C_COMPILER="$cc" -DBLINKSPOT_WITH_LONG_TESTS=OFF >"$work/configure.log" 2>&1 ||
  { tail -n 30 "$work/configure.log" >&2; keep=1; echo "test_clang.sh: configure failed ($work)" >&2; exit 1; }
cmake --build "$build" -j"$jobs" --target "${targets[@]}" >"$work/build.log" 2>&1 ||
  { grep -E "error|Error" "$work/build.log" | head -n 40 >&2; keep=1
    echo "test_clang.sh: build failed (log $work/build.log)" >&2; exit 1; }
echo "test_clang.sh: built ${targets[*]} in $((SECONDS - start)) s"

status=0
regex="^($(IFS='|'; echo "${targets[*]}")):"
ctest --test-dir "$build" -R "$regex" -j"$jobs" --output-on-failure || status=1
regress="$build/testbenches/cosim/cosim_regress"
(cd "$work" && "$regress" 1000 1) || status=1
"$regress" --speed || { echo "test_clang.sh: cosim_regress --speed failed" >&2; status=1; }

if [ "$status" -ne 0 ]; then keep=1; fi
if [ "$keep" -eq 1 ]; then echo "test_clang.sh: kept $work"; fi
if [ "$status" -ne 0 ]; then echo "test_clang.sh: FAILED" >&2; else echo "test_clang.sh: PASS"; fi
exit "$status"
