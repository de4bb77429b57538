"""The package's view of one FMU and what a run of it gives: `Slave` (an FMPy instance with the
package's callbacks, start values by declared type, FMI 2.0 and 3.0, both interfaces; `MePlant`
and `MeController` for Model Exchange), the FMUs' log messages (`Logger`, `fmi2_callbacks`),
`Result`, `Status`, `Terminated`, `FMUError`, and the per-step inputs (`InputSignal`, `signal`).
The closed loop over these is `wingrock_fmu.cosim`; one archive alone, `wingrock_fmu.single`.
"""

from __future__ import annotations

import itertools
import logging
import math
import re
import shutil
import tempfile
from collections import deque
import functools
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Concatenate, Literal, NoReturn, ParamSpec, TypeAlias, TypeVar

import numpy as np
from fmpy import extract, read_model_description
from numpy.typing import ArrayLike, NDArray

from . import _fmpy
from ._fmpy import FMICallException
from ._versions import Fmi2, Kind, for_version, kind_of

#: Columns of a run, the same as the Rust CLI's CSV.
COLUMNS = ("t", "phi", "p", "u", "e1", "e2", "s", "f", "f_hat")
#: The column a loop through the actuator adds after COLUMNS: the actuator's output, the plant's u
#: (`u` stays the controller's command).
U_APPLIED = "u_applied"

#: The model names of the plant's and the controller's archives.
MODELS = ("WingRockPlant", "WingRockController")
#: The model name of the actuator's archive (docs/model.md §9.5).
ACTUATOR_MODEL = "WingRockActuator"
#: A log sink: logger(instance_name, status, category, message); status 0..4 = OK..Fatal.
Logger: TypeAlias = Callable[[str, int, str, str], None]
#: A start value: Real as a number, Integer as a whole number, Boolean as a bool or "true"/"false",
#: Enumeration as an item name or value; numbers may also be given as text.
StartValue: TypeAlias = "float | int | bool | str | np.floating[Any] | np.integer[Any] | np.bool_"
#: Start values by name; an FMI 3.0 array takes a sequence of its elements (nested or flat, row-major).
StartValues: TypeAlias = "Mapping[str, StartValue | Sequence[Any] | NDArray[Any]]"
#: A per-step input: a function of time, or samples (times, values) interpolated linearly
#: (held constant outside them), evaluated at every communication point and held over the step.
InputSignal: TypeAlias = "Callable[[float], float] | tuple[ArrayLike, ArrayLike]"
Ordering: TypeAlias = Literal["gauss-seidel", "jacobi"]
Interface: TypeAlias = Literal["co-simulation", "model-exchange"]
FloatArray: TypeAlias = NDArray[np.float64]

ORDERINGS: tuple[Ordering, ...] = ("gauss-seidel", "jacobi")
INTERFACES: tuple[Interface, ...] = ("co-simulation", "model-exchange")

#: The package's logger: the FMUs' messages go to it unless a `logger` is given.
LOG = logging.getLogger("wingrock_fmu")
#: The logging level of each FMI status (OK, warning, discard, error, fatal, pending): a discard
#: is the end of a run the package reports in `Status`, so it is no warning.
_LEVELS = (logging.DEBUG, logging.WARNING, logging.INFO, logging.ERROR, logging.CRITICAL, logging.DEBUG)


def _text(b: bytes | None) -> str:
    return b.decode("utf-8", "replace") if b else ""


def log_message(instance: str, status: int, category: str, message: str) -> None:
    """The default sink: the message to the `wingrock_fmu` logger, at the level of its status."""
    level = _LEVELS[status] if 0 <= status < len(_LEVELS) else logging.ERROR
    LOG.log(level, "%s: %s", instance, message)


# FMPy keeps ONE Python logger per process for its C log proxy (see _fmpy.point_log_proxy), so all
# our callbacks share one dispatcher, alive for the whole process, routing by componentEnvironment.
_SINKS: dict[int, Logger] = {}
_KEYS = itertools.count(1)


def _dispatch(environment: int | None, instance: bytes | None, status: int, category: bytes | None,
              message: bytes | None) -> None:
    sink = _SINKS.get(environment or 0, log_message)
    sink(_text(instance), int(status), _text(category), _text(message))


