#!/usr/bin/python3
"""Our CMA-ES against Debian's python3-cmaes: evaluations to reach 1e-8 (median of 5 seeds), ours within
a factor 1.5 of the reference: sphere, ellipsoid and Rosenbrock in 10-D, sphere and ellipsoid in 20-D,
and Rastrigin in 10-D with a large population (lambda 200, sigma0 2, both sides; a run that has not
reached 1e-8 after 60,000 evaluations fails, and ours must succeed in at least as many seeds as the
reference less one; the medians are over the successful seeds). Prints both."""
import json
import statistics
import subprocess
import sys

import numpy as np
from cmaes import CMA

BIN = sys.argv[1]
TARGET = 1e-8
BUDGET = 60000
SEEDS = [1, 2, 3, 4, 5]


def sphere(x):
    return float(np.sum(x * x))


def ellipsoid(x):
    n = len(x)
    return float(sum(1e6 ** (i / (n - 1)) * x[i] ** 2 for i in range(n)))


def rosenbrock(x):
    return float(sum(100 * (x[i + 1] - x[i] ** 2) ** 2 + (1 - x[i]) ** 2 for i in range(len(x) - 1)))


def rastrigin(x):
    return float(10 * len(x) + np.sum(x * x - 10 * np.cos(2 * np.pi * x)))


def reference(f, seed, dim, sigma0, popsize):
    opt = CMA(mean=np.full(dim, 0.5), sigma=sigma0, seed=seed, population_size=popsize)
    evaluations = 0
    while evaluations < BUDGET:
        solutions = []
        for _ in range(opt.population_size):
            x = opt.ask()
            v = f(x)
            evaluations += 1
            if v < TARGET:
                return evaluations
            solutions.append((x, v))
        opt.tell(solutions)
    return None


def ours(name, seed, dim, sigma0, popsize):
    cmd = [BIN, "--seed", str(seed), "--sigma0", str(sigma0), "--max-evals", str(BUDGET)]
    if popsize:
        cmd += ["--lambda", str(popsize)]
    out = subprocess.run(cmd + ["benchmark", "--function", name, "--dim", str(dim), "--target", str(TARGET)],
                         capture_output=True, text=True, check=True).stdout
    d = json.loads(out)
    return d["evaluations"] if d["reached"] else None


CASES = [("sphere", sphere, 10, 0.3, None), ("ellipsoid", ellipsoid, 10, 0.3, None), ("rosenbrock", rosenbrock, 10, 0.3, None),
         ("sphere", sphere, 20, 0.3, None), ("ellipsoid", ellipsoid, 20, 0.3, None), ("rastrigin", rastrigin, 10, 2.0, 200)]
failed = False
for name, f, dim, sigma0, popsize in CASES:
    refs = [r for r in (reference(f, s, dim, sigma0, popsize) for s in SEEDS) if r is not None]
    mine = [m for m in (ours(name, s, dim, sigma0, popsize) for s in SEEDS) if m is not None]
    if not mine or not refs:
        ok = len(mine) >= len(refs) - 1 and bool(mine)
        print(f"{name} {dim}-D: nomo reached {TARGET} in {len(mine)} of 5 seeds, python3-cmaes in {len(refs)} {'ok' if ok else 'FAILED'}")
        failed |= not ok
        continue
    ref, me = statistics.median(refs), statistics.median(mine)
    ok = me <= 1.5 * ref and len(mine) >= len(refs) - 1
    failed |= not ok
    print(f"{name} {dim}-D to {TARGET}{' (lambda ' + str(popsize) + ')' if popsize else ''}: nomo {me:.0f} evaluations "
          f"({len(mine)} of 5 seeds), python3-cmaes {ref:.0f} ({len(refs)} of 5) ({me / ref:.2f}x) {'ok' if ok else 'TOO SLOW'}")
sys.exit(1 if failed else 0)
