"""The `wingrock sweep` of the Rust CLI, over the FMUs (FMPy) on a Dask cluster.

    python python/sweep_fmu.py --grid alpha=15,25 --grid phi0=-2:2:9 --set p0=0.5 \\
        [--grid step=1e-3:8e-3:8 --grid ordering=gauss-seidel,jacobi --grid interface=cs,me] \\
        [--random k2=20:100 --samples 4 --seed 1] [--step 1e-3 --stop 20] \\
        [--workers N | --scheduler tcp://HOST:PORT] [--dist DIR] --out sweep_fmu.csv

Cases are expanded exactly as the Rust sweep expands them (same grid points, the same seeded
SplitMix64 draws) and the CSV has the Rust sweep's columns, so the two files compare row by row.
Parameter names are the FMUs' (`omega_d`; `omega-d` is accepted too). Besides the FMU
parameters a case may set the co-simulation: `step` (s, else --step), `ordering` (`gauss-seidel`,
`jacobi`) and `interface` (`cs`: both FMUs in Co-Simulation; `me`: the plant's Model Exchange
interface under CVode, rtol 1e-10, between the points).
By default a `LocalCluster` on 127.0.0.1 runs the cases; `--scheduler` sends the identical tasks to
an existing cluster (this package is uploaded to its workers, and the FMUs travel as bytes, so the
workers need no shared files).

Each worker thread extracts and instantiates the two FMUs once (per interface) and reuses the
instances for all its cases: `fmi2Reset`, the case's start values, initialization, run (`_loop`).
"""

from __future__ import annotations

import argparse
import hashlib
import math
import os
import shutil
import sys
import tempfile
import threading
import time
import zipfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, TypeAlias

import numpy as np
from fmpy import extract, read_model_description

from ._fmpy import FMICallException
from .cosim import ClosedLoop, nominal_times, step_sizes
from .metrics import POSITION_TOL, VELOCITY_TOL, WINDOW, chattering_index, rms, settling_time
from .units import Interface, Ordering, Result, Slave, StartValue, model_reason

#: A parameter value: a number, a Boolean, or a name (algorithm, ordering, interface).
Value: TypeAlias = "float | bool | str"
Case: TypeAlias = dict[str, Value]
#: ("uniform", lo, hi, log) or ("choice", values).
Distribution: TypeAlias = "tuple[str, float, float, bool] | tuple[str, list[Value]]"

#: Parameters of the plant FMU a case may set: all of them, as `wingrock sweep` names them.
PLANT_PARAMETERS = ("alpha", "custom_coefficients", "a1", "a2", "a3", "a4", "a5", "C", "D", "Ad", "omega_d", "phi0",
                    "p0")
#: Parameters of the controller FMU a case may set: all but `sample_period` (the master's `step` here).
CONTROLLER_PARAMETERS = ("algorithm", "k1", "k2", "gamma_f", "gamma_c", "gamma_sigma", "gamma_pi", "M_f", "M_c",
                         "sigma_min", "sigma_max", *(f"{g}[{i},{j}]" for g in ("c0", "sigma0")
                                                     for i in (1, 2) for j in (1, 2)),
                         "kp0", "ki0", "K", "eta", "Phi", "u_max", "external_reference", "ref_amplitude",
                         "ref_omega", "ref_phase", "model_alpha", "model_custom_coefficients",
                         *(f"model_a{i}" for i in range(1, 6)), "model_C", "model_D")
#: The sweep's own: `sets` (the FMI 3.0 controller's structural parameter `m`; an FMI 2.0
#: controller has 2 sets per input only) and `model_error` (the plant runs model_error x (table row
#: at alpha), the smc model keeps the row).
SWEEP_PARAMETERS = ("sets", "model_error")
#: The co-simulation settings of a case (`interface` is this sweep's only).
COSIM_PARAMETERS = ("step", "ordering", "interface")
#: Every name a case may set: `wingrock sweep`'s list, in its order, then `interface`.
PARAMETERS = PLANT_PARAMETERS + CONTROLLER_PARAMETERS + SWEEP_PARAMETERS + COSIM_PARAMETERS
#: The Boolean parameters (values `true`, `false`).
BOOLEANS = ("custom_coefficients", "external_reference", "model_custom_coefficients")
ALGORITHMS = ("mfsmc", "afsmc", "smc")
ORDERINGS: dict[str, Ordering] = {"gauss-seidel": "gauss-seidel", "jacobi": "jacobi"}
#: The interface axis: its values and the plant interface each runs.
INTERFACES: dict[str, Interface] = {"cs": "co-simulation", "me": "model-exchange"}
#: Names whose values are words, not numbers: their choices, spelled as written in the CSV.
WORDS: dict[str, tuple[str, ...]] = {"algorithm": ALGORITHMS, "ordering": tuple(ORDERINGS),
                                     "interface": tuple(INTERFACES), **{b: ("true", "false") for b in BOOLEANS}}