_DISPATCH = _fmpy.logger_type(_dispatch)


def install_log_proxy() -> None:
    """Point FMPy's process-wide log proxy at our dispatcher again (e.g. after simulate_fmu(logger=))."""
    _fmpy.point_log_proxy(_DISPATCH)


@dataclass
class Callbacks:
    """FMI 2.0 callbacks whose log messages go to one sink; `release()` when no instance uses them."""

    functions: Any  # fmi2CallbackFunctions (ctypes)
    key: int

    def log_message(self, instance: str) -> Callable[[int | None, int, bytes | None, bytes | None], None]:
        """An FMI 3.0 logMessage callback into the same sink (FMI 3.0 formats the message itself
        and passes no instance name)."""
        name = instance.encode()
        key = self.key

        def log(_environment: int | None, status: int, category: bytes | None, message: bytes | None) -> None:
            _dispatch(key, name, status, category, message)

        return log

    def release(self) -> None:
        _SINKS.pop(self.key, None)


def fmi2_callbacks(logger: Logger) -> Any:
    """FMI 2.0 callbacks (`fmi2CallbackFunctions`) whose log messages (formatted) go to `logger`.

    Keep the returned object alive as long as any instance created with it. Don't mix with
    `fmpy.simulate_fmu(logger=...)` in one process: that re-points FMPy's single proxy at a temporary
    callback (pass `fmu_instance=` made with these callbacks instead).
    """
    return _callbacks(logger).functions


def _callbacks(logger: Logger) -> Callbacks:
    key = next(_KEYS)
    _SINKS[key] = logger
    return Callbacks(_fmpy.callbacks(_DISPATCH, key), key)


# ---------------------------------------------------------------- results

@dataclass(frozen=True)
class Status:
    """How a run ended: `terminated` is False when it reached its stop time; else `time` is the last
    successful time an FMU reported, `fmu` the instance that ended the run and `reason` its message
    (e.g. the plant's runaway). A refusal for misuse (fmi2Error) raises instead."""

    terminated: bool
    time: float
    reason: str = ""
    fmu: str = ""


@dataclass(frozen=True)
class Result:
    """The record of a run: one row per communication point up to the end (`rows`, a numpy record
    array with the fields `names`: COLUMNS, then the extra outputs), and how it ended (`status`).
    Fields read as attributes or items: `run.t`, `run["e1"]` (float arrays)."""

    rows: np.recarray[Any, Any]
    status: Status

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.rows.dtype.names or ())

    def __getattr__(self, name: str) -> FloatArray:
        rows = self.__dict__.get("rows")
        if rows is None or name.startswith("__") or name not in (rows.dtype.names or ()):
            raise AttributeError(f"{name!r} is not a field of this run; fields: {', '.join(rows.dtype.names or ())}"
                                 if rows is not None else name)
        field_values: FloatArray = rows[name]
        return field_values

    def __getitem__(self, name: str) -> FloatArray:
        if name not in self.names:
            raise KeyError(f"{name!r} is not a field of this run; fields: {', '.join(self.names)}")
        field_values: FloatArray = self.rows[name]
        return field_values

    def __len__(self) -> int:
        return len(self.rows)


class Terminated(RuntimeError):
    """An FMU ended the simulation at `time`: Model Exchange terminateSimulation, or a Co-Simulation
    step that returned fmi2Discard with fmi2Terminated or fmi3Discard with terminateSimulation
    (then `time` is the last successful time it reported)."""

    def __init__(self, time: float, fmu: str = "", reason: str = ""):
        super().__init__(f"{fmu or 'the FMU'} ended the simulation at t = {time}" + (f": {reason}" if reason else ""))
        self.time = time
        self.fmu = fmu
        self.reason = reason


class FMUError(FMICallException):  # type: ignore[misc]  # FMPy is untyped
    """An FMI call the FMU refused, with its own words: `reason`, the last error (else warning) it
    logged, and `fmu`, the instance. A subclass of FMPy's FMICallException (`function`, `status`)."""

    def __init__(self, cause: FMICallException, fmu: str, reason: str):
        Exception.__init__(self, f"{fmu}: {str(cause).rstrip('.')}" + (f": {reason}" if reason else ""))
        self.function, self.status = cause.function, cause.status
        self.fmu, self.reason = fmu, reason


