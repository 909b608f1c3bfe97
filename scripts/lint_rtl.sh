#!/usr/bin/env bash
# lint_rtl.sh DIR: verilator --lint-only -Wall over every .v file in DIR, each as its own top,
# with DIR as the library path. Exits non-zero on any warning or error.
set -euo pipefail
dir=${1:?usage: lint_rtl.sh RTL_DIR}
status=0
shopt -s nullglob
files=("$dir"/*.v)
if [ ${#files[@]} -eq 0 ]; then
  echo "lint_rtl.sh: no .v files in $dir" >&2
  exit 1
fi
for f in "${files[@]}"; do
  top=$(basename "$f" .v)
  if ! out=$(verilator --lint-only -Wall -Wno-DECLFILENAME -I"$dir/include" -I"$dir" -y "$dir" \
      --top-module "$top" "$f" 2>&1); then
    echo "$out"
    echo "lint_rtl.sh: $f: warnings or errors" >&2
    status=1
  elif [ -n "$out" ]; then
    echo "$out"
  fi
done
[ $status -eq 0 ] && echo "lint_rtl.sh: ${#files[@]} files clean"
exit $status
