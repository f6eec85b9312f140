#!/usr/bin/python3
"""Our CMA-ES against Debian's python3-cmaes: evaluations to reach 1e-8 in 10-D (median of 5 seeds),
ours within a factor 1.5 of the reference on sphere, ellipsoid and Rosenbrock. Prints both."""
import json
import statistics
import subprocess
import sys

import numpy as np
from cmaes import CMA

BIN = sys.argv[1]
DIM = 10
TARGET = 1e-8
SEEDS = [1, 2, 3, 4, 5]


def sphere(x):
    return float(np.sum(x * x))


def ellipsoid(x):
    n = len(x)
    return float(sum(1e6 ** (i / (n - 1)) * x[i] ** 2 for i in range(n)))


def rosenbrock(x):
    return float(sum(100 * (x[i + 1] - x[i] ** 2) ** 2 + (1 - x[i]) ** 2 for i in range(len(x) - 1)))


def reference(f, seed):
    opt = CMA(mean=np.full(DIM, 0.5), sigma=0.3, seed=seed)
    evaluations = 0
    while evaluations < 200000:
        solutions = []
        for _ in range(opt.population_size):
            x = opt.ask()
            v = f(x)
            evaluations += 1
            if v < TARGET:
                return evaluations
            solutions.append((x, v))
        opt.tell(solutions)
    return evaluations


def ours(name, seed):
    out = subprocess.run([BIN, "--seed", str(seed), "--sigma0", "0.3", "benchmark", "--function", name, "--dim", str(DIM),
                          "--target", str(TARGET)], capture_output=True, text=True, check=True).stdout
    d = json.loads(out)
    assert d["reached"], d
    return d["evaluations"]


failed = False
for name, f in [("sphere", sphere), ("ellipsoid", ellipsoid), ("rosenbrock", rosenbrock)]:
    ref = statistics.median(reference(f, s) for s in SEEDS)
    mine = statistics.median(ours(name, s) for s in SEEDS)
    ok = mine <= 1.5 * ref
    failed |= not ok
    print(f"{name} {DIM}-D to {TARGET}: nomo {mine:.0f} evaluations, python3-cmaes {ref:.0f} ({mine / ref:.2f}x) {'ok' if ok else 'TOO SLOW'}")
sys.exit(1 if failed else 0)
