"""Co-simulate WingRockPlant.fmu and WingRockController.fmu with FMPy.

    from wingrock_fmu import cosimulate
    run = cosimulate("dist/WingRockPlant.fmu", "dist/WingRockController.fmu",
                     plant={"alpha": 25, "phi0": 1.8, "p0": 1.0},
                     controller={"algorithm": "mfsmc"}, step=1e-3, stop=20.0)
    run.t, run.phi, run.u, run.e1, ...; run.status.terminated, run.status.time, run.status.reason

Wiring (docs/model.md §5.3): plant.phi -> controller.phi, plant.p -> controller.p, controller.u -> plant.u.

With an actuator archive between them (docs/model.md §9.5: `actuator_fmu=`, its start values
`actuator={"tau": 0.05}`) controller.u -> actuator.u_cmd and actuator.u -> plant.u; the run's `u`
stays the commanded one and the applied one is the column `u_applied`:

    run = cosimulate(archive("plant"), archive("controller"), actuator_fmu=archive("actuator"),
                     actuator={"tau": 0.05}, plant={"alpha": 25, "phi0": 0.2, "p0": 0.05})
    run.u, run.u_applied

For step-by-step control (interleaving loops, FMU state) use `ClosedLoop`; `fmi2_callbacks(logger)`
captures the FMUs' log messages instead of printing them.

FMI 2.0 and FMI 3.0 archives both work (by the archive's fmiVersion, one may be mixed with the
other); in FMI 3.0 an array's elements are named as in FMI 2.0 (`theta[1]`, `c[1,2]`).

`plant_interface="model-exchange"` integrates the plant's Model Exchange interface with FMPy's
CVode between communication points (u held) instead of stepping its Co-Simulation interface.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, Protocol, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from . import _fast
from .units import (
    ACTUATOR_MODEL,
    COLUMNS,
    FloatArray,
    fmi2_callbacks,
    input_value,
    InputSignal,
    Interface,
    INTERFACES,
    Logger,
    MeController,
    MePlant,
    MODELS,
    Ordering,
    ORDERINGS,
    Result,
    signal,
    Slave,
    StartValues,
    Status,
    Terminated,
    to_records,
    U_APPLIED,
)


# ---------------------------------------------------------------- the closed loop

def step_sizes(step: float | ArrayLike, stop: float) -> FloatArray:
    """Communication steps: a given sequence, or `step` repeated up to `stop` (the last one
    shortened only when `step` does not divide `stop`), the clock of `wingrock::sim::Grid`."""
    if np.ndim(step):
        given: FloatArray = np.asarray(step, dtype=float)
        if given.ndim != 1 or given.size == 0:
            raise ValueError(f"step: give a step or a non-empty 1-D sequence of steps (got shape {given.shape})")
        bad = np.flatnonzero(~(np.isfinite(given) & (given > 0)))
        if bad.size:
            raise ValueError(f"step[{bad[0]}] = {given[bad[0]]}: every step must be finite and > 0")
        return given
    h = float(step)  # type: ignore[arg-type]
    if not h > 0 or not stop > 0:
        raise ValueError(f"step and stop must be > 0 (got step={step!r}, stop={stop})")
    n = int(np.ceil(stop / h - 1e-9))
    hs = np.full(n, h)
    t_last = 0.0  # the master's clock before the last step, accumulated t += h like the loop
    for x in hs[:-1]:
        t_last += x
    if stop - t_last < h * (1 - 1e-6):
        hs[-1] = stop - t_last
    return hs


def _decimal(h: float) -> tuple[int, int] | None:
    """(m, d) with h the double nearest m·10^−d, for a step with a short decimal form (1e-3: (1, 3))."""
    import decimal

    sign, digits, exp = decimal.Decimal(repr(h)).as_tuple()
    if sign or not isinstance(exp, int):
        return None
    m, d = int("".join(map(str, digits))), -exp
    if d < 0:
        m, d = m * 10 ** (-d), 0
    return (m, d) if m < 1 << 53 and d <= 22 and m / 10 ** d == h else None


def nominal_times(step: float, stop: float) -> FloatArray:
    """The nominal time k·h of each communication point of `step_sizes(step, stop)` (the double
    nearest the decimal k·h when h has a short decimal form, so 1 ms gives 0.009, not
    0.009000000000000001), `stop` at the last one: the time column of `wingrock::sim::Grid::time`.
    The FMUs still run on the master's clock t += h, which differs by its rounding only."""
    n = len(step_sizes(step, stop))
    h = float(step)
    dec = _decimal(h)
    ks = range(n)
    times = [float(k * dec[0]) / float(10 ** dec[1]) if dec and k * dec[0] < 1 << 53 else k * h for k in ks]
    return np.array([*times, float(stop)])


