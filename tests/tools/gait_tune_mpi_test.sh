#!/usr/bin/env bash
# nomo-gait-tune under Open MPI on localhost: the same generations as a single-process run (the
# evaluation is deterministic), work on every rank, and a hung rank reported and worked around
# (its candidate re-dispatched, the run finished, a non-zero exit) instead of a silent hang.
set -euo pipefail
bin="$1"; out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
args=(--robot-type 0 --mu 2 --lambda 6 --generations 2 --window 1)
mpi=(mpirun --allow-run-as-root --oversubscribe)

"$bin" --workers 1 "${args[@]}" --out "$out/one" 2>/dev/null >/dev/null
timeout -k 10 120 "${mpi[@]}" -np 2 "$bin" --mpi "${args[@]}" --out "$out/mpi" > "$out/mpi.txt" 2>&1
diff "$out/one/generations.csv" "$out/mpi/generations.csv"
cmp "$out/one/type0.toml" "$out/mpi/type0.toml"
grep -q "2 MPI ranks" "$out/mpi.txt"
rank1=$(sed -n 's/.*MPI rank 1: \([0-9]*\) evaluations.*/\1/p' "$out/mpi.txt")
test "${rank1:-0}" -gt 0
# Fresh noise: the noise round travels with each candidate, so the ranks score what one process does.
fresh=(--robust 1 --fresh-noise)
"$bin" --workers 1 "${args[@]}" "${fresh[@]}" --out "$out/one_fresh" 2>/dev/null >/dev/null
timeout -k 10 120 "${mpi[@]}" -np 2 "$bin" --mpi "${args[@]}" "${fresh[@]}" --out "$out/mpi_fresh" > /dev/null 2>&1
diff "$out/one_fresh/generations.csv" "$out/mpi_fresh/generations.csv"
cmp "$out/one_fresh/type0.toml" "$out/mpi_fresh/type0.toml"

set +e
# After rank 0 has reported the lost rank and exited, mpirun (Open MPI 4.1.4) now and then hangs tearing
# the job down (2 of 8 runs here, with rank 1 gone too): 45 s bounds that, and the checks below are of
# what rank 0 wrote.
NOMO_MPI_TEST_HANG_RANK=1 timeout -k 5 45 "${mpi[@]}" -x NOMO_MPI_TEST_HANG_RANK -np 3 "$bin" --mpi --mpi-timeout 2 "${args[@]}" \
  --out "$out/lost" > "$out/lost.txt" 2>&1
code=$?
set -e
pkill -f -- "--out $out/lost" || true   # whatever mpirun left behind if the timeout had to end it
test "$code" -ne 0
# Rank 0 itself finished and said so (whether mpirun then ended at once or had to be ended).
grep -q "a rank was lost; results are written" "$out/lost.txt"
grep -q "MPI rank 1 gave no answer" "$out/lost.txt"
grep -q "rank 1: 0 evaluations (lost)" "$out/lost.txt"
diff "$out/one/generations.csv" "$out/lost/generations.csv"
echo "nomo-gait-tune MPI: ok"
