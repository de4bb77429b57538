"""The loop and sweep rows of scripts/bench.sh (issue 30), each pair measured side by side in one
run: rounds in which every row of every tree runs in turn, the median of each figure.

    bench_loops.py [--rounds N] --side LABEL TREE DIST WINGROCK BENCH_TABLES [--side ...]

A side is one tree: LABEL names it in the tables, TREE is its checkout (its python/wingrock_fmu
is the package measured), DIST its packed FMUs (fmu-build --native), WINGROCK its `wingrock`
binary, BENCH_TABLES a comma-separated list of files holding its per_step bench tables (the
monolithic closed loop's ns per step, the median over them). Rows:

1. Python, the large case (α = 25 deg, φ0 = 1.8 rad, p0 = 1 rad/s, mfsmc), 20 s at 1 ms, FMI 2.0
   and 3.0: a plain loop on FMPy's FMU2Slave / FMU3Slave (get φ, p, f; set φ, p; get u, e1, e2,
   s, f_hat; set u; two doStep; one NumPy row of 9 columns), `ClosedLoop.run` (the package's
   loop) and, where the tree has it, `ClosedLoop.run(reference=True)`: µs per step of the
   process's CPU time, each round in a fresh process;
2. the Rust sweep (`wingrock sweep`) over the README's grid (docs/sweeps.md: α × algorithm × φ0
   × p0, 2,601 cases of 20 s at 1 ms) on 1 and 2 threads: cases/s (wall), CPU time per case
   (the process's user + system time) against the monolithic closed loop's time for one 20-s
   case (per_step's ns per step × 20,000), and CPU per simulated step (a case that stops early
   counts its steps up to its fail_time) against the monolithic ns per step;
3. the Dask sweep (`python -m wingrock_fmu.sweep`, a LocalCluster) over a 36-case grid (α ×
   algorithm × φ0 × p0, 3 × 3 × 2 × 2) on 1 and 2 workers: the cases/s it reports (the sweep's
   wall time, from scatter to gather, without the cluster's start).
"""

from __future__ import annotations

import argparse
import collections
import csv
import json
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

RUST_GRID = ["--grid", "alpha=15,21.5,25", "--grid", "algorithm=mfsmc,afsmc,smc", "--grid", "phi0=-3:3:17",
             "--grid", "p0=-4:4:17"]
DASK_GRID = ["--grid", "alpha=15,21.5,25", "--grid", "algorithm=mfsmc,afsmc,smc", "--grid", "phi0=0.2,1.8",
             "--grid", "p0=0.05,1"]
STEP, STOP = 1e-3, 20.0
STEPS = 20000

#: The Python loops, run in a fresh process per round with the tree's package first on sys.path.
LOOPS = r'''
import inspect, json, sys, time
import numpy as np
from wingrock_fmu import ClosedLoop, step_sizes

dist = sys.argv[1]
steps = step_sizes(1e-3, 20.0)
LARGE = {"alpha": 25, "phi0": 1.8, "p0": 1.0}
reference = "reference" in inspect.signature(ClosedLoop.run).parameters


def loop(folder):
    return ClosedLoop(f"{folder}/WingRockPlant.fmu", f"{folder}/WingRockController.fmu", plant=LARGE,
                      controller={"algorithm": "mfsmc"})


def plain(folder, fmi3):
    """The plain FMPy loop on the loop's FMPy instances (made and initialized by the package)."""
    with loop(folder) as cl:
        p, c = cl.plant.fmu, cl.controller.fmu
        p_out = [int(cl.plant.variable(n).valueReference) for n in ("phi", "p", "f")]
        c_in = [int(cl.controller.variable(n).valueReference) for n in ("phi", "p")]
        c_out = [int(cl.controller.variable(n).valueReference) for n in ("u", "e1", "e2", "s", "f_hat")]
        p_u = [int(cl.plant.variable("u").valueReference)]
        pget, cget = (p.getFloat64, c.getFloat64) if fmi3 else (p.getReal, c.getReal)
        pset, cset = (p.setFloat64, c.setFloat64) if fmi3 else (p.setReal, c.setReal)
        rows = np.empty((len(steps) + 1, 9))
        t = 0.0
        start = time.process_time()
        for k, h in enumerate(steps.tolist()):
            phi, rate, f = pget(p_out)
            cset(c_in, [phi, rate])
            u, e1, e2, s, f_hat = cget(c_out)
            pset(p_u, [u])
            rows[k] = (t, phi, rate, u, e1, e2, s, f, f_hat)
            c.doStep(t, h)
            p.doStep(t, h)
            t += h
        return (time.process_time() - start) / len(steps) * 1e6


def package(folder, ref):
    with loop(folder) as cl:
        start = time.process_time()
        cl.run(steps, reference=True) if ref else cl.run(steps)
        return (time.process_time() - start) / len(steps) * 1e6


out = {}
for version, folder in (("2.0", dist), ("3.0", dist + "/fmi3")):
    try:
        row = {"plain": plain(folder, version == "3.0"), "package": package(folder, False)}
        if reference:
            row["reference"] = package(folder, True)
    except FileNotFoundError:
        continue
    out[version] = row
print(json.dumps(out))
'''


