"""Misuse of the FMI 3.0 entry points through FMPy's low-level FMU3Slave, as test_misuse.py does
for FMI 2.0: every call is refused with fmi3Error and a log message, the process survives, and the
instance keeps working where FMI 3.0 allows it."""

import math
from ctypes import byref, c_bool, c_double

import pytest
from fmpy.fmi1 import FMICallException

from support import instantiate3, vr

ERROR, DISCARD = 3, 2
TOKEN0 = "{00000000-0000-0000-0000-000000000000}"


def _init(fmu, md=None, start=None):
    for name, value in (start or {}).items():
        fmu.setFloat64([vr(md, name)], [float(value)])
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()


def _ready(raw3, unzipped3, key, start=None):
    fmu = raw3(key)
    md = unzipped3[key][1]
    _init(fmu, md, start)
    return fmu, md


def _own(unzipped3, log, key, start=None):
    """An initialized instance the test frees itself (not through raw3, which frees at teardown)."""
    d, md = unzipped3[key]
    fmu = instantiate3(d, md, log, name=key)
    _init(fmu, md, start)
    return fmu, md


def _refused(log, call, *words):
    log.clear()
    with pytest.raises(FMICallException) as err:
        call()
    assert err.value.status == ERROR, err.value
    msgs = " | ".join(log.errors())
    assert msgs, "no error was logged"
    for w in words:
        assert w in msgs, (w, msgs)
    return msgs


def _step_works(fmu, md, t=0.0, h=1e-3, outputs=("phi", "p")):
    fmu.doStep(t, h)
    values = fmu.getFloat64([vr(md, n) for n in outputs if any(v.name == n for v in md.modelVariables)])
    assert all(math.isfinite(v) for v in values), values


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_wrong_instantiation_token_is_refused(raw3, unzipped3, log, key):
    with pytest.raises(Exception, match="instantiate"):
        raw3(key, guid=TOKEN0)
    assert any("instantiationToken" in m and TOKEN0 in m for m in log.errors()), log.records
    fmu, md = _ready(raw3, unzipped3, key)  # the right token still works in the same process
    _step_works(fmu, md)


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_calls_in_the_wrong_state(raw3, unzipped3, log, key):
    md = unzipped3[key][1]
    fmu = raw3(key)
    _refused(log, lambda: fmu.doStep(0.0, 1e-3), "Instantiated")
    _refused(log, fmu.exitInitializationMode, "Instantiated")
    fmu.enterInitializationMode(startTime=0.0)
    _refused(log, lambda: fmu.doStep(0.0, 1e-3), "InitializationMode")
    _refused(log, lambda: fmu.enterInitializationMode(startTime=0.0))
    fmu.exitInitializationMode()
    # Model Exchange functions on a Co-Simulation instance; no event mode in Co-Simulation
    _refused(log, fmu.enterEventMode, "Co-Simulation")
    _refused(log, fmu.updateDiscreteStates, "Co-Simulation")
    _refused(log, fmu.enterStepMode)
    _step_works(fmu, md)


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_unknown_value_reference(raw3, unzipped3, log, key):
    fmu, md = _ready(raw3, unzipped3, key)
    _refused(log, lambda: fmu.setFloat64([9999], [1.0]), "9999")
    _refused(log, lambda: fmu.getFloat64([9999]), "9999")
    _refused(log, lambda: fmu.setInt64([9999], [1]), "9999")
    _refused(log, lambda: fmu.getBoolean([9999]), "9999")
    _step_works(fmu, md)


@pytest.mark.parametrize("array", ["theta", "c", "sigma", "c0", "sigma0"])
def test_element_value_references_inside_an_array_are_refused(raw3, unzipped3, log, array):
    """An array has the value reference of its first element only; the next three are no variables."""
    fmu, md = _ready(raw3, unzipped3, "controller")
    first = vr(md, array)
    for element in (first + 1, first + 3):
        assert not any(v.valueReference == element for v in md.modelVariables)
        _refused(log, lambda: fmu.getFloat64([element]), str(element))
        _refused(log, lambda: fmu.getFloat64([element], nValues=4), str(element))
    assert len(fmu.getFloat64([first], nValues=4)) == 4
    _step_works(fmu, md, outputs=("u",))


