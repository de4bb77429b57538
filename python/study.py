"""The paper's study through the FMUs: every case (docs/model.md §3) with every algorithm, an ablation,
open-loop limit cycles, in Gauss–Seidel and in Jacobi order, and MF-SMC through the roll actuator
(docs/model.md §9.7: the three FMUs at τ = 10, 20, 50 ms with the default limits, and with the rate
limit lifted); writes results/csv/*.csv, the figures (results/*.png and *.pdf) and results/summary.md.

    .venv/bin/python python/study.py          (FMUs from $WINGROCK_DIST, default <repo>/dist)

Run it after python/linearization.py and python/robustness.py (scripts/study.sh does), so the
summary's figure list includes their figures.

The metrics (docs/model.md §4) are implemented here once (`settling_time` … `run_metrics`).
"""

from __future__ import annotations

import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy.fmi1 import FMICallException
from wingrock_fmu import Slave, Terminated, cosimulate
from wingrock_fmu.metrics import POSITION_TOL, VELOCITY_TOL, WINDOW, chattering_index, rms, settling_time, window

REPO = Path(__file__).resolve().parent.parent
DIST = Path(os.environ.get("WINGROCK_DIST", REPO / "dist"))
PLANT_FMU = str(DIST / "WingRockPlant.fmu")
CONTROLLER_FMU = str(DIST / "WingRockController.fmu")
ACTUATOR_FMU = str(DIST / "WingRockActuator.fmu")
OUT = REPO / "results"
CSV = OUT / "csv"

STEP, STOP = 1e-3, 20.0

ALPHAS = (15.0, 21.5, 25.0)
STARTS = {"small": (0.2, 0.05), "large": (1.8, 1.0)}  # (phi0 rad, p0 rad/s)

#: Controller outputs recorded beside the standard columns.
EXTRA = ("kp", "ki", *(f"theta[{k}]" for k in range(1, 5)),
         *(f"c[{i},{j}]" for i in (1, 2) for j in (1, 2)), *(f"sigma[{i},{j}]" for i in (1, 2) for j in (1, 2)))


def algorithms(alpha: float) -> dict:
    """The compared controllers (label -> FMU parameters); smc gets the plant's true model."""
    return {
        "mfsmc": {"algorithm": "mfsmc"},
        "afsmc": {"algorithm": "afsmc"},
        "smc": {"algorithm": "smc", "model_alpha": alpha},
        "sign-smc": {"algorithm": "smc", "model_alpha": alpha, "Phi": 0.0},
    }


#: Ablation of MF-SMC: which adaptive part does the work.
ABLATION = {
    "mfsmc, fixed MFs (γc = γσ = 0)": {"algorithm": "mfsmc", "gamma_c": 0.0, "gamma_sigma": 0.0},
    "mfsmc, PI only (γf = γc = γσ = 0)": {"algorithm": "mfsmc", "gamma_f": 0.0, "gamma_c": 0.0, "gamma_sigma": 0.0},
    "mfsmc, no PI (γPI = 0)": {"algorithm": "mfsmc", "gamma_pi": 0.0},
}


@dataclass
class Run:
    case: str
    alpha: float
    label: str
    data: object | None  # wingrock_fmu.Result of a full run, None if the co-simulation failed or ended early
    metrics: dict
    error: str = ""
    ordering: str = "gauss-seidel"


# --- metrics (docs/model.md §4) -------------------------------------------------------------------------

def run_metrics(r) -> dict:
    w = window(r.t)
    k = int(np.argmax(np.abs(r.u)))
    return {
        "ts_pos": settling_time(r.t, r.e1, POSITION_TOL),
        "ts_vel": settling_time(r.t, r.e2, VELOCITY_TOL),
        "rms_e1": rms(r.t, r.e1),
        "peak_u": float(abs(r.u[k])),
        "t_peak_u": float(r.t[k]),
        "chatter": chattering_index(r.u),
        "chatter_ss": chattering_index(r.u[w]),
        "f_err": float(np.max(np.abs(r.f - r.f_hat)[w])),
        "f_max": float(np.max(np.abs(r.f)[w])),
        "kp_end": float(r.kp[-1]) if "kp" in r.names else float("nan"),
        "theta_max": float(np.max(np.sqrt(sum(r[f"theta_{k}"] ** 2 for k in range(1, 5)))))
        if "theta_1" in r.names else float("nan"),
        "e1_range": (float(r.e1.min()), float(r.e1.max())),
        "e2_range": (float(r.e2.min()), float(r.e2.max())),
        "peak_p": float(np.max(np.abs(r.p))),
        "finite": bool(np.all(np.isfinite([r[n] for n in r.names]))),
    }


# --- runs --------------------------------------------------------------------------------------

def write_csv(path: Path, r):
    np.savetxt(path, np.column_stack([r[n] for n in r.names]), delimiter=",", fmt="%.10g",
               header=",".join(r.names), comments="")


def closed_loop(case: str, alpha: float, label: str, controller: dict, tag: str,
                ordering: str = "gauss-seidel") -> Run:
    phi0, p0 = STARTS[case]
    extra = EXTRA if controller["algorithm"] != "smc" else ()
    try:
        r = cosimulate(PLANT_FMU, CONTROLLER_FMU, plant={"alpha": alpha, "phi0": phi0, "p0": p0},
                       controller=controller, step=STEP, stop=STOP, extra=extra, ordering=ordering)
    except FMICallException as exc:  # an FMU refused a step with fmi2Error
        return Run(case, alpha, label, None, {}, error=f"{type(exc).__name__}: {exc}", ordering=ordering)
    suffix = "" if ordering == "gauss-seidel" else "_jacobi"
    write_csv(CSV / f"{case}_a{alpha:g}_{tag}{suffix}.csv", r)
    if r.status.terminated:  # e.g. the plant ran away: the rows so far are in the CSV
        return Run(case, alpha, label, None, {}, error=f"ended at t = {r.status.time:g} s: {r.status.reason}",
                   ordering=ordering)
    return Run(case, alpha, label, r, run_metrics(r), ordering=ordering)


