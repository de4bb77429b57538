"""The communication step x ordering map of the paper's cases, from the Rust sweep's CSVs.

    .venv/bin/python python/step_map.py results/step_map_small.csv results/step_map_large.csv \\
        --out results/step_map

Each CSV is one `wingrock sweep` over `alpha`, `step` and `ordering` for one initial condition
(its `phi0`, `p0` columns). Writes `<out>.png` and `<out>.svg`: one row of panels per CSV (success,
position settling time, RMS e1 over 10-20 s), one cell per (alpha, ordering) and step; prints the
largest step that runs to the stop time for each case and ordering (the step limits of docs/using.md).
"""

from __future__ import annotations

import argparse
import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

ORDERINGS = ("gauss-seidel", "jacobi")


@dataclass(frozen=True)
class Cell:
    """One case of the sweep: its settings and figures (NaN where the run stopped)."""

    alpha: float
    step: float
    ordering: str
    ok: bool
    settling: float
    rms_e1: float


@dataclass(frozen=True)
class StepMap:
    """The cells of one initial condition, on the (alpha, ordering) x step grid."""

    phi0: float
    p0: float
    alphas: list[float]
    steps: list[float]
    cells: dict[tuple[float, str, float], Cell]

    def rows(self) -> list[tuple[float, str]]:
        return [(a, o) for a in self.alphas for o in ORDERINGS]

    def grid(self, value: str) -> np.ndarray:
        """A (rows x steps) array of `value` ("ok", "settling" or "rms_e1"); NaN where missing."""
        out = np.full((len(self.rows()), len(self.steps)), np.nan)
        for i, (a, o) in enumerate(self.rows()):
            for j, h in enumerate(self.steps):
                cell = self.cells.get((a, o, h))
                if cell is not None:
                    out[i, j] = float(getattr(cell, value))
        return out

    def limit(self, alpha: float, ordering: str) -> float | None:
        """The largest step of the grid up to which every step runs to the stop time."""
        best = None
        for h in self.steps:
            cell = self.cells.get((alpha, ordering, h))
            if cell is None or not cell.ok:
                break
            best = h
        return best


def _number(text: str) -> float:
    return float(text) if text not in ("", "inf") else (math.inf if text == "inf" else math.nan)


def read(path: Path) -> StepMap:
    """A Rust sweep CSV with the columns alpha, step, ordering (and fixed phi0, p0)."""
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no cases")
    missing = {"phi0", "p0", "alpha", "step", "ordering", "status"} - set(rows[0])
    if missing:
        raise ValueError(f"{path}: missing columns {sorted(missing)} (run the sweep with --set phi0=, --set p0=, "
                         "--grid alpha=, --grid step=, --grid ordering=)")
    cells: dict[tuple[float, str, float], Cell] = {}
    for r in rows:
        cell = Cell(alpha=float(r["alpha"]), step=float(r["step"]), ordering=r["ordering"], ok=r["status"] == "ok",
                    settling=_number(r["settling_position"]), rms_e1=_number(r["rms_e1"]))
        cells[(cell.alpha, cell.ordering, cell.step)] = cell
    return StepMap(phi0=float(rows[0]["phi0"]), p0=float(rows[0]["p0"]),
                   alphas=sorted({c.alpha for c in cells.values()}), steps=sorted({c.step for c in cells.values()}),
                   cells=cells)


def _panel(ax: Axes, m: StepMap, values: np.ndarray, title: str, fmt: str, log: bool = False) -> None:
    shown = np.log10(values) if log else values
    if title.startswith("success"):
        image = ax.imshow(shown, cmap=ListedColormap(["#d95f5f", "#5fa85f"]), vmin=0, vmax=1, aspect="auto")
    else:
        masked = np.ma.masked_invalid(shown)
        cmap = plt.get_cmap("viridis").copy()
        cmap.set_bad("#d0d0d0")
        image = ax.imshow(masked, cmap=cmap, aspect="auto")
        bar = ax.figure.colorbar(image, ax=ax, fraction=0.05, pad=0.02)
        bar.set_label(("log10 " if log else "") + title.split(", ")[-1])
    for i in range(values.shape[0]):
        for j in range(values.shape[1]):
            v = values[i, j]
            if title.startswith("success"):
                text, color = ("ok" if v == 1 else "fail"), "black"
            else:
                text = "-" if math.isnan(v) else format(v, fmt)
                dark = not math.isnan(v) and float(np.asarray(image.norm(shown[i, j]))) < 0.5
                color = "white" if dark else "black"
            ax.text(j, i, text, ha="center", va="center", fontsize=6, color=color)
    ax.set_xticks(range(len(m.steps)), [f"{h * 1e3:g}" for h in m.steps])
    ax.set_yticks(range(len(m.rows())), [f"α = {a:g}°, {'GS' if o == 'gauss-seidel' else 'Jacobi'}"
                                         for a, o in m.rows()], fontsize=7)
    ax.set_xlabel("communication step h (ms)")
    ax.set_title(title, fontsize=9)


def plot(maps: Sequence[StepMap], out: Path) -> list[Path]:
    """The figure of `maps` (one row each) as `<out>.png` and `<out>.svg`."""
    fig, axes = plt.subplots(len(maps), 3, figsize=(15, 3.2 * len(maps)), squeeze=False, constrained_layout=True)
    for row, m in zip(axes, maps):
        start = f"φ0 = {m.phi0:g} rad, p0 = {m.p0:g} rad/s"
        _panel(row[0], m, m.grid("ok"), f"success (runs to 20 s; fail: the plant ran away), {start}", "")
        _panel(row[1], m, m.grid("settling"), f"{start}, settling time e1 [s]", ".2f")
        _panel(row[2], m, 1e3 * m.grid("rms_e1"), f"{start}, RMS e1 10-20 s [mrad]", ".2f", log=True)
    fig.suptitle("MF-SMC closed loop (Rust, FMU semantics) over the communication step and the master's ordering "
                 "(GS: Gauss–Seidel); grey: the plant ran away", fontsize=10)
    paths = [out.with_suffix(".png"), out.with_suffix(".svg")]
    out.parent.mkdir(parents=True, exist_ok=True)
    plt.rcParams["svg.hashsalt"] = "step_map"  # the same SVG for the same data
    for p in paths:
        fig.savefig(p, dpi=150, metadata={"Date": None} if p.suffix == ".svg" else None)
    plt.close(fig)
    return paths


def limits(maps: Sequence[StepMap]) -> list[str]:
    """One line per initial condition and ordering: the largest step that runs, per alpha."""
    lines = []
    for m in maps:
        for o in ORDERINGS:
            per_alpha = ", ".join(
                f"α {a:g}: " + (f"{h * 1e3:g} ms" if (h := m.limit(a, o)) is not None else "none")
                for a in m.alphas)
            lines.append(f"phi0 = {m.phi0:g}, p0 = {m.p0:g}, {o}: runs to the end up to {per_alpha}")
    return lines


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    parser.add_argument("csv", nargs="+", type=Path, help="Rust sweep CSVs, one per initial condition")
    parser.add_argument("--out", type=Path, default=Path("results/step_map"), help="figure path without suffix")
    args = parser.parse_args(argv)
    maps = [read(p) for p in args.csv]
    for p in plot(maps, args.out):
        print(f"step_map: wrote {p}")
    for line in limits(maps):
        print(f"step_map: {line}")


if __name__ == "__main__":
    main()
