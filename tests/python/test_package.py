"""The Python side as users get it (the wheel: test_wheel.py): values
converted by their declared type, per-step inputs, the ME controller's default sample period, no
extracted FMU folders left behind, and a run the FMU ends kept as a result with its status."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest
import wingrock_fmu
from fmpy.fmi1 import FMICallException
from wingrock_fmu import ClosedLoop, Slave, Terminated, cosimulate
from wingrock_fmu.cosim import Result

REPO = Path(__file__).resolve().parents[2]


def test_the_tests_import_the_installed_package():
    """No sys.path entry of the repository's python/ folder: the package comes from the install."""
    assert str(REPO / "python") not in sys.path[:1]
    from importlib.metadata import distribution

    assert distribution("wingrock-fmu").version


# ---------------------------------------------------------------- values by declared type

def test_boolean_given_as_text_is_parsed_not_truthy(plant_fmu, controller_fmu):
    """`"false"` keeps the external reference off: e1 at 1 ms and u(0) of the default run (with
    bool("false") == True the reference switched on: e1 = 0.200049, u = -3)."""
    default = cosimulate(plant_fmu, controller_fmu, stop=0.001)
    for off in ("false", "False", False, 0):
        run = cosimulate(plant_fmu, controller_fmu, controller={"external_reference": off}, stop=0.001)
        assert run.e1[1] == default.e1[1] and run.u[0] == default.u[0] == 57.0, off
        assert abs(run.e1[1] - 0.199079) < 1e-6
    on = cosimulate(plant_fmu, controller_fmu, controller={"external_reference": "true"}, stop=0.001)
    assert abs(on.e1[1] - 0.200049) < 1e-6 and on.u[0] == -3.0