def median(values: list[float]) -> float | None:
    return statistics.median(values) if values else None


def monolithic_ns(tables: str) -> float | None:
    """The monolithic closed loop's ns per step, the median over per_step's tables in `tables`."""
    found = []
    for path in filter(None, tables.split(",")):
        for line in Path(path).read_text().splitlines():
            m = re.match(r"^\| closed loop, layer's Rust `Instance` API \| ([\d.]+) \|", line)
            if m:
                found.append(float(m[1]))
    return median(found)


def package_env(tree: str) -> dict[str, str]:
    python = str(Path(tree, "python").resolve())
    return {**os.environ, "PYTHONPATH": python + os.pathsep + os.environ.get("PYTHONPATH", "")}


def python_loops(tree: str, dist: str) -> dict[str, dict[str, float]]:
    done = subprocess.run([sys.executable, "-c", LOOPS, str(Path(dist).resolve())], cwd=tempfile.gettempdir(),
                          env=package_env(tree), capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.exit(f"bench_loops: the Python loops of {tree} failed:\n{done.stderr}")
    result: dict[str, dict[str, float]] = json.loads(done.stdout.strip().splitlines()[-1])
    return result


def rust_sweep(wingrock: str, jobs: int) -> tuple[float, float, int, int, str]:
    """(wall s, CPU s, cases, simulated steps, cases by status) of `wingrock sweep` over RUST_GRID
    on `jobs` threads."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "sweep.csv"
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run([wingrock, "sweep", *RUST_GRID, "--jobs", str(jobs), "--out", str(out)], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        with open(out, newline="") as f:
            rows = list(csv.DictReader(f))
    steps = sum(STEPS if r["status"] == "ok" else round(float(r["fail_time"] or 0.0) / STEP) for r in rows)
    statuses = collections.Counter(r["status"] for r in rows)
    return wall, cpu, len(rows), steps, ", ".join(f"{n} {status}" for status, n in statuses.most_common())


def dask_sweep(tree: str, dist: str, workers: int) -> float:
    """Cases/s the Dask sweep reports over DASK_GRID on `workers` workers."""
    with tempfile.TemporaryDirectory() as tmp:
        done = subprocess.run([sys.executable, "-m", "wingrock_fmu.sweep", *DASK_GRID, "--workers", str(workers),
                               "--dist", str(Path(dist).resolve()), "--out", str(Path(tmp) / "fmu.csv")],
                              cwd=tmp, env=package_env(tree), capture_output=True, text=True, check=False)
    m = re.search(r"cases in [\d.]+ s on (\d+) workers \(([\d.]+) cases/s\)", done.stderr)
    if done.returncode != 0 or m is None or int(m[1]) != workers:
        sys.exit(f"bench_loops: the Dask sweep of {tree} on {workers} workers failed:\n{done.stderr}")
    return float(m[2])


def fmt(x: float | None, digits: int = 1) -> str:
    return "—" if x is None else f"{x:.{digits}f}"


def ratio(a: float | None, b: float | None) -> str:
    return "—" if a is None or b is None or b == 0 else f"{a / b:.2f}x"


def main() -> None:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    ap.add_argument("--side", nargs=5, action="append", required=True,
                    metavar=("LABEL", "TREE", "DIST", "WINGROCK", "BENCH_TABLES"))
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    sides = [dict(zip(("label", "tree", "dist", "wingrock", "tables"), s)) for s in args.side]
    loops: dict[str, dict[str, dict[str, list[float]]]] = {s["label"]: {} for s in sides}
    rust: dict[tuple[str, int], list[tuple[float, float, int, int, str]]] = {}
    dask: dict[tuple[str, int], list[float]] = {}
    for _ in range(args.rounds):
        for s in sides:  # Python loops: two processes per round and tree, the trees in turn
            for _ in range(2):
                for version, row in python_loops(s["tree"], s["dist"]).items():
                    for what, us in row.items():
                        loops[s["label"]].setdefault(version, {}).setdefault(what, []).append(us)
        for jobs in (1, 2):
            for s in sides:
                rust.setdefault((s["label"], jobs), []).append(rust_sweep(s["wingrock"], jobs))
        for workers in (1, 2):
            for s in sides:
                dask.setdefault((s["label"], workers), []).append(dask_sweep(s["tree"], s["dist"], workers))

    print(f"Python loops: the large case, {STEPS} steps of 1 ms, µs per step of the process's CPU time, median "
          f"of {2 * args.rounds} processes (the trees and rows in turn).")
    print()
    print("| tree | FMI | plain FMPy loop | `ClosedLoop.run` | ratio | `ClosedLoop.run(reference=True)` | ratio |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for s in sides:
        for version, times in loops[s["label"]].items():
            plain, fast, ref = (median(times.get(k, [])) for k in ("plain", "package", "reference"))
            print(f"| {s['label']} | {version} | {fmt(plain)} | {fmt(fast)} | {ratio(fast, plain)} | {fmt(ref)} | "
                  f"{ratio(ref, plain)} |")
    print()
    print(f"Rust sweep (`wingrock sweep`) over the README's grid ({' '.join(RUST_GRID)}), 20 s at 1 ms; median of "
          f"{args.rounds} runs, the trees and thread counts in turn. Monolithic: per_step's closed loop "
          f"(`wingrock::sim`), ns per step × {STEPS}.")
    print()
    print("| tree | threads | cases/s | CPU ms per case | monolithic ms per 20-s case | ratio "
          "| CPU ns per simulated step | monolithic ns per step | ratio |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for s in sides:
        mono = monolithic_ns(s["tables"])
        for jobs in (1, 2):
            runs = rust[(s["label"], jobs)]
            rate = median([n / wall for wall, _, n, _, _ in runs])
            per_case = median([cpu / n * 1e3 for _, cpu, n, _, _ in runs])
            per_step = median([cpu / steps * 1e9 for _, cpu, _, steps, _ in runs])
            mono_case = None if mono is None else mono * STEPS * 1e-6
            print(f"| {s['label']} | {jobs} | {fmt(rate, 0)} | {fmt(per_case, 2)} | {fmt(mono_case, 2)} | "
                  f"{ratio(per_case, mono_case)} | {fmt(per_step, 0)} | {fmt(mono, 0)} | {ratio(per_step, mono)} |")
    n_cases, n_steps, statuses = rust[(sides[-1]["label"], 1)][0][2:]
    print()
    print(f"({n_cases} cases: {statuses}; {n_steps / (n_cases * STEPS):.0%} of their steps run, the cases that "
          "stop end early.)")
    print()
    print(f"Dask sweep (`python -m wingrock_fmu.sweep`, a LocalCluster) over {' '.join(DASK_GRID)} (36 cases of "
          f"20 s at 1 ms): the cases/s it reports, median of {args.rounds} runs, in turn.")
    print()
    print("| tree | workers | cases/s | ratio to 1 worker |")
    print("|---|---:|---:|---:|")
    for s in sides:
        one = median(dask[(s["label"], 1)])
        for workers in (1, 2):
            rate = median(dask[(s["label"], workers)])
            print(f"| {s['label']} | {workers} | {fmt(rate)} | {ratio(rate, one)} |")


if __name__ == "__main__":
    main()