#: Other spellings accepted for the words.
ALIASES = {"gauss_seidel": "gauss-seidel", "co-simulation": "cs", "co_simulation": "cs",
           "model-exchange": "me", "model_exchange": "me"}

#: docs/model.md §1.2 aerodynamic table (α deg, a1..a5), needed to scale the plant's row for model_error.
TABLE = ((15.0, (-0.01026, -0.02117, -0.14181, 0.99735, -0.83478)),
         (21.5, (-0.04207, 0.01456, 0.04714, -0.18583, 0.24234)),
         (25.0, (-0.05686, 0.03254, 0.07334, -0.35970, 1.46810)))

#: Columns after the case number and the parameters (as the Rust sweep writes them).
METRIC_COLUMNS = ("status", "settling_position", "settling_velocity", "rms_e1", "peak_u", "chattering",
                  "max_approx_error", "finite", "fail_time", "reason")


# ---------------------------------------------------------------- cases (as src/sweep.rs)

def refusal(name: str, message: str) -> ValueError:
    """A refused setting, worded as the Rust sweep's (`invalid parameter `name`: message`)."""
    return ValueError(f"invalid parameter `{name}`: {message}")


def canonical(name: str) -> str:
    """The parameter's name as the FMUs spell it (`-` accepted for `_`), or a ValueError listing them."""
    name = name.strip()
    spelled = name.replace("-", "_")
    if spelled not in PARAMETERS:
        raise refusal(name, f"is not a sweep parameter; the sweep parameters: {', '.join(PARAMETERS)}")
    return spelled


def _value(name: str, text: str) -> Value:
    text = text.strip()
    if name in BOOLEANS:
        if text not in ("true", "false"):
            raise refusal(name, f"`{text}` is not true or false")
        return text == "true"
    if name in WORDS:
        word = ALIASES.get(text, text)
        if word not in WORDS[name]:
            raise refusal(name, f"unknown {name} `{text}` (expected {', '.join(WORDS[name])})")
        return word
    try:
        return float(text)
    except ValueError:
        raise refusal(name, f"`{text}` is not a number") from None


def _split(spec: str) -> tuple[str, str]:
    name, sep, rest = spec.partition("=")
    if not sep:
        raise refusal(spec, "expected name=values (e.g. phi0=-2:2:21 or alpha=15,25)")
    return canonical(name), rest


def _real(name: str, text: str) -> float:
    v = _value(name, text)
    if isinstance(v, str):
        raise refusal(name, f"takes {', '.join(WORDS[name])}, not a range")
    return v


def _range(name: str, lo_text: str, hi_text: str, log: str | None) -> tuple[float, float, bool]:
    lo, hi = _real(name, lo_text), _real(name, hi_text)
    if log not in (None, "log"):
        raise refusal(name, f"unknown spacing `{log}` (expected log)")
    if not (math.isfinite(lo) and math.isfinite(hi)) or (log and not (lo > 0 and hi > 0)):
        raise refusal(name, f"bad range {plain(lo)}..{plain(hi)} (log spacing needs both ends > 0)")
    return lo, hi, log == "log"


def spaced(lo: float, hi: float, i: int, n: int, log: bool) -> float:
    """Point i of n from lo to hi (both ends exact), evenly or geometrically spaced."""
    if n == 1 or i == 0:
        return lo
    if i + 1 == n:
        return hi
    t = i / (n - 1)
    return math.exp(math.log(lo) + (math.log(hi) - math.log(lo)) * t) if log else lo + (hi - lo) * t


def parse_setting(spec: str) -> tuple[str, Value]:
    """`name=value` -> (name, value)."""
    name, rest = _split(spec)
    return name, _value(name, rest)