_S = TypeVar("_S", bound="Slave")
_P = ParamSpec("_P")
_R = TypeVar("_R")


def _with_reason(method: Callable[Concatenate[_S, _P], _R]) -> Callable[Concatenate[_S, _P], _R]:
    """`method` with an FMICallException raised again as an `FMUError` carrying the FMU's reason."""
    @functools.wraps(method)
    def wrapped(self: _S, *args: _P.args, **kwargs: _P.kwargs) -> _R:
        try:
            return method(self, *args, **kwargs)
        except FMUError:
            raise
        except FMICallException as e:
            raise FMUError(e, self.name, self.last_error()) from e
    return wrapped  # type: ignore[return-value]  # functools' wrapper type, the same call signature


# ---------------------------------------------------------------- values by declared type

def _number(name: str, value: object) -> float:
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} is a Real: give a number, not the Boolean {value!r}")
    if isinstance(value, (int, float, np.integer, np.floating)):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            raise ValueError(f"{name} is a Real: {value!r} is not a number") from None
    raise TypeError(f"{name} is a Real: give a number, not {type(value).__name__} {value!r}")


def _whole(name: str, value: object) -> int:
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} is an Integer: give a whole number, not the Boolean {value!r}")
    if isinstance(value, (int, np.integer)):
        return int(value)
    x = _number(name, value) if isinstance(value, (float, np.floating, str)) else None
    if x is None or not x.is_integer():
        raise ValueError(f"{name} is an Integer: {value!r} is not a whole number")
    return int(x)


def _boolean(name: str, value: object) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)) and int(value) in (0, 1):
        return bool(value)
    if isinstance(value, str) and value.strip().lower() in ("true", "false", "1", "0"):
        return value.strip().lower() in ("true", "1")
    raise ValueError(f"{name} is a Boolean: give True/False (or 'true'/'false', 1/0), not {value!r}")


def _enumeration(name: str, value: object, items: Mapping[str, int]) -> int:
    listing = ", ".join(f"{k} = {v}" for k, v in items.items())
    if isinstance(value, str) and value in items:
        return items[value]
    if not isinstance(value, (str, bool, np.bool_)) and isinstance(value, (int, np.integer)):
        if int(value) in items.values():
            return int(value)
    raise ValueError(f"{value!r} is not an item of {name}; items: {listing}")


# ---------------------------------------------------------------- one FMU

#: An element of an array variable: `c[1,2]` (one index a dimension, from 1), or `theta[3]` (the
#: flat index in row-major order, as FMI 2.0 names the elements).
_ELEMENT = re.compile(r"^(?P<name>.+)\[(?P<indices>\s*\d+\s*(?:,\s*\d+\s*)*)\]$")


@dataclass(frozen=True)
class Selection:
    """Named Float values of one FMU read in one get call: the value references, how many values
    they return (an FMI 3.0 array: all its elements) and where each named value is among them."""

    vrs: list[int]
    n_values: int
    picks: list[int] | None  # None: the values as they come


