#!/usr/bin/env bash
# Starts the eleven NomoFC agents against a server, one after the other (rcssserver3d needs that),
# like the league's start scripts:  start.sh HOST [PORT] [TEAM]
# Environment: NOMO_AGENT (binary; default build/release/bin/nomo-agent next to this script's repo),
# NOMO_CONFIG (config folder), NOMO_SYNC=1 (the server runs in sync mode), NOMO_PLAYERS (default 11),
# NOMO_AGENT_ARGS (extra arguments), NOMO_DELAY (seconds between agents, default 1),
# NOMO_RUN_DIR (where the PID file and the logs go; default /tmp/nomofc).
# kill.sh stops exactly the processes this started (their PIDs are in the PID file).
set -euo pipefail
if [[ $# -lt 1 || "$1" == "-h" || "$1" == "--help" ]]; then
  echo "usage: $0 HOST [PORT] [TEAM]" >&2
  exit 2
fi
host=$1
port=${2:-3100}
team=${3:-NomoFC}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
agent=${NOMO_AGENT:-$repo/build/release/bin/nomo-agent}
config=${NOMO_CONFIG:-$repo/config}
players=${NOMO_PLAYERS:-11}
delay=${NOMO_DELAY:-1}
run_dir=${NOMO_RUN_DIR:-/tmp/nomofc}
if [[ ! -x "$agent" ]]; then
  echo "start.sh: no agent binary at $agent (run make, or set NOMO_AGENT)" >&2
  exit 1
fi
if ! [[ "$port" =~ ^[0-9]+$ ]]; then
  echo "start.sh: PORT must be a number, got '$port'" >&2
  exit 2
fi
mkdir -p "$run_dir"
pids="$run_dir/$team-$host-$port.pids"
if [[ -s "$pids" ]]; then
  echo "start.sh: $pids exists: is this team already running? (kill.sh $team stops it)" >&2
  exit 1
fi
args=(--host "$host" --port "$port" --team "$team" --config "$config")
[[ "${NOMO_SYNC:-0}" == 1 ]] && args+=(--sync)
# shellcheck disable=SC2206
extra=(${NOMO_AGENT_ARGS:-})
order=(1 10 11 7 9 8 4 2 3 5 6)
for ((k = 0; k < players; k++)); do
  unum=${order[$k]}
  "$agent" "${args[@]}" --unum "$unum" "${extra[@]}" >"$run_dir/$team-$unum.log" 2>&1 &
  echo $! >>"$pids"
  echo "start.sh: $team #$unum pid $! (log $run_dir/$team-$unum.log)"
  sleep "$delay"
done
