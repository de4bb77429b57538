"""Robustness maps from the Rust sweep (`wingrock sweep`): results/robustness_*.png.

    .venv/bin/python python/robustness.py --run    # run the sweeps (~25 s on 2 cores), then draw
    .venv/bin/python python/robustness.py          # draw from the CSVs already in results/

- robustness_settling.png, robustness_rms.png: position settling time (|e1| <= 0.01 rad for good)
  and RMS e1 over 10-20 s over a phi0 x p0 grid, for each alpha (rows) and algorithm (columns);
  from results/sweep_initial_conditions.csv.
- robustness_model_error.png: RMS e1 against model error (the plant runs factor x its table row,
  the smc model keeps the row) and alpha, for each algorithm, at the paper's small and large
  starts; from results/sweep_model_error_{small,large}.csv.
Runaways (the plant's state escaped, the run refused) are hatched grey; runs that never settle
within the 20 s are dotted cyan. Every sweep runs at the communication step STEP (Gauss–Seidel),
which each map states; angles are drawn in degrees (the CSVs keep rad). PNG and PDF each.
"""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
OUT = REPO / "results"
ALGORITHMS = ("mfsmc", "afsmc", "smc")
ALPHAS = (15.0, 21.5, 25.0)
STARTS = {"small": (0.2, 0.05), "large": (1.8, 1.0)}  # docs/model.md §3
STEP, STOP = 1e-3, 20.0  # communication step and stop time (s) of every sweep below
DEG = 180.0 / np.pi
RUN = f"communication step {STEP * 1e3:g} ms, Gauss–Seidel, {STOP:g} s"

#: CSV name -> `wingrock sweep` arguments.
SWEEPS = {
    "sweep_initial_conditions.csv": ["--grid", "alpha=15,21.5,25", "--grid", "algorithm=mfsmc,afsmc,smc",
                                     "--grid", "phi0=-3:3:17", "--grid", "p0=-4:4:17"],
    **{f"sweep_model_error_{name}.csv": ["--set", f"phi0={phi0}", "--set", f"p0={p0}",
                                         "--grid", "algorithm=mfsmc,afsmc,smc", "--grid", "alpha=15:25:11",
                                         "--grid", "model_error=-1:3:17"]
       for name, (phi0, p0) in STARTS.items()},
}

RUNAWAY = dict(facecolor="0.75", edgecolor="0.35", hatch="xxx", linewidth=0)
NEVER = dict(facecolor="tab:cyan", edgecolor="0.2", hatch="...", linewidth=0)


def wingrock_command() -> list[str]:
    """The Rust CLI: $WINGROCK_BIN, else cargo run --release."""
    if "WINGROCK_BIN" in os.environ:
        return [os.environ["WINGROCK_BIN"]]
    return ["cargo", "run", "--release", "-q", "--bin", "wingrock", "--"]


def run_sweeps():
    OUT.mkdir(exist_ok=True)
    for name, args in SWEEPS.items():
        subprocess.run([*wingrock_command(), "sweep", *args, "--step", str(STEP), "--stop", str(STOP),
                        "--out", str(OUT / name)], cwd=REPO, check=True)


def load(path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text: str) -> float:
    return float(text) if text else np.nan


#: Drawn in degrees: the factor from the CSV's rad for each column shown.
SCALE = {"phi0": DEG, "p0": DEG, "rms_e1": DEG}


def grid_of(rows, x: str, y: str, value: str):
    """(xs, ys, values, status) arrays over the distinct x and y of `rows`, angles in degrees."""
    xs = sorted({float(r[x]) for r in rows})
    ys = sorted({float(r[y]) for r in rows})
    v = np.full((len(ys), len(xs)), np.nan)
    status = np.full((len(ys), len(xs)), "", dtype=object)
    for r in rows:
        i, j = ys.index(float(r[y])), xs.index(float(r[x]))
        v[i, j], status[i, j] = number(r[value]) * SCALE.get(value, 1.0), r["status"]
    return np.array(xs) * SCALE.get(x, 1.0), np.array(ys) * SCALE.get(y, 1.0), v, status


def edges(c):
    """Cell edges around centres c (evenly spaced)."""
    h = (c[1] - c[0]) if len(c) > 1 else 1.0
    return np.concatenate([c - h / 2, [c[-1] + h / 2]])


def heat(ax, rows, x, y, value, norm, cmap):
    """One heat map; runaway cells hatched grey, never-settled (inf) cells black. Counts."""
    xs, ys, v, status = grid_of(rows, x, y, value)
    # Values below the colour scale (e.g. settled at t = 0) take its lowest colour.
    shown = np.clip(np.where(np.isinf(v), np.nan, v), norm.vmin, None)
    mesh = ax.pcolormesh(edges(xs), edges(ys), np.ma.masked_invalid(shown), norm=norm, cmap=cmap, shading="flat")
    hx, hy = np.diff(edges(xs)), np.diff(edges(ys))
    counts = {"runaway": 0, "never": 0}
    for i in range(len(ys)):
        for j in range(len(xs)):
            style = None
            if status[i, j] != "ok":
                style, key = RUNAWAY, "runaway"
            elif np.isinf(v[i, j]):
                style, key = NEVER, "never"
            if style:
                counts[key] += 1
                ax.add_patch(Rectangle((xs[j] - hx[j] / 2, ys[i] - hy[i] / 2), hx[j], hy[i], **style))
    return mesh, counts


def legend(fig):
    fig.legend(handles=[Patch(**RUNAWAY, label="runaway (plant state escaped, run refused)"),
                        Patch(**NEVER, label="not settled within 20 s")],
               loc="lower center", ncol=2, frameon=False, bbox_to_anchor=(0.5, 0.0))