def parse_axis(spec: str) -> tuple[str, list[Value]]:
    """`name=v1,v2,...` or `name=lo:hi:n[:log]` -> (name, values)."""
    name, rest = _split(spec)
    parts = rest.split(":")
    if 3 <= len(parts) <= 4 and name not in WORDS:
        lo, hi, log = _range(name, parts[0], parts[1], parts[3] if len(parts) == 4 else None)
        n = int(parts[2]) if parts[2].strip().isdigit() else 0
        if n < 1:
            raise refusal(name, f"`{parts[2]}` is not a count >= 1")
        return name, [spaced(lo, hi, i, n, log) for i in range(n)]
    if len(parts) == 1:
        return name, [_value(name, v) for v in rest.split(",")]
    raise refusal(name, f"`{rest}`: expected v1,v2,... or lo:hi:n[:log]")


def parse_random(spec: str) -> tuple[str, Distribution]:
    """`name=lo:hi[:log]` (uniform) or `name=v1,v2,...` (a choice) -> (name, distribution)."""
    name, rest = _split(spec)
    parts = rest.split(":")
    if 2 <= len(parts) <= 3 and name not in WORDS:
        return name, ("uniform", *_range(name, parts[0], parts[1], parts[2] if len(parts) == 3 else None))
    if len(parts) == 1:
        return name, ("choice", [_value(name, v) for v in rest.split(",")])
    raise refusal(name, f"`{rest}`: expected lo:hi[:log] or v1,v2,...")


class SplitMix64:
    """The Rust sweep's generator (`wingrock::sweep::SplitMix64`), draw for draw."""

    MASK = (1 << 64) - 1

    def __init__(self, seed: int):
        self.state = seed & self.MASK

    def next_u64(self) -> int:
        self.state = (self.state + 0x9E3779B97F4A7C15) & self.MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & self.MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & self.MASK
        return z ^ (z >> 31)

    def next_f64(self) -> float:
        return (self.next_u64() >> 11) * (1.0 / (1 << 53))

    def draw(self, distribution: Distribution) -> Value:
        u = self.next_f64()
        if len(distribution) == 2:
            values = distribution[1]
            return values[min(int(u * len(values)), len(values) - 1)]
        _, lo, hi, log = distribution
        return math.exp(math.log(lo) + (math.log(hi) - math.log(lo)) * u) if log else lo + (hi - lo) * u


Settings: TypeAlias = "Sequence[tuple[str, Any]] | Mapping[str, Any]"


def _pairs(what: str, given: Settings) -> list[tuple[str, Any]]:
    """(name, item) pairs of a mapping or a sequence of pairs, each name checked (`canonical`)."""
    items = list(given.items()) if isinstance(given, Mapping) else list(given)
    if not all(isinstance(i, tuple) and len(i) == 2 and isinstance(i[0], str) for i in items):
        raise TypeError(f"{what}: give a mapping name -> value or a sequence of (name, value) pairs, not {given!r}")
    return [(canonical(n), v) for n, v in items]


def expand(fixed: Settings = (), grid: Settings = (), random: Settings = (), samples: int = 0,
           seed: int = 0) -> tuple[list[str], list[Case]]:
    """(columns, cases): every case a dict name -> value in column order, grid-major (first axis
    slowest), `samples` seeded draws of the random parameters per grid point. Each of `fixed`
    (values), `grid` (value lists) and `random` (distributions) is a mapping by name or a sequence
    of (name, ...) pairs; names are checked here (a ValueError lists the sweep parameters)."""
    fixed, grid, random = _pairs("fixed", fixed), _pairs("grid", grid), _pairs("random", random)
    columns = [n for n, _ in fixed] + [n for n, _ in grid] + [n for n, _ in random]
    dup = next((i for i, n in enumerate(columns) if n in columns[:i]), None)
    if dup is not None:
        raise refusal(columns[dup], f"given twice (column {dup + 1})")
    empty = next((n for n, values in grid if not len(values)), None)
    if empty is not None:
        raise refusal(empty, "has no values")
    if samples and not random:
        raise refusal("samples", "needs at least one random parameter")
    if random and samples < 1:
        raise refusal("samples", "random parameters need samples >= 1")
    rng = SplitMix64(seed)
    points: list[list[Value]] = [[]]
    for _, values in grid:
        points = [p + [v] for p in points for v in values]
    cases = []
    for point in points:
        for _ in range(max(samples, 1)):
            case: Case = dict(fixed)
            case.update(zip((n for n, _ in grid), point))
            case.update((n, rng.draw(d)) for n, d in random)
            cases.append(case)
    return columns, cases


