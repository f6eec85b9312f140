#!/usr/bin/env bash
# Builds the libFuzzer target for the wire codecs (clang, ASan + UBSan) and runs it for a bounded time,
# seeded with messages from the real-server traces. Usage: tools/run-fuzz.sh [SECONDS] (default 60).
# Exits non-zero if the fuzzer finds a crash, a leak or undefined behaviour.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shared="${NOMO_SHARED_DIR:-../shared}"

cmake --preset fuzz >/dev/null
cmake --build build/fuzz -j 2 --target nomo-fuzz-protocol

corpus=build/fuzz/corpus
mkdir -p "$corpus"
if [ -z "$(ls -A "$corpus")" ]; then
  # Seeds: every 10th message of each trace, one file each.
  for t in agent_trace agent2_trace monitor_trace sent_agent1 sent_agent2; do
    f="$shared/traces/$t.txt"
    [ -f "$f" ] || continue
    awk -v dir="$corpus" -v t="$t" 'NR % 10 == 1 { fn = dir "/" t "_" NR; printf "%s", $0 > fn; close(fn) }' "$f"
  done
fi

echo "run-fuzz: fuzzing the wire codecs for ${seconds} s"
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  build/fuzz/tests/fuzz/nomo-fuzz-protocol "$corpus" -max_total_time="$seconds" -max_len=65536 \
  -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build/fuzz/ 2>build/fuzz/fuzz.log || {
    tail -n 60 build/fuzz/fuzz.log >&2
    echo "run-fuzz: the fuzzer found a problem; reproducer under build/fuzz/ (crash-*, leak-*, ...)" >&2
    exit 1
  }
grep -E 'stat::number_of_executed_units|stat::peak_rss_mb' build/fuzz/fuzz.log || true
echo "run-fuzz: no crash in ${seconds} s"
