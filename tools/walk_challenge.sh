#!/usr/bin/env bash
# The walk-forward challenge for every robot type, through nomo-match: one robot a side (both run
# the walk-forward behaviour from their kick-off spots), WALK_SECONDS of game time from the kick-off,
# RUNS runs per type. Each run's match.json has every robot's ground-truth travel ("robots");
# tools/match_table.py walk OUT_DIR makes the table.
#   walk_challenge.sh OUT_DIR [RUNS]
# Environment: NOMO_MATCH (default build/release/bin/nomo-match; may carry a prefix such as
# "ip netns exec NS"), WALK_SECONDS (12), NOMO_MATCH_ARGS
# (extra nomo-match arguments; with --server it plays on that server), NOMO_SERVER_UP and
# NOMO_SERVER_DOWN (commands run before and after each run, to start an external server afresh).
set -euo pipefail
if [[ $# -lt 1 || "$1" == "-h" || "$1" == "--help" ]]; then
  echo "usage: $0 OUT_DIR [RUNS]" >&2
  exit 2
fi
out=$1
runs=${2:-2}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# NOMO_MATCH may be a command with arguments (e.g. "ip netns exec NS .../nomo-match").
read -r -a match <<< "${NOMO_MATCH:-$(dirname "$here")/build/release/bin/nomo-match}"
seconds=${WALK_SECONDS:-12}
# shellcheck disable=SC2206
extra=(${NOMO_MATCH_ARGS:-})
if ! [[ "$runs" =~ ^[0-9]+$ && "$runs" -ge 1 ]]; then
  echo "walk_challenge.sh: RUNS must be a positive number, got '$runs'" >&2
  exit 2
fi
# On nomo-sim --duration is both halves; the walk is timed in the first. An external server's game
# ends after --duration seconds of game time, inside its first half.
external=0
for a in "${extra[@]}"; do [[ "$a" == --server* ]] && external=1; done
duration=$((external ? seconds : 2 * seconds))
mkdir -p "$out"
for type in 0 1 2 3 4; do
  for ((run = 1; run <= runs; run++)); do
    [[ -n "${NOMO_SERVER_UP:-}" ]] && bash -c "$NOMO_SERVER_UP"
    dir="$out/type${type}_run${run}"
    status=0
    "${match[@]}" --players 1 --duration "$duration" --seed "$run" --out "$dir" --agent-arg=--behavior --agent-arg=walk-forward \
      --agent-arg=--type --agent-arg="$type" "${extra[@]}" > "$dir.txt" 2>&1 || status=$?
    [[ -n "${NOMO_SERVER_DOWN:-}" ]] && bash -c "$NOMO_SERVER_DOWN"
    echo "walk_challenge.sh: type $type run $run: exit $status ($dir)"
  done
done