def table_coefficients(alpha: float) -> tuple[float, ...]:
    """a1..a5 at alpha (deg): the rows exactly, piecewise-linear in between (as the plant)."""
    if not 15.0 <= alpha <= 25.0:
        raise ValueError(f"invalid parameter `alpha`: {alpha} deg is outside the tabulated range [15, 25] deg")
    for a, row in TABLE:
        if a == alpha:
            return row
    (a0, c0), (a1, c1) = next((w0, w1) for w0, w1 in zip(TABLE, TABLE[1:]) if alpha < w1[0])
    s = (alpha - a0) / (a1 - a0)
    return tuple(c0[i] + s * (c1[i] - c0[i]) for i in range(5))


def start_values(case: Mapping[str, Value],
                 plant_defaults: Mapping[str, float]) -> tuple[dict[str, StartValue], dict[str, StartValue]]:
    """The plant's and the controller's start values for `case`; `plant_defaults`: the plant FMU's
    start values of alpha, C and D (used when the case does not set them). The smc model
    (model_alpha, model_C, model_D) follows the plant's unless the case sets it, as in `wingrock sweep`."""
    plant: dict[str, StartValue] = {}
    controller: dict[str, StartValue] = {}
    model_error = 1.0
    for name, value in case.items():
        if name in COSIM_PARAMETERS:
            continue
        if name in PLANT_PARAMETERS:
            plant[name] = value
        elif name == "model_error":
            model_error = float(value)
        elif name == "sets":
            if value != 2:
                controller["m"] = value  # an FMI 2.0 controller refuses it: it has no m
        else:
            controller[name] = value
    known = {**plant_defaults, **plant}
    for name in ("alpha", "C", "D"):
        controller.setdefault(f"model_{name}", known[name])
    if model_error != 1.0:
        if not math.isfinite(model_error):
            raise refusal("model_error", f"must be finite (got {plain(model_error)})")
        plant["custom_coefficients"] = True
        plant.update((f"a{i + 1}", model_error * a) for i, a in enumerate(table_coefficients(float(known["alpha"]))))
    return plant, controller


def plain(x: float) -> str:
    """`x` as the Rust sweep prints numbers (`wingrock::number::plain`): shortest round-trip digits,
    positional for 1e-4 <= |x| < 1e16 (`15`, `0.009`), else with an exponent (`1.5e-7`, `2e16`);
    zero as `0`, and `NaN`, `inf`, `-inf`."""
    x = float(x)
    if x == 0:
        return "0"
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    text = repr(x)  # Python's repr switches to an exponent at the same bounds
    mantissa, _, exponent = text.partition("e")
    mantissa = mantissa.removesuffix(".0")
    return f"{mantissa}e{int(exponent)}" if exponent else mantissa


def _display(x: float) -> str:
    """`x` as Rust's `{}` prints an f64 in a message: shortest digits, never an exponent."""
    if not math.isfinite(x):
        return plain(x)
    import decimal

    return format(decimal.Decimal(repr(float(x))), "f").removesuffix(".0")


def _positive(name: str, value: float) -> None:
    if not math.isfinite(value):
        raise refusal(name, f"must be finite (got {_display(value)})")
    if value <= 0:
        raise refusal(name, f"must be > 0 (got {_display(value)})")


def check_grid(step: float, stop: float) -> None:
    """The Rust sweep's checks of its grid: step and stop > 0, and a stop after the start of the
    RMS e1 window (else its figure would be NaN)."""
    _positive("step", step)
    _positive("stop", stop)
    start, end = WINDOW
    if not stop > start:
        raise refusal("stop", f"must be > {_display(start)} s, the start of the RMS e1 window "
                              f"{_display(start)}-{_display(end)} s (got {_display(stop)})")


def cosim_settings(case: Mapping[str, Value], step: float) -> tuple[float, Ordering, Interface]:
    """The case's communication step (default `step`), ordering and plant interface."""
    h = float(case.get("step", step))
    _positive("step", h)
    return h, ORDERINGS[str(case.get("ordering", "gauss-seidel"))], INTERFACES[str(case.get("interface", "cs"))]


