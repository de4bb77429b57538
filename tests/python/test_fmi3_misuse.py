"""Misuse only FMI 3.0 has, through FMPy's low-level FMU3Slave (test_misuse.py runs the misuse both
versions share for each): arrays and nValues, typed access, the state machine, the runaway's
fmi3Discard, terminate/reset/free after errors, corrupted FMU states. Every call is refused with
fmi3Error and a log message, the process survives, the instance keeps working where FMI 3.0 allows."""

import math
from ctypes import byref, c_bool, c_double

import pytest
from fmpy.fmi1 import FMICallException

from support import Calls, instantiate3, refused, step_works, vr

DISCARD = 2


@pytest.fixture
def calls(raw3, unzipped3):
    return Calls("3.0", raw3, unzipped3)


@pytest.fixture
def own(unzipped3, log):
    """`calls` on instances the test frees itself (raw3 frees at teardown)."""
    return Calls("3.0", lambda k, guid=None, name=None: instantiate3(*unzipped3[k], log, guid, name or k), unzipped3)


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_calls_in_the_wrong_state(calls, log, key):
    md = calls.md(key)
    fmu = calls.make(key)
    refused(log, lambda: fmu.doStep(0.0, 1e-3), "Instantiated")
    refused(log, fmu.exitInitializationMode, "Instantiated")
    fmu.enterInitializationMode(startTime=0.0)
    refused(log, lambda: fmu.doStep(0.0, 1e-3), "InitializationMode")
    refused(log, lambda: fmu.enterInitializationMode(startTime=0.0))
    fmu.exitInitializationMode()
    # Model Exchange functions on a Co-Simulation instance; no event mode in Co-Simulation
    refused(log, fmu.enterEventMode, "Co-Simulation")
    refused(log, fmu.updateDiscreteStates, "Co-Simulation")
    refused(log, fmu.enterStepMode)
    step_works(calls, fmu, md)


@pytest.mark.parametrize("array", ["theta", "c", "sigma", "c0", "sigma0"])
def test_element_value_references_inside_an_array_are_refused(calls, log, array):
    """An array has the value reference of its first element only; the next three are no variables."""
    fmu, md = calls.ready("controller")
    first = vr(md, array)
    for element in (first + 1, first + 3):
        assert not any(v.valueReference == element for v in md.modelVariables)
        refused(log, lambda: fmu.getFloat64([element]), str(element))
        refused(log, lambda: fmu.getFloat64([element], nValues=4), str(element))
    assert len(fmu.getFloat64([first], nValues=4)) == 4
    step_works(calls, fmu, md, outputs=("u",))


@pytest.mark.parametrize("n", [1, 3, 5])
def test_wrong_number_of_values_is_refused(calls, log, n):
    fmu, md = calls.ready("controller")
    theta, u, k1 = vr(md, "theta"), vr(md, "u"), vr(md, "k1")
    refused(log, lambda: fmu.getFloat64([theta], nValues=n), f"nValues = {n}")
    refused(log, lambda: fmu.getFloat64([u, theta], nValues=n + 1 if n != 4 else 6), "nValues")
    refused(log, lambda: fmu.setFloat64([k1], [2.0] * (n + 1)), "nValues")
    assert fmu.getFloat64([k1]) == [1.0]  # unchanged
    assert len(fmu.getFloat64([u, theta], nValues=5)) == 5
    step_works(calls, fmu, md, outputs=("u",))


def test_wrong_type_for_a_value_reference_is_refused(calls, log):
    fmu, md = calls.ready("controller")
    refused(log, lambda: fmu.getFloat64([vr(md, "algorithm")]), "algorithm", "Int64")
    refused(log, lambda: fmu.getInt32([vr(md, "algorithm")]), "algorithm")
    refused(log, lambda: fmu.getInt64([vr(md, "k1")]))
    assert fmu.getInt64([vr(md, "algorithm")]) == [1]
    assert fmu.getBoolean([vr(md, "external_reference")]) == [False]


@pytest.mark.parametrize("bad", [math.nan, math.inf], ids=["nan", "inf"])
def test_non_finite_array_element_is_refused(calls, log, bad):
    md = calls.md("controller")
    fmu = calls.make("controller")
    fmu.enterInitializationMode(startTime=0.0)
    refused(log, lambda: fmu.setFloat64([vr(md, "c0")], [-1.0, bad, -1.0, 1.0]), "c0")
    assert fmu.getFloat64([vr(md, "c0")], nValues=4) == [-1.0, 1.0, -1.0, 1.0]
    fmu.exitInitializationMode()
    step_works(calls, fmu, md, outputs=("u",))


def _do_step(fmu, t, h):
    """fmi3DoStep with its outputs: (status, terminateSimulation, earlyReturn, lastSuccessfulTime)."""
    flags, last = [c_bool(), c_bool(), c_bool()], c_double()
    try:
        fmu.fmi3DoStep(fmu.component, t, h, c_bool(True), *map(byref, flags), byref(last))
        status = 0
    except FMICallException as e:
        status = e.status
    return status, flags[1].value, flags[2].value, last.value


def test_a_step_after_the_runaway_is_refused(own, log):
    """The escaping open loop: fmi3Discard with terminateSimulation and lastSuccessfulTime = the
    step's start, never an early return; then every further step is refused, the outputs stay
    finite, fmi3Terminate and fmi3FreeInstance succeed."""
    fmu, md = own.ready("plant", {"alpha": 15.0, "phi0": 1.8, "p0": 1.0})
    t, h = 0.0, 1e-2
    while t < 20.0:
        status, terminate, early, last = _do_step(fmu, t, h)
        assert not early
        if status:
            break
        t += h
    assert status == DISCARD and terminate and last == t and 1.0 < t < 20.0, (status, terminate, last, t)
    assert any("ended the simulation" in m for m in log.messages(min_status=DISCARD)), log.records
    for start in (t, t + h):
        refused(log, lambda: fmu.doStep(start, h), "terminated")
    assert all(math.isfinite(x) for x in fmu.getFloat64([vr(md, "phi"), vr(md, "p")]))
    assert fmu.terminate() == 0
    fmu.freeInstance()


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_terminate_reset_and_free_after_errors(own, log, key):
    fmu, md = own.ready(key)
    refused(log, lambda: fmu.getFloat64([9999]))
    refused(log, lambda: fmu.doStep(1.0, 1e-3))
    assert fmu.terminate() == 0
    refused(log, lambda: fmu.doStep(0.0, 1e-3), "Terminated")
    refused(log, fmu.terminate)
    assert fmu.reset() == 0
    own.enter(fmu)
    fmu.exitInitializationMode()
    step_works(own, fmu, md, outputs=("phi", "u"))
    refused(log, lambda: fmu.setFloat64([9999], [0.0]))
    fmu.freeInstance()


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_corrupted_serialized_state_is_refused(calls, log, key):
    fmu, md = calls.ready(key)
    step_works(calls, fmu, md, outputs=("phi", "u"))
    state = fmu.getFMUState()
    good = fmu.serializeFMUState(state)
    fmu.freeFMUState(state)
    flipped = bytearray(good)
    flipped[len(good) // 2] ^= 0x5A
    for bad in (b"", good[:-1], bytes(flipped), good + b"\0"):
        refused(log, lambda: fmu.deserializeFMUState(bad))
    restored = fmu.deserializeFMUState(good)
    fmu.setFMUState(restored)
    fmu.freeFMUState(restored)
    step_works(calls, fmu, md, t=1e-3, outputs=("phi", "u"))
