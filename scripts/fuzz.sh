#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (the `fuzz` preset: clang, ASan, UBSan) and runs each
# for a fixed time. fuzz_urdf starts from models/*.urdf and, when present, ../shared/urdf/*.urdf;
# fuzz_solver from nothing. The corpora grow in build/fuzz/corpus/<harness> between runs; a crash
# leaves its input in build/fuzz/artifacts/ and fails the script.
#
#   bash scripts/fuzz.sh                      # each harness for 10 minutes
#   bash scripts/fuzz.sh --minutes 60         # each for an hour
#   bash scripts/fuzz.sh --seconds 60 fuzz_solver
#   bash scripts/fuzz.sh --seconds 60 --seed 1   # the same inputs in the same order (CI)
#   build/fuzz/fuzz/fuzz_urdf build/fuzz/artifacts/crash-...   # replay one input
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=600
seed=0  # libFuzzer's: 0 picks a new one each run
harnesses=()
while (($#)); do
  case "$1" in
    --minutes) seconds=$(($2 * 60)); shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    -h | --help) sed -n '2,12s/^# \{0,1\}//p' "$0"; exit 0 ;;
    fuzz_urdf | fuzz_solver) harnesses+=("$1"); shift ;;
    *) echo "fuzz.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
((${#harnesses[@]})) || harnesses=(fuzz_urdf fuzz_solver)

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target "${harnesses[@]}"

root=build/fuzz
mkdir -p "$root/artifacts"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0"
status=0
for h in "${harnesses[@]}"; do
  corpus="$root/corpus/$h"
  mkdir -p "$corpus"
  seeds=()
  # No seeds: inputs of any length from the start, so that the set-up is passed at once.
  extra=(-len_control=0)
  max_len=4096
  if [[ $h == fuzz_urdf ]]; then
    seeds=(models)
    [[ -d ../shared/urdf ]] && seeds+=(../shared/urdf)
    max_len=262144
    extra=()
  fi
  echo "fuzz.sh: $h for ${seconds}s, seed $seed (corpus $corpus${seeds:+, seeds ${seeds[*]}})"
  if ! "$root/fuzz/$h" -seed="$seed" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2560 \
      -max_len="$max_len" "${extra[@]}" -print_final_stats=1 -artifact_prefix="$root/artifacts/$h-" \
      "$corpus" "${seeds[@]}" 2>"$root/$h.log"; then
    echo "fuzz.sh: $h found a failure; see $root/$h.log and $root/artifacts/" >&2
    tail -n 40 "$root/$h.log" >&2
    status=1
  else
    grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$root/$h.log" | sed "s/^/  $h /"
  fi
done
exit $status
