"""Every use of FMPy that is not its documented public API, in one place.

FMPy's public API (`extract`, `read_model_description`, `FMU2Slave`, `FMU2Model`, `simulate_fmu`)
is imported directly where it is used. What it does not offer publicly, and why we need it:

- `fmpy.fmi2.calloc`, `free` and the `fmi2Callback*TYPE` ctypes: FMI 2.0 callbacks of our own
  (`fmi2CallbackFunctions`), so the FMUs' log messages go to a Python sink per instance;
- `fmpy.logging.addLoggerProxy`: FMPy formats the variadic log messages in C, through one proxy
  per process that calls the last logger registered; we keep it pointed at one dispatcher;
- `fmpy.sundials.CVodeSolver`: CVode between communication points for the Model Exchange plant;
- `fmpy.fmi1.FMICallException` and the `fmi2Discard`, `fmi2Terminated`, `fmi2LastSuccessfulTime`
  constants: the exception FMPy raises for a status above fmi2Warning, and the status queries that
  tell a terminated Co-Simulation step from a refused one (`do_step2`);
- `fmu.dll` (the loaded shared library) and `fmu.component`: the fast loops (`_fast`) call the
  FMUs' fmi2GetReal / fmi2SetReal / fmi2DoStep (fmi3GetFloat64 / fmi3SetFloat64 / fmi3DoStep)
  through the library FMPy loaded, on the instance FMPy made (`entry_point`);
- `FMU3Slave.fmi3DoStep` with outputs of our own: `FMU3Slave.doStep` raises on fmi3Discard before
  it returns terminateSimulation and lastSuccessfulTime, which tell a terminated step (`do_step3`).

If a new FMPy moves one of them, this module is the one to change.
"""

from __future__ import annotations

from ctypes import CFUNCTYPE, byref, c_bool, c_double, c_int, c_void_p, cast
from typing import Any, Callable

from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    calloc,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Discard,
    fmi2LastSuccessfulTime,
    fmi2Terminated,
    free,
)

__all__ = ["FMICallException", "callbacks", "point_log_proxy", "cvode", "do_step2", "do_step3", "ended2", "ended3",
           "entry_point"]

DISCARD = 2  # fmi2Discard = fmi3Discard

#: dispatcher(componentEnvironment, instance_name, status, category, message), bytes or None.
Dispatcher = Callable[[int | None, bytes | None, int, bytes | None, bytes | None], None]

_ALLOCATE = fmi2CallbackAllocateMemoryTYPE(calloc)
_FREE = fmi2CallbackFreeMemoryTYPE(free)


def callbacks(logger: Any, environment: int) -> Any:
    """An `fmi2CallbackFunctions` with `environment` whose logger is FMPy's C proxy, which formats
    the message and calls `logger` (a ctypes logger from `logger_type`); this also points the
    process-wide proxy at `logger`."""
    from fmpy.logging import addLoggerProxy

    made = fmi2CallbackFunctions()
    made.logger = logger
    made.allocateMemory = _ALLOCATE
    made.freeMemory = _FREE
    made.componentEnvironment = environment
    addLoggerProxy(byref(made))  # made.logger becomes the proxy
    return made


def logger_type(dispatch: Dispatcher) -> Any:
    """`dispatch` as an FMI 2.0 logger callback (keep the result alive)."""
    return fmi2CallbackLoggerTYPE(dispatch)


def point_log_proxy(logger: Any) -> None:
    """Point FMPy's process-wide log proxy at `logger` (a ctypes logger from `logger_type`)."""
    from fmpy.logging import addLoggerProxy

    scratch = fmi2CallbackFunctions()
    scratch.logger = logger
    addLoggerProxy(byref(scratch))


def cvode(**options: Any) -> Any:
    """`fmpy.sundials.CVodeSolver(**options)`."""
    from fmpy.sundials import CVodeSolver

    return CVodeSolver(**options)


def do_step2(fmu: Any, time: float, h: float) -> float | None:
    """fmi2DoStep: None when the step is done, fmi2LastSuccessfulTime when the FMU ended the
    simulation (fmi2Discard with fmi2Terminated); any other refusal raises FMICallException."""
    try:
        fmu.doStep(currentCommunicationPoint=time, communicationStepSize=h)
    except FMICallException as exc:
        return ended2(fmu, exc)
    return None


def ended2(fmu: Any, exc: FMICallException) -> float:
    """After fmi2DoStep refused with `exc`: fmi2LastSuccessfulTime when the FMU ended the
    simulation (fmi2Discard with fmi2Terminated), else `exc` raised again."""
    if exc.status == fmi2Discard and fmu.getBooleanStatus(fmi2Terminated):
        return float(fmu.getRealStatus(fmi2LastSuccessfulTime))
    raise exc


def do_step3(fmu: Any, time: float, h: float) -> float | None:
    """fmi3DoStep: None when the step is done, lastSuccessfulTime when the FMU ended the simulation
    (fmi3Discard with terminateSimulation); any other refusal raises FMICallException."""
    event, terminate, early, last = c_bool(), c_bool(), c_bool(), c_double()
    try:
        fmu.fmi3DoStep(fmu.component, time, h, c_bool(True), byref(event), byref(terminate), byref(early),
                       byref(last))
    except FMICallException as exc:
        return ended3(exc, terminate.value, last.value)
    return None


def ended3(exc: FMICallException, terminate: bool, last: float) -> float:
    """After fmi3DoStep refused with `exc` and returned `terminate` (terminateSimulation) and
    `last` (lastSuccessfulTime): `last` when the FMU ended the simulation (fmi3Discard with
    terminateSimulation), else `exc` raised again."""
    if exc.status == DISCARD and terminate:
        return float(last)
    raise exc


#: A C function returning an int status, called without argument conversion: every argument is a
#: ctypes object made once (a pointer, a c_double, a c_size_t, an array of value references).
_ENTRY = CFUNCTYPE(c_int)


def entry_point(fmu: Any, name: str) -> Any:
    """The FMI function `name` of the shared library FMPy loaded for `fmu` (FMPy's own ctypes
    function, which checks the status and converts each argument), as a plain ctypes function of
    the same address that does neither: the caller passes ctypes objects and checks the status."""
    address = cast(getattr(fmu.dll, name), c_void_p).value
    if not address:
        raise AttributeError(f"{name} is not in the FMU's shared library")
    return _ENTRY(address)