# ---------------------------------------------------------------- on a worker

#: An FMU for the workers: (digest, path or the archive's bytes).
FmuRef: TypeAlias = "tuple[str, str | bytes | Path]"

#: Per process: FMU digest -> extracted folder; (digests, interface, thread) -> loop.
_EXTRACTED: dict[str, str] = {}
_LOOPS: dict[tuple[str, str, str, int], tuple[ClosedLoop, list[tuple[str, int, str, str]], Any]] = {}
#: Per process: instances made and cases run (see `worker_stats`).
_STATS = {"instances": 0, "extractions": 0, "cases": 0}
_LOCK = threading.Lock()


def _scratch() -> str:
    """A folder that lives as long as this worker (Dask removes its local directory)."""
    try:
        from distributed import get_worker
        return tempfile.mkdtemp(prefix="wingrock-fmu-", dir=get_worker().local_directory)
    except ValueError:  # not on a worker
        return tempfile.mkdtemp(prefix="wingrock-fmu-")


def _extracted(digest: str, fmu: str | bytes | Path) -> str:
    """`fmu` (a path or the archive's bytes) extracted once per process."""
    with _LOCK:
        if digest not in _EXTRACTED:
            folder = _scratch()
            path = fmu
            if isinstance(fmu, bytes):
                path = os.path.join(folder, "model.fmu")
                Path(path).write_bytes(fmu)
            _EXTRACTED[digest] = str(extract(str(path), unzipdir=os.path.join(folder, "unzipped")))
            _STATS["extractions"] += 1
        return _EXTRACTED[digest]


def release_worker() -> None:
    """Free this process's cached instances and delete their extracted folders (outside a Dask
    worker, whose local directory is removed with it)."""
    with _LOCK:
        for loop, _, _ in _LOOPS.values():
            loop.close()
        _LOOPS.clear()
        for folder in _EXTRACTED.values():
            shutil.rmtree(Path(folder).parent, ignore_errors=True)
        _EXTRACTED.clear()


def _loop(plant: FmuRef, controller: FmuRef,
          interface: Interface) -> tuple[ClosedLoop, list[tuple[str, int, str, str]], Any]:
    """This thread's (ClosedLoop, log records, plant model description) for the two FMUs and the
    plant `interface`, made on first use."""
    key = (plant[0], controller[0], interface, threading.get_ident())
    if key not in _LOOPS:
        records: list[tuple[str, int, str, str]] = []
        dirs = (_extracted(*plant), _extracted(*controller))
        loop = ClosedLoop(None, None, unzipdirs=dirs, logger=lambda *r: records.append(r),
                          plant_interface=interface)
        _LOOPS[key] = (loop, records, read_model_description(dirs[0]))
        with _LOCK:
            _STATS["instances"] += 1
    return _LOOPS[key]


def _reinitialize(slave: Slave, start: Mapping[str, StartValue], md: Any) -> None:
    """fmi2Reset, then the initialization Slave.load does, with new start values."""
    slave.fmu.reset()
    slave.initialize(start, 0.0, None, md)


def _reason(records: Iterable[tuple[str, int, str, str]]) -> str:
    """The model's own message in the last error logged (after the FMI layer's prefix)."""
    errors = [m for _, status, _, m in records if status >= 3]
    return model_reason(errors[-1]) if errors else "refused without a log message"


def _status(reason: str) -> str:
    if "ran away" in reason or "admissible region" in reason:  # CS refusal or discard; ME terminateSimulation
        return "runaway"
    if "internal steps" in reason or "cannot be resolved" in reason:  # as the Rust sweep
        return "substeps"
    if "controller refused" in reason:
        return "controller"
    return "error"


def metrics(run: Result) -> dict[str, float | bool]:
    """docs/model.md §4 figures of a full run, as `wingrock::metrics::RunMetrics`."""
    half = run.t >= run.t[-1] / 2
    return {
        "settling_position": settling_time(run.t, run.e1, POSITION_TOL),
        "settling_velocity": settling_time(run.t, run.e2, VELOCITY_TOL),
        "rms_e1": rms(run.t, run.e1),  # NaN for a run shorter than 10 s, as in Rust
        "peak_u": float(np.max(np.abs(run.u))),
        "chattering": chattering_index(run.u),
        "max_approx_error": float(np.max(np.abs(run.f[half] - run.f_hat[half]))),
        "finite": all(bool(np.all(np.isfinite(run[n]))) for n in run.names),
    }


