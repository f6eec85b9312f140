#!/usr/bin/env bash
# Stops the agents start.sh started (by the PIDs it recorded), nothing else:  kill.sh [TEAM]
# Without TEAM, every team started from NOMO_RUN_DIR (default /tmp/nomofc).
set -uo pipefail
run_dir=${NOMO_RUN_DIR:-/tmp/nomofc}
shopt -s nullglob
if [[ $# -ge 1 ]]; then files=("$run_dir/$1"-*.pids); else files=("$run_dir"/*.pids); fi
if [[ ${#files[@]} -eq 0 ]]; then
  echo "kill.sh: nothing to stop (no PID files in $run_dir)"
  exit 0
fi
for f in "${files[@]}"; do
  while read -r pid; do
    [[ "$pid" =~ ^[0-9]+$ ]] || continue
    # Only our own agents: a recycled PID belonging to something else is left alone.
    if [[ "$(cat "/proc/$pid/comm" 2>/dev/null)" == nomo-agent ]]; then
      kill "$pid" 2>/dev/null && echo "kill.sh: stopped $pid"
    fi
  done <"$f"
  rm -f "$f"
done
exit 0
