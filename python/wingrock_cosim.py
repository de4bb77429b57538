"""Co-simulate WingRockPlant.fmu and WingRockController.fmu with FMPy's FMU2Slave API.

    from wingrock_cosim import cosimulate
    run = cosimulate("dist/WingRockPlant.fmu", "dist/WingRockController.fmu",
                     plant={"alpha": 25, "phi0": 1.8, "p0": 1.0},
                     controller={"algorithm": "mfsmc"}, step=1e-3, stop=20.0)
    run["t"], run["phi"], run["u"], run["e1"], ...

Wiring (SPEC §5): plant.phi -> controller.phi, plant.p -> controller.p, controller.u -> plant.u.
"""

from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass, field

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

#: Columns of a run, the same as the Rust CLI's CSV.
COLUMNS = ("t", "phi", "p", "u", "e1", "e2", "s", "f", "f_hat")


@dataclass
class Slave:
    """One instantiated FMU with name-based access."""

    fmu: FMU2Slave
    variables: dict
    enumerations: dict
    unzipdir: str
    time: float = 0.0
    _vr_cache: dict = field(default_factory=dict)

    @classmethod
    def load(cls, path: str, instance_name: str, start_values: dict | None = None,
             start_time: float = 0.0, stop_time: float | None = None) -> "Slave":
        md = read_model_description(path)
        unzipdir = extract(path, unzipdir=tempfile.mkdtemp(prefix=instance_name + "-"))
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance_name)
        fmu.instantiate()
        enumerations = {t.name: {i.name: int(i.value) for i in t.items} for t in md.typeDefinitions}
        slave = cls(fmu, {v.name: v for v in md.modelVariables}, enumerations, unzipdir, start_time)
        fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        slave.set(**(start_values or {}))
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        return slave

    def _vr(self, name: str):
        v = self.variables[name]
        return v.valueReference, v.type

    def set(self, **values):
        """Set variables by name; enumeration items may be given by name."""
        for name, value in values.items():
            var = self.variables.get(name)
            if var is None:
                raise KeyError(f"{name!r} is not a variable of this FMU")
            vr = var.valueReference
            if var.type == "Real":
                self.fmu.setReal([vr], [float(value)])
            elif var.type == "Boolean":
                self.fmu.setBoolean([vr], [bool(value)])
            elif var.type == "Enumeration":
                items = self.enumerations[var.declaredType.name]
                self.fmu.setInteger([vr], [items[value] if isinstance(value, str) else int(value)])
            else:
                self.fmu.setInteger([vr], [int(value)])

    def real_vrs(self, names) -> list:
        return [self.variables[n].valueReference for n in names]

    def step(self, h: float):
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.unzipdir, ignore_errors=True)


def step_sizes(step, stop: float) -> np.ndarray:
    """Communication steps: a constant `step` (last one shortened to end at `stop`) or a given sequence."""
    if np.ndim(step):
        return np.asarray(step, dtype=float)
    n = int(np.ceil(stop / step - 1e-9))
    times = np.minimum(np.arange(n + 1) * step, stop)
    return np.diff(times)


def cosimulate(plant_fmu: str, controller_fmu: str, plant: dict | None = None, controller: dict | None = None,
               step=1e-3, stop: float = 20.0, ordering: str = "gauss-seidel", extra=()) -> np.ndarray:
    """Run the closed loop; returns a structured array with COLUMNS (+ `extra` controller outputs).

    ordering="gauss-seidel": plant outputs -> controller inputs, then u is read at the same point.
    ordering="jacobi": all outputs are read first, then all inputs are set, then all FMUs step.
    """
    if ordering not in ("gauss-seidel", "jacobi"):
        raise ValueError(f"unknown ordering {ordering!r}")
    hs = step_sizes(step, stop)
    p = Slave.load(plant_fmu, "plant", plant)
    c = Slave.load(controller_fmu, "controller", controller)
    try:
        p_out = p.real_vrs(["phi", "p", "f"])
        c_in = c.real_vrs(["phi", "p"])
        c_out = c.real_vrs(["u", "e1", "e2", "s", "f_hat", *extra])
        p_u = p.real_vrs(["u"])
        rows = np.empty((len(hs) + 1, len(COLUMNS) + len(extra)))
        t = 0.0
        for k in range(len(hs) + 1):
            phi, rate, f = p.fmu.getReal(p_out)
            if ordering == "gauss-seidel":
                c.fmu.setReal(c_in, [phi, rate])
                u, e1, e2, s, f_hat, *more = c.fmu.getReal(c_out)
            else:
                u, e1, e2, s, f_hat, *more = c.fmu.getReal(c_out)
                c.fmu.setReal(c_in, [phi, rate])
            p.fmu.setReal(p_u, [u])
            rows[k] = (t, phi, rate, u, e1, e2, s, f, f_hat, *more)
            if k == len(hs):
                break
            c.step(hs[k])
            p.step(hs[k])
            t += hs[k]
    finally:
        p.close()
        c.close()
    return np.rec.fromarrays(rows.T, names=list(COLUMNS) + [x.replace("[", "_").replace("]", "").replace(",", "_") for x in extra])