def timed_closed_loop(job: tuple) -> tuple[Run, float]:
    """`closed_loop(*job)` and its wall time, for a worker process."""
    t0 = time.perf_counter()
    run = closed_loop(*job)
    return run, time.perf_counter() - t0


def open_loop(alpha: float, phi0: float, p0: float, h: float = 0.05, stop: float = 1500.0):
    """Plant alone (u = 0, Ad = 0) on a coarse communication grid; stops where the plant ends the
    run (a runaway: fmi2Discard with fmi2Terminated, or a refused step).

    Returns (t, phi, p) up to the last accepted step and the reason it stopped ('' if it did not)."""
    n = int(round(stop / h))
    rows, error = [], ""
    with Slave.load(PLANT_FMU, "plant", {"alpha": alpha, "phi0": phi0, "p0": p0, "Ad": 0.0}) as s:
        vrs = s.real_vrs(["phi", "p"])
        try:
            for k in range(n + 1):
                rows.append((k * h, *s.fmu.getReal(vrs)))
                if k < n:
                    s.time = k * h
                    s.step(h)
        except Terminated as stop_:
            error = stop_.reason or str(stop_)
        except FMICallException:  # an FMU that refuses the runaway step with fmi2Error
            error = s.last_reason() or "the plant refused the step"
    return np.array(rows).T, error


def cycle_figures(t, phi, tail=300.0):
    """Amplitude max|φ| and period (mean spacing of upward zero crossings) over the last `tail` s."""
    m = t >= t[-1] - tail
    tt, x = t[m], phi[m]
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tc = tt[up] - x[up] * (tt[up + 1] - tt[up]) / (x[up + 1] - x[up])
    period = float(np.mean(np.diff(tc))) if tc.size >= 2 else float("nan")
    return float(np.max(np.abs(x))), period


def loop_outcome(amplitude: float) -> str:
    """Classifies a bounded open-loop run by its final amplitude (threshold 0.05 rad ≈ 3°)."""
    return "limit cycle" if amplitude > 0.05 else "decays to the origin"


#: Open-loop starts per α: (phi0, p0); see docs/model.md §1.5 for the expected behaviour.
OPEN_LOOP_STARTS = {
    25.0: [(0.2, 0.05), (1.0, 0.0)],
    21.5: [(0.2, 0.05), (0.9, 0.0)],
    15.0: [(0.25, 0.0), (0.32, 0.0), (0.2, 0.05)],
}


def fmt_t(x: float) -> str:
    return "never" if not np.isfinite(x) else f"{x:.3f} s"


def progress(i: int, n: int, run: Run, dt: float):
    order = "" if run.ordering == "gauss-seidel" else " (Jacobi)"
    head = f"[{i:2d}/{n}] {run.case:5s} α={run.alpha:<4g} {run.label + order:34s}"
    if run.data is None:
        print(f"{head} FAILED ({run.error})  {dt:.1f} s", flush=True)
        return
    m = run.metrics
    print(f"{head} ts(e1)={fmt_t(m['ts_pos']):>8s} ts(e2)={fmt_t(m['ts_vel']):>8s} "
          f"RMS e1={m['rms_e1']:.2e} rad  peak|u|={m['peak_u']:6.0f}  chatter={m['chatter']:7.0f}  "
          f"{dt:.1f} s", flush=True)


# --- through the actuator (docs/model.md §9.7) -----------------------------------------------------

#: The actuator's time constants of the study (s) and its default limits (docs/model.md §9.2).
TAUS = (0.01, 0.02, 0.05)
U_MAX, RATE_MAX = 20.0, 80.0
#: What it takes: rate limits (rad/s³) tried at the slowest lag with the small start.
LIFTED = ((0.05, 150.0), (0.05, 200.0))
#: The case fig10 shows.
ACTUATED_FIGURE_CASE = ("small", 25.0)


@dataclass
class ActuatedRun:
    """MF-SMC (the paper's gains) through the actuator: one case at one (τ, rate limit)."""

    case: str
    alpha: float
    tau: float
    rate_max: float
    metrics: dict
    data: object | None = None  # the wingrock_fmu.Result, kept for the figure's case only
    error: str = ""


def suppressed(m: dict) -> bool:
    """Wing rock suppressed as the Rust core's study judges it (tests/numerics/actuator.rs): the
    run reaches its end, position settling ≤ 2 s and RMS e1 over 10–20 s ≤ 3e-3 rad (docs/model.md §4)."""
    return m["runaway"] is None and m["ts_pos"] <= 2.0 and m["rms_e1"] <= 3e-3


def actuated_loop(job: tuple) -> tuple[ActuatedRun, float]:
    """The three FMUs controller → actuator → plant (Gauss–Seidel, 1 ms, 20 s) for one job
    (case, α, τ, rate limit), and its wall time."""
    case, alpha, tau, rate_max = job
    phi0, p0 = STARTS[case]
    t0 = time.perf_counter()
    try:
        r = cosimulate(PLANT_FMU, CONTROLLER_FMU, plant={"alpha": alpha, "phi0": phi0, "p0": p0},
                       controller={"algorithm": "mfsmc"}, step=STEP, stop=STOP, actuator_fmu=ACTUATOR_FMU,
                       actuator={"tau": tau, "rate_max": rate_max, "u_max": U_MAX})
    except FMICallException as exc:  # an FMU refused a step with fmi2Error
        return ActuatedRun(case, alpha, tau, rate_max, {}, error=f"{type(exc).__name__}: {exc}"), \
            time.perf_counter() - t0
    write_csv(CSV / f"actuated_{case}_a{alpha:g}_tau{tau * 1e3:g}ms_rate{rate_max:g}.csv", r)
    ended = r.status.terminated
    m = {
        "runaway": r.status.time if ended else None,
        "reason": r.status.reason,
        "ts_pos": settling_time(r.t, r.e1, POSITION_TOL) if not ended else float("inf"),
        "rms_e1": rms(r.t, r.e1) if not ended else float("nan"),
        "peak_cmd": float(np.max(np.abs(r.u))),
        "peak_applied": float(np.max(np.abs(r.u_applied))),
        "max_rate": float(np.max(np.abs(np.diff(r.u_applied)) / np.diff(r.t))),
    }
    m["suppressed"] = suppressed(m)
    keep = (case, alpha) == ACTUATED_FIGURE_CASE
    return ActuatedRun(case, alpha, tau, rate_max, m, r if keep else None), time.perf_counter() - t0