@dataclass
class Slave:
    """One instantiated FMU (Co-Simulation) with name-based access; a context manager that frees
    the instance and deletes its extracted folder on exit. FMI 2.0 or 3.0 by the archive's
    fmiVersion (`api`); `fmu` is FMPy's instance (FMU2Slave or FMU3Slave, FMU2Model or FMU3Model
    in the Model Exchange subclasses)."""

    fmu: Any
    variables: dict[str, Any]  # name -> fmpy ModelVariable
    enumerations: dict[str, dict[str, int]]
    unzipdir: str
    time: float = 0.0
    owns_unzipdir: bool = True
    callbacks: Callbacks | None = None
    name: str = ""
    messages: deque[tuple[int, str]] = field(default_factory=lambda: deque(maxlen=50))
    api: Fmi2 = field(default_factory=lambda: for_version("2.0"))
    #: The FMI 3.0 structural parameters set in Configuration Mode: value reference -> value.
    sizes: dict[int, int] = field(default_factory=dict)

    #: The interface of the class.
    KIND: ClassVar[Kind] = "co-simulation"

    @staticmethod
    def interface(md: Any) -> Any:
        """The interface of this class in a model description (None if the FMU has none)."""
        return md.coSimulation

    @classmethod
    def load(cls, path: str | None, instance_name: str, start_values: StartValues | None = None,
             start_time: float = 0.0, stop_time: float | None = None, logger: Logger | None = None,
             unzipdir: str | None = None, model: str | None = None, **options: Any) -> Any:
        """Instantiate and initialize `path` (.fmu, FMI 2.0 or 3.0); `unzipdir`: an already extracted
        copy to share (instances then share one loaded library; it is not deleted on close).
        `options`: fields of a subclass (e.g. MePlant's relative_tolerance). Log messages go to
        `logger` (default: the `wingrock_fmu` logger) and the last ones are kept in `messages`.
        `model`: the model name the archive must hold (else a ValueError, before instantiation)."""
        if unzipdir is None and path is None:
            raise ValueError("give the FMU's path or an extracted folder (unzipdir)")
        md = read_model_description(unzipdir or path)
        if model is not None and md.modelName != model:
            swapped = ""
            if ACTUATOR_MODEL in (model, md.modelName) and md.modelName in (*MODELS, ACTUATOR_MODEL):
                swapped = " (were the plant's, the controller's and the actuator's archives swapped?)"
            elif md.modelName in MODELS:
                swapped = " (were the plant's and the controller's archives swapped?)"
            raise ValueError(f"{instance_name}: {path or unzipdir} holds the model {md.modelName}, not {model}{swapped}")
        api = for_version(md.fmiVersion)
        interface = cls.interface(md)
        if interface is None:
            raise ValueError(f"{path or unzipdir} has no {cls.KIND} interface")
        owns = unzipdir is None
        folder = unzipdir or tempfile.mkdtemp(prefix=instance_name + "-")
        callbacks: Callbacks | None = None
        fmu: Any = None
        try:
            if owns:
                extract(path, unzipdir=folder)
            fmu = api.CLASSES[cls.KIND](guid=md.guid, unzipDirectory=folder,
                                        modelIdentifier=interface.modelIdentifier, instanceName=instance_name)
            kept: deque[tuple[int, str]] = deque(maxlen=50)
            sink = logger or log_message

            def keep(instance: str, status: int, category: str, message: str) -> None:
                kept.append((status, message))
                sink(instance, status, category, message)

            callbacks = _callbacks(keep)
            api.instantiate(fmu, callbacks, instance_name)
        except BaseException:
            if callbacks is not None:
                callbacks.release()
            if owns:
                shutil.rmtree(folder, ignore_errors=True)
            raise
        try:
            enumerations = {t.name: {i.name: int(i.value) for i in t.items} for t in md.typeDefinitions}
            slave = cls(fmu, {v.name: v for v in md.modelVariables}, enumerations, folder, start_time,
                        owns_unzipdir=owns, callbacks=callbacks, name=instance_name, messages=kept, api=api,
                        **options)
        except BaseException:
            fmu.freeInstance()
            callbacks.release()
            if owns:
                shutil.rmtree(folder, ignore_errors=True)
            raise
        try:
            slave.initialize(start_values or {}, start_time, stop_time, md)
        except BaseException:
            slave.close(terminate=False)  # a refused parameter or start value: free, then re-raise
            raise
        return slave

    @_with_reason
    def initialize(self, start_values: StartValues, start_time: float, stop_time: float | None,
                   md: Any) -> None:
        """Start values, experiment, initialization mode in and out (also after a reset). FMI 3.0
        structural parameters among the start values (the controller's `m`) are set first, in
        Configuration Mode; the arrays they size then have their new sizes."""
        self.time = start_time
        self.sizes.clear()
        def is_structural(name: str) -> bool:  # a scalar: never an element name
            var = self.variables.get(name) or self.variables.get(name.replace("-", "_"))
            return var is not None and var.causality == "structuralParameter"
        structural = {n: v for n, v in start_values.items() if is_structural(n)}
        if structural:
            self.fmu.enterConfigurationMode()
            for name, value in structural.items():
                var = self.variable(name)
                self._set(var, [value])
                self.sizes[int(var.valueReference)] = int(self.api.get(self.fmu, var.type, [var.valueReference], 1)[0])
            self.fmu.exitConfigurationMode()
        self.set(**{n: v for n, v in start_values.items() if n not in structural})
        self.api.enter_initialization(self.fmu, self.tolerance(), start_time, stop_time)
        self.fmu.exitInitializationMode()
        self.initialized(md)

    def tolerance(self) -> float | None:
        """The relative tolerance told to the FMU at initialization (None: not defined)."""
        return None

    def initialized(self, md: Any) -> None:
        """Called after exitInitializationMode."""

    def variable(self, name: str) -> Any:
        """The model variable `name` (`-` accepted for `_`), or a KeyError that lists the valid names."""
        var = self.variables.get(name) or self.variables.get(name.replace("-", "_"))
        if var is None:
            hint = " (an FMI 2.0 archive has no structural parameters: see the FMI 3.0 one)" if (
                self.api.version == "2.0") else ""
            raise KeyError(f"{name!r} is not a variable of this FMU{hint}; its variables: {', '.join(self.variables)}")
        return var

    def shape(self, var: Any) -> tuple[int, ...]:
        """The dimensions of a variable now (() for a scalar): those a structural parameter sizes
        follow its value set in Configuration Mode, else its start value."""
        return tuple(int(d.start) if d.start is not None else
                     self.sizes.get(int(d.variable.valueReference), int(d.variable.start))
                     for d in getattr(var, "dimensions", None) or ())

    def size(self, var: Any) -> int:
        """The number of values of a variable now (an FMI 3.0 array: its elements)."""
        return int(np.prod(self.shape(var)))

    def locate(self, name: str) -> tuple[Any, int | None]:
        """(variable, flat element index) of `name`: a variable (index None), or an element of an
        FMI 3.0 array, `c[1,2]` or the flat `theta[3]` (row-major, from 1)."""
        element = _ELEMENT.match(name)
        if name in self.variables or element is None or element["name"] not in self.variables:
            return self.variable(name), None
        var = self.variables[element["name"]]
        shape = self.shape(var)
        indices = [int(i) for i in element["indices"].split(",")]
        size = self.size(var)
        if shape and len(indices) == len(shape) and all(1 <= i <= n for i, n in zip(indices, shape)):
            return var, int(np.ravel_multi_index([i - 1 for i in indices], shape))
        if shape and len(indices) == 1 and 1 <= indices[0] <= size:
            return var, indices[0] - 1
        dims = "x".join(map(str, shape)) or "a scalar"
        raise KeyError(f"{name!r}: {var.name} is {dims}; give one index from 1 per dimension, or one flat index "
                       f"from 1 to {size}")

    def elements(self, name: str) -> list[str]:
        """The names of the values of `name`: an array's elements (`c[1,1]`, `c[1,2]`, ...: FMI 3.0's
        array, or the elements FMI 2.0 lists under that name), else `name` itself."""
        if name not in self.variables and _ELEMENT.match(name) is None:
            listed = [n for n in self.variables if n.startswith(name + "[")]  # FMI 2.0 lists the elements
            if listed:
                return listed
        var, index = self.locate(name)
        shape = self.shape(var)
        if index is not None or not shape:
            return [name]
        return [f"{var.name}[{','.join(str(i + 1) for i in at)}]" for at in np.ndindex(*shape)]

    def set(self, **values: StartValue | Sequence[Any] | NDArray[Any]) -> None:
        """Set variables by name, each converted by its declared type (a wrong one raises
        TypeError or ValueError naming the variable): Real/Float64 and Integer from numbers (or
        numeric text), Boolean from bool or 'true'/'false', Enumeration from an item name or value.
        An FMI 3.0 array takes a sequence of all its elements (row-major), or its elements one by
        one by name (`c0[1,2]`; the others keep their start values)."""
        arrays: dict[str, list[Any]] = {}
        for name, value in values.items():
            var, index = self.locate(name)
            size, shape = self.size(var), self.shape(var)
            if index is not None:
                if var.name not in arrays and shape != tuple(var.shape or ()):
                    # Sized anew in Configuration Mode: the others keep the values the FMU gave them.
                    arrays[var.name] = self.api.get(self.fmu, var.type, [var.valueReference], size)
                start: list[Any] = [*str(var.start).split()] if var.start is not None else [0.0] * size
                whole = arrays.setdefault(var.name, start)
                whole[index] = value
            elif shape:
                items = list(np.ravel(np.asarray(value, dtype=object)))
                if len(items) != size:
                    raise ValueError(f"{var.name} has {size} elements ({'x'.join(map(str, shape))}), "
                                     f"got {len(items)} values")
                arrays[var.name] = items
            else:
                self._set(var, [value])
        for name, items in arrays.items():
            self._set(self.variables[name], items)

    @_with_reason
    def _set(self, var: Any, values: Sequence[Any]) -> None:
        kind = kind_of(var.type)
        convert: dict[str, Callable[[str, object], object]] = {
            "float": _number, "whole": _whole, "bool": _boolean,
            "enum": lambda n, v: _enumeration(n, v, self.enumerations[var.declaredType.name]),
        }
        if kind not in convert:
            raise TypeError(f"{var.name}: variables of type {var.type} are not supported")
        self.api.set(self.fmu, var.type, [var.valueReference], [convert[kind](var.name, v) for v in values])

    def real_vrs(self, names: Iterable[str]) -> list[int]:
        return [int(self.variable(n).valueReference) for n in names]

    def select(self, names: Iterable[str]) -> Selection:
        """Float variables or array elements by name, as one get call (`get_floats`)."""
        vrs: list[int] = []
        first: dict[int, int] = {}  # value reference -> position of its first value
        picks: list[int] = []
        n = 0
        for name in names:
            var, index = self.locate(name)
            if kind_of(var.type) != "float":
                raise TypeError(f"{name} is a {var.type}: only Real/Float64 values can be read as columns")
            vr = int(var.valueReference)
            if vr not in first:
                first[vr] = n
                vrs.append(vr)
                n += self.size(var)
            picks.extend([first[vr] + index] if index is not None else range(first[vr], first[vr] + self.size(var)))
        return Selection(vrs, n, None if picks == list(range(n)) else picks)

    @_with_reason
    def get_floats(self, selection: Selection) -> list[float]:
        values = self.api.get(self.fmu, self.api.FLOAT, selection.vrs, selection.n_values)
        return values if selection.picks is None else [values[i] for i in selection.picks]

    @_with_reason
    def set_floats(self, vrs: Sequence[int], values: Sequence[float]) -> None:
        """Set scalar Float variables by value reference."""
        self.api.set(self.fmu, self.api.FLOAT, vrs, values)

    def last_reason(self, worst: int = 1) -> str:
        """The model's own words in the last message of status `worst` or above it logged (default:
        a warning or worse; the FMI function's prefix cut)."""
        for status, message in reversed(self.messages):
            if status >= worst:
                return model_reason(message)
        return ""

    def last_error(self) -> str:
        """The model's words in the last error it logged, else in its last warning."""
        return self.last_reason(3) or self.last_reason()

    def sample(self) -> None:
        """Bring the outputs up to the inputs just set (a co-simulation FMU does that itself)."""

    @_with_reason
    def step(self, h: float) -> None:
        """DoStep from self.time over h; `Terminated` if the FMU ended the simulation (fmi2Discard
        with fmi2Terminated, fmi3Discard with terminateSimulation); FMICallException for any other
        refusal."""
        last = self.api.do_step(self.fmu, self.time, h)
        if last is not None:
            self.time = last
            raise Terminated(self.time, self.name, self.last_reason())
        self.time += h

    @_with_reason
    def refused(self, function: str, status: int) -> NoReturn:
        """What an FMPy call does when the FMI function `function` returns `status` above
        fmi2Warning, raised as the package's methods raise it (an `FMUError` with the FMU's reason):
        the fast loops (`_fast`) call the C functions themselves and end here on a refusal."""
        raise FMICallException(function=function, status=status)

    @_with_reason
    def refused_step(self, status: int, terminate: bool = False, last: float = 0.0) -> NoReturn:
        """What `step` does when DoStep from self.time returns `status` above fmi2Warning (FMI 3.0:
        with its terminateSimulation and lastSuccessfulTime outputs): `Terminated` at the last
        successful time if the FMU ended the simulation, else an `FMUError` (the fast loops)."""
        self.time = self.api.ended(self.fmu, FMICallException(function=self.api.DO_STEP, status=status), terminate,
                                   last)
        raise Terminated(self.time, self.name, self.last_reason())

    def get_state(self) -> tuple[float, Any]:
        """(time, FMU state); free it with `free_state`."""
        return self.time, self.api.method(self.fmu, "get_state")()

    def set_state(self, state: tuple[float, Any]) -> None:
        self.time, fmu_state = state
        self.api.method(self.fmu, "set_state")(fmu_state)

    def free_state(self, fmu_state: Any) -> None:
        """Free an FMU state of `get_state` (its second item)."""
        self.api.method(self.fmu, "free_state")(fmu_state)

    def serialize(self) -> tuple[float, bytes]:
        """The current FMU state as (time, bytes)."""
        state = self.api.method(self.fmu, "get_state")()
        try:
            return self.time, bytes(self.api.method(self.fmu, "serialize")(state))
        finally:
            self.free_state(state)

    def deserialize(self, saved: tuple[float, bytes]) -> None:
        """Restore a state from `serialize` (possibly of another instance of the same FMU)."""
        time, blob = saved
        state = self.api.method(self.fmu, "deserialize")(blob)
        try:
            self.api.method(self.fmu, "set_state")(state)
        finally:
            self.free_state(state)
        self.time = time

    def close(self, terminate: bool = True) -> None:
        """Terminate (if `terminate`; refused after an error, which is ignored), FreeInstance, and
        the extracted folder deleted, whatever fails."""
        try:
            if terminate:
                try:
                    self.fmu.terminate()
                except FMICallException:
                    pass
        finally:
            try:
                self.fmu.freeInstance()
            finally:
                if self.callbacks is not None:
                    self.callbacks.release()
                if self.owns_unzipdir:
                    shutil.rmtree(self.unzipdir, ignore_errors=True)

    def __enter__(self) -> Any:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def model_reason(message: str) -> str:
    """The model's words in a log message: without the FMI layer's prefix (`fmi2DoStep: `,
    `... failed: `, `... ended the simulation: `) and its note on the status queries."""
    for note in ("; fmi2Terminated = ", "; terminateSimulation = "):
        message = message.split(note, 1)[0]
    for marker in ("initialization failed: ", "failed: ", "ended the simulation: "):
        if marker in message:
            return message.split(marker, 1)[1]
    return message.split(": ", 1)[1] if message.startswith(("fmi2", "fmi3")) and ": " in message else message


