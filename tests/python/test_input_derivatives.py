"""fmi2SetRealInputDerivatives through FMPy: the plant (canInterpolateInputs) ramps u over the
next step, so a ramp input is followed exactly on any grid; the controller refuses."""

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from support import vr


def _plant_run(raw, md, with_rates: bool, h=0.05, n=20):
    """The plant driven by u(t) = 0.5·t, sampled every h, with or without its derivative."""
    fmu = raw("plant")
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    u, state = vr(md, "u"), [vr(md, "phi"), vr(md, "p")]
    for k in range(n):
        t = k * h
        fmu.setReal([u], [0.5 * t])
        if with_rates:
            fmu.setRealInputDerivatives([u], [1], [0.5])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    return np.array(fmu.getReal(state))


def test_plant_declares_and_uses_input_derivatives(raw, unzipped):
    md = unzipped["plant"][1]
    assert md.coSimulation.canInterpolateInputs
    assert not unzipped["controller"][1].coSimulation.canInterpolateInputs
    foh, zoh = _plant_run(raw, md, True), _plant_run(raw, md, False)
    # With the derivative the plant sees the exact ramp, so the grid no longer matters.
    exact = _plant_run(raw, md, True, h=0.05 / 10, n=20 * 10)
    assert np.abs(foh - exact).max() < 1e-8, (foh, exact)
    assert np.abs(zoh - exact).max() > 1e-3, (zoh, exact)


def test_controller_refuses_input_derivatives(raw, unzipped):
    md = unzipped["controller"][1]
    fmu = raw("controller")
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    with pytest.raises(FMICallException):
        fmu.setRealInputDerivatives([vr(md, "phi")], [1], [1.0])