def _field(name: str) -> str:
    return name.replace("[", "_").replace("]", "").replace(",", "_")


#: Inputs the loop wires itself (not settable through `inputs=`).
WIRED = {"plant": ("u",), "controller": ("phi", "p"), "actuator": ("u_cmd",)}

#: The FMU states of a loop at one point: (time, plant state, controller state[, actuator state]).
LoopState: TypeAlias = "tuple[float, tuple[float, Any], tuple[float, Any]] | " \
                       "tuple[float, tuple[float, Any], tuple[float, Any], tuple[float, Any]]"
#: A loop's serialized states: (time, plant bytes, controller bytes[, actuator bytes]).
SavedLoop: TypeAlias = "tuple[float, bytes, bytes] | tuple[float, bytes, bytes, bytes]"


class ClosedLoop:
    """Plant and controller wired as in docs/model.md §5.3, advanced one communication step at a time.

        with ClosedLoop(plant_fmu, controller_fmu, plant={...}, controller={...}) as loop:
            row = loop.exchange()   # values at loop.time (COLUMNS + extra)
            loop.step(1e-3)         # both FMUs from loop.time to loop.time + h
            run = loop.run(steps)   # or a whole run: a Result

    `inputs`: per-step inputs of either FMU by variable name (`"d_ext"`, `"phi_ref"`, or
    `"plant.d_ext"`), each a function of t or (times, values), set at every communication point.
    `step`: the communication step, used as the ME controller's default `sample_period`.

    `actuator_fmu`: WingRockActuator.fmu (FMI 2.0 or 3.0, Co-Simulation) between controller and
    plant (docs/model.md §9.5), with its start values `actuator` (e.g. {"tau": 0.05}): the
    controller's u is the actuator's `u_cmd`, the actuator's `u` the plant's u. The rows then hold
    COLUMNS (`u` the command), `u_applied` (the actuator's output at the point, what the plant
    holds over the step), then the extras; `unzipdirs` and `names` may give a third item, the
    actuator's (its instance is named "actuator" by default).
    """

    def __init__(self, plant_fmu: str | None, controller_fmu: str | None,
                 plant: StartValues | None = None,
                 controller: StartValues | None = None, ordering: Ordering = "gauss-seidel",
                 extra: Iterable[str] = (), logger: Logger | None = None,
                 unzipdirs: tuple[str, str] | tuple[str, str, str] | None = None,
                 names: tuple[str, str] | tuple[str, str, str] = ("plant", "controller"),
                 plant_interface: Interface = "co-simulation", relative_tolerance: float = 1e-10,
                 controller_interface: Interface = "co-simulation",
                 inputs: Mapping[str, InputSignal] | None = None, step: float | None = None,
                 actuator_fmu: str | None = None, actuator: StartValues | None = None):
        if ordering not in ORDERINGS:
            raise ValueError(f"unknown ordering {ordering!r} (expected {' or '.join(ORDERINGS)})")
        for name, interface in (("plant", plant_interface), ("controller", controller_interface)):
            if interface not in INTERFACES:
                raise ValueError(f"unknown {name}_interface {interface!r} (expected {' or '.join(INTERFACES)})")
        if controller_interface == "model-exchange" and ordering != "gauss-seidel":
            raise ValueError("the ME controller samples at its events: use ordering='gauss-seidel'")
        adir = unzipdirs[2] if unzipdirs is not None and len(unzipdirs) > 2 else None
        if actuator is not None and actuator_fmu is None and adir is None:
            raise ValueError("actuator start values given without the actuator's archive (actuator_fmu)")
        controller = dict(controller or {})
        if controller_interface == "model-exchange" and "sample_period" not in controller and step is not None:
            controller["sample_period"] = step
        self.ordering: Ordering = ordering
        pdir, cdir = unzipdirs[:2] if unzipdirs is not None else (None, None)
        self.plant: Slave
        self.controller: Slave
        #: The actuator between controller and plant, or None (the two-FMU loop).
        self.actuator: Slave | None = None
        if plant_interface == "model-exchange":
            self.plant = MePlant.load(plant_fmu, names[0], plant, logger=logger, unzipdir=pdir, model=MODELS[0],
                                      relative_tolerance=relative_tolerance)
        else:
            self.plant = Slave.load(plant_fmu, names[0], plant, logger=logger, unzipdir=pdir, model=MODELS[0])
        try:
            kind = MeController if controller_interface == "model-exchange" else Slave
            self.controller = kind.load(controller_fmu, names[1], controller, logger=logger, unzipdir=cdir,
                                        model=MODELS[1])
        except BaseException:
            self.plant.close()
            raise
        try:
            if actuator_fmu is not None or adir is not None:
                self.actuator = Slave.load(actuator_fmu, names[2] if len(names) > 2 else "actuator", actuator,
                                           logger=logger, unzipdir=adir, model=ACTUATOR_MODEL)
        except BaseException:
            self.close()
            raise
        try:
            self.inputs = self._resolve_inputs(inputs or {})
            # an FMI 3.0 array as extra: all its elements, named as in FMI 2.0 (c[1,1], ...)
            self.extra = tuple(e for x in extra for e in self.controller.elements(x))
            applied = [U_APPLIED] if self.actuator is not None else []
            self.names = list(COLUMNS) + applied + [_field(x) for x in self.extra]
            self._p_out = self.plant.select(["phi", "p", "f"])
            self._c_in = self.controller.real_vrs(["phi", "p"])
            self._c_out = self.controller.select(["u", "e1", "e2", "s", "f_hat", *self.extra])
            self._p_u = self.plant.real_vrs(["u"])
            if self.actuator is not None:
                self._a_in = self.actuator.real_vrs(["u_cmd"])
                self._a_out = self.actuator.select(["u"])
        except BaseException:
            self.close()
            raise
        self.time = 0.0

    def units(self) -> list[tuple[str, Slave]]:
        """(role, FMU) of each unit of the loop: plant, controller[, actuator]."""
        out = [("plant", self.plant), ("controller", self.controller)]
        return out + ([("actuator", self.actuator)] if self.actuator is not None else [])

    def _resolve_inputs(self, inputs: Mapping[str, InputSignal]) -> list[tuple[Slave, int, Callable[[float], float]]]:
        """(FMU, value reference, signal) of each input, found by name in the plant, then the
        controller (then the actuator)."""
        out = []
        units = self.units()
        for key, given in inputs.items():
            owner, _, name = key.rpartition(".")
            candidates = [(label, s) for label, s in units if owner in ("", label)]
            found = None
            for label, slave in candidates:
                var = slave.variables.get(name) or slave.variables.get(name.replace("-", "_"))
                if var is not None and var.causality == "input":
                    if var.name in WIRED[label]:
                        raise ValueError(f"input {key}: {label}.{var.name} is wired by the loop")
                    found = (slave, int(var.valueReference), signal(key, given))
                    break
            if found is None:
                free = [f"{label}.{v.name}" for label, s in units
                        for v in s.variables.values() if v.causality == "input" and v.name not in WIRED[label]]
                raise KeyError(f"{key!r} is not an input of the FMUs; inputs: {', '.join(free)}")
            out.append(found)
        return out

    def _apply_inputs(self) -> None:
        for slave, vr, stimulus in self.inputs:
            slave.set_floats([vr], [input_value(f"{slave.name} vr {vr}", stimulus, self.time)])

    def exchange(self) -> tuple[float, ...]:
        """Move values along the wires at the current point; returns (t, phi, p, u, ..., *extra)
        (with the actuator: (t, phi, p, u, ..., f_hat, u_applied, *extra)).

        Gauss-Seidel: the per-step inputs, plant outputs -> controller inputs, then u is read
        (with the actuator: u -> its u_cmd, then its u is read).
        Jacobi: all outputs are read first (u from the inputs of the previous point), then all
        inputs are set.
        The plant's u is set last: the controller's u, or the actuator's.
        """
        p, c, a = self.plant, self.controller, self.actuator
        if self.ordering == "gauss-seidel":
            self._apply_inputs()
            phi, rate, f = p.get_floats(self._p_out)
            c.set_floats(self._c_in, [phi, rate])
            c.sample()
            u, e1, e2, s, f_hat, *more = c.get_floats(self._c_out)
            if a is not None:
                a.set_floats(self._a_in, [u])
                (applied,) = a.get_floats(self._a_out)
        else:
            phi, rate, f = p.get_floats(self._p_out)
            u, e1, e2, s, f_hat, *more = c.get_floats(self._c_out)
            if a is not None:
                (applied,) = a.get_floats(self._a_out)
            c.set_floats(self._c_in, [phi, rate])
            if a is not None:
                a.set_floats(self._a_in, [u])
            self._apply_inputs()
        if a is None:
            p.set_floats(self._p_u, [u])
            return (self.time, phi, rate, u, e1, e2, s, f, f_hat, *more)
        p.set_floats(self._p_u, [applied])
        return (self.time, phi, rate, u, e1, e2, s, f, f_hat, applied, *more)

    def step(self, h: float) -> None:
        """Every FMU over h: controller, actuator, plant (`Terminated` if one ends the simulation)."""
        self.controller.step(h)
        if self.actuator is not None:
            self.actuator.step(h)
        self.plant.step(h)
        self.time += h

    def get_state(self) -> LoopState:
        """Every FMU's state (in memory) at the current point: (time, plant, controller[, actuator])."""
        if self.actuator is None:
            return self.time, self.plant.get_state(), self.controller.get_state()
        return self.time, self.plant.get_state(), self.controller.get_state(), self.actuator.get_state()

    def set_state(self, state: LoopState) -> None:
        self._check_units(len(state) - 1)
        self.time = state[0]
        for (_, unit), unit_state in zip(self.units(), state[1:]):
            unit.set_state(unit_state)

    def free_state(self, state: LoopState) -> None:
        for (_, unit), (_, fmu_state) in zip(self.units(), state[1:]):
            unit.free_state(fmu_state)

    def serialize(self) -> SavedLoop:
        """(time, plant bytes, controller bytes[, actuator bytes])."""
        if self.actuator is None:
            return self.time, self.plant.serialize()[1], self.controller.serialize()[1]
        return self.time, self.plant.serialize()[1], self.controller.serialize()[1], self.actuator.serialize()[1]

    def deserialize(self, saved: SavedLoop) -> None:
        self._check_units(len(saved) - 1)
        time = saved[0]
        for (_, unit), blob in zip(self.units(), saved[1:]):
            unit.deserialize((time, blob))
        self.time = time

    def _check_units(self, n: int) -> None:
        if n != len(self.units()):
            raise ValueError(f"a state of {n} FMUs, but this loop has {len(self.units())}")

    def run(self, steps: ArrayLike, times: ArrayLike | None = None, reference: bool = False) -> Result:
        """Exchange, step over each h of `steps`, exchange at the end; one row per point, its `t`
        from `times` (one per point, e.g. `nominal_times`) if given, else the master's clock. If an
        FMU ends the simulation (`Terminated`), the rows up to the last point before it and a
        status saying when and why; any other refusal raises.

        The run calls the FMUs' C functions itself (`wingrock_fmu._fast`: value references and
        buffers made once, each row written by the FMUs into a preallocated array, every status
        checked). `reference=True` runs `exchange` and `step` instead, through FMPy's methods: the
        same FMI calls in the same order, the same rows bit for bit, the same messages, exceptions
        and status, about twice the time. A loop whose `exchange`, `step` or units' methods were
        replaced (a subclass, a patched instance) runs that way too."""
        hs, stamps = _checked(steps, times)
        if not reference and self.runs_fast():
            return _fast.closed_loop(self, hs, stamps)
        return record(self, self.names, hs, stamps)

    def runs_fast(self) -> bool:
        """Whether `run` takes the fast loop: it does exactly what `exchange` and `step` do, for
        the loop's and its units' methods are the package's own (not a subclass's or a patched
        instance's), the FMUs FMPy's instances without an FMI call logger, and the wired values
        laid out as the package selects them (`wingrock_fmu._fast.replicates`)."""
        if any(getattr(type(self), n) is not m or n in vars(self) for n, m in _FAST_STANDS_IN_FOR.items()):
            return False
        return _fast.replicates(self)

    def close(self) -> None:
        try:
            if self.actuator is not None:
                self.actuator.close()
        finally:
            try:
                self.controller.close()
            finally:
                self.plant.close()

    def __enter__(self) -> ClosedLoop:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