class _HeldInputs:
    """Inputs for FMPy's CVodeSolver: none of its own (the master sets u at communication points)."""

    def apply(self, *args: Any, **kwargs: Any) -> None:
        pass

    def nextEvent(self, time: float) -> float:  # noqa: N802 (FMPy's name)
        return float("inf")


@dataclass
class MePlant(Slave):
    """One Model Exchange FMU integrated by FMPy's CVode between communication points; `step(h)`
    behaves like a co-simulation step with the inputs held (CVode restarts after each input
    change, the events of the FMU are handled as FMI 2.0 §3.2 and FMI 3.0 §3.2 say; a
    terminateSimulation raises `Terminated`)."""

    solver: Any = None
    relative_tolerance: float = 1e-10

    KIND: ClassVar[Kind] = "model-exchange"

    @staticmethod
    def interface(md: Any) -> Any:
        return md.modelExchange

    def tolerance(self) -> float | None:
        return self.relative_tolerance

    def initialized(self, md: Any) -> None:
        """The initial event iteration, continuous-time mode, and CVode from the initial state."""
        self._event_iteration()
        self.fmu.enterContinuousTimeMode()
        f = self.fmu
        self.solver = _fmpy.cvode(
            nx=md.numberOfContinuousStates, nz=md.numberOfEventIndicators,
            get_x=f.getContinuousStates, set_x=f.setContinuousStates, get_dx=self.api.method(f, "derivatives"),
            get_z=f.getEventIndicators, get_nominals=f.getNominalsOfContinuousStates,
            set_time=f.setTime, input=_HeldInputs(), startTime=self.time,
            relativeTolerance=self.relative_tolerance, maxNumSteps=100_000)

    def _event_iteration(self) -> None:
        """NewDiscreteStates / UpdateDiscreteStates until the FMU is done; `Terminated` if it ends
        the simulation."""
        update = self.api.method(self.fmu, "update_discrete_states")
        while True:
            needed, terminate, *_ = update()
            if terminate:
                raise Terminated(self.time, self.name, self.last_reason())
            if not needed:
                return

    @_with_reason
    def step(self, h: float) -> None:
        """Integrate from self.time to self.time + h with the inputs as set now."""
        t_end = self.time + h
        self.solver.reset(self.time)  # the inputs may have jumped at this communication point
        t = self.time
        while t < t_end and not math.isclose(t, t_end, rel_tol=0.0, abs_tol=1e-12):
            state_event, _, t = self.solver.step(t, t_end)
            self.fmu.setTime(t)
            step_event, terminate = self.fmu.completedIntegratorStep()
            if terminate:
                self.time = t
                raise Terminated(t, self.name, self.last_reason())
            if state_event or step_event:
                self.fmu.enterEventMode()
                self.time = t
                self._event_iteration()
                self.fmu.enterContinuousTimeMode()
                self.solver.reset(t)
        self.time = t_end
        self.fmu.setTime(t_end)

    def set_state(self, state: tuple[float, Any]) -> None:
        super().set_state(state)
        self.solver.reset(self.time)

    def deserialize(self, saved: tuple[float, bytes]) -> None:
        super().deserialize(saved)
        self.solver.reset(self.time)