def run_case(case: Case, plant: FmuRef, controller: FmuRef, step: float, stop: float,
             reference: bool = False) -> dict[str, Any]:
    """One case on this worker's cached instances; `plant`, `controller`: (digest, path or bytes).
    Returns the metric columns (status, figures or fail_time and reason). A run an FMU ends
    (fmi2Discard + fmi2Terminated, or terminateSimulation) and a refused step both give the
    failure's status, the time of the last point reached and the model's reason. `reference`:
    the loop through FMPy's methods (`ClosedLoop.run`), the same figures bit for bit."""
    try:
        h, ordering, interface = cosim_settings(case, step)
    except ValueError as e:
        return {"status": "invalid", "reason": str(e)}
    loop, records, md = _loop(plant, controller, interface)
    records.clear()
    with _LOCK:
        _STATS["cases"] += 1
    defaults = {n: float(loop.plant.variable(n).start) for n in ("alpha", "C", "D")}
    try:
        plant_start, controller_start = start_values(case, defaults)
    except ValueError as e:
        return {"status": "invalid", "reason": str(e)}
    loop.time = 0.0
    loop.ordering = ordering
    try:
        _reinitialize(loop.plant, plant_start, md)
        _reinitialize(loop.controller, controller_start, None)
    except (FMICallException, ValueError, TypeError) as e:
        return {"status": "invalid", "reason": _reason(records) if isinstance(e, FMICallException) else str(e)}
    try:
        run = loop.run(step_sizes(h, stop), nominal_times(h, stop), reference=reference)
    except FMICallException:
        reason = _reason(records)
        return {"status": _status(reason), "fail_time": float(loop.time), "reason": reason}
    if run.status.terminated:
        reason = run.status.reason or _reason(records)
        return {"status": _status(reason), "fail_time": float(run.t[-1]), "reason": reason}
    return {"status": "ok", **metrics(run)}


def worker_stats() -> dict[str, int]:
    """This process's counts: FMU extractions, instance pairs made, cases run."""
    return dict(_STATS)


# ---------------------------------------------------------------- client side

def _fmu(path: str | Path) -> tuple[str, bytes]:
    data = Path(path).read_bytes()
    return hashlib.sha256(data).hexdigest(), data


def local_cluster(workers: int | None = None, processes: bool = True) -> Any:
    """A LocalCluster on 127.0.0.1, one thread per worker (default: one worker per core)."""
    from distributed import LocalCluster

    return LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=processes,
                        host="127.0.0.1", dashboard_address=None)  # type: ignore[no-untyped-call]


def sweep(client: Any, plant_fmu: str | Path, controller_fmu: str | Path, cases: Sequence[Case],
          step: float = 1e-3, stop: float = 20.0, reference: bool = False) -> list[dict[str, Any]]:
    """Run `cases` (from `expand`) on the cluster of `client`; the metric columns of each, in order.
    Refused (ValueError) as `wingrock sweep` refuses them: a step or stop <= 0, a stop <= 10 s.
    `reference`: each case's loop through FMPy's methods (see `run_case`)."""
    check_grid(step, stop)
    plant, controller = _fmu(plant_fmu), _fmu(controller_fmu)
    # The archives go to every worker once; tasks refer to them.
    shared = client.scatter({"plant": plant[1], "controller": controller[1]}, broadcast=True, hash=False)
    tasks = client.map(run_case, cases, plant=(plant[0], shared["plant"]),
                       controller=(controller[0], shared["controller"]), step=step, stop=stop, reference=reference,
                       pure=False)
    results: list[dict[str, Any]] = client.gather(tasks)
    return results


def upload_package(client: Any) -> None:
    """This package, zipped, onto every worker of `client` (for a cluster without it installed)."""
    here = Path(__file__).resolve().parent
    with tempfile.TemporaryDirectory() as tmp:
        archive = Path(tmp) / "wingrock_fmu.zip"
        with zipfile.ZipFile(archive, "w") as z:
            for f in sorted(here.glob("*.py")) + [here / "py.typed"]:
                z.write(f, f"{here.name}/{f.name}")
        client.upload_file(str(archive))


def _text(v: object) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    return plain(float(v)) if isinstance(v, (int, float, np.integer, np.floating)) else str(v)