@pytest.mark.parametrize("start,error", [
    ({"external_reference": "nope"}, "is a Boolean"),
    ({"external_reference": 2}, "is a Boolean"),
    ({"k2": True}, "is a Real"),
    ({"k2": "sixty"}, "is a Real"),
    ({"k2": [60.0]}, "is a Real"),
    ({"algorithm": "fuzzy"}, "not an item of algorithm"),
    ({"algorithm": 7}, "not an item of algorithm"),
    ({"algorithm": True}, "not an item of algorithm"),
])
def test_a_value_of_the_wrong_type_is_refused_with_its_name(controller_fmu, start, error, tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    with pytest.raises((TypeError, ValueError), match=error):
        Slave.load(controller_fmu, "controller", start)
    assert list(tmp_path.iterdir()) == []  # the extracted copy is gone


def test_numbers_as_text_and_dash_spelled_names(plant_fmu, controller_fmu):
    a = cosimulate(plant_fmu, controller_fmu, plant={"omega-d": "8", "phi0": "0.3"}, stop=0.05)
    b = cosimulate(plant_fmu, controller_fmu, plant={"omega_d": 8.0, "phi0": 0.3}, stop=0.05)
    np.testing.assert_array_equal(a.rows, b.rows)


# ---------------------------------------------------------------- per-step inputs

def test_constant_d_ext_equals_a_constant_disturbance(plant_fmu, controller_fmu):
    """d_ext = 0.3 set at every point equals Ad = 0.3 with omega_d = 0 (Ad·cos 0 = 0.3)."""
    for ordering in ("gauss-seidel", "jacobi"):
        via_input = cosimulate(plant_fmu, controller_fmu, plant={"Ad": 0.0}, inputs={"d_ext": lambda t: 0.3},
                               stop=1.0, ordering=ordering)
        via_param = cosimulate(plant_fmu, controller_fmu, plant={"Ad": 0.3, "omega_d": 0.0}, stop=1.0,
                               ordering=ordering)
        np.testing.assert_allclose(via_input.rows.tolist(), via_param.rows.tolist(), rtol=1e-13, atol=1e-15)
        plain = cosimulate(plant_fmu, controller_fmu, plant={"Ad": 0.0}, stop=1.0, ordering=ordering)
        assert np.max(np.abs(plain.phi - via_input.phi)) > 1e-4


def test_samples_and_functions_give_the_same_input(plant_fmu, controller_fmu):
    times, values = np.array([0.0, 0.5, 1.0]), np.array([0.0, 2.0, -1.0])
    gust = cosimulate(plant_fmu, controller_fmu, inputs={"plant.d_ext": (times, values)}, stop=1.0)
    same = cosimulate(plant_fmu, controller_fmu, inputs={"d_ext": lambda t: float(np.interp(t, times, values))},
                      stop=1.0)
    np.testing.assert_array_equal(gust.rows, same.rows)


def test_an_external_reference_through_inputs(plant_fmu, controller_fmu):
    run = cosimulate(plant_fmu, controller_fmu, controller={"external_reference": True},
                     inputs={"phi_ref": lambda t: 0.1 * t, "p_ref": lambda t: 0.1}, stop=0.5)
    np.testing.assert_allclose(run.e1, run.phi - 0.1 * run.t, atol=1e-12)
    np.testing.assert_allclose(run.e2, run.p - 0.1, atol=1e-12)


@pytest.mark.parametrize("inputs,error", [({"u": lambda t: 0.0}, "wired"), ({"controller.phi": lambda t: 0.0}, "wired"),
                                          ({"gust": lambda t: 0.0}, "not an input"),
                                          ({"d_ext": "0.3"}, "function of t")])
def test_bad_inputs_are_refused(plant_fmu, controller_fmu, inputs, error, tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    with pytest.raises((KeyError, ValueError, TypeError), match=error):
        cosimulate(plant_fmu, controller_fmu, inputs=inputs, stop=0.01)
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------- the ME controller's sample period

def test_me_controller_takes_its_sample_period_from_the_step(plant_fmu, controller_fmu):
    """No `sample_period` given: a 2 ms step works (it was a ValueError) and equals the CS loop."""
    me = cosimulate(plant_fmu, controller_fmu, plant={"phi0": 1.8, "p0": 1.0}, step=2e-3, stop=2.0,
                    plant_interface="model-exchange", controller_interface="model-exchange")
    cs = cosimulate(plant_fmu, controller_fmu, plant={"phi0": 1.8, "p0": 1.0}, step=2e-3, stop=2.0)
    assert len(me) == len(cs) == 1001
    assert np.max(np.abs(me.phi - cs.phi)) < 1e-6


# ---------------------------------------------------------------- extracted folders

def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_helpers_delete_their_extractions_also_on_errors(plant_fmu, controller_fmu, tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    cosimulate(plant_fmu, controller_fmu, stop=0.01)
    with ClosedLoop(plant_fmu, controller_fmu) as loop:
        loop.run(np.full(3, 1e-3))
    with pytest.raises(RuntimeError, match="boom"), ClosedLoop(plant_fmu, controller_fmu) as loop:
        raise RuntimeError("boom")
    with pytest.raises(FMICallException):  # a refused start value (fmi2Error) during initialization
        cosimulate(plant_fmu, controller_fmu, plant={"alpha": 40}, stop=0.01)
    with pytest.raises(FMICallException):  # the controller refuses, the plant was already made
        cosimulate(plant_fmu, controller_fmu, controller={"k2": -1.0}, stop=0.01)
    assert _leftovers(tmp_path) == []


def _run_example(tmp_path: Path, dist: Path, prelude: str = "") -> subprocess.CompletedProcess[str]:
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    script = prelude + f"import runpy; runpy.run_path({str(REPO / 'examples' / 'fmpy_closed_loop.py')!r}, run_name='__main__')"
    env = {**os.environ, "TMPDIR": str(tmp), "WINGROCK_DIST": str(dist), "MPLBACKEND": "Agg"}
    return subprocess.run([sys.executable, "-c", script], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=300)


def test_example_leaves_no_extracted_folders(tmp_path, dist):
    done = _run_example(tmp_path, dist)
    assert done.returncode == 0, done.stderr
    assert "final |e1|" in done.stdout and (tmp_path / "fmpy_closed_loop.png").is_file()
    assert _leftovers(tmp_path / "tmp") == []


def test_example_leaves_no_extracted_folders_when_a_step_fails(tmp_path, dist):
    fail = ("import fmpy.fmi2 as f\n"
            "calls = [0]\n"
            "step = f.FMU2Slave.doStep\n"
            "def failing(self, *a, **k):\n"
            "    calls[0] += 1\n"
            "    if calls[0] > 100: raise RuntimeError('injected failure')\n"
            "    return step(self, *a, **k)\n"
            "f.FMU2Slave.doStep = failing\n")
    done = _run_example(tmp_path, dist, fail)
    assert done.returncode != 0 and "injected failure" in done.stderr, done.stderr
    assert _leftovers(tmp_path / "tmp") == []


# ---------------------------------------------------------------- a run the FMU ends

def test_model_exchange_runaway_returns_the_rows_and_a_status(plant_fmu, controller_fmu):
    """The open-loop large start at α = 15 (u_max ≈ 0) escapes; the ME plant ends the run with
    terminateSimulation: the rows up to there and the status, no exception."""
    run = cosimulate(plant_fmu, controller_fmu, plant={"alpha": 15, "phi0": 1.8, "p0": 1.0},
                     controller={"u_max": 1e-6}, plant_interface="model-exchange", stop=20.0)
    assert isinstance(run, Result) and run.status.terminated and run.status.fmu == "plant"
    assert len(run) > 100 and run.t[-1] < 20.0 and run.t[-1] <= run.status.time < run.t[-1] + 1e-3
    assert "admissible region" in run.status.reason, run.status
    assert np.all(np.isfinite(run.rows.tolist()))


class _DiscardingFmu:
    """A stand-in FMU2Slave whose step ends the simulation the standard way at `last` (FMI 2.0
    §4.2.2: fmi2Discard, then fmi2Terminated = true and fmi2LastSuccessfulTime)."""

    def __init__(self, status: int, terminated: bool, last: float):
        self.status, self.terminated, self.last = status, terminated, last

    def doStep(self, currentCommunicationPoint: float, communicationStepSize: float) -> None:  # noqa: N802, N803
        raise FMICallException("fmi2DoStep", self.status)

    def getBooleanStatus(self, kind: int) -> bool:  # noqa: N802
        assert kind == 3  # fmi2Terminated
        return self.terminated

    def getRealStatus(self, kind: int) -> float:  # noqa: N802
        assert kind == 2  # fmi2LastSuccessfulTime
        return self.last


def _stand_in(fmu: _DiscardingFmu) -> Slave:
    slave = Slave(fmu, {}, {}, "", time=1.0, owns_unzipdir=False, name="plant")
    slave.messages.append((2, "fmi2DoStep: plant state ran away at t = 1.0004 s"))
    return slave


def test_discard_with_terminated_is_the_end_of_the_run():
    slave = _stand_in(_DiscardingFmu(2, True, 1.0))
    with pytest.raises(Terminated) as stop:
        slave.step(1e-3)
    assert stop.value.time == 1.0 and stop.value.fmu == "plant"
    assert stop.value.reason == "plant state ran away at t = 1.0004 s"


@pytest.mark.parametrize("status,terminated", [(3, True), (2, False)])
def test_an_error_or_a_discard_without_terminated_still_raises(status, terminated):
    with pytest.raises(FMICallException):
        _stand_in(_DiscardingFmu(status, terminated, 1.0)).step(1e-3)


def test_a_terminated_step_keeps_the_rows_of_the_loop(plant_fmu, controller_fmu, monkeypatch):
    """The closed loop turns `Terminated` from a step into the rows so far and the status."""
    with ClosedLoop(plant_fmu, controller_fmu) as loop:
        real_step = loop.plant.step

        def step(h: float) -> None:
            if loop.time >= 0.05 - 1e-12:
                raise Terminated(loop.time, "plant", "ran away")
            real_step(h)

        monkeypatch.setattr(loop.plant, "step", step)
        run = loop.run(np.full(100, 1e-3))
    assert len(run) == 51 and abs(run.t[-1] - 0.05) < 1e-12
    assert run.status.terminated and run.status.reason == "ran away" and run.status.fmu == "plant"


def test_public_names():
    for name in ("cosimulate", "ClosedLoop", "Slave", "MePlant", "MeController", "Result", "Status", "Terminated",
                 "fmi2_callbacks", "step_sizes", "COLUMNS"):
        assert hasattr(wingrock_fmu, name), name


def test_co_simulation_runaway_returns_the_rows_and_a_status(plant_fmu, controller_fmu):
    """With the plant's standard ending (fmi2Discard, fmi2Terminated, fmi2LastSuccessfulTime) the
    escaping case returns its rows up to the runaway and the plant's reason."""
    run = cosimulate(plant_fmu, controller_fmu, plant={"alpha": 15, "phi0": 1.8, "p0": 1.0},
                     controller={"u_max": 1e-6}, stop=20.0)
    assert run.status.terminated and run.status.fmu == "plant" and "ran away" in run.status.reason, run.status
    assert len(run) > 100 and run.t[-1] < 20.0 and abs(run.status.time - run.t[-1]) < 1e-9
