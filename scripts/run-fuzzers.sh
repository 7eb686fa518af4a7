#!/usr/bin/env bash
# Runs every libFuzzer target in DIR for SECONDS each, seeded from tests/data (fuzz/README.md).
# A crash, leak, sanitizer report or an input that takes over 30 s fails the run and leaves the
# reproducer in build-asan/crashes/.
set -euo pipefail
dir=${1:?usage: run-fuzzers.sh DIR SECONDS}
seconds=${2:-20}
root=$(cd "$(dirname "$0")/.." && pwd)
crashes="$dir/../crashes"
# assimp (uninstrumented) leaks on some malformed files; see tests/sanitizers/lsan.supp.
export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
mkdir -p "$crashes"
for target in "$dir"/fuzz_*; do
  [ -x "$target" ] || continue
  name=$(basename "$target")
  case " ${SPHEREGUARD_FUZZ_SKIP:-} " in
    *" $name "*) echo "sphereguard: skipping $name (SPHEREGUARD_FUZZ_SKIP)"; continue ;;
  esac
  corpus="$dir/../corpus/$name"
  mkdir -p "$corpus"
  seeds="$root/fuzz/seeds/${name#fuzz_}"
  echo "sphereguard: fuzzing $name for ${seconds}s"
  "$target" -max_total_time="$seconds" -timeout=30 -max_len=65536 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$crashes/$name-" "$corpus" $( [ -d "$seeds" ] && echo "$seeds" ) \
    > "$dir/../$name.log" 2>&1 || { tail -40 "$dir/../$name.log"; exit 1; }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$dir/../$name.log" | tr '\n' ' '
  echo
done
