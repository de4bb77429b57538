"""Misuse through FMPy's low-level FMU2Slave API: every call is refused with fmi2Error and a log
message, the Python process survives, and the instance keeps working where FMI 2.0 allows it."""

import math

import pytest
from fmpy.fmi1 import FMICallException

from support import initialize, vr

ERROR = 3


def _ready(raw, unzipped, key, start=None):
    fmu = raw(key)
    initialize(fmu, start, unzipped[key][1])
    return fmu, unzipped[key][1]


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
    values = fmu.getReal([vr(md, n) for n in outputs if any(v.name == n for v in md.modelVariables)])
    assert all(math.isfinite(v) for v in values), values


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_wrong_guid_is_refused(raw, unzipped, log, key):
    with pytest.raises(Exception, match="instantiate"):
        raw(key, guid="{00000000-0000-0000-0000-000000000000}")
    assert any("GUID" in m for m in log.errors()), log.records
    fmu, md = _ready(raw, unzipped, key)  # the right GUID still works in the same process
    _step_works(fmu, md)


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_unknown_value_reference(raw, unzipped, log, key):
    fmu, md = _ready(raw, unzipped, key)
    _refused(log, lambda: fmu.setReal([9999], [1.0]), "9999")
    _refused(log, lambda: fmu.getReal([9999]), "9999")
    _refused(log, lambda: fmu.setInteger([9999], [1]))
    _step_works(fmu, md)


@pytest.mark.parametrize("key,output", [("plant", "phi"), ("plant", "f"), ("controller", "u"), ("controller", "theta[1]")])
def test_setting_an_output_is_refused(raw, unzipped, log, key, output):
    fmu, md = _ready(raw, unzipped, key)
    before = fmu.getReal([vr(md, output)])
    _refused(log, lambda: fmu.setReal([vr(md, output)], [123.0]), output)
    assert fmu.getReal([vr(md, output)]) == before
    _step_works(fmu, md)


@pytest.mark.parametrize("key,name,value", [("plant", "alpha", 21.5), ("plant", "phi0", 1.0),
                                            ("controller", "kp0", 2.0), ("controller", "sigma_min", 0.1)])
def test_fixed_parameter_after_initialization_is_refused(raw, unzipped, log, key, name, value):
    fmu, md = _ready(raw, unzipped, key)
    before = fmu.getReal([vr(md, name)])
    _refused(log, lambda: fmu.setReal([vr(md, name)], [value]), name)
    assert fmu.getReal([vr(md, name)]) == before
    _step_works(fmu, md)


@pytest.mark.parametrize("key,name,good,bad", [("plant", "Ad", 2.0, math.inf), ("controller", "k1", 2.0, -1.0),
                                               ("controller", "u_max", 5.0, -1.0)])
def test_tunable_parameter_after_initialization_is_checked_and_kept(raw, unzipped, log, key, name, good, bad):
    fmu, md = _ready(raw, unzipped, key)
    assert next(v for v in md.modelVariables if v.name == name).variability == "tunable"
    _step_works(fmu, md)
    fmu.setReal([vr(md, name)], [good])
    assert fmu.getReal([vr(md, name)]) == [good]
    _refused(log, lambda: fmu.setReal([vr(md, name)], [bad]), name)
    assert fmu.getReal([vr(md, name)]) == [good], "a refused value replaced the tunable's"
    _step_works(fmu, md, t=1e-3)


@pytest.mark.parametrize("key,name", [("plant", "u"), ("plant", "d_ext"), ("controller", "phi"), ("controller", "p")])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
def test_non_finite_input_is_refused(raw, unzipped, log, key, name, bad):
    fmu, md = _ready(raw, unzipped, key)
    _refused(log, lambda: fmu.setReal([vr(md, name)], [bad]), name)
    assert math.isfinite(fmu.getReal([vr(md, name)])[0])
    _step_works(fmu, md, outputs=("phi", "p", "u", "s"))


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_bad_do_step_arguments(raw, unzipped, log, key):
    fmu, md = _ready(raw, unzipped, key)
    _refused(log, lambda: fmu.doStep(0.5, 1e-3))    # wrong currentCommunicationPoint
    _refused(log, lambda: fmu.doStep(0.0, -1e-3))   # negative step
    _refused(log, lambda: fmu.doStep(0.0, 0.0))     # zero step
    _refused(log, lambda: fmu.doStep(math.nan, 1e-3))
    _step_works(fmu, md, t=0.0)
    _refused(log, lambda: fmu.doStep(0.0, 1e-3))    # time has moved on to 1 ms
    _step_works(fmu, md, t=1e-3)


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_do_step_before_initialization(raw, unzipped, log, key):
    fmu = raw(key)
    _refused(log, lambda: fmu.doStep(0.0, 1e-3))
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    _refused(log, lambda: fmu.doStep(0.0, 1e-3))
    fmu.exitInitializationMode()
    _step_works(fmu, unzipped[key][1])


@pytest.mark.parametrize("key,name,value", [("controller", "k1", -1.0), ("controller", "k2", 0.0),
                                            ("controller", "u_max", -1.0), ("controller", "sigma_min", 20.0),
                                            ("plant", "alpha", 40.0), ("plant", "alpha", 14.9)])
def test_invalid_parameter_fails_initialization(raw, unzipped, log, key, name, value):
    md = unzipped[key][1]
    fmu = raw(key)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([vr(md, name)], [value])  # range checks happen when the parameters are complete
    _refused(log, fmu.exitInitializationMode, name)
    _refused(log, lambda: fmu.doStep(0.0, 1e-3))


@pytest.mark.parametrize("value", [7, 0, -1, 4])
def test_invalid_algorithm_item_is_refused(raw, unzipped, log, value):
    md = unzipped["controller"][1]
    fmu = raw("controller")
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    _refused(log, lambda: fmu.setInteger([vr(md, "algorithm")], [value]), "algorithm")
    assert fmu.getInteger([vr(md, "algorithm")]) == [1]  # unchanged: mfsmc
    fmu.exitInitializationMode()
    _step_works(fmu, md, outputs=("u",))


def test_valid_algorithm_items_are_accepted(raw, unzipped):
    md = unzipped["controller"][1]
    items = {i.name: int(i.value) for t in md.typeDefinitions if t.name == "Algorithm" for i in t.items}
    assert set(items) == {"mfsmc", "afsmc", "smc"}
    for name, value in items.items():
        fmu = raw("controller", name=name)
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setInteger([vr(md, "algorithm")], [value])
        fmu.exitInitializationMode()
        assert fmu.getInteger([vr(md, "algorithm")]) == [value]
