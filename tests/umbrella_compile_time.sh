#!/usr/bin/env bash
# What a user's file pays for including wbik: one that includes <wbik/wbik.hpp> must compile at
# -O2 in at most LIMIT seconds of CPU, user + system, the best of three (docs/performance.md,
# "Compile time"). CPU time rather than wall time, so that a busy machine does not fail it.
# Usage: umbrella_compile_time.sh <c++ compiler> <wbik include dir> <eigen include dir> <limit s>
set -euo pipefail
compiler=$1 include_dir=$2 eigen_dir=$3 limit=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '#include <wbik/wbik.hpp>\nint main() {}\n' > "$work/user.cpp"
TIMEFORMAT='%U %S'
best=
for attempt in 1 2 3; do
  times=$( { time "$compiler" -std=c++17 -O2 -c -I"$include_dir" -isystem "$eigen_dir" \
    "$work/user.cpp" -o "$work/user.o"; } 2>&1 )
  seconds=$(awk '{ printf "%.2f", $1 + $2 }' <<< "$times")
  echo "attempt $attempt: $seconds s"
  if [[ -z $best ]] || awk -v a="$seconds" -v b="$best" 'BEGIN { exit !(a < b) }'; then
    best=$seconds
  fi
done
echo "best: $best s (limit $limit s)"
awk -v a="$best" -v b="$limit" 'BEGIN { exit !(a <= b) }'