@dataclass
class MeController(Slave):
    """A sampled Model Exchange unit without continuous states (the controller's ME interface):
    `sample()` is its time event at the current point (event mode, the discrete-state update with
    the inputs just set, back to continuous-time mode), `step(h)` moves to the next point, which
    must be the next event time the FMU reported (communication step = `sample_period`)."""

    next_event: float | None = None
    in_event_mode: bool = True  # ExitInitializationMode leaves a ME unit in event mode (2.0 and 3.0)

    KIND: ClassVar[Kind] = "model-exchange"

    @staticmethod
    def interface(md: Any) -> Any:
        return md.modelExchange

    def initialized(self, md: Any) -> None:
        self.next_event, self.in_event_mode = None, True

    @_with_reason
    def sample(self) -> None:
        f = self.fmu
        if not self.in_event_mode:
            f.setTime(self.time)
            f.enterEventMode()
        update = self.api.method(f, "update_discrete_states")
        while True:
            needed, terminate, _, _, defined, next_time = update()
            if terminate:
                raise Terminated(self.time, self.name, self.last_reason())
            if not needed:
                break
        self.next_event = float(next_time) if defined else None
        f.enterContinuousTimeMode()
        self.in_event_mode = False

    def step(self, h: float) -> None:
        t = self.time + h
        if self.next_event is None or not math.isclose(t, self.next_event, rel_tol=0.0, abs_tol=1e-9):
            raise ValueError(f"the ME controller's next event is at {self.next_event}, not at {t}: "
                             "use a communication step equal to its sample_period")
        self.time = self.next_event
        self.fmu.setTime(self.time)