def csv_row(index: int, case: Mapping[str, Value], columns: Sequence[str], result: Mapping[str, Any]) -> str:
    """One row as `wingrock::sweep::Outcome::csv_row` writes it: the figures of a finished run, or
    the status, the failure time and the quoted reason."""
    row = [str(index), *(_text(case[c]) for c in columns)]
    if result["status"] == "ok":
        row += ["ok", *(_text(result[c]) for c in METRIC_COLUMNS[1:8]), "", ""]
    else:
        fail_time = result.get("fail_time")
        reason = str(result.get("reason", "")).replace('"', '""')
        row += [result["status"], *[""] * 7, "" if fail_time is None else _text(fail_time), f'"{reason}"']
    return ",".join(row)


def write_csv(path: str | Path, columns: Sequence[str], cases: Sequence[Case],
              results: Sequence[Mapping[str, Any]]) -> None:
    """The Rust sweep's CSV, byte for byte: case, parameters, METRIC_COLUMNS ("-" for standard output)."""
    lines = [",".join(["case", *columns, *METRIC_COLUMNS])]
    lines += [csv_row(i, case, columns, result) for i, (case, result) in enumerate(zip(cases, results))]
    text = "\n".join(lines) + "\n"
    if str(path) == "-":
        sys.stdout.write(text)
    else:
        Path(path).write_text(text)


def main(argv: Sequence[str] | None = None) -> int:
    default_dist = os.environ.get("WINGROCK_DIST", "dist")
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="Parameters: " + ", ".join(PARAMETERS))
    ap.add_argument("--grid", action="append", default=[], help="name=v1,v2,... or name=lo:hi:n[:log]")
    ap.add_argument("--random", action="append", default=[], help="name=lo:hi[:log] or name=v1,v2,...")
    ap.add_argument("--samples", type=int, default=0, help="random draws per grid point")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--set", action="append", default=[], help="fixed name=value for every case")
    ap.add_argument("--step", type=float, help="communication step (s) of cases without `step` [0.001]")
    ap.add_argument("--stop", type=float, default=20.0)
    ap.add_argument("--dist", default=default_dist,
                    help="folder of WingRockPlant.fmu and WingRockController.fmu [$WINGROCK_DIST or dist/]")
    ap.add_argument("--scheduler", help="tcp://HOST:PORT of an existing Dask cluster [a LocalCluster]")
    ap.add_argument("--workers", type=int, help="LocalCluster workers [one per core]")
    ap.add_argument("--out", default="-", help="CSV file, '-' for standard output")
    args = ap.parse_args(argv)
    # Tasks must refer to this module by its package name (not __main__) so the workers import it.
    import wingrock_fmu.sweep as mod
    from distributed import Client

    try:
        columns, cases = mod.expand([parse_setting(s) for s in args.set], [parse_axis(s) for s in args.grid],
                                    [parse_random(s) for s in args.random], args.samples, args.seed)
        if args.step is not None and "step" in columns:
            raise ValueError("step: given both as --step and as a sweep parameter")
        args.step = 1e-3 if args.step is None else args.step
        check_grid(args.step, args.stop)
    except ValueError as e:
        ap.error(str(e))
    dist = Path(args.dist)
    print(f"sweep_fmu: {len(cases)} cases", file=sys.stderr, flush=True)
    cluster = None if args.scheduler else mod.local_cluster(args.workers)
    with Client(args.scheduler or cluster) as client:  # type: ignore[no-untyped-call]
        if args.scheduler:
            upload_package(client)
        start = time.perf_counter()
        results = mod.sweep(client, dist / "WingRockPlant.fmu", dist / "WingRockController.fmu", cases,
                            args.step, args.stop)
        seconds = time.perf_counter() - start
        workers = len(client.scheduler_info()["workers"])
    if cluster is not None:
        cluster.close()
    ok = sum(r["status"] == "ok" for r in results)
    invalid = sum(r["status"] == "invalid" for r in results)
    print(f"sweep_fmu: {len(cases)} cases in {seconds:.2f} s on {workers} workers ({len(cases) / seconds:.1f} cases/s);"
          f" {ok} ran to the end, {len(cases) - ok} stopped", file=sys.stderr)
    write_csv(args.out, columns, cases, results)
    return 1 if cases and invalid == len(cases) else 0


if __name__ == "__main__":
    sys.exit(main())