@pytest.mark.parametrize("n", [1, 3, 5])
def test_wrong_number_of_values_is_refused(raw3, unzipped3, log, n):
    fmu, md = _ready(raw3, unzipped3, "controller")
    theta, u, k1 = vr(md, "theta"), vr(md, "u"), vr(md, "k1")
    _refused(log, lambda: fmu.getFloat64([theta], nValues=n), f"nValues = {n}")
    _refused(log, lambda: fmu.getFloat64([u, theta], nValues=n + 1 if n != 4 else 6), "nValues")
    _refused(log, lambda: fmu.setFloat64([k1], [2.0] * (n + 1)), "nValues")
    assert fmu.getFloat64([k1]) == [1.0]  # unchanged
    assert len(fmu.getFloat64([u, theta], nValues=5)) == 5
    _step_works(fmu, md, outputs=("u",))


def test_wrong_type_for_a_value_reference_is_refused(raw3, unzipped3, log):
    fmu, md = _ready(raw3, unzipped3, "controller")
    _refused(log, lambda: fmu.getFloat64([vr(md, "algorithm")]), "algorithm", "Int64")
    _refused(log, lambda: fmu.getInt32([vr(md, "algorithm")]), "algorithm")
    _refused(log, lambda: fmu.getInt64([vr(md, "k1")]))
    assert fmu.getInt64([vr(md, "algorithm")]) == [1]
    assert fmu.getBoolean([vr(md, "external_reference")]) == [False]


@pytest.mark.parametrize("key,output", [("plant", "phi"), ("plant", "f"), ("controller", "u"), ("controller", "kp")])
def test_setting_an_output_is_refused(raw3, unzipped3, log, key, output):
    fmu, md = _ready(raw3, unzipped3, key)
    before = fmu.getFloat64([vr(md, output)])
    _refused(log, lambda: fmu.setFloat64([vr(md, output)], [123.0]), output)
    assert fmu.getFloat64([vr(md, output)]) == before
    _step_works(fmu, md)


@pytest.mark.parametrize("key,name", [("plant", "u"), ("plant", "d_ext"), ("controller", "phi"), ("controller", "p")])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
def test_non_finite_input_is_refused(raw3, unzipped3, log, key, name, bad):
    fmu, md = _ready(raw3, unzipped3, key)
    _refused(log, lambda: fmu.setFloat64([vr(md, name)], [bad]), name)
    assert math.isfinite(fmu.getFloat64([vr(md, name)])[0])
    _step_works(fmu, md, outputs=("phi", "p", "u", "s"))


@pytest.mark.parametrize("bad", [math.nan, math.inf], ids=["nan", "inf"])
def test_non_finite_array_element_is_refused(raw3, unzipped3, log, bad):
    md = unzipped3["controller"][1]
    fmu = raw3("controller")
    fmu.enterInitializationMode(startTime=0.0)
    _refused(log, lambda: fmu.setFloat64([vr(md, "c0")], [-1.0, bad, -1.0, 1.0]), "c0")
    assert fmu.getFloat64([vr(md, "c0")], nValues=4) == [-1.0, 1.0, -1.0, 1.0]
    fmu.exitInitializationMode()
    _step_works(fmu, md, outputs=("u",))


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_bad_do_step_arguments(raw3, unzipped3, log, key):
    fmu, md = _ready(raw3, unzipped3, key)
    _refused(log, lambda: fmu.doStep(0.5, 1e-3))    # wrong currentCommunicationPoint
    _refused(log, lambda: fmu.doStep(0.0, -1e-3))   # negative step
    _refused(log, lambda: fmu.doStep(0.0, 0.0))     # zero step
    _refused(log, lambda: fmu.doStep(math.nan, 1e-3))
    _step_works(fmu, md, t=0.0)
    _refused(log, lambda: fmu.doStep(0.0, 1e-3))    # time has moved on to 1 ms
    _step_works(fmu, md, t=1e-3)


