#!/usr/bin/env bash
# nomo-gait-tune under Open MPI on localhost: the same generations as a single-process run (the
# evaluation is deterministic), work on every rank, and a hung or frozen rank reported and worked
# around (its candidate re-dispatched, the run finished, exit code 3) instead of a silent hang.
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

# One faulty job of -np 3: the fault injection VAR makes rank 1 misbehave (mpi_evaluator.cc); the
# output goes to $out/NAME.txt, the exit code to $code and the processes still running to $left.
faulty_run() {
  local var="$1" name="$2"
  set +e
  env "$var=1" timeout -k 5 60 "${mpi[@]}" -x "$var" -np 3 "$bin" --mpi --mpi-timeout 2 "${args[@]}" \
    --out "$out/$name" > "$out/$name.txt" 2>&1
  code=$?
  set -e
  left=$(pgrep -fc -- "--out $out/$name" || true)
  pkill -f -- "--out $out/$name" || true
  diff "$out/one/generations.csv" "$out/$name/generations.csv"
}

# A rank whose evaluation hangs: reported as lost, its candidate re-dispatched, the run finished with
# the same generations, and - since the rank's own thread still answers the stop - the job ends
# normally with rank 0's exit code 3, nothing left running.
faulty_run NOMO_MPI_TEST_HANG_RANK lost
test "$code" -eq 3 || { cat "$out/lost.txt"; echo "exit code $code, expected 3"; exit 1; }
test "$left" -eq 0 || { echo "$left processes left running"; exit 1; }
grep -q "a rank was lost; results are written (exit code 3)" "$out/lost.txt"
grep -q "MPI rank 1 gave no answer" "$out/lost.txt"
grep -q "rank 1: 0 evaluations (lost)$" "$out/lost.txt"

# A rank that stops as a whole (a dead machine) cannot answer the stop either: rank 0 writes its
# results, says so and ends the job with MPI_Abort. mpirun (Open MPI 4.1.4) now and then crashes or
# hangs tearing an aborted job down, so the checks are of what rank 0 wrote, within a bound.
faulty_run NOMO_MPI_TEST_FREEZE_RANK frozen
test "$code" -ne 0
grep -q "rank 1: 0 evaluations (lost), no answer to stop" "$out/frozen.txt"
grep -q "waiting up to 2 s (--mpi-timeout) for every rank to answer the stop" "$out/frozen.txt"
grep -q "a rank did not answer the stop either, ending the job (MPI_Abort)" "$out/frozen.txt"

# A rank that delivered every result and then stops answering is not lost, and rank 0 does not say
# it was.
faulty_run NOMO_MPI_TEST_FREEZE_AT_STOP_RANK mute
test "$code" -ne 0
grep -q "rank 1: [1-9][0-9]* evaluations, no answer to stop" "$out/mute.txt"
grep -q "nomo-gait-tune: results are written; a rank did not answer the stop, ending the job (MPI_Abort)" "$out/mute.txt"
if grep -q "a rank was lost" "$out/mute.txt"; then echo "rank 1 was never lost" >&2; exit 1; fi
echo "nomo-gait-tune MPI: ok"
