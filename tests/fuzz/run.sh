#!/usr/bin/env bash
# A bounded libFuzzer run: TARGET SEED_CORPUS WORK_DIR RUNS SECONDS (RUNS inputs with seed 1, at
# most SECONDS). New inputs go to WORK_DIR/corpus;
# a crash, leak, sanitizer report or foreign exception leaves WORK_DIR/crash-* and fails.
# Reproduce one with: TARGET WORK_DIR/crash-...
set -uo pipefail
target=$1 seeds=$2 work=$3 runs=$4 secs=$5
rm -rf "$work" && mkdir -p "$work/corpus"
cd "$work"
ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
  "$target" -seed=1 -runs="$runs" -max_total_time="$secs" -max_len=4096 -rss_limit_mb=4096 -timeout=20 \
  -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "$seeds" >"$work/log" 2>&1
rc=$?
grep -E "^stat::number_of_executed_units|^#[0-9]+ *DONE" "$work/log" | tail -2
if [ $rc -ne 0 ] || ls "$work"/crash-* "$work"/leak-* "$work"/timeout-* >/dev/null 2>&1; then
  tail -40 "$work/log"
  echo "fuzz: $(basename "$target") failed (exit $rc); inputs in $work"
  exit 1
fi
echo "1 passed, 0 failed ($(basename "$target"), $runs inputs)"
