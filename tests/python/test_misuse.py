"""Misuse through FMPy's low-level FMU2Slave and FMU3Slave APIs (each test for FMI 2.0 and 3.0):
every call is refused with an Error status and a log message, the Python process survives, and the
instance keeps working where the standard allows it. FMI 3.0 only: test_fmi3_misuse.py."""

import math

import pytest

from support import Calls, refused, step_works, vr


@pytest.fixture(params=["2.0", "3.0"])
def calls(request, raw, unzipped, raw3, unzipped3):
    """The low-level calls of one FMI version on instances of its archives."""
    if request.param == "2.0":
        return Calls("2.0", raw, unzipped)
    return Calls("3.0", raw3, unzipped3)


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_wrong_guid_is_refused(calls, log, key):
    with pytest.raises(Exception, match="instantiate"):
        calls.make(key, guid="{00000000-0000-0000-0000-000000000000}")
    assert any(calls.TOKEN[calls.version] in m for m in log.errors()), log.records
    fmu, md = calls.ready(key)  # the right GUID still works in the same process
    step_works(calls, fmu, md)


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_unknown_value_reference(calls, log, key):
    fmu, md = calls.ready(key)
    refused(log, lambda: calls.set(fmu, [9999], [1.0]), "9999")
    refused(log, lambda: calls.get(fmu, [9999]), "9999")
    refused(log, lambda: calls.set(fmu, [9999], [1], "Enumeration"))
    step_works(calls, fmu, md)


@pytest.mark.parametrize("key,output", [("plant", "phi"), ("plant", "f"), ("controller", "u"), ("controller", "kp")])
def test_setting_an_output_is_refused(calls, log, key, output):
    fmu, md = calls.ready(key)
    before = calls.get(fmu, [vr(md, output)])
    refused(log, lambda: calls.set(fmu, [vr(md, output)], [123.0]), output)
    assert calls.get(fmu, [vr(md, output)]) == before
    step_works(calls, fmu, md)


def test_setting_an_array_output_is_refused(calls, log):
    """theta: FMI 2.0's scalar element theta[1], FMI 3.0's whole 2x2 array."""
    name, n = {"2.0": ("theta[1]", 1), "3.0": ("theta", 4)}[calls.version]
    fmu, md = calls.ready("controller")
    theta = [vr(md, name)]
    before = calls.get(fmu, theta, n_values=n)
    refused(log, lambda: calls.set(fmu, theta, [123.0] * n), name)
    assert calls.get(fmu, theta, n_values=n) == before


@pytest.mark.parametrize("key,name,value", [("plant", "alpha", 21.5), ("plant", "phi0", 1.0),
                                            ("controller", "kp0", 2.0), ("controller", "sigma_min", 0.1)])
def test_fixed_parameter_after_initialization_is_refused(calls, log, key, name, value):
    fmu, md = calls.ready(key)
    before = calls.get(fmu, [vr(md, name)])
    refused(log, lambda: calls.set(fmu, [vr(md, name)], [value]), name)
    assert calls.get(fmu, [vr(md, name)]) == before
    step_works(calls, fmu, md)


@pytest.mark.parametrize("key,name,good,bad", [("plant", "Ad", 2.0, math.inf), ("controller", "k1", 2.0, -1.0),
                                               ("controller", "u_max", 5.0, -1.0)])
def test_tunable_parameter_after_initialization_is_checked_and_kept(calls, log, key, name, good, bad):
    fmu, md = calls.ready(key)
    assert next(v for v in md.modelVariables if v.name == name).variability == "tunable"
    step_works(calls, fmu, md)
    calls.set(fmu, [vr(md, name)], [good])
    assert calls.get(fmu, [vr(md, name)]) == [good]
    refused(log, lambda: calls.set(fmu, [vr(md, name)], [bad]), name)
    assert calls.get(fmu, [vr(md, name)]) == [good], "a refused value replaced the tunable's"
    step_works(calls, fmu, md, t=1e-3)


@pytest.mark.parametrize("key,name", [("plant", "u"), ("plant", "d_ext"), ("controller", "phi"), ("controller", "p")])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
def test_non_finite_input_is_refused(calls, log, key, name, bad):
    fmu, md = calls.ready(key)
    refused(log, lambda: calls.set(fmu, [vr(md, name)], [bad]), name)
    assert math.isfinite(calls.get(fmu, [vr(md, name)])[0])
    step_works(calls, fmu, md, outputs=("phi", "p", "u", "s"))


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_bad_do_step_arguments(calls, log, key):
    fmu, md = calls.ready(key)
    refused(log, lambda: fmu.doStep(0.5, 1e-3))    # wrong currentCommunicationPoint
    refused(log, lambda: fmu.doStep(0.0, -1e-3))   # negative step
    refused(log, lambda: fmu.doStep(0.0, 0.0))     # zero step
    refused(log, lambda: fmu.doStep(math.nan, 1e-3))
    step_works(calls, fmu, md, t=0.0)
    refused(log, lambda: fmu.doStep(0.0, 1e-3))    # time has moved on to 1 ms
    step_works(calls, fmu, md, t=1e-3)


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_do_step_before_initialization(calls, log, key):
    fmu = calls.make(key)
    refused(log, lambda: fmu.doStep(0.0, 1e-3))
    calls.enter(fmu)
    refused(log, lambda: fmu.doStep(0.0, 1e-3))
    fmu.exitInitializationMode()
    step_works(calls, fmu, calls.md(key))


@pytest.mark.parametrize("key,name,value", [("controller", "k1", -1.0), ("controller", "k2", 0.0),
                                            ("controller", "u_max", -1.0), ("controller", "sigma_min", 20.0),
                                            ("plant", "alpha", 40.0), ("plant", "alpha", 14.9)])
def test_invalid_parameter_fails_initialization(calls, log, key, name, value):
    """Refused at ExitInitializationMode (range checks need all parameters), no step after it;
    Reset makes the same instance usable again."""
    md = calls.md(key)
    fmu = calls.make(key)
    calls.enter(fmu)
    calls.set(fmu, [vr(md, name)], [value])  # range checks happen when the parameters are complete
    refused(log, fmu.exitInitializationMode, name)
    refused(log, lambda: fmu.doStep(0.0, 1e-3))
    assert fmu.reset() == 0
    calls.enter(fmu)
    fmu.exitInitializationMode()
    step_works(calls, fmu, md, outputs=("phi", "p", "u"))


@pytest.mark.parametrize("value", [7, 0, -1, 4])
def test_invalid_algorithm_item_is_refused(calls, log, value):
    md = calls.md("controller")
    fmu = calls.make("controller")
    calls.enter(fmu)
    algorithm = [vr(md, "algorithm")]
    refused(log, lambda: calls.set(fmu, algorithm, [value], "Enumeration"), "algorithm")
    assert calls.get(fmu, algorithm, "Enumeration") == [1]  # unchanged: mfsmc
    fmu.exitInitializationMode()
    step_works(calls, fmu, md, outputs=("u",))


def test_valid_algorithm_items_are_accepted(calls):
    md = calls.md("controller")
    items = {i.name: int(i.value) for t in md.typeDefinitions if t.name == "Algorithm" for i in t.items}
    assert set(items) == {"mfsmc", "afsmc", "smc"}
    for name, value in items.items():
        fmu = calls.make("controller", name=name)
        calls.enter(fmu)
        calls.set(fmu, [vr(md, "algorithm")], [value], "Enumeration")
        fmu.exitInitializationMode()
        assert calls.get(fmu, [vr(md, "algorithm")], "Enumeration") == [value]