def initial_condition_maps(rows, value, label, norm, cmap, path):
    fig, axes = plt.subplots(len(ALPHAS), len(ALGORITHMS), figsize=(11, 9.6), sharex=True, sharey=True,
                             constrained_layout=True)
    fig.get_layout_engine().set(rect=(0, 0.04, 1, 0.96))
    notes = []
    for a, alpha in enumerate(ALPHAS):
        for g, alg in enumerate(ALGORITHMS):
            ax = axes[a, g]
            sel = [r for r in rows if float(r["alpha"]) == alpha and r["algorithm"] == alg]
            mesh, counts = heat(ax, sel, "phi0", "p0", value, norm, cmap)
            for name, (phi0, p0) in STARTS.items():
                ax.plot(phi0 * DEG, p0 * DEG, marker="o", mfc="none", mec="white", ms=7, mew=1.5)
            ax.set_title(f"{alg}, α = {alpha:g}°  ({counts['runaway']} runaways)", fontsize=9)
            notes.append((alpha, alg, counts))
            if a == len(ALPHAS) - 1:
                ax.set_xlabel("φ(0) (deg)")
            if g == 0:
                ax.set_ylabel("p(0) (deg/s)")
    fig.colorbar(mesh, ax=axes, label=label, shrink=0.8)
    fig.suptitle(f"{label} over initial conditions (circles: the paper's small and large starts)\n{RUN}")
    legend(fig)
    save(fig, path)
    return notes


def save(fig, path: Path):
    """`path` (PNG) and the same figure as PDF beside it."""
    fig.savefig(path, dpi=110)
    fig.savefig(path.with_suffix(".pdf"))
    plt.close(fig)


def model_error_maps(runs: dict, path):
    fig, axes = plt.subplots(len(runs), len(ALGORITHMS) + 1, figsize=(15, 7.2), constrained_layout=True)
    fig.get_layout_engine().set(rect=(0, 0.05, 1, 0.95))
    norm = LogNorm(1e-4 * DEG, 1e-2 * DEG)
    for s, (start, rows) in enumerate(runs.items()):
        for g, alg in enumerate(ALGORITHMS):
            ax = axes[s, g]
            mesh, counts = heat(ax, [r for r in rows if r["algorithm"] == alg], "model_error", "alpha", "rms_e1",
                                norm, "viridis")
            ax.axvline(1.0, color="white", lw=0.8, ls="--")
            ax.set_title(f"{alg}, {start} start ({counts['runaway']} runaways)", fontsize=9)
            ax.set_xlabel("model error factor")
            ax.set_ylabel("α (deg)")
        # The same figures as lines at the table's ends, runaways as crosses on the axis.
        ax = axes[s, -1]
        for g, alg in enumerate(ALGORITHMS):
            for alpha, ls in ((25.0, "-"), (15.0, "--")):
                sel = sorted((float(r["model_error"]), r) for r in rows
                             if r["algorithm"] == alg and float(r["alpha"]) == alpha)
                x = np.array([m for m, _ in sel])
                y = np.array([number(r["rms_e1"]) * DEG if r["status"] == "ok" else np.nan for _, r in sel])
                ax.plot(x, y, ls, color=f"C{g}", label=f"{alg}, α = {alpha:g}°")
                lost = [m for m, r in sel if r["status"] != "ok"]
                ax.plot(lost, np.full(len(lost), 1.1e-4 * DEG), "x", color=f"C{g}", ms=7, mew=2)
        ax.set_yscale("log")
        ax.set_ylim(1e-4 * DEG, 1e-2 * DEG)
        ax.axvline(1.0, color="0.5", lw=0.8, ls=":")
        ax.set_title(f"{start} start: α = 25° solid,\n15° dashed; ×: runaway", fontsize=9)
        ax.set_xlabel("model error factor")
        ax.set_ylabel("RMS e1 over 10–20 s (deg)")
        ax.legend(fontsize=7, ncol=2)
        phi0, p0 = STARTS[start]
        axes[s, 0].set_title(f"{start}: φ0 = {phi0 * DEG:.1f}°, p0 = {p0 * DEG:.1f}°/s\n"
                             + axes[s, 0].get_title(), fontsize=9)
    fig.colorbar(mesh, ax=axes[:, :len(ALGORITHMS)], label="RMS e1 over 10–20 s (deg)", shrink=0.8)
    fig.suptitle("Tracking error against model error: the plant runs factor × its table row, smc cancels the "
                 f"nominal row (dashed: factor 1)\n{RUN}")
    legend(fig)
    save(fig, path)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--run", action="store_true", help="run the sweeps first (wingrock sweep)")
    args = ap.parse_args(argv)
    start = time.perf_counter()
    if args.run:
        run_sweeps()
    missing = [n for n in SWEEPS if not (OUT / n).is_file()]
    if missing:
        print(f"robustness: {', '.join(missing)} missing in {OUT}: run with --run", file=sys.stderr)
        return 1
    ic = load(OUT / "sweep_initial_conditions.csv")
    initial_condition_maps(ic, "settling_position", "position settling time (s)", LogNorm(0.05, 20), "magma_r",
                           OUT / "robustness_settling.png")
    initial_condition_maps(ic, "rms_e1", "RMS e1 over 10–20 s (deg)", LogNorm(1e-4 * DEG, 1e-2 * DEG), "viridis",
                           OUT / "robustness_rms.png")
    model_error_maps({s: load(OUT / f"sweep_model_error_{s}.csv") for s in STARTS}, OUT / "robustness_model_error.png")
    print(f"robustness: maps in {OUT} ({time.perf_counter() - start:.1f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
