"""What differs between FMI 2.0 and FMI 3.0 for `Slave` and its subclasses: one stateless object a
version (`for_version(md.fmiVersion)`), whose methods take the FMPy instance; the rest of the
package is one code path for both."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar, Literal

from fmpy.fmi2 import FMU2Model, FMU2Slave
from fmpy.fmi3 import FMU3Model, FMU3Slave

from . import _fmpy

Kind = Literal["co-simulation", "model-exchange"]

#: FMPy's type name of every declared type we convert from (Real and Float32/Float64 alike).
_FLOAT = {"Real", "Float32", "Float64"}
_WHOLE = {"Integer", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64"}


#: FMPy's method (FMI 2.0, FMI 3.0) of each operation that only the name tells apart.
_METHODS = {
    "get_state": ("getFMUstate", "getFMUState"),
    "set_state": ("setFMUstate", "setFMUState"),
    "free_state": ("freeFMUstate", "freeFMUState"),
    "serialize": ("serializeFMUstate", "serializeFMUState"),
    "deserialize": ("deSerializeFMUstate", "deserializeFMUState"),
    "update_discrete_states": ("newDiscreteStates", "updateDiscreteStates"),
    "derivatives": ("getDerivatives", "getContinuousStateDerivatives"),
}


def kind_of(type_name: str) -> str:
    """"float", "whole", "bool" or "enum" for a declared type (FMI 2.0 or 3.0 name), else the name."""
    if type_name in _FLOAT:
        return "float"
    if type_name in _WHOLE:
        return "whole"
    return {"Boolean": "bool", "Enumeration": "enum"}.get(type_name, type_name)


class Fmi2:
    """FMI 2.0 through FMPy's FMU2Slave / FMU2Model."""

    version: ClassVar[str] = "2.0"
    CLASSES: ClassVar[dict[str, type]] = {"co-simulation": FMU2Slave, "model-exchange": FMU2Model}
    #: The declared type whose values the loop moves (phi, p, u, ...).
    FLOAT: ClassVar[str] = "Real"
    #: The column of `_METHODS`.
    COLUMN: ClassVar[int] = 0
    #: The C functions of the fast loops (`_fast`): get and set the loop's Float values, step.
    GET: ClassVar[str] = "fmi2GetReal"
    SET: ClassVar[str] = "fmi2SetReal"
    DO_STEP: ClassVar[str] = "fmi2DoStep"

    def suffix(self, type_name: str) -> str:
        """FMPy's get/set suffix for a declared type."""
        return {"float": "Real", "whole": "Integer", "enum": "Integer", "bool": "Boolean"}[kind_of(type_name)]

    def instantiate(self, fmu: Any, callbacks: Any, instance_name: str) -> None:
        """fmi2Instantiate with our callbacks (a `cosim.Callbacks`)."""
        fmu.instantiate(callbacks=callbacks.functions)

    def enter_initialization(self, fmu: Any, tolerance: float | None, start: float, stop: float | None) -> None:
        fmu.setupExperiment(tolerance=tolerance, startTime=start, stopTime=stop)
        fmu.enterInitializationMode()

    def get(self, fmu: Any, type_name: str, vrs: Sequence[int], n_values: int) -> list[Any]:
        """The values of `vrs` (`n_values` in all: arrays count all their elements)."""
        values: list[Any] = getattr(fmu, "get" + self.suffix(type_name))(vrs)
        return values

    def set(self, fmu: Any, type_name: str, vrs: Sequence[int], values: Sequence[Any]) -> None:
        getattr(fmu, "set" + self.suffix(type_name))(vrs, values)

    def do_step(self, fmu: Any, time: float, h: float) -> float | None:
        """None when the step is done, the last successful time when the FMU ended the simulation."""
        return _fmpy.do_step2(fmu, time, h)

    def ended(self, fmu: Any, exc: Any, terminate: bool, last: float) -> float:
        """After a DoStep refused with `exc` (FMICallException): the last successful time when the
        FMU ended the simulation, else `exc` raised again (`terminate`, `last`: FMI 3.0's outputs
        of the call; FMI 2.0 asks the FMU)."""
        return _fmpy.ended2(fmu, exc)

    def method(self, fmu: Any, operation: str) -> Any:
        """The bound FMPy method of an operation of `_METHODS` (FMU state, discrete-state update,
        derivatives)."""
        return getattr(fmu, _METHODS[operation][self.COLUMN])


class Fmi3(Fmi2):
    """FMI 3.0 through FMPy's FMU3Slave / FMU3Model: typed get/set with nValues, enumerations as
    Int64, the experiment set up by fmi3EnterInitializationMode, the logger a plain callback."""

    version: ClassVar[str] = "3.0"
    CLASSES: ClassVar[dict[str, type]] = {"co-simulation": FMU3Slave, "model-exchange": FMU3Model}
    FLOAT: ClassVar[str] = "Float64"
    COLUMN: ClassVar[int] = 1
    GET: ClassVar[str] = "fmi3GetFloat64"
    SET: ClassVar[str] = "fmi3SetFloat64"
    DO_STEP: ClassVar[str] = "fmi3DoStep"

    def suffix(self, type_name: str) -> str:
        return "Int64" if type_name == "Enumeration" else type_name

    def instantiate(self, fmu: Any, callbacks: Any, instance_name: str) -> None:
        fmu.instantiate(logMessage=callbacks.log_message(instance_name))

    def enter_initialization(self, fmu: Any, tolerance: float | None, start: float, stop: float | None) -> None:
        fmu.enterInitializationMode(tolerance=tolerance, startTime=start, stopTime=stop)

    def get(self, fmu: Any, type_name: str, vrs: Sequence[int], n_values: int) -> list[Any]:
        values: list[Any] = getattr(fmu, "get" + self.suffix(type_name))(vrs, nValues=n_values)
        return values

    def do_step(self, fmu: Any, time: float, h: float) -> float | None:
        return _fmpy.do_step3(fmu, time, h)

    def ended(self, fmu: Any, exc: Any, terminate: bool, last: float) -> float:
        return _fmpy.ended3(exc, terminate, last)


VERSIONS: dict[str, Fmi2] = {"2.0": Fmi2(), "3.0": Fmi3()}


def for_version(fmi_version: str) -> Fmi2:
    """The version object of a model description's fmiVersion (a clear error for others)."""
    api = VERSIONS.get(fmi_version)
    if api is None:
        raise ValueError(f"FMI {fmi_version} FMUs are not supported (FMI 2.0 and 3.0 are)")
    return api
