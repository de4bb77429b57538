"""One archive on its own (Co-Simulation, FMI 2.0 or 3.0): `simulate` and the command
`wingrock-fmu-simulate`, a stand-in for `fmpy simulate` that ends a run the FMU ends the same way in
both versions (FMPy 0.3.32's `FMU3Slave.doStep` raises at fmi3Discard; the package's `Slave` does not).

    from wingrock_fmu import archive, simulate
    run = simulate(archive("plant", fmi=3), start_values={"alpha": 15, "phi0": 1.8, "p0": 1.0})
    run.time, run.phi, run.status   # the runaway: status.terminated, rows kept up to it

    wingrock-fmu-simulate dist/fmi3/WingRockPlant.fmu --start-values alpha 15 phi0 1.8 p0 1.0 \\
        --stop 20 --step 1e-3 --output out.csv

At each communication point the inputs are set first, then the outputs are recorded, then the step
is taken (a row holds the outputs that answer its inputs). Exit status: 0 when the run reached its
stop time or the FMU ended it (then the rows up to there are written and standard error says
when and why), 1 when the FMU refused a call, 2 for a bad command line.
"""

from __future__ import annotations

import argparse
import csv
import sys
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from fmpy import read_model_description

from . import _fast
from ._versions import kind_of
from .cosim import nominal_times, record, step_sizes
from .units import FMUError, InputSignal, Logger, Result, Slave, StartValues, input_value, signal

__all__ = ["simulate", "main", "DEFAULT_STEP", "TIME"]

#: The communication step when neither the caller nor the archive's DefaultExperiment gives one.
DEFAULT_STEP = 1e-3
#: The time column, named as in FMPy's results and the reference material's CSVs.
TIME = "time"


class _Run:
    """One `Slave` as `record` drives it: inputs set, then outputs read, at each point."""

    def __init__(self, slave: Slave, inputs: Mapping[str, InputSignal], outputs: Sequence[str]):
        self.slave = slave
        self.inputs = [(name, int(slave.variable(name).valueReference), signal(name, s))
                       for name, s in _checked_inputs(slave, inputs).items()]
        self.selection = slave.select(outputs)

    @property
    def time(self) -> float:
        return self.slave.time

    def exchange(self) -> tuple[float, ...]:
        for name, vr, stimulus in self.inputs:
            self.slave.set_floats([vr], [input_value(name, stimulus, self.time)])
        return (self.time, *self.slave.get_floats(self.selection))

    def step(self, h: float) -> None:
        self.slave.step(h)

    def runs_fast(self) -> bool:
        """Whether `simulate` may take the fast loop (`wingrock_fmu._fast.single`): this run's
        methods and its unit's are the package's own, and the unit is a Co-Simulation one."""
        if any(getattr(type(self), n) is not getattr(_Run, n) or n in vars(self) for n in ("exchange", "step")):
            return False
        return self.slave.KIND == "co-simulation" and _fast.unit_replicated(self.slave)


def _checked_inputs(slave: Slave, inputs: Mapping[str, InputSignal]) -> Mapping[str, InputSignal]:
    """`inputs` with each name checked to be a Float input of the FMU (a KeyError lists them)."""
    free = [n for n, v in slave.variables.items() if v.causality == "input" and kind_of(v.type) == "float"]
    for name in inputs:
        if name not in free:
            raise KeyError(f"{name!r} is not an input of {slave.name}; its inputs: {', '.join(free)}")
    return inputs


def default_outputs(slave: Slave) -> list[str]:
    """The FMU's Float outputs, in the model description's order."""
    return [n for n, v in slave.variables.items() if v.causality == "output" and kind_of(v.type) == "float"]


def _experiment(archive: str, stop: float | None, step: float | None) -> tuple[float, float]:
    """(stop, step): the given ones, else the archive's DefaultExperiment, else 20 s and 1 ms."""
    experiment = read_model_description(archive).defaultExperiment
    if stop is None:
        stop = float(experiment.stopTime) if experiment and experiment.stopTime else 20.0
    if step is None:
        step = float(experiment.stepSize) if experiment and experiment.stepSize else DEFAULT_STEP
    return stop, step