def actuated_jobs() -> list[tuple]:
    """Every case at every τ with the default limits, then the small cases with lifted rate limits."""
    jobs = [(case, alpha, tau, RATE_MAX) for tau in TAUS for alpha in ALPHAS for case in STARTS]
    return jobs + [("small", alpha, tau, rate) for tau, rate in LIFTED for alpha in ALPHAS]


def actuated_progress(i: int, n: int, run: ActuatedRun, dt: float):
    head = f"[actuator {i:2d}/{n}] τ={run.tau * 1e3:g} ms u̇max={run.rate_max:g} {run.case:5s} α={run.alpha:<4g}"
    if run.error:
        print(f"{head} FAILED ({run.error})  {dt:.1f} s", flush=True)
        return
    m = run.metrics
    what = (f"runaway at {m['runaway']:.3f} s" if m["runaway"] is not None else
            f"{'suppressed' if m['suppressed'] else 'not suppressed'}, RMS e1={m['rms_e1']:.2e} rad")
    print(f"{head} {what}  peak|u_cmd|={m['peak_cmd']:.2g}  peak|u|={m['peak_applied']:.4g}  {dt:.1f} s", flush=True)


# --- summary.md --------------------------------------------------------------------------------

PAPER = {  # the paper's Tables 2–3; ESAFIS and RBF are its citations of Rong et al. 2014
    "ESAFIS [26]": ("5 s", "0 … 10", "3 s", "−10 … 0"),
    "RBF [26]": ("7 s", "−40 … 40", "8 s", "−80 … 80"),
    "MF-SMC (paper)": ("4 s", "0 … 0.2", "1 s", "−0.7 … 0"),
}
MAIN = ("mfsmc", "afsmc", "smc", "sign-smc")


def _num(x):
    return f"{x:.3g}".replace("-", "−")


def _rng(x):
    return f"{_num(x[0])} … {_num(x[1])}"


def _ts(x):
    return "never" if not np.isfinite(x) else f"{x:.2f} s"


def _paper_tables(idx, alpha):
    lines = []
    for title, ts, rng, paper_ts, paper_rng in (
            ("Table 2 — position (e1)", "ts_pos", "e1_range", 0, 1),
            ("Table 3 — velocity (e2)", "ts_vel", "e2_range", 2, 3)):
        ours = [lab for lab in MAIN[:3]]
        lines += [f"**{title}**, α = {alpha:g}°; ours as small case / large case", "",
                  "| | " + " | ".join(PAPER) + " | " + " | ".join(f"{o} (ours)" for o in ours) + " |",
                  "|---" * (1 + len(PAPER) + len(ours)) + "|"]
        conv = [v[paper_ts] for v in PAPER.values()]
        bnd = [v[paper_rng] for v in PAPER.values()]
        for o in ours:
            sm, lg = idx.get(("small", alpha, o)), idx.get(("large", alpha, o))
            conv.append(" / ".join(_ts(r.metrics[ts]) if r else "—" for r in (sm, lg)))
            bnd.append(" / ".join(_rng(r.metrics[rng]) if r else "—" for r in (sm, lg)))
        lines += ["| Convergence time | " + " | ".join(conv) + " |",
                  "| Signal bounded | " + " | ".join(bnd) + " |", ""]
    return lines


