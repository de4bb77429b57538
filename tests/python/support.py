"""Helpers of the FMPy suite: the paper cases, docs/model.md §4 acceptance and FMI log capture."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from wingrock_fmu import fmi2_callbacks
from wingrock_fmu._versions import for_version
from wingrock_fmu.metrics import POSITION_TOL, VELOCITY_TOL, chattering_index, rms, settling_time

#: The study scripts (python/*.py, beside the package, not part of it).
SCRIPTS = Path(__file__).resolve().parents[2] / "python"


def script(name: str) -> ModuleType:
    """The study script python/<name>.py as a module (its folder on sys.path, as when run)."""
    if str(SCRIPTS) not in sys.path:
        sys.path.append(str(SCRIPTS))
    return importlib.import_module(name)


#: The paper's six cases (docs/model.md §3): (id, alpha, phi0, p0).
CASES = [(f"alpha{a}-{size}", a, phi0, p0)
         for a in (15, 21.5, 25)
         for size, phi0, p0 in (("small", 0.2, 0.05), ("large", 1.8, 1.0))]


def memoized_cases(plant_fmu, controller_fmu):
    """run(alpha, phi0, p0, ordering="gauss-seidel"): cosimulate at 1 ms over 20 s, each case once."""
    from wingrock_fmu import cosimulate

    cache = {}

    def run(alpha, phi0, p0, ordering="gauss-seidel"):
        key = (alpha, phi0, p0, ordering)
        if key not in cache:
            cache[key] = cosimulate(plant_fmu, controller_fmu, plant={"alpha": alpha, "phi0": phi0, "p0": p0},
                                    step=1e-3, stop=20.0, ordering=ordering)
        return cache[key]

    return run


def metrics(run) -> dict:
    return {
        "position_settling": settling_time(run.t, run.e1, POSITION_TOL),
        "velocity_settling": settling_time(run.t, run.e2, VELOCITY_TOL),
        "rms_e1": rms(run.t, run.e1),
        "peak_u": float(np.max(np.abs(run.u))),
        "chattering": chattering_index(run.u),
    }


def assert_tracks(run, stop=20.0):
    """docs/model.md §4 acceptance: settling ≤ 2 s / ≤ 1 s, RMS e1 over 10–20 s ≤ 3e-3 rad, no NaN, full run."""
    for name in run.names:
        assert np.all(np.isfinite(run[name])), f"non-finite values in {name}"
    assert abs(run.t[-1] - stop) < 1e-9, f"run ended at {run.t[-1]}"
    m = metrics(run)
    assert m["position_settling"] <= 2.0, m
    assert m["velocity_settling"] <= 1.0, m
    assert m["rms_e1"] <= 3e-3, m
    return m


class LogCapture:
    """FMI logger collecting (instance, status, category, message)."""

    def __init__(self):
        self.records = []
        self.callbacks = fmi2_callbacks(self)

    def __call__(self, instance, status, category, message):
        self.records.append((instance, status, category, message))

    def log_message(self, name):
        """An FMI 3.0 logMessage callback into this capture for the instance `name`."""
        def log(_environment, status, category, message):
            self(name, status, (category or b"").decode(), (message or b"").decode())
        return log

    def clear(self):
        self.records.clear()

    def messages(self, min_status=0):
        return [m for _, s, _, m in self.records if s >= min_status]

    def errors(self):
        return self.messages(min_status=3)


def instantiate(unzipdir, md, log: LogCapture, guid=None, name=None, call_logger=None) -> FMU2Slave:
    """A low-level instance (state Instantiated) logging into `log` (FMI calls into `call_logger`)."""
    fmu = FMU2Slave(guid=md.guid if guid is None else guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName=name or md.coSimulation.modelIdentifier, fmiCallLogger=call_logger)
    fmu.instantiate(callbacks=log.callbacks, loggingOn=False)
    return fmu


def instantiate3(unzipdir, md, log: LogCapture, token=None, name=None) -> FMU3Slave:
    """A low-level FMI 3.0 Co-Simulation instance (state Instantiated) logging into `log`."""
    name = name or md.coSimulation.modelIdentifier
    fmu = FMU3Slave(guid=md.guid if token is None else token, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate(logMessage=log.log_message(name))
    return fmu


def vr(md, name) -> int:
    return next(v.valueReference for v in md.modelVariables if v.name == name)


def initialize(fmu, start: dict | None = None, md=None):
    """setupExperiment(0) + start values (Real by name; needs md) + init mode in and out."""
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in (start or {}).items():
        fmu.setReal([vr(md, name)], [float(value)])
    fmu.exitInitializationMode()


class Calls:
    """Low-level calls on FMU2Slave or FMU3Slave instances of one FMI version, for tests that hold
    for both (`make`: the `raw`/`raw3` factory, `unzipped`: its archives)."""

    #: The word the instantiation refusal names.
    TOKEN = {"2.0": "GUID", "3.0": "instantiationToken"}

    def __init__(self, version, make, unzipped):
        self.version, self.make, self.unzipped = version, make, unzipped
        self.api = for_version(version)

    def md(self, key):
        return self.unzipped[key][1]

    def enter(self, fmu, start_time=0.0):
        """The experiment and initialization mode (fmi2SetupExperiment + fmi2EnterInitializationMode,
        or fmi3EnterInitializationMode)."""
        self.api.enter_initialization(fmu, None, start_time, None)

    def ready(self, key, start=None, name=None):
        """A new instance initialized with the Float start values `start` (by name, set in
        initialization mode)."""
        fmu, md = self.make(key, name=name), self.md(key)
        self.enter(fmu)
        for n, value in (start or {}).items():
            self.set(fmu, [vr(md, n)], [float(value)])
        fmu.exitInitializationMode()
        return fmu, md

    def get(self, fmu, vrs, type_name=None, n_values=None):
        return self.api.get(fmu, type_name or self.api.FLOAT, vrs, n_values or len(vrs))

    def set(self, fmu, vrs, values, type_name=None):
        self.api.set(fmu, type_name or self.api.FLOAT, vrs, values)


def refused(log, call, *words):
    """`call()` raises FMICallException with status Error and logs an error naming `words`."""
    import pytest
    from fmpy.fmi1 import FMICallException

    log.clear()
    with pytest.raises(FMICallException) as err:
        call()
    assert err.value.status == 3, err.value
    msgs = " | ".join(log.errors())
    assert msgs, "no error was logged"
    for w in words:
        assert w in msgs, (w, msgs)
    return msgs


def step_works(calls, fmu, md, t=0.0, h=1e-3, outputs=("phi", "p")):
    """A step from `t` over `h` succeeds and the `outputs` the FMU has are finite."""
    import math

    fmu.doStep(t, h)
    values = calls.get(fmu, [vr(md, n) for n in outputs if any(v.name == n for v in md.modelVariables)])
    assert all(math.isfinite(v) for v in values), values