#: The methods of `ClosedLoop` the fast loop stands in for, as defined above (a loop whose
#: methods were replaced since goes the reference way).
_FAST_STANDS_IN_FOR = {name: getattr(ClosedLoop, name) for name in ("exchange", "step", "_apply_inputs")}


class Steppable(Protocol):
    """What `record` drives: a clock, the values at the current point, one step."""

    @property
    def time(self) -> float: ...

    def exchange(self) -> tuple[float, ...]: ...

    def step(self, h: float) -> None: ...


def record(unit: Steppable, names: Sequence[str], steps: ArrayLike, times: ArrayLike | None = None) -> Result:
    """`unit.exchange()` at each point and `unit.step(h)` over each h of `steps` (fields `names`;
    `t` from `times` if given). A `Terminated` step ends the run: the rows up to the last point
    before it, and a status saying when and why; any other refusal raises."""
    hs, stamps = _checked(steps, times)
    rows = np.empty((len(hs) + 1, len(names)))
    n = 0
    status = Status(False, unit.time)
    try:
        for h in hs:
            rows[n] = unit.exchange()
            n += 1
            unit.step(float(h))
        rows[n] = unit.exchange()
        n += 1
        status = Status(False, unit.time)
    except Terminated as stop:
        status = Status(True, stop.time, stop.reason, stop.fmu)
    if stamps is not None:
        rows[:n, 0] = stamps[:n]
    return Result(to_records(rows[:n], names), status)


