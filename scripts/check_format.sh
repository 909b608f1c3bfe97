#!/usr/bin/env bash
# check_format.sh ROOT: clang-format --dry-run -Werror over the project's C++ sources.
set -euo pipefail
root=${1:?usage: check_format.sh ROOT}
cd "$root"
mapfile -t files < <(git ls-files -co --exclude-standard -- 'cmodel/*' 'host/*' 'sim/*' 'testbenches/*' \
  | grep -E '\.(cpp|hpp|h|cc)$' || true)
if [ ${#files[@]} -eq 0 ]; then
  echo "check_format.sh: no C++ files"; exit 0
fi
clang-format --dry-run -Werror "${files[@]}"
echo "check_format.sh: ${#files[@]} files formatted"