def signal(name: str, given: InputSignal) -> Callable[[float], float]:
    """An `InputSignal` as a function of t (samples interpolated linearly, held outside them)."""
    if callable(given):
        return given
    try:
        times, values = (np.asarray(a, dtype=float) for a in given)
    except (TypeError, ValueError):
        raise TypeError(f"input {name}: give a function of t or (times, values), not {given!r}") from None
    if times.ndim != 1 or times.shape != values.shape or times.size == 0 or np.any(np.diff(times) < 0):
        raise ValueError(f"input {name}: times and values must be 1-D, of one length, times ascending")
    return lambda t: float(np.interp(t, times, values))


def input_value(name: str, stimulus: Callable[[float], float], t: float) -> float:
    """The input's value at t (a non-finite one is refused with the input's name)."""
    value = float(stimulus(t))
    if not math.isfinite(value):
        raise ValueError(f"input {name} is {value} at t = {t}")
    return value


def to_records(rows: ArrayLike, names: Sequence[str]) -> np.recarray[Any, Any]:
    """Rows (one per point) as a record array with fields `names`."""
    columns = np.asarray(rows, dtype=float).reshape(-1, len(names)).T
    records: np.recarray[Any, Any] = np.rec.fromarrays(list(columns), dtype=[(n, float) for n in names])
    return records
