"""The package's run loops on the FMUs' C functions: `ClosedLoop.run` and `simulate` by default.

FMPy still loads each archive (extraction, the shared library, instantiation with the package's
callbacks, the model description) and the package's `Slave` still initializes it; only the loop
is done here. Per run: the value references become C arrays once, every argument a ctypes object
made once (`_Unit`), and FMPy's loaded entry points (`fmu.dll.fmi2GetReal`, ...) are called
without argument conversion (`_fmpy.entry_point`). The FMUs write their outputs straight into a
preallocated float64 array, one row per point in the order of the get calls; the inputs they read
(φ, p for the controller; u for the plant, or with the actuator its u_cmd and the plant's u) are
taken from the same row, so no Python float is made for a wired value. The columns are put in
the package's order at the end (an exact copy).

What stays as in the reference (`ClosedLoop.exchange` and `step` through FMPy's methods, run by
`record`, and `reference=True`): the FMI calls and their order, hence the rows bit for bit and the
FMUs' log messages; every status above fmi2Warning ends the run as FMPy's check does, raised by
`Slave.refused` / `Slave.refused_step` as the package's methods raise it (`FMUError` with the FMU's
reason, `Terminated` for a discarded step that ended the simulation, the truncated rows and the
`Status`); the clocks (`loop.time`, each unit's `time`) are left as the reference leaves them,
also after an exception. Model Exchange units are stepped (and the ME controller sampled) by their
own methods, which integrate with FMPy's CVode; only their get and set calls are done here.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from ctypes import Array, c_bool, c_double, c_int, c_size_t, c_uint, c_void_p, pointer
from typing import Any, Protocol

import numpy as np
from fmpy.fmi2 import FMU2Model, FMU2Slave
from fmpy.fmi3 import FMU3Model, FMU3Slave

from . import _fmpy
from .units import FloatArray, Ordering, Result, Selection, Slave, Status, Terminated, input_value, to_records

#: A per-step input as a loop or a run resolves it: (FMU, value reference, signal).
Stimulus = tuple[Slave, int, Callable[[float], float]]


class Loop(Protocol):
    """What `closed_loop` reads of a `wingrock_fmu.cosim.ClosedLoop` (whose `runs_fast` says when
    it may stand in for the loop's own methods) and leaves set: the clock."""

    time: float
    plant: Slave
    controller: Slave
    actuator: Slave | None
    names: list[str]
    ordering: Ordering
    inputs: list[Stimulus]
    _p_out: Selection
    _c_in: list[int]
    _c_out: Selection
    _p_u: list[int]
    _a_in: list[int]
    _a_out: Selection


class Run(Protocol):
    """What `single` reads of one archive's run (`wingrock_fmu.single`): its FMU, the outputs'
    get call and the inputs by (name, value reference, signal)."""

    slave: Slave
    selection: Selection
    inputs: list[tuple[str, int, Callable[[float], float]]]

#: FMPy's classes the package instantiates, and the methods of each the reference loop calls (a
#: run whose FMPy methods were replaced since this module was imported goes the reference way).
_FMPY_METHODS = {cls: {name: getattr(cls, name) for name in names} for cls, names in (
    (FMU2Slave, ("getReal", "setReal", "doStep", "fmi2GetReal", "fmi2SetReal", "fmi2DoStep")),
    (FMU2Model, ("getReal", "setReal", "fmi2GetReal", "fmi2SetReal")),
    (FMU3Slave, ("getFloat64", "setFloat64", "fmi3GetFloat64", "fmi3SetFloat64", "fmi3DoStep")),
    (FMU3Model, ("getFloat64", "setFloat64", "fmi3GetFloat64", "fmi3SetFloat64")))}
#: The package's methods of one FMU this module stands in for.
_SLAVE_METHODS = {name: getattr(Slave, name) for name in ("get_floats", "set_floats", "step")}
_SAMPLE = Slave.sample  # a Co-Simulation unit's sample(): nothing to do

_FLOAT = 8  # bytes of a float64


def unit_replicated(slave: Slave) -> bool:
    """Whether the fast loop does for `slave` exactly what its methods do."""
    fmu = slave.fmu
    methods = _FMPY_METHODS.get(type(fmu))
    if methods is None or getattr(fmu, "fmiCallLogger", None) is not None or getattr(fmu, "component", None) is None:
        return False
    if any(getattr(type(fmu), n) is not m or n in vars(fmu) for n, m in methods.items()):
        return False
    own = vars(slave)
    if any(n in own for n in ("get_floats", "set_floats", "step", "sample", "refused", "refused_step")):
        return False
    cls = type(slave)
    if cls.get_floats is not _SLAVE_METHODS["get_floats"] or cls.set_floats is not _SLAVE_METHODS["set_floats"]:
        return False
    # A Co-Simulation unit's step is done here; other units step (and sample) by their own methods.
    return slave.KIND != "co-simulation" or cls.step is _SLAVE_METHODS["step"]


def replicates(loop: Loop) -> bool:
    """Whether `closed_loop` does exactly what `loop`'s units and wiring do: the units' methods
    are the package's own (not a subclass's or a patched instance's), the FMUs FMPy's instances
    without an FMI call logger, and the wired values laid out as the package selects them. (The
    loop's own methods are for `ClosedLoop.runs_fast` to check.)"""
    p_out, c_out = loop._p_out, loop._c_out
    laid_out = (list(p_out.picks or range(p_out.n_values))[:3] == [0, 1, 2] and len(loop._c_in) == 2
                and len(loop._p_u) == 1 and (c_out.picks or [0])[0] == 0)
    a = loop.actuator
    if a is not None:
        a_out = loop._a_out
        laid_out = (laid_out and len(loop._a_in) == 1 and a_out.n_values == 1 and (a_out.picks or [0]) == [0]
                    and a.KIND == "co-simulation" and unit_replicated(a))
    return laid_out and unit_replicated(loop.plant) and unit_replicated(loop.controller)


class _Unit:
    """One FMU's C entry points and the ctypes arguments of its calls, made once per run."""

    def __init__(self, slave: Slave):
        self.slave = slave
        fmu, api = slave.fmu, slave.api
        self.fmi3 = api.version == "3.0"
        self.get_function, self.set_function, self.step_function = api.GET, api.SET, api.DO_STEP
        self.get = _fmpy.entry_point(fmu, api.GET)
        self.set = _fmpy.entry_point(fmu, api.SET)
        self.co_simulation = slave.KIND == "co-simulation"
        self.instance = c_void_p(fmu.component)
        # DoStep's arguments: the unit's clock and the step (set before each call), then FMI 3.0's
        # outputs (terminateSimulation and lastSuccessfulTime reset before each call, as FMPy's
        # fresh ones are).
        self.time, self.h = c_double(), c_double()
        self.terminate, self.last = c_bool(), c_double()
        if self.co_simulation:
            self.do_step = _fmpy.entry_point(fmu, api.DO_STEP)
            if self.fmi3:
                self.step_args: tuple[Any, ...] = (self.instance, self.time, self.h, c_bool(True), pointer(c_bool()),
                                                   pointer(self.terminate), pointer(c_bool()), pointer(self.last))
            else:
                self.step_args = (self.instance, self.time, self.h, c_int(1))  # noSetFMUStatePriorToCurrentPoint

    def _args(self, vrs: Sequence[int], n_values: int, values: Any) -> tuple[Any, ...]:
        refs: Array[c_uint] = (c_uint * len(vrs))(*vrs)
        n = (c_size_t(n_values),) if self.fmi3 else ()
        return (self.instance, refs, c_size_t(len(vrs)), values, *n)

    def get_args(self, selection: Selection, values: Any) -> tuple[Any, ...]:
        """The arguments of the get call of `selection` into `values` (a pointer)."""
        return self._args(selection.vrs, selection.n_values, values)

    def set_args(self, vrs: Sequence[int], values: Any) -> tuple[Any, ...]:
        """The arguments of a set call of the scalars `vrs` from `values` (a pointer or an array)."""
        return self._args(vrs, len(vrs), values)


#: A per-step input of the fast loop: (set call, its arguments, its value buffer, name, signal).
_Input = tuple[Callable[..., int], tuple[Any, ...], Any, str, Callable[[float], float], Slave, str]


def _input(unit: _Unit, vr: int, name: str, stimulus: Callable[[float], float]) -> _Input:
    value = (c_double * 1)()
    return unit.set, unit.set_args([vr], value), value, name, stimulus, unit.slave, unit.set_function


def _clock(t0: float, hs: FloatArray, n: int) -> FloatArray:
    """The master's clock at the first n points, t0 + h0 + h1 + ... added one by one as the
    reference does (`np.add.accumulate` adds in order)."""
    times: FloatArray = np.add.accumulate(np.concatenate(([t0], hs)))
    return times[:n]


def _positions(selection: Selection) -> list[int]:
    return list(selection.picks) if selection.picks is not None else list(range(selection.n_values))


def closed_loop(loop: Loop, hs: FloatArray, stamps: FloatArray | None) -> Result:
    """`record(loop, loop.names, hs, stamps)` on the FMUs' C functions (see the module's doc)."""
    p, c, a = loop.plant, loop.controller, loop.actuator
    P, C = _Unit(p), _Unit(c)
    p_out, c_out = loop._p_out, loop._c_out
    # A row: the loop's time, then the values of the plant's get call, then the controller's
    # (then the actuator's u).
    start_c = 1 + p_out.n_values
    start_a = start_c + c_out.n_values
    raw = np.empty((len(hs) + 1, start_a + (1 if a is not None else 0)))
    p_row, c_row = c_void_p(), c_void_p()  # this row's plant block (φ, p, f) and controller block (u, ...)
    a_row = c_void_p()  # and the actuator's u
    p_get, c_get = P.get_args(p_out, p_row), C.get_args(c_out, c_row)
    # φ, p and u where the get put them: the plant's u the controller's, or the actuator's
    c_set, p_set = C.set_args(loop._c_in, p_row), P.set_args(loop._p_u, c_row if a is None else a_row)
    pget, pset, cget, cset = P.get, P.set, C.get, C.set
    units = {id(p): P, id(c): C}
    if a is not None:
        A = _Unit(a)
        units[id(a)] = A
        a_get, a_set = A.get_args(loop._a_out, a_row), A.set_args(loop._a_in, c_row)  # u_cmd: the controller's u
        aget, aset, a_do, a_args = A.get, A.set, A.do_step, A.step_args
        a_time, a_h, a_terminate, a_last, a3 = A.time, A.h, A.terminate, A.last, A.fmi3
        G_A, S_A = A.get_function, A.set_function
        ta = a.time
    own_a = a is not None
    inputs = [_input(units[id(slave)], vr, f"{slave.name} vr {vr}", stimulus) for slave, vr, stimulus in
              loop.inputs]
    sample = None if type(c).sample is _SAMPLE else c.sample  # the ME controller's time event at each point
    gauss_seidel = loop.ordering == "gauss-seidel"
    c_cs, p_cs = C.co_simulation, P.co_simulation
    c_do, p_do = (C.do_step if c_cs else None), (P.do_step if p_cs else None)
    c_args, p_args = (C.step_args if c_cs else ()), (P.step_args if p_cs else ())
    c_time, p_time, c_h, p_h = C.time, P.time, C.h, P.h
    c_terminate, c_last, p_terminate, p_last = C.terminate, C.last, P.terminate, P.last
    c3, p3 = C.fmi3, P.fmi3
    G_P, S_P, G_C, S_C = P.get_function, P.set_function, C.get_function, C.set_function
    t0 = t = loop.time
    tc, tp = c.time, p.time  # the Co-Simulation units' clocks, kept here during the run
    own_c, own_p = c_cs, p_cs
    address, stride = raw.ctypes.data, raw.strides[0]
    hl: list[float] = hs.tolist()
    last = len(hl)
    n = 0
    try:
        for k in range(last + 1):
            p_row.value = address + _FLOAT
            c_row.value = address + start_c * _FLOAT
            if a is not None:
                a_row.value = address + start_a * _FLOAT
            if gauss_seidel:
                for function, args, value, name, stimulus, slave, called in inputs:
                    value[0] = input_value(name, stimulus, t)
                    st = function(*args)
                    if st > 1:
                        slave.refused(called, st)
                st = pget(*p_get)
                if st > 1:
                    p.refused(G_P, st)
                st = cset(*c_set)
                if st > 1:
                    c.refused(S_C, st)
                if sample is not None:
                    sample()
                st = cget(*c_get)
                if st > 1:
                    c.refused(G_C, st)
                if a is not None:
                    st = aset(*a_set)
                    if st > 1:
                        a.refused(S_A, st)
                    st = aget(*a_get)
                    if st > 1:
                        a.refused(G_A, st)
            else:
                st = pget(*p_get)
                if st > 1:
                    p.refused(G_P, st)
                st = cget(*c_get)
                if st > 1:
                    c.refused(G_C, st)
                if a is not None:
                    st = aget(*a_get)
                    if st > 1:
                        a.refused(G_A, st)
                st = cset(*c_set)
                if st > 1:
                    c.refused(S_C, st)
                if a is not None:
                    st = aset(*a_set)
                    if st > 1:
                        a.refused(S_A, st)
                for function, args, value, name, stimulus, slave, called in inputs:
                    value[0] = input_value(name, stimulus, t)
                    st = function(*args)
                    if st > 1:
                        slave.refused(called, st)
            st = pset(*p_set)
            if st > 1:
                p.refused(S_P, st)
            n += 1
            if k == last:
                break
            h = hl[k]
            if c_do is not None:
                c_time.value, c_h.value = tc, h
                if c3:
                    c_terminate.value, c_last.value = False, 0.0
                st = c_do(*c_args)
                if st > 1:
                    c.time, own_c = tc, False
                    c.refused_step(st, c_terminate.value, c_last.value)
                tc += h
            else:
                c.step(h)
            if a is not None:
                a_time.value, a_h.value = ta, h
                if a3:
                    a_terminate.value, a_last.value = False, 0.0
                st = a_do(*a_args)
                if st > 1:
                    a.time, own_a = ta, False
                    a.refused_step(st, a_terminate.value, a_last.value)
                ta += h
            if p_do is not None:
                p_time.value, p_h.value = tp, h
                if p3:
                    p_terminate.value, p_last.value = False, 0.0
                st = p_do(*p_args)
                if st > 1:
                    p.time, own_p = tp, False
                    p.refused_step(st, p_terminate.value, p_last.value)
                tp += h
            else:
                p.step(h)
            t += h
            address += stride
        status = Status(False, t)
    except Terminated as stop:
        status = Status(True, stop.time, stop.reason, stop.fmu)
    finally:
        if own_c:
            c.time = tc
        if own_p:
            p.time = tp
        if own_a and a is not None:
            a.time = ta
        loop.time = t
    rows = raw[:n]
    rows[:, 0] = _clock(t0, hs, n) if stamps is None else stamps[:n]
    pp, pc = _positions(p_out), [start_c + i for i in _positions(c_out)]
    # COLUMNS: t, phi, p, u, e1, e2, s, f, f_hat, (u_applied,) then the extra controller outputs
    applied = [start_a] if a is not None else []
    columns = [0, 1 + pp[0], 1 + pp[1], pc[0], pc[1], pc[2], pc[3], 1 + pp[2], pc[4], *applied, *pc[5:]]
    return Result(to_records(rows[:, columns], loop.names), status)


def single(run: Run, names: Sequence[str], hs: FloatArray, stamps: FloatArray | None) -> Result:
    """`record(run, names, hs, stamps)` for one archive (`simulate`) on its C functions: the
    inputs set, the outputs read into the row, the step, at each point."""
    slave = run.slave
    U = _Unit(slave)
    raw = np.empty((len(hs) + 1, 1 + run.selection.n_values))
    row = c_void_p()
    get, get_args, G = U.get, U.get_args(run.selection, row), U.get_function
    inputs = [_input(U, vr, name, stimulus) for name, vr, stimulus in run.inputs]
    do, args, time, step_h, terminate, last_time, fmi3 = U.do_step, U.step_args, U.time, U.h, U.terminate, U.last, U.fmi3
    t0 = t = slave.time
    own = True
    address, stride = raw.ctypes.data, raw.strides[0]
    hl: list[float] = hs.tolist()
    last = len(hl)
    n = 0
    try:
        for k in range(last + 1):
            for function, input_args, value, name, stimulus, _, called in inputs:
                value[0] = input_value(name, stimulus, t)
                st = function(*input_args)
                if st > 1:
                    slave.refused(called, st)
            row.value = address + _FLOAT
            st = get(*get_args)
            if st > 1:
                slave.refused(G, st)
            n += 1
            if k == last:
                break
            h = hl[k]
            time.value, step_h.value = t, h
            if fmi3:
                terminate.value, last_time.value = False, 0.0
            st = do(*args)
            if st > 1:
                slave.time, own = t, False
                slave.refused_step(st, terminate.value, last_time.value)
            t += h
            address += stride
        status = Status(False, t)
    except Terminated as stop:
        status = Status(True, stop.time, stop.reason, stop.fmu)
    finally:
        if own:
            slave.time = t
    rows = raw[:n]
    rows[:, 0] = _clock(t0, hs, n) if stamps is None else stamps[:n]
    columns = [0, *(1 + i for i in _positions(run.selection))]
    return Result(to_records(rows[:, columns], names), status)
