#!/usr/bin/python3
"""The NomoFC paper's experiment grid: (mu, lambda) in {(5,40), (5,80), (10,40), (10,80)} x 3 runs,
sigma0 = 0.5, mean 0.5, with nomo-gait-tune, and a summary table (markdown) of each run: whether it
reached fitness >= 9 in the 10 s window, evaluations until it did, best fitness, final sigma.

Usage: gait_grid.py --bin nomo-gait-tune --out DIR [--robot-type 0] [--generations 100] [--max-evals N]
                    [--runs 3] [--feedback] [--ranges design|extended] [--resume] [--small]
                    [--restarts none|ipop|bipop|local] [--restart-stall N] [--restart-sigma S]
                    [--target F] [--skip-reached] [--max-lambda N] [--only MU,LAMBDA,RUN ...]
--small is the budget mode CI runs: (2,4) x 1 run, 2 generations (unless --generations), 1 s window.
--resume continues every run of an earlier grid in DIR from its checkpoint up to --generations (same
seeds and settings); the wall times are then those of the continuation. The restart options are passed
to every run (with --resume they may differ from the part resumed from; the summary says which).
--skip-reached (with --resume) continues only the runs that have not reached the target yet; the others
keep the generations they have (a run's best never falls, so one that reached it stays there), and the
summary lists them as they stand, saying how many were not continued.
--target is the fitness a run counts as reaching (default 9, the paper's 9 m in 10 s).
--max-lambda (with --restarts ipop or bipop) stops the restarts' population doubling at N candidates.
--only runs just the named runs of the grid (e.g. --only 5,40,0 10,40,1), with their own seeds.
"""
import argparse
import collections
import csv
import os
import subprocess
import sys
import time


# One run of the grid as the summary reports it. new_evaluations: those this invocation ran (all of
# them, or with --resume those after the checkpoint), which the evaluation rate is of.
Run = collections.namedtuple("Run", "mu lam run reached best sigma generations evaluations wall new_evaluations")


def read_generations(out):
    """The rows of a run's generations.csv; ValueError when it has none."""
    with open(os.path.join(out, "generations.csv")) as fh:
        gens = list(csv.DictReader(fh))
    if not gens:
        raise ValueError("no generations")
    return gens


