"""FMPy helpers for WingRockPlant.fmu and WingRockController.fmu: the closed loop (`cosimulate`,
`ClosedLoop`; through WingRockActuator.fmu with `actuator_fmu=`), one archive alone (`simulate`,
the command `wingrock-fmu-simulate`), the FMUs one by one (`Slave`, `MePlant`, `MeController`),
docs/model.md §4 metrics (`wingrock_fmu.metrics`) and the parameter sweep over the FMUs on Dask
(`wingrock_fmu.sweep`).

    from wingrock_fmu import archive, cosimulate
    run = cosimulate(archive("plant"), archive("controller"),
                     plant={"alpha": 25, "phi0": 1.8, "p0": 1.0}, step=1e-3, stop=20.0)

The FMI 3.0 archives (`archive("plant", fmi=3)`, dist/fmi3/) work the same way: the version is
read from the archive. `archive` finds them in the installed wheel or in the checkout's dist/.
"""

from .archives import archive
from .single import simulate
from .cosim import ClosedLoop, cosimulate, nominal_times, step_sizes
from .units import (
    COLUMNS,
    InputSignal,
    Interface,
    Logger,
    MeController,
    MePlant,
    Ordering,
    Result,
    Slave,
    StartValue,
    Status,
    Terminated,
    FMUError,
    U_APPLIED,
    fmi2_callbacks,
    install_log_proxy,
)

__all__ = ["COLUMNS", "ClosedLoop", "FMUError", "InputSignal", "Interface", "Logger", "MeController", "MePlant",
           "Ordering",
           "Result", "Slave", "StartValue", "Status", "Terminated", "archive", "cosimulate", "fmi2_callbacks",
           "install_log_proxy", "nominal_times", "simulate", "step_sizes", "U_APPLIED"]
