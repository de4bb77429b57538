"""Figures of the study (matplotlib, Agg), in the style of the paper's Figs. 2–19, each saved as
PNG and PDF.

Every angle-valued signal is plotted in degrees (as the paper quotes its initial conditions): φ, e1
and the centres in deg, p, e2, s in deg/s, u, f, f̂, θ in deg/s²; each axis says so. The tables of
results/summary.md keep SI units (rad)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 110
DEG = 180.0 / np.pi
COLORS = {"mfsmc": "C0", "afsmc": "C1", "smc": "C2", "sign-smc": "C3"}
plt.rcParams.update({"font.size": 9, "axes.grid": True, "grid.alpha": 0.3, "legend.fontsize": 8,
                     "figure.constrained_layout.use": True})


ENV = 2 * np.pi / 10.0  # envelope window: one period of the cos 10t disturbance
ENV_LABEL = "max over a 0.63 s window"
TOL_DEG = 0.01 * DEG  # docs/model.md §4's position tolerance, 0.01 rad
E1_LIM = (5e-6 * DEG, 3 * DEG)  # |e1| axis (deg)


def envelope(t, y, width=ENV):
    """Centred running max of |y| over `width` seconds (uniform samples): readable error envelopes."""
    n = max(1, int(round(width / (t[1] - t[0]))))
    padded = np.concatenate([np.zeros(n // 2), np.abs(y), np.zeros(n - 1 - n // 2)])  # |y| >= 0: neutral
    return t, np.lib.stride_tricks.sliding_window_view(padded, n).max(axis=1)


def _index(runs):
    return {(r.case, r.alpha, r.label): r for r in runs if r.data is not None}


def _title(case, alpha):
    phi0, p0 = {"small": (11.46, 2.865), "large": (103.14, 57.3)}[case]
    return f"{case} case, α = {alpha:g}°: φ(0) = {phi0}°, φ̇(0) = {p0}°/s"


def _inset(ax, t, *ys, lo=2.0, color=None):
    """Zoom on the tail (t >= lo) of converged signals."""
    m = t >= lo
    ins = ax.inset_axes([0.45, 0.45, 0.52, 0.5])
    for k, y in enumerate(ys):
        ins.plot(t[m], y[m], lw=0.7, color=color or f"C{k}", ls="-" if k == 0 else "--")
    ins.tick_params(labelsize=7)
    ins.set_title(f"zoom t ≥ {lo:g} s", fontsize=7)
    ins.grid(alpha=0.3)


def tracking(r, path):
    """Figs. 2–7 / 10–15: φ and p vs reference, e1, e2, s, u; the last row on a log-time axis, where
    the initial transient (the peak of u within the first 0.2 s) is visible."""
    d = r.data
    ref_phi, ref_p = d.phi - d.e1, d.p - d.e2
    fig = plt.figure(figsize=(10, 11))
    grid = fig.add_gridspec(4, 2)
    ax = np.empty((3, 2), dtype=object)
    for i in range(3):
        for j in range(2):
            ax[i, j] = fig.add_subplot(grid[i, j], sharex=ax[0, 0] if (i, j) != (0, 0) else None)
    ax[0, 0].plot(d.t, d.phi * DEG, label="φ")
    ax[0, 0].plot(d.t, ref_phi * DEG, "k--", lw=0.9, label="φd = sin t")
    ax[0, 0].set_ylabel("roll angle (deg)")
    ax[0, 1].plot(d.t, d.p * DEG, label="φ̇ = p")
    ax[0, 1].plot(d.t, ref_p * DEG, "k--", lw=0.9, label="φ̇d = cos t")
    ax[0, 1].set_ylabel("roll rate (deg/s)")
    ax[1, 0].plot(d.t, d.e1 * DEG)
    ax[1, 0].set_ylabel("e1 = φ − φd (deg)")
    _inset(ax[1, 0], d.t, d.e1 * DEG)
    ax[1, 1].plot(d.t, d.e2 * DEG)
    ax[1, 1].set_ylabel("e2 = p − φ̇d (deg/s)")
    _inset(ax[1, 1], d.t, d.e2 * DEG)
    ax[2, 0].plot(d.t, d.s * DEG)
    ax[2, 0].set_ylabel("s = k1·e2 + k2·e1 (deg/s)")
    _inset(ax[2, 0], d.t, d.s * DEG)
    ax[2, 1].plot(d.t, d.u * DEG)
    ax[2, 1].set_ylabel("u (deg/s²)")
    _inset(ax[2, 1], d.t, d.u * DEG)
    for a in ax[0]:
        a.legend(loc="lower left")
    for a in ax[2]:
        a.set_xlabel("t (s)")
    # The transient on a log-time axis (t = 0 itself is off that axis).
    m = d.t > 0
    left, right = fig.add_subplot(grid[3, 0]), fig.add_subplot(grid[3, 1])
    left.semilogx(d.t[m], np.abs(d.e1[m]) * DEG, label="|e1| (deg)")
    left.semilogx(d.t[m], np.abs(d.e2[m]) * DEG, "--", label="|e2| (deg/s)")
    left.set_yscale("log")
    left.set_ylabel("|e1| (deg), |e2| (deg/s)")
    left.legend(loc="lower left")
    right.semilogx(d.t[m], d.u[m] * DEG, color="C3")
    right.set_ylabel("u (deg/s²)")
    k = int(np.argmax(np.abs(d.u)))
    right.annotate(f"peak |u| = {abs(d.u[k]) * DEG:,.0f} deg/s² ({abs(d.u[k]):,.0f} rad/s²) at t = {d.t[k] * 1e3:.0f} ms",
                   (0.02, 0.95), xycoords="axes fraction", va="top", fontsize=8)
    for a in (left, right):
        a.set_xlabel("t (s), log scale: the transient")
    fig.suptitle(f"MF-SMC through the FMUs — {_title(r.case, r.alpha)}")
    return _save(fig, path)


def adaptation(r, path):
    """Figs. 8–9 / 16–17: f vs f̂, f − f̂, θ, centres, widths, PI gains."""
    d = r.data
    fig, ax = plt.subplots(3, 2, figsize=(10, 8.5), sharex=True)
    ax[0, 0].plot(d.t, d.f * DEG, label="f (plant)")
    ax[0, 0].plot(d.t, d.f_hat * DEG, "--", label="f̂ (fuzzy)")
    ax[0, 0].set_ylabel("f (deg/s²)")
    ax[0, 0].legend(loc="lower left")
    _inset(ax[0, 0], d.t, d.f * DEG, d.f_hat * DEG)
    ax[0, 1].plot(d.t, (d.f - d.f_hat) * DEG, color="C3")
    ax[0, 1].set_ylabel("f − f̂ (deg/s²)")
    _inset(ax[0, 1], d.t, (d.f - d.f_hat) * DEG, color="C3")
    for k in range(1, 5):
        ax[1, 0].plot(d.t, d[f"theta_{k}"] * DEG, label=f"θ{k}")
    ax[1, 0].set_ylabel("θ (deg/s²)")
    ax[1, 0].legend(loc="upper right", ncol=2)
    ax[1, 1].plot(d.t, d.kp, label="kp")
    ax[1, 1].plot(d.t, d.ki, label="ki")
    ax[1, 1].set_ylabel("adaptive PI gains")
    ax[1, 1].legend(loc="center right")
    names = {1: "φ", 2: "p"}
    for i in (1, 2):
        for j in (1, 2):
            ax[2, 0].plot(d.t, d[f"c_{i}_{j}"] * DEG, label=f"c{i}{j} ({names[i]})")
            ax[2, 1].plot(d.t, d[f"sigma_{i}_{j}"] * DEG, label=f"σ{i}{j} ({names[i]})")
    ax[2, 0].set_ylabel("centres c_ij (deg for φ, deg/s for p)")
    ax[2, 1].set_ylabel("widths σ_ij (deg for φ, deg/s for p)")
    for a in ax[2]:
        a.legend(loc="best", ncol=2)
        a.set_xlabel("t (s)")
    fig.suptitle(f"MF-SMC adaptation — {_title(r.case, r.alpha)}")
    return _save(fig, path)


def alpha_grid(idx, alphas, path):
    """MF-SMC at every α: |e1| (log) and u, small and large case."""
    fig, ax = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    for col, case in enumerate(("small", "large")):
        for k, alpha in enumerate(alphas):
            r = idx.get((case, alpha, "mfsmc"))
            if r is None:
                continue
            d = r.data
            ax[0, col].semilogy(*envelope(d.t, d.e1 * DEG), lw=0.9, color=f"C{k}", label=f"α = {alpha:g}°")
            m = d.t >= 1.0
            ax[1, col].plot(d.t[m], d.f[m] * DEG, lw=0.8, color=f"C{k}", label=f"α = {alpha:g}°")
        ax[0, col].axhline(TOL_DEG, color="k", ls=":", lw=0.8)
        ax[0, col].set_ylim(*E1_LIM)
        ax[0, col].set_title(f"{case} case")
        ax[0, col].set_ylabel(f"|e1| (deg), {ENV_LABEL}")
        ax[1, col].set_ylabel("plant f(φ, p) along the run, t ≥ 1 s (deg/s²)")
        ax[1, col].set_xlabel("t (s)")
        ax[0, col].legend(loc="upper right")
    fig.suptitle("MF-SMC over the angle of attack: the plant's f differs, the tracking error hardly does")
    return _save(fig, path)


def open_loop(loops, path):
    """Open-loop plant (u = 0, d = 0): φ(t) and phase portraits at each α."""
    alphas = sorted({lp["alpha"] for lp in loops}, reverse=True)
    fig, ax = plt.subplots(2, len(alphas), figsize=(12, 6.5))
    for col, alpha in enumerate(alphas):
        for k, lp in enumerate(x for x in loops if x["alpha"] == alpha):
            lbl = f"φ0 = {lp['phi0'] * DEG:.1f}°, p0 = {lp['p0'] * DEG:.1f}°/s"
            if lp["error"]:
                lbl += f"\n(escapes: the plant ends the run at t ≈ {lp['t'][-1]:.0f} s)"
            ax[0, col].plot(lp["t"], lp["phi"] * DEG, lw=0.7, color=f"C{k}", label=lbl)
            ax[1, col].plot(lp["phi"] * DEG, lp["p"] * DEG, lw=0.6, color=f"C{k}")
            ax[1, col].plot(lp["phi"][0] * DEG, lp["p"][0] * DEG, "o", color=f"C{k}", ms=4)
        ax[0, col].set_title(f"α = {alpha:g}°")
        ax[0, col].set_xlabel("t (s)")
        ax[0, col].set_ylabel("φ (deg)")
        ax[0, col].set_ylim(-90, 90)
        ax[0, col].legend(loc="lower left", fontsize=7)
        ax[1, col].set_xlabel("φ (deg)")
        ax[1, col].set_ylabel("p (deg/s)")
        if alpha == 15.0:
            ax[1, col].set_xlim(-40, 40)
            ax[1, col].set_ylim(-6, 6)
            ax[1, col].set_title("origin stable inside an unstable cycle ≈ 18° (0.31 rad)", fontsize=8)
        else:
            ax[1, col].set_title("stable limit cycle (wing rock)", fontsize=8)
    fig.suptitle("Open-loop plant FMU (u = 0, Ad = 0, communication step 0.05 s)")
    return _save(fig, path)


def comparison(idx, alpha, path):
    """mfsmc / afsmc / smc / sign-smc: |e1|, u during the transient, u zoomed (chattering)."""
    fig, ax = plt.subplots(3, 2, figsize=(10, 9))
    for col, case in enumerate(("small", "large")):
        for label, color in COLORS.items():
            r = idx.get((case, alpha, label))
            if r is None:
                continue
            d = r.data
            ax[0, col].semilogy(*envelope(d.t, d.e1 * DEG), lw=0.9, color=color, label=label)
            m = d.t <= 0.5
            ax[1, col].plot(d.t[m], d.u[m] * DEG, lw=0.8, color=color, label=label)
            z = (d.t >= 10.0) & (d.t <= 10.1)
            ax[2, col].plot(d.t[z], d.u[z] * DEG, lw=0.8, color=color, label=label, drawstyle="steps-post")
        ax[0, col].axhline(TOL_DEG, color="k", ls=":", lw=0.8)
        ax[0, col].set_ylim(*E1_LIM)
        ax[0, col].set_ylabel(f"|e1| (deg), {ENV_LABEL}")
        ax[0, col].set_xlabel("t (s)")
        ax[0, col].set_title(_title(case, alpha), fontsize=9)
        ax[1, col].set_ylabel("u (deg/s²), first 0.5 s")
        ax[1, col].set_xlabel("t (s)")
        ax[2, col].set_ylabel("u (deg/s²), zoom 10–10.1 s")
        ax[2, col].set_xlabel("t (s)")
        ax[0, col].legend(loc="upper right", ncol=2)
    fig.suptitle("MF-SMC vs adaptive fuzzy SMC (fixed MFs) vs SMC with the true model (sat, and sign: Φ = 0)")
    return _save(fig, path)


def ablation(idx, labels, alpha, path):
    """Moving vs fixed membership functions vs PI only vs no PI."""
    fig, ax = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    for col, case in enumerate(("small", "large")):
        for k, label in enumerate(labels):
            r = idx.get((case, alpha, label))
            if r is None:
                continue
            d = r.data
            ax[0, col].semilogy(*envelope(d.t, d.e1 * DEG), lw=0.9, color=f"C{k}", label=label)
            ax[1, col].semilogy(*envelope(d.t, (d.f - d.f_hat) * DEG), lw=0.9, color=f"C{k}", label=label)
        ax[0, col].axhline(TOL_DEG, color="k", ls=":", lw=0.8)
        ax[0, col].set_ylim(*E1_LIM)
        ax[0, col].set_ylabel(f"|e1| (deg), {ENV_LABEL}")
        ax[0, col].set_title(_title(case, alpha), fontsize=9)
        ax[1, col].set_ylabel(f"|f − f̂| (deg/s²), {ENV_LABEL}")
        ax[1, col].set_xlabel("t (s)")
    ax[0, 0].legend(loc="lower left", fontsize=7)
    ax[1, 0].text(0.98, 0.97, "PI only: f̂ ≡ 0, so its curve is |f| itself", transform=ax[1, 0].transAxes,
                  ha="right", va="top", fontsize=7, color="C2")
    fig.suptitle("Ablation: moving vs fixed membership functions, and the adaptive PI term")
    return _save(fig, path)


def actuator(acts, taus, lifted, path, u_max=20.0, horizon=4.0):
    """MF-SMC through the roll actuator (docs/model.md §9.7), one case: φ against the reference, and
    the commanded vs the applied u, at each τ with the default limits and at (τ, rate limit) =
    `lifted`; u on a symmetric log axis (linear within ±u_max), the runaway marked."""
    panels = [next((a for a in acts if a.tau == tau and a.rate_max == min(b.rate_max for b in acts)), None)
              for tau in taus]
    panels.append(next((a for a in acts if (a.tau, a.rate_max) == tuple(lifted)), None))
    panels = [a for a in panels if a is not None]
    fig, ax = plt.subplots(2, len(panels), figsize=(3.2 * len(panels), 6.5), sharex=True, sharey="row", squeeze=False)
    for col, a in enumerate(panels):
        d = a.data
        m = d.t <= horizon
        ax[0, col].plot(d.t[m], d.phi[m] * DEG, lw=0.9, label="φ")
        ax[0, col].plot(d.t[m], (d.phi - d.e1)[m] * DEG, "k--", lw=0.8, label="φd = sin t")
        ax[1, col].plot(d.t[m], d.u[m] * DEG, lw=0.8, color="C3", label="u commanded")
        ax[1, col].plot(d.t[m], d.u_applied[m] * DEG, lw=0.9, color="C0", label="u applied")
        for k, lim in enumerate((u_max, -u_max)):
            ax[1, col].axhline(lim * DEG, color="k", ls=":", lw=0.7, label="±u_max" if k == 0 else None)
        ax[1, col].set_yscale("symlog", linthresh=u_max * DEG)
        runaway = a.metrics.get("runaway")
        if runaway is not None:
            for row in ax[:, col]:
                row.axvline(runaway, color="C3", ls=":", lw=0.9)
            ax[0, col].text(0.03, 0.04, f"runaway at {runaway:.2f} s", transform=ax[0, col].transAxes, fontsize=8,
                            color="C3")
        else:
            verdict = "suppressed" if a.metrics.get("suppressed") else "not suppressed"
            ax[0, col].text(0.03, 0.04, f"{verdict}: RMS e1 (10–20 s) {a.metrics['rms_e1'] * DEG:.2g} deg",
                            transform=ax[0, col].transAxes, fontsize=8)
        limits = "default limits" if col < len(taus) else "rate limit lifted"
        ax[0, col].set_title(f"τ = {a.tau * 1e3:g} ms, u̇max = {a.rate_max:g} rad/s³\n({limits})", fontsize=9)
        ax[1, col].set_xlabel("t (s)")
    ax[0, 0].set_ylabel("roll angle φ (deg)")
    ax[1, 0].set_ylabel("u (deg/s²), symlog: linear within ±u_max")
    ax[0, 0].legend(loc="upper right", fontsize=7)
    ax[1, 0].legend(loc="upper right", fontsize=7)
    first = panels[0]
    fig.suptitle(f"MF-SMC through the roll actuator (±{u_max:g} rad/s²) — {_title(first.case, first.alpha)}")
    return _save(fig, path)


def save(fig, path: Path, dpi: int = DPI) -> Path:
    """`path` (PNG) and the same figure as PDF beside it; closes the figure."""
    fig.savefig(path, dpi=dpi)
    fig.savefig(path.with_suffix(".pdf"))
    plt.close(fig)
    return path


_save = save


def make_all(runs, loops, out: Path, alpha: float = 25.0) -> list[Path]:
    idx = _index(runs)
    alphas = sorted({r.alpha for r in runs})
    paths = []
    for n, case in enumerate(("small", "large")):
        r = idx.get((case, alpha, "mfsmc"))
        if r is not None:
            paths.append(tracking(r, out / f"fig{2 * n + 1}_{case}_a{alpha:g}_tracking.png"))
            paths.append(adaptation(r, out / f"fig{2 * n + 2}_{case}_a{alpha:g}_adaptation.png"))
    paths.append(comparison(idx, alpha, out / "fig5_comparison.png"))
    variants = list(dict.fromkeys(r.label for r in runs if r.label.startswith("mfsmc,")))
    ablation_labels = ["mfsmc", *variants, "afsmc"]
    paths.append(ablation(idx, ablation_labels, alpha, out / "fig6_ablation.png"))
    paths.append(alpha_grid(idx, alphas, out / "fig7_alpha_grid.png"))
    paths.append(open_loop(loops, out / "fig8_open_loop.png"))
    return paths