def _checked(steps: ArrayLike, times: ArrayLike | None) -> tuple[FloatArray, FloatArray | None]:
    """`steps` and `times` as float arrays, `times` checked to give one value per point."""
    hs: FloatArray = np.asarray(steps, dtype=float)
    stamps: FloatArray | None = None if times is None else np.asarray(times, dtype=float)
    if stamps is not None and stamps.shape != (len(hs) + 1,):
        raise ValueError(f"times: {len(hs) + 1} values expected (one per point), got {stamps.shape}")
    return hs, stamps


def _uniform_step(step: float | ArrayLike) -> float | None:
    hs = np.atleast_1d(np.asarray(step, dtype=float))
    return float(hs[0]) if hs.size and np.all(hs == hs[0]) else None


def cosimulate(plant_fmu: str, controller_fmu: str, plant: StartValues | None = None,
               controller: StartValues | None = None, step: float | ArrayLike = 1e-3,
               stop: float = 20.0, ordering: Ordering = "gauss-seidel", extra: Iterable[str] = (),
               logger: Logger | None = None, plant_interface: Interface = "co-simulation",
               relative_tolerance: float = 1e-10, controller_interface: Interface = "co-simulation",
               inputs: Mapping[str, InputSignal] | None = None, reference: bool = False,
               actuator_fmu: str | None = None, actuator: StartValues | None = None) -> Result:
    """Run the closed loop; returns a `Result` (fields COLUMNS + the `extra` controller outputs,
    and the `status`: a run the plant ends, e.g. at a runaway, keeps its rows up to there). The
    `t` column holds the nominal times k·h (`nominal_times`) of a scalar step.

    step: the communication step, or a sequence of steps (then `stop` is ignored).
    ordering="gauss-seidel": plant outputs -> controller inputs, then u is read at the same point.
    ordering="jacobi": all outputs are read first, then all inputs are set, then all FMUs step.
    plant_interface="model-exchange": the plant's ME interface, integrated by FMPy's CVode with
    `relative_tolerance` (absolute tolerance: that times the states' nominals) between the points.
    controller_interface="model-exchange": the controller's sampled ME interface, one time event
    per point (Gauss–Seidel only; its `sample_period` defaults to `step`).
    With both in ME the whole loop is Model Exchange, as in a tool that integrates everything.
    inputs: per-step inputs by name, e.g. {"d_ext": lambda t: 0.5 * (t > 5)} (see `ClosedLoop`).
    reference=True: the loop through FMPy's per-call methods, the reference of the default fast
    loop (the same rows bit for bit; see `ClosedLoop.run`).
    actuator_fmu: WingRockActuator.fmu between controller and plant, with its start values
    `actuator` (docs/model.md §9.5; see `ClosedLoop`): `u` is the command, `u_applied` the
    actuator's output that the plant receives.
    """
    with ClosedLoop(plant_fmu, controller_fmu, plant, controller, ordering, extra, logger,
                    plant_interface=plant_interface, relative_tolerance=relative_tolerance,
                    controller_interface=controller_interface, inputs=inputs,
                    step=_uniform_step(step), actuator_fmu=actuator_fmu, actuator=actuator) as loop:
        times = None if np.ndim(step) else nominal_times(float(step), stop)  # type: ignore[arg-type]
        return loop.run(step_sizes(step, stop), times, reference=reference)