def simulate(archive: str, start_values: StartValues | None = None, stop: float | None = None,
             step: float | None = None, inputs: Mapping[str, InputSignal] | None = None,
             outputs: Iterable[str] | None = None, logger: Logger | None = None, reference: bool = False) -> Result:
    """Co-simulate one archive from t = 0 to `stop` with the communication step `step` (defaults:
    the archive's DefaultExperiment). `inputs`: Float inputs by name, each a function of t or
    samples (times, values) interpolated linearly, set at every point and held over the step.
    `outputs`: the recorded variables (default: every Float output; an FMI 3.0 array gives all its
    elements). Returns a `Result` with the fields `time` (the nominal k·h) and the outputs; when
    the FMU ends the run (the plant's runaway: fmi2Discard with fmi2Terminated, or fmi3Discard
    with terminateSimulation) the rows up to the last point before it and `status.terminated`;
    a refusal raises `FMUError`. The loop calls the archive's C functions itself (as
    `ClosedLoop.run`); `reference=True` runs it through FMPy's methods instead, with the same
    rows bit for bit."""
    stop, step = _experiment(archive, stop, step)
    hs = step_sizes(step, stop)
    with Slave.load(archive, Path(archive).stem, start_values, stop_time=stop, logger=logger) as slave:
        names = [e for o in (default_outputs(slave) if outputs is None else outputs) for e in slave.elements(o)]
        run = _Run(slave, inputs or {}, names)
        if not reference and run.runs_fast():
            return _fast.single(run, [TIME, *names], hs, nominal_times(step, stop))
        return record(run, [TIME, *names], hs, nominal_times(step, stop))


# ---------------------------------------------------------------- the command


def read_inputs(path: str) -> dict[str, tuple[Any, Any]]:
    """A CSV of stimuli (first column the time, a column per input, named in the header; FMPy's
    input-file shape) as samples by input name."""
    with open(path, newline="") as f:
        table = list(csv.reader(f))
    header, rows = [h.strip().strip('"') for h in table[0]], np.array(table[1:], dtype=float)
    if rows.ndim != 2 or rows.shape[1] != len(header):
        raise ValueError(f"{path}: every row needs {len(header)} values, as the header names")
    return {name: (rows[:, 0], rows[:, i]) for i, name in enumerate(header) if i > 0}


def write_csv(path: str, run: Result) -> None:
    """The rows as CSV (header: the field names), numbers in their shortest exact form; `-`:
    standard output."""
    lines = [",".join(run.names)] + [",".join(repr(float(x)) for x in row) for row in run.rows.tolist()]
    text = "\n".join(lines) + "\n"
    if path == "-":
        sys.stdout.write(text)
    else:
        Path(path).write_text(text)


def _pairs(values: Sequence[str]) -> dict[str, str]:
    if len(values) % 2:
        raise ValueError(f"--start-values takes NAME VALUE pairs, got {len(values)} words")
    return dict(zip(values[::2], values[1::2]))


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="wingrock-fmu-simulate", description=(__doc__ or "").split("\n\n")[0],
                                 epilog="Exit status: 0 when the run reached --stop or the FMU ended it (rows "
                                        "written, a message on standard error), 1 when the FMU refused a call, "
                                        "2 for a bad command line.")
    ap.add_argument("archive", help="an .fmu (FMI 2.0 or 3.0, Co-Simulation)")
    ap.add_argument("--start-values", nargs="+", default=[], metavar="NAME VALUE", help="start values, in pairs")
    ap.add_argument("--stop", type=float, help="stop time (s) [the archive's DefaultExperiment]")
    ap.add_argument("--step", type=float, help="communication step (s) [the archive's DefaultExperiment]")
    ap.add_argument("--input-file", help="CSV of stimuli: time, then one column per input")
    ap.add_argument("--output-variables", nargs="+", help="variables to record [every output]")
    ap.add_argument("--output", default="-", help="CSV file, '-' for standard output [-]")
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    ap = parser()
    args = ap.parse_args(argv)
    try:
        start_values = _pairs(args.start_values)
        inputs = read_inputs(args.input_file) if args.input_file else {}
    except (ValueError, OSError) as e:
        ap.error(str(e))
    try:
        run = simulate(args.archive, start_values, args.stop, args.step, inputs, args.output_variables)
    except (FMUError, KeyError, TypeError, ValueError) as e:
        print(f"wingrock-fmu-simulate: {e}", file=sys.stderr)
        return 1
    write_csv(args.output, run)
    if run.status.terminated:
        print(f"wingrock-fmu-simulate: {run.status.fmu} ended the run at t = {run.status.time}: "
              f"{run.status.reason} ({len(run)} rows written)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