@pytest.mark.parametrize("key,name,value", [("controller", "k1", -1.0), ("controller", "u_max", -1.0),
                                            ("controller", "sigma_min", 20.0), ("plant", "alpha", 40.0)])
def test_invalid_parameter_is_refused_at_exit_initialization_and_the_instance_recovers(
        raw3, unzipped3, log, key, name, value):
    """Refused at fmi3ExitInitializationMode (range checks need all parameters), no step after
    it; fmi3Reset makes the same instance usable again with valid values."""
    md = unzipped3[key][1]
    fmu = raw3(key)
    fmu.setFloat64([vr(md, name)], [value])
    fmu.enterInitializationMode(startTime=0.0)
    _refused(log, fmu.exitInitializationMode, name)
    _refused(log, lambda: fmu.doStep(0.0, 1e-3))
    assert fmu.reset() == 0
    _init(fmu)
    _step_works(fmu, md, outputs=("phi", "p", "u"))


@pytest.mark.parametrize("value", [7, 0, -1, 4])
def test_invalid_algorithm_item_is_refused(raw3, unzipped3, log, value):
    md = unzipped3["controller"][1]
    fmu = raw3("controller")
    fmu.enterInitializationMode(startTime=0.0)
    _refused(log, lambda: fmu.setInt64([vr(md, "algorithm")], [value]), "algorithm")
    assert fmu.getInt64([vr(md, "algorithm")]) == [1]  # unchanged: mfsmc
    fmu.exitInitializationMode()
    _step_works(fmu, md, outputs=("u",))


def _do_step(fmu, t, h):
    """fmi3DoStep with its outputs: (status, terminateSimulation, earlyReturn, lastSuccessfulTime)."""
    flags, last = [c_bool(), c_bool(), c_bool()], c_double()
    try:
        fmu.fmi3DoStep(fmu.component, t, h, c_bool(True), *map(byref, flags), byref(last))
        status = 0
    except FMICallException as e:
        status = e.status
    return status, flags[1].value, flags[2].value, last.value


def test_a_step_after_the_runaway_is_refused(unzipped3, log):
    """The escaping open loop: fmi3Discard with terminateSimulation and lastSuccessfulTime = the
    step's start, never an early return; then every further step is refused, the outputs stay
    finite, fmi3Terminate and fmi3FreeInstance succeed."""
    fmu, md = _own(unzipped3, log, "plant", {"alpha": 15.0, "phi0": 1.8, "p0": 1.0})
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
        _refused(log, lambda: fmu.doStep(start, h), "terminated")
    assert all(math.isfinite(x) for x in fmu.getFloat64([vr(md, "phi"), vr(md, "p")]))
    assert fmu.terminate() == 0
    fmu.freeInstance()


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_terminate_reset_and_free_after_errors(unzipped3, log, key):
    fmu, md = _own(unzipped3, log, key)
    _refused(log, lambda: fmu.getFloat64([9999]))
    _refused(log, lambda: fmu.doStep(1.0, 1e-3))
    assert fmu.terminate() == 0
    _refused(log, lambda: fmu.doStep(0.0, 1e-3), "Terminated")
    _refused(log, fmu.terminate)
    assert fmu.reset() == 0
    _init(fmu)
    _step_works(fmu, md, outputs=("phi", "u"))
    _refused(log, lambda: fmu.setFloat64([9999], [0.0]))
    fmu.freeInstance()


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_corrupted_serialized_state_is_refused(raw3, unzipped3, log, key):
    fmu, md = _ready(raw3, unzipped3, key)
    _step_works(fmu, md, outputs=("phi", "u"))
    state = fmu.getFMUState()
    good = fmu.serializeFMUState(state)
    fmu.freeFMUState(state)
    flipped = bytearray(good)
    flipped[len(good) // 2] ^= 0x5A
    for bad in (b"", good[:-1], bytes(flipped), good + b"\0"):
        _refused(log, lambda: fmu.deserializeFMUState(bad))
    restored = fmu.deserializeFMUState(good)
    fmu.setFMUState(restored)
    fmu.freeFMUState(restored)
    _step_works(fmu, md, t=1e-3, outputs=("phi", "u"))