def first_reaching(gens, target):
    """The evaluations after which a run's best first reached the target, or None."""
    return next((int(g["evaluations"]) for g in gens if float(g["best"]) >= target), None)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--robot-type", type=int, default=0)
    ap.add_argument("--generations", type=int, default=None, help="per run (default 100; 2 with --small)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--small", action="store_true")
    ap.add_argument("--feedback", action="store_true", help="tune the walk's feedback gains too (16-D)")
    ap.add_argument("--max-evals", type=int, default=0, help="evaluation budget per run (0: generations only)")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--resume", action="store_true", help="continue the runs in --out from their checkpoints")
    ap.add_argument("--ranges", choices=["design", "extended"], default="design",
                    help="the parameter box: Table 1 (the paper's grid) or extended (omega to 20 rad/s, r to 50 deg)")
    ap.add_argument("--restarts", choices=["none", "ipop", "bipop", "local"], default="none",
                    help="nomo-gait-tune --restarts for every run")
    ap.add_argument("--restart-stall", type=int, default=0, help="nomo-gait-tune --restart-stall (generations)")
    ap.add_argument("--restart-sigma", type=float, default=None, help="nomo-gait-tune --restart-sigma (with --restarts local)")
    ap.add_argument("--max-lambda", type=int, default=0, help="nomo-gait-tune --max-lambda (with --restarts ipop or bipop)")
    ap.add_argument("--only", nargs="+", default=None, metavar="MU,LAMBDA,RUN", help="run only these runs of the grid")
    ap.add_argument("--target", type=float, default=9.0, help="the fitness a run counts as reaching (default 9)")
    ap.add_argument("--skip-reached", action="store_true",
                    help="with --resume: continue only the runs that have not reached --target yet")
    args = ap.parse_args()
    if args.skip_reached and not args.resume:
        print("gait_grid: --skip-reached needs --resume", file=sys.stderr)
        return 2
    if args.restart_stall < 0:
        print("gait_grid: --restart-stall must not be negative", file=sys.stderr)
        return 2
    if args.restart_sigma is not None and args.restarts != "local":
        print("gait_grid: --restart-sigma needs --restarts local", file=sys.stderr)
        return 2
    if args.max_lambda < 0 or (args.max_lambda > 0 and args.restarts not in ("ipop", "bipop")):
        print("gait_grid: --max-lambda must be positive and needs --restarts ipop or bipop", file=sys.stderr)
        return 2
    grid = [(5, 40), (5, 80), (10, 40), (10, 80)]
    if args.generations is not None and args.generations < 1:
        print("gait_grid: --generations must be at least 1", file=sys.stderr)
        return 2
    runs, generations, window, target = args.runs, 100 if args.generations is None else args.generations, 10.0, args.target
    if args.small:
        grid, runs, generations, window = [(2, 4)], 1, 2 if args.generations is None else args.generations, 1.0
    only = None
    if args.only is not None:
        only = set()
        for item in args.only:
            try:
                mu, lam, run = (int(v) for v in item.split(","))
            except ValueError:
                print(f"gait_grid: --only {item}: expected MU,LAMBDA,RUN, e.g. 5,40,0", file=sys.stderr)
                return 2
            if (mu, lam) not in grid or not 0 <= run < runs:
                print(f"gait_grid: --only {item}: not a run of the grid ({grid}, runs 0-{runs - 1})", file=sys.stderr)
                return 2
            only.add((mu, lam, run))
    os.makedirs(args.out, exist_ok=True)
    rows = []
    skipped = 0  # runs --skip-reached left as they were
    grid_start = time.monotonic()
    for mu, lam in grid:
        for run in range(runs):
            if only is not None and (mu, lam, run) not in only:
                continue
            out = os.path.join(args.out, f"mu{mu}_lambda{lam}_run{run}")
            cmd = [args.bin, "--robot-type", str(args.robot_type), "--mu", str(mu), "--lambda", str(lam), "--sigma0", "0.5",
                   "--generations", str(generations), "--window", str(window), "--workers", str(args.workers),
                   "--seed", str(1000 * mu + 10 * lam + run), "--out", out]
            if args.feedback:
                cmd.append("--feedback")
            if args.ranges != "design":
                cmd += ["--ranges", args.ranges]
            if args.restarts != "none":
                cmd += ["--restarts", args.restarts, "--restart-stall", str(args.restart_stall)]
                if args.restart_sigma is not None:
                    cmd += ["--restart-sigma", str(args.restart_sigma)]
                if args.max_lambda > 0:
                    cmd += ["--max-lambda", str(args.max_lambda)]
            if args.max_evals > 0:
                cmd += ["--max-evals", str(args.max_evals)]
            before = 0  # evaluations of the part resumed from
            wall = 0.0
            if args.resume:
                cmd.append("--resume")
                try:
                    done = read_generations(out)
                except OSError as e:
                    print(f"gait_grid: --resume: {out}/generations.csv: {e.strerror}", file=sys.stderr)
                    return 1
                except (ValueError, KeyError) as e:
                    print(f"gait_grid: --resume: {out}/generations.csv: not a generations table ({e})", file=sys.stderr)
                    return 1
                before = int(done[-1]["evaluations"])
            keep = args.skip_reached and first_reaching(done, target) is not None
            if keep:
                skipped += 1
                gens = done
            else:
                run_start = time.monotonic()
                r = subprocess.run(cmd, capture_output=True, text=True)
                wall = time.monotonic() - run_start
                if r.returncode != 0:
                    print(f"gait_grid: {' '.join(cmd)} failed: {r.stderr.strip()}", file=sys.stderr)
                    return 1
                gens = read_generations(out)
            last = gens[-1]
            rows.append(Run(mu, lam, run, first_reaching(gens, target), float(last["best"]), float(last["sigma2"]) ** 0.5,
                            int(last["generation"]), int(last["evaluations"]), wall, int(last["evaluations"]) - before))
            print(f"gait_grid: mu {mu} lambda {lam} run {run}: best {rows[-1].best:.3f} in {wall:.0f} s"
                  f"{' (already at the target, not continued)' if keep else ''}", flush=True)
    grid_wall = time.monotonic() - grid_start
    summary = os.path.join(args.out, "summary.md")
    with open(summary, "w") as fh:
        fh.write(f"| mu | lambda | run | reached {target:g} m | evaluations to {target:g} | best fitness | final sigma "
                 "| generations | evaluations | wall time |\n")
        fh.write("|---|---|---|---|---|---|---|---|---|---|\n")
        for mu, lam, run, reached, best, sigma, gens, evals, wall, _ in rows:
            fh.write(f"| {mu} | {lam} | {run} | {'yes' if reached else 'no'} | {reached or '-'} | {best:.3f} | {sigma:.4f} "
                     f"| {gens} | {evals} | {wall:.0f} s |\n")
        hits = sum(1 for r in rows if r.reached)
        total_evals = sum(r.evaluations for r in rows)
        new_evals = sum(r.new_evaluations for r in rows)
        budget = f"{generations} generations a run" + (f" or {args.max_evals} evaluations, whichever comes first" if args.max_evals > 0 else "")
        timing = (f"{total_evals} evaluations in {grid_wall:.0f} s" if not args.resume else
                  f"{total_evals} evaluations, of which {new_evals} resumed in {grid_wall:.0f} s")
        restarts = ("" if args.restarts == "none" else
                    f", restarts {args.restarts} (stall {args.restart_stall}"
                    f"{'' if args.restart_sigma is None else f', sigma {args.restart_sigma:g}'}"
                    f"{'' if args.max_lambda <= 0 else f', population at most {args.max_lambda}'}"
                    f"{', in the resumed part' if args.resume else ''})")
        fh.write(f"\n{hits} of {len(rows)} runs reached fitness >= {target:g}; {args.ranges} ranges{restarts}, {budget}"
                 f"{f' except {skipped} already at the target, not continued (they keep the generations they have)' if skipped else ''}; "
                 f"{timing} ({new_evals / max(grid_wall, 1e-9):.1f} evaluations/s with {args.workers} workers"
                 f"{'; wall times of the resumed part' if args.resume else ''}).\n")
    print(open(summary).read())
    return 0


if __name__ == "__main__":
    sys.exit(main())