def _case_table(rows):
    lines = ["| case | α (°) | algorithm | ts pos (s) | ts vel (s) | RMS e1 10–20 s (rad) | peak \\|u\\| (rad/s²) "
             "| chattering, run | chattering, 10–20 s | max \\|f − f̂\\| 10–20 s (rad/s²) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r.data is None:
            lines.append(f"| {r.case} | {r.alpha:g} | {r.label} | failed: {r.error} | | | | | | |")
            continue
        m = r.metrics
        ts = lambda x: "never" if not np.isfinite(x) else f"{x:.3f}"  # noqa: E731
        lines.append(f"| {r.case} | {r.alpha:g} | {r.label} | {ts(m['ts_pos'])} | {ts(m['ts_vel'])} | "
                     f"{m['rms_e1']:.2e} | {m['peak_u']:.0f} | {m['chatter']:.0f} | {m['chatter_ss']:.1f} | "
                     f"{m['f_err']:.3f} |")
    return lines


def _ratio_span(idx, a, b, key, cases=tuple(STARTS)):
    """min and max over α (and the given cases) of metric(b) / metric(a)."""
    q = [idx[(c, al, b)].metrics[key] / idx[(c, al, a)].metrics[key]
         for c in cases for al in ALPHAS if (c, al, a) in idx and (c, al, b) in idx]
    return (min(q), max(q)) if q else (float("nan"), float("nan"))


def _mm(lo, hi, fmt="{:.2f}"):
    """'lo–hi', or one value if both print the same."""
    a, b = fmt.format(lo), fmt.format(hi)
    return a if a == b else f"{a}–{b}"


def _span(idx, a, b, key):
    """'x–y (small), x–y (large)' for metric(b) / metric(a)."""
    return ", ".join(f"{_mm(*_ratio_span(idx, a, b, key, (c,)))} ({c})" for c in STARTS)


def _values(idx, label, key, case, fmt="{:.2g}"):
    v = [idx[(case, al, label)].metrics[key] for al in ALPHAS if (case, al, label) in idx]
    return _mm(min(v), max(v), fmt) if v else "—"


def _ablation_text(idx):
    fixed, pi_only, no_pi = ABLATION
    out = ["Ratios are variant / full MF-SMC on the same case, ranges over the three α.", ""]
    out.append(f"- **Moving vs fixed membership functions.** Freezing the centres and widths inside MF-SMC "
               f"(everything else unchanged) multiplies RMS e1 over 10–20 s by {_span(idx, 'mfsmc', fixed, 'rms_e1')} "
               f"and the position settling time by {_span(idx, 'mfsmc', fixed, 'ts_pos')}; max |f − f̂| goes from "
               f"{_values(idx, 'mfsmc', 'f_err', 'large')} to {_values(idx, fixed, 'f_err', 'large')} rad/s² in the "
               f"large case.")
    out.append(f"- **The adaptive PI term alone** (θ frozen at 0, so f̂ ≡ 0: no fuzzy approximation at all) gives "
               f"RMS e1 {_span(idx, 'mfsmc', pi_only, 'rms_e1')} and position settling "
               f"{_span(idx, 'mfsmc', pi_only, 'ts_pos')} × those of full MF-SMC. In the small case PI alone "
               f"settles in {_values(idx, pi_only, 'ts_pos', 'small', '{:.2f}')} s against "
               f"{_values(idx, 'mfsmc', 'ts_pos', 'small', '{:.2f}')} s: the fuzzy part's transient (f̂ up to "
               f"≈ 10 rad/s² in the first second, fig2) delays convergence.")
    fe = [(idx[k].metrics["f_err"], idx[k].metrics["f_max"]) for k in idx if k[2] == "mfsmc"]
    if fe:
        worse = sum(e > f for e, f in fe)
        out.append(f"- **Approximation quality.** Over 10–20 s, max |f − f̂| of MF-SMC is "
                   f"{min(e for e, _ in fe):.2f}–{max(e for e, _ in fe):.2f} rad/s², while max |f| itself is only "
                   f"{min(f for _, f in fe):.2f}–{max(f for _, f in fe):.2f} rad/s² along the tracked trajectory: in "
                   f"{worse} of {len(fe)} cases the fuzzy estimate is further from f than f̂ = 0 would be. With "
                   f"2 × 2 rules, f̂ absorbs the 1 rad/s² disturbance and the transient (max ‖θ‖ over the run: "
                   f"{_values(idx, 'mfsmc', 'theta_max', 'small', '{:.2f}')} small, "
                   f"{_values(idx, 'mfsmc', 'theta_max', 'large', '{:.2f}')} large, against the projection bound "
                   f"Mf = 10; figs. 2 and 4), not f.")
    npi = [idx[k] for k in idx if k[2] == no_pi]
    if npi:
        out.append(f"- **Without the PI term** (γPI = 0, kp = ki = 0) MF-SMC keeps only −f̂ and the equivalent "
                   f"control: position settling "
                   + ", ".join(f"{_ts(r.metrics['ts_pos'])} ({r.case}, {r.alpha:g}°)" for r in npi)
                   + f"; RMS e1 {min(r.metrics['rms_e1'] for r in npi):.1e}–{max(r.metrics['rms_e1'] for r in npi):.1e}"
                   f" rad (docs/model.md §4 asks ≤ 3e-3 rad): bounded, but far from the acceptance figures.")
    out.append(f"- **afsmc** (fixed MFs, linear gain K = 20 and sat(s/Φ) instead of the adaptive PI) has RMS e1 "
               f"{_span(idx, 'mfsmc', 'afsmc', 'rms_e1')} × MF-SMC's. The adaptive kp ends at "
               f"{_values(idx, 'mfsmc', 'kp_end', 'small', '{:.1f}')} in the small case (below K = 20: afsmc tracks "
               f"better) and at {_values(idx, 'mfsmc', 'kp_end', 'large', '{:.0f}')} in the large case (above K: "
               f"MF-SMC tracks better). The difference is the gain on s, not the fuzzy part.")
    out.append("")
    out.append("Conclusion: the adaptive PI gain on s does the tracking. Moving membership functions are "
               "indistinguishable from fixed ones in the small case; in the large case they recover part of what "
               "the fuzzy approximator's transient bias costs, and there PI alone (no fuzzy system) beats fixed MFs. This "
               "agrees with docs/model.md §2.5's note from an independent implementation; the paper's attribution of the "
               "performance to the moving membership functions is not supported by our runs.")
    return out


def _chattering_text(idx):
    ss = {lab: [idx[k].metrics["chatter_ss"] for k in idx if k[2] == lab] for lab in MAIN}
    rm = {lab: [idx[k].metrics["rms_e1"] for k in idx if k[2] == lab] for lab in MAIN}
    if not all(ss.values()):
        return []
    floor = 4 * 1.0 * 10.0 / (2 * np.pi) * (WINDOW[1] - WINDOW[0])
    cont = ss["mfsmc"] + ss["afsmc"] + ss["smc"]
    return ["", "## Chattering", "",
            f"Over 10–20 s the chattering index is {min(cont):.0f}–{max(cont):.0f} for mfsmc, afsmc and smc, "
            f"essentially the floor set by cancelling the disturbance cos 10t itself (4·1·10/(2π)·10 s ≈ "
            f"{floor:.0f}), and {_mm(min(ss['sign-smc']), max(ss['sign-smc']), '{:,.0f}')} for sign-SMC: about "
            f"{(min(ss['sign-smc']) - floor) / (2 * 1.5 * (WINDOW[1] - WINDOW[0])):.0f} jumps of 2η = 3 rad/s² per "
            f"second (fig5, bottom row). In exchange sign-SMC has the smallest RMS e1 "
            f"({_mm(min(rm['sign-smc']), max(rm['sign-smc']), '{:.1e}')} rad, vs "
            f"{min(rm['smc']):.1e} rad for the boundary-layer smc): at a 1 kHz update rate chattering buys accuracy."]


def _count(acts, tau, rate=RATE_MAX, cases=None):
    """(suppressed, runs) among the actuated runs at (τ, rate limit), of the given starts."""
    runs = [a for a in acts if a.tau == tau and a.rate_max == rate and not a.error and (cases is None or a.case in cases)]
    return sum(a.metrics["suppressed"] for a in runs), len(runs)


def _actuator_table(acts):
    lines = ["| τ (ms) | u̇max (rad/s³) | case | α (°) | wing rock suppressed | runaway at (s) / RMS e1 10–20 s (rad) "
             "| peak \\|u\\| commanded (rad/s²) | peak \\|u\\| applied (rad/s²) | max \\|du/dt\\| applied (rad/s³) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for a in acts:
        head = f"| {a.tau * 1e3:g} | {a.rate_max:g} | {a.case} | {a.alpha:g} |"
        if a.error:
            lines.append(f"{head} failed: {a.error} | | | | |")
            continue
        m = a.metrics
        end = f"runaway at {m['runaway']:.3f} s" if m["runaway"] is not None else f"{m['rms_e1']:.2e} rad"
        lines.append(f"{head} {'yes' if m['suppressed'] else 'no'} | {end} | {m['peak_cmd']:.3g} | "
                     f"{m['peak_applied']:.4g} | {m['max_rate']:.4g} |")
    return lines


def _actuator_text(acts, idx):
    """The answer to issue 28's question, from the actuated runs (and the runs without the actuator)."""
    default = [a for a in acts if a.rate_max == RATE_MAX and not a.error]
    if not default:
        return []
    n_cases = len(STARTS) * len(ALPHAS)
    counts = [_count(acts, tau) for tau in TAUS]
    total = sum(c for c, _ in counts)
    taus = ", ".join(f"{tau * 1e3:g}" for tau in TAUS)
    per_tau = ", ".join(f"{c} of {n} at {tau * 1e3:g} ms" for (c, n), tau in zip(counts, TAUS))
    if total == 0:
        answer = f"**No.** MF-SMC suppresses wing rock in none of the {n_cases} cases at any τ ({per_tau})."
    elif total == sum(n for _, n in counts):
        answer = f"**Yes**, in every case at every τ ({per_tau})."
    else:
        answer = f"**Only in part**: it suppresses wing rock in {per_tau}."
    out = ["", "## Through the actuator (docs/model.md §9)", "",
           f"Can MF-SMC with the paper's gains still suppress wing rock through a roll actuator of τ = {taus} ms with "
           f"realistic limits (±{U_MAX:g} rad/s², {RATE_MAX:g} rad/s³, docs/model.md §9.2)? The three FMUs "
           "`WingRockPlant.fmu`, `WingRockController.fmu` and `WingRockActuator.fmu` wired controller → actuator → "
           f"plant (`wingrock_fmu.ClosedLoop(..., actuator_fmu=)`), Gauss–Seidel, {STEP * 1e3:g} ms, {STOP:g} s, the "
           "six cases. Wing rock counts as suppressed when the run reaches its end with position settling ≤ 2 s and "
           "RMS e1 over 10–20 s ≤ 3e-3 rad (docs/model.md §4; the criterion of the Rust core's study, "
           "`tests/numerics/actuator.rs`). `u` is the controller's command, the applied u the actuator's output, "
           "what the plant receives (fig10).", "", answer, ""]
    unstable = [a for a in default if a.alpha != 15.0]
    stable = [a for a in default if a.alpha == 15.0]
    ran = [a.metrics["runaway"] for a in unstable if a.metrics["runaway"] is not None]
    if unstable and len(ran) == len(unstable):
        out.append(f"- Where the origin is unstable (α = 21.5° and 25°, the wing-rock angles) the roll runs away in "
                   f"every run, at t = {min(ran):.2f}–{max(ran):.2f} s: the plant leaves its admissible region and "
                   "ends the run (fmi2Discard).")
    bounded = [a for a in stable if a.metrics["runaway"] is None]
    if bounded:
        free = [idx[(c, 15.0, "mfsmc")].metrics["rms_e1"] for c in STARTS if (c, 15.0, "mfsmc") in idx]
        without = f" (without the actuator: {_mm(min(free), max(free), '{:.1e}')} rad)" if free else ""
        out.append(f"- At α = 15° the loop stays bounded in {len(bounded)} of {len(stable)} runs but φ does not "
                   f"follow the reference: RMS e1 {_mm(min(a.metrics['rms_e1'] for a in bounded), max(a.metrics['rms_e1'] for a in bounded))} "
                   f"rad{without}.")
    pk_a = [a.metrics["peak_applied"] for a in default]
    pk_c = [a.metrics["peak_cmd"] for a in default]
    rate = max(a.metrics["max_rate"] for a in default)
    out.append(f"- The applied u reaches {min(pk_a):.4g}–{max(pk_a):.4g} rad/s² and never passes the limit "
               f"{U_MAX:g}; it never moves faster than {rate:.4g} rad/s³ (limit {RATE_MAX:g}). The controller does not "
               f"know the limits: its command winds up to {min(pk_c):.2g}–{max(pk_c):.2g} rad/s².")
    tried = []
    for tau, rate_max in LIFTED:
        c, n = _count(acts, tau, rate_max, ("small",))
        done = [a for a in acts if a.tau == tau and a.rate_max == rate_max and not a.error and a.metrics["suppressed"]]
        detail = (f" (position settling {_mm(min(a.metrics['ts_pos'] for a in done), max(a.metrics['ts_pos'] for a in done))} s, "
                  f"RMS e1 {_mm(min(a.metrics['rms_e1'] for a in done), max(a.metrics['rms_e1'] for a in done), '{:.1e}')} rad)"
                  if done else "")
        tried.append(f"at {rate_max:g} rad/s³ ({rate_max / RATE_MAX:g} × the default) and τ = {tau * 1e3:g} ms "
                     f"in {c} of {n}{detail}")
    if tried:
        out.append("- What it takes: with the rate limit lifted (the position limit kept), MF-SMC suppresses wing rock "
                   "from the small start " + "; ".join(tried) + ".")
    out += ["", "Rows: every case at each τ with the default limits, then the small start with the lifted rate limits.",
            ""]
    return out + _actuator_table(acts)


#: Every figure of results/ (PNG, and PDF beside it) and what it shows; the step map is the Rust sweep's.
FIGURES = {
    "fig1_small_a25_tracking": "small start, α = 25°: φ, p against the reference, e1, e2, s, u, and the first "
                               "second on a log-time axis (paper Figs. 2–7)",
    "fig3_large_a25_tracking": "the same for the large start, where the transient (peak |u| in the first 0.2 s) "
                               "is on the log-time row (paper Figs. 10–15)",
    "fig2_small_a25_adaptation": "small start: f vs f̂, f − f̂, θ, kp/ki, centres, widths (Figs. 8–9)",
    "fig4_large_a25_adaptation": "the same for the large start (Figs. 16–17)",
    "fig5_comparison": "mfsmc / afsmc / smc / sign-smc: |e1|, u in the first 0.5 s, u over 10–10.1 s (chattering)",
    "fig6_ablation": "moving vs fixed MFs, PI only, no PI, afsmc: |e1| and |f − f̂|",
    "fig7_alpha_grid": "MF-SMC at each α: |e1| and the plant's f along the run",
    "fig8_open_loop": "open-loop plant: φ(t) and phase portraits at each α (limit cycles, the escape at 15°)",
    "fig9_hopf": "eigenvalues of the FMU's Jacobian at the origin against α (Hopf point) and the limit-cycle "
                 "amplitudes (`python/linearization.py`)",
    "fig10_actuator": "MF-SMC through the roll actuator, small start at α = 25°: φ against the reference and the "
                      "commanded vs the applied u at τ = 10, 20, 50 ms with the default limits (±20 rad/s², "
                      "80 rad/s³), and at 50 ms with the rate limit lifted to 200 rad/s³",
    "robustness_settling": "position settling time over φ(0) × p(0), per α and algorithm (Rust sweep, 1 ms)",
    "robustness_rms": "RMS e1 over 10–20 s over φ(0) × p(0), per α and algorithm (Rust sweep, 1 ms)",
    "robustness_model_error": "RMS e1 against model error × α at both starts (Rust sweep, 1 ms)",
    "step_map": "success, position settling time and RMS e1 over communication step (1–10 ms) × ordering "
                "(Gauss–Seidel, Jacobi) at each α, small and large start (Rust sweep with the FMUs' sampled-data "
                "semantics; `python/step_map.py`, data in `step_map_{small,large}.csv`)",
    "documentation_page": "the plant archive's `documentation/index.html` rendered by headless Chromium "
                          "(`tests/python/test_documentation.py` with `WINGROCK_SCREENSHOT`; not a study output)",
}


def _figure_list(out: Path) -> list[str]:
    """The figures present in `out`, described (known ones first), each with its vector copy."""
    pngs = sorted(p.stem for p in out.glob("*.png"))
    names = [n for n in FIGURES if n in pngs] + [n for n in pngs if n not in FIGURES]
    lines = []
    for n in names:
        vector = [f"`{n}{ext}`" for ext in (".svg", ".pdf") if (out / f"{n}{ext}").is_file()]
        what = FIGURES.get(n, "(written by another step of `scripts/study.sh`)")
        lines.append(f"- `{n}.png`" + (f" ({', '.join(vector)})" if vector else "") + f": {what}.")
    return lines


def _ordering_text(idx, jdx):
    """Jacobi against Gauss–Seidel on the same case and algorithm."""
    both = [(idx[k], jdx[k]) for k in jdx if k in idx]
    if not both:
        return []
    q = {key: [j.metrics[key] / g.metrics[key] for g, j in both] for key in ("rms_e1", "ts_pos", "peak_u")}
    ok = sum(all(j.metrics[t] <= lim for t, lim in (("ts_pos", 2.0), ("ts_vel", 1.0))) and j.metrics["rms_e1"] <= 3e-3
             for _, j in both if j.label != "sign-smc")
    n = sum(1 for _, j in both if j.label != "sign-smc")
    return [f"Same cases, Jacobi order (all outputs read, then all inputs set: the controller sees the plant "
            f"one step late). Jacobi / Gauss–Seidel over the {len(both)} pairs: RMS e1 "
            f"{_mm(min(q['rms_e1']), max(q['rms_e1']))}×, position settling {_mm(min(q['ts_pos']), max(q['ts_pos']))}×, "
            f"peak |u| {_mm(min(q['peak_u']), max(q['peak_u']))}×. {ok} of {n} runs of mfsmc, afsmc and smc meet "
            f"docs/model.md §4's acceptance figures in Jacobi order.", ""]


def write_summary(path: Path, runs, loops, wall: float, acts=()):
    import fmpy
    idx = {(r.case, r.alpha, r.label): r for r in runs if r.data is not None and r.ordering == "gauss-seidel"}
    jdx = {(r.case, r.alpha, r.label): r for r in runs if r.data is not None and r.ordering == "jacobi"}
    L = ["# Study: moving-fuzzy SMC of wing rock, through the FMUs", "",
         f"Generated by `scripts/study.sh` (builds the FMUs, then `python/study.py`); {len(runs)} closed-loop "
         f"co-simulations, {len(acts)} through the actuator, {len(loops)} open-loop runs and the figures took "
         f"**{wall:.0f} s** wall time "
         f"(FMPy {fmpy.__version__}, 2-core machine). CSVs of every run: `results/csv/` (not in git).", "",
         "## Setup", "",
         f"- `WingRockPlant.fmu` + `WingRockController.fmu`, FMPy `FMU2Slave`, Gauss–Seidel (and Jacobi for the "
         f"four main algorithms, section *Jacobi order*), communication step "
         f"{STEP * 1e3:g} ms, {STOP:g} s; reference φd = sin t, disturbance cos 10t (plant defaults), k1 = 1, k2 = 60, "
         f"γPI = 0.3 (docs/model.md §3).",
         "- Cases: α ∈ {15, 21.5, 25}° × small (φ0 = 0.2 rad, p0 = 0.05 rad/s) / large (1.8 rad, 1.0 rad/s).",
         "- `mfsmc`: controller defaults (docs/model.md §2.8). `afsmc`: fixed MFs, K = 20, η = 1.5, Φ = 0.05. `smc`: the true "
         "model (`model_alpha` = plant α), same K, η, Φ. `sign-smc`: `smc` with Φ = 0 (pure sign, the chattering "
         "baseline).",
         "- Units: the tables give SI values (rad, rad/s, rad/s²); the figures show angles in degrees (deg, deg/s, "
         "deg/s²), every axis labelled with its unit.", "",
         "## Metric definitions (ours; the paper's tables define none)", "",
         f"- Convergence (settling) time: earliest t after which |e1| ≤ {POSITION_TOL} rad (position) or "
         f"|e2| ≤ {VELOCITY_TOL} rad/s (velocity) for the rest of the run (docs/model.md §4); samples every 1 ms.",
         "- Signal bounded: [min, max] of e1 (rad) or e2 (rad/s) over the whole run.",
         "- RMS e1 over 10–20 s; peak |u| over the run; chattering index Σ|u(k+1) − u(k)| over all 1 ms samples "
         "(the whole run, which includes the initial transient, and over 10–20 s only); max |f − f̂| over 10–20 s "
         "(f from the plant, f̂ from the controller at the same sample; for `smc` f̂ is the model).", "",
         "## Tables 2–3 (paper's shape)", "",
         "ESAFIS and RBF are the paper's citations of Rong et al. 2014, not runs of ours. The paper does not say "
         "which α or which initial condition its tables refer to, nor how it measures convergence.", ""]
    L += _paper_tables(idx, 25.0)
    L += ["## Every case and algorithm", ""]
    L += _case_table([r for r in runs if r.label in MAIN and r.ordering == "gauss-seidel"])
    L += ["", "## Jacobi order", ""]
    L += _ordering_text(idx, jdx)
    L += _case_table([r for r in runs if r.ordering == "jacobi"])
    L += ["", "## Ablation: moving vs fixed membership functions", ""]
    L += _case_table([r for r in runs if r.ordering == "gauss-seidel" and (r.label == "mfsmc" or r.label in ABLATION)])
    L += [""] + _ablation_text(idx)
    L += _chattering_text(idx)
    large = [idx[k] for k in idx if k[0] == "large" and k[2] in MAIN]
    if large:
        pk = [r.metrics["peak_u"] for r in large]
        tp = [r.metrics["t_peak_u"] for r in large]
        pp = [r.metrics["peak_p"] for r in large]
        L += ["", "## Control effort", "",
              f"In the large case every algorithm asks for peak |u| = {min(pk):,.0f}–{max(pk):,.0f} rad/s² "
              f"(at t = {min(tp) * 1e3:.0f}–{max(tp) * 1e3:.0f} ms) and drives |p| up to "
              f"{min(pp):.0f}–{max(pp):.0f} rad/s: k2 = 60 with e1(0) = 1.8 rad gives s(0) = 108. No real aileron "
              "provides a roll acceleration of ~2,100 rad/s²; the paper's large case is a numerical exercise. The "
              "controller's `u_max` parameter (not used in this study) imposes an actuator limit."]
    L += _actuator_text(acts, idx)
    L += ["", "## Open loop (plant alone, u = 0, Ad = 0)", "",
          "| α (°) | φ0 (rad) | p0 (rad/s) | simulated | outcome | max \\|φ\\|, last 300 s (rad) | period (s) |",
          "|---|---|---|---|---|---|---|"]
    for lp in loops:
        if lp["error"]:
            outcome, amp, per = f"escapes; the plant ends the run at t = {lp['t'][-1]:.1f} s", "—", "—"
        else:
            outcome = loop_outcome(lp["amplitude"])
            amp = f"{lp['amplitude']:.3f}"
            per = f"{lp['period']:.1f}" if outcome == "limit cycle" else "—"
        L.append(f"| {lp['alpha']:g} | {lp['phi0']:g} | {lp['p0']:g} | {lp['t'][-1]:.0f} s | {outcome} | {amp} | {per} |")
    L += ["", "docs/model.md §1.5 expects ≈ 0.588 rad / 45 s at 25°, ≈ 0.507 rad / 52 s at 21.5°, and at 15° a stable origin "
          "inside an unstable cycle at ≈ 0.31 rad. At 15° the paper's small start (0.2 rad, 0.05 rad/s) lies "
          "outside that cycle (p0 is large against ω·0.31 ≈ 0.019 rad/s) and escapes.", "",
          "## Figures", "",
          "Every figure is in `results/` as PNG and as PDF (vector, for print); angles in degrees.", ""]
    L += _figure_list(path.parent) + [""]
    path.write_text("\n".join(L))


RESULTS_PAGE = REPO / "docs" / "results.md"
PAGE_BEGIN, PAGE_END = "<!-- BEGIN generated: python/study.py -->\n", "<!-- END generated -->"


def headline(idx, jdx) -> list[str]:
    """MF-SMC at α = 25° against the paper, and whether every case meets SPEC's acceptance figures."""
    runs = [idx.get((case, 25.0, "mfsmc")) for case in STARTS]
    if not all(runs):
        return ["MF-SMC at α = 25° did not complete: see results/summary.md."]
    m = [r.metrics for r in runs]
    rows = ["| | paper (MF-SMC) | ours, small start | ours, large start |", "|---|---|---|---|",
            f"| position convergence | 4 s | {m[0]['ts_pos']:.3f} s | {m[1]['ts_pos']:.3f} s |",
            f"| velocity convergence | 1 s | {m[0]['ts_vel']:.3f} s | {m[1]['ts_vel']:.3f} s |",
            f"| RMS e1, 10–20 s | — | {m[0]['rms_e1']:.1e} rad | {m[1]['rms_e1']:.1e} rad |",
            f"| peak \\|u\\| | — | {m[0]['peak_u']:,.0f} rad/s² | {m[1]['peak_u']:,.0f} rad/s² |"]
    def meeting(runs_of) -> int:
        cases = [runs_of.get((case, alpha, "mfsmc")) for case in STARTS for alpha in ALPHAS]
        return sum(1 for r in cases if r is not None and r.metrics["ts_pos"] <= 2.0 and r.metrics["ts_vel"] <= 1.0
                   and r.metrics["rms_e1"] <= 3e-3)

    n = len(STARTS) * len(ALPHAS)
    return rows + ["", f"MF-SMC meets the acceptance figures (position ≤ 2 s, velocity ≤ 1 s, RMS e1 ≤ 3e-3 rad) in "
                   f"{meeting(idx)} of {n} cases in Gauss–Seidel order and {meeting(jdx)} of {n} in Jacobi order."]


def actuator_headline(acts) -> list[str]:
    """MF-SMC through the actuator: in how many cases it suppresses wing rock, per τ."""
    if not any(a.rate_max == RATE_MAX and not a.error for a in acts):
        return []
    per_tau = ", ".join(f"{c} of {n} at τ = {tau * 1e3:g} ms" for (c, n), tau in
                        ((_count(acts, tau), tau) for tau in TAUS))
    lifted = "; ".join(f"with the rate limit at {rate:g} rad/s³ (τ = {tau * 1e3:g} ms), in "
                       f"{'{} of {}'.format(*_count(acts, tau, rate, ('small',)))} small-start cases"
                       for tau, rate in LIFTED)
    return ["", f"Through the roll actuator (docs/model.md §9; ±{U_MAX:g} rad/s², {RATE_MAX:g} rad/s³) MF-SMC with the "
            f"paper's gains suppresses wing rock in {per_tau}; {lifted}."]


def write_results_page(idx, jdx, acts=()) -> None:
    """The generated block of docs/results.md."""
    text = RESULTS_PAGE.read_text()
    i, j = text.index(PAGE_BEGIN) + len(PAGE_BEGIN), text.index(PAGE_END)
    block = headline(idx, jdx) + actuator_headline(acts)
    RESULTS_PAGE.write_text(text[:i] + "\n".join(block) + "\n" + text[j:])


def main() -> int:
    import figures

    t_start = time.perf_counter()
    CSV.mkdir(parents=True, exist_ok=True)
    for fmu in (PLANT_FMU, CONTROLLER_FMU, ACTUATOR_FMU):
        if not Path(fmu).is_file():
            print(f"study: {fmu} not found (build with `cargo run --release -p fmu-build`)", file=sys.stderr)
            return 2

    jobs = []
    for case in STARTS:
        for alpha in ALPHAS:
            for label, ctrl in algorithms(alpha).items():
                jobs.append((case, alpha, label, ctrl, label))
            for k, (label, ctrl) in enumerate(ABLATION.items()):
                jobs.append((case, alpha, label, ctrl, f"ablation{k + 1}"))
    jobs = [(*job, "gauss-seidel") for job in jobs] + [(*job, "jacobi") for job in jobs if job[2] in MAIN]
    runs = []
    # The runs are independent: one process per core, results in job order.
    acts = []
    with ProcessPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        for i, (run, dt) in enumerate(pool.map(timed_closed_loop, jobs), 1):
            runs.append(run)
            progress(i, len(jobs), run, dt)
        # MF-SMC through the actuator (docs/model.md §9.7).
        more = actuated_jobs()
        for i, (act, dt) in enumerate(pool.map(actuated_loop, more), 1):
            acts.append(act)
            actuated_progress(i, len(more), act, dt)

    loops = []
    for alpha, starts in OPEN_LOOP_STARTS.items():
        for phi0, p0 in starts:
            (t, phi, p), error = open_loop(alpha, phi0, p0)
            np.savetxt(CSV / f"open_loop_a{alpha:g}_phi{phi0:g}_p{p0:g}.csv", np.column_stack([t, phi, p]),
                       delimiter=",", fmt="%.10g", header="t,phi,p", comments="")
            amp, period = cycle_figures(t, phi) if not error else (float("nan"), float("nan"))
            loops.append({"alpha": alpha, "phi0": phi0, "p0": p0, "t": t, "phi": phi, "p": p, "error": error,
                          "amplitude": amp, "period": period})
            what = (f"escapes: the plant ends the run after t = {t[-1]:.2f} s ({error})" if error else
                    f"{loop_outcome(amp)}: max|φ| over last 300 s = {amp:.3f} rad"
                    + (f", period {period:.1f} s" if loop_outcome(amp) == "limit cycle" else ""))
            print(f"[open loop] α={alpha:<4g} φ0={phi0:<4g} p0={p0:<4g} {t[-1]:5.0f} s simulated: {what}", flush=True)

    paths = figures.make_all([r for r in runs if r.ordering == "gauss-seidel"], loops, OUT)
    paths.append(figures.actuator([a for a in acts if a.data is not None], TAUS, LIFTED[-1], OUT / "fig10_actuator.png",
                                  u_max=U_MAX))
    for p in paths:
        print(f"[figure] {p.relative_to(REPO)}", flush=True)
    wall = time.perf_counter() - t_start
    write_summary(OUT / "summary.md", runs, loops, wall, acts)
    by_key = lambda order: {(r.case, r.alpha, r.label): r for r in runs if r.data is not None and r.ordering == order}
    write_results_page(by_key("gauss-seidel"), by_key("jacobi"), acts)
    print(f"[results page] {RESULTS_PAGE.relative_to(REPO)}")
    print(f"[summary] {(OUT / 'summary.md').relative_to(REPO)}")
    print(f"study: {len(runs)} closed-loop runs, {len(acts)} through the actuator, {len(loops)} open-loop runs, "
          f"wall time {wall:.1f} s")
    failed = [r for r in runs if r.data is None and r.label in MAIN and r.ordering == "gauss-seidel"]
    return 1 if failed or any(a.error for a in acts) else 0


if __name__ == "__main__":
    sys.exit(main())
