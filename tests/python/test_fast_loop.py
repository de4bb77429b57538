"""Issue 30: the package's fast loop (`wingrock_fmu._fast`, the default of `ClosedLoop.run`,
`cosimulate`, `simulate` and the Dask sweep's cases) does what the reference loop
(`reference=True`: `ClosedLoop.exchange` / `step` through FMPy's methods) does, bit for bit: the
rows (the raw float64 bits, NaN payloads included), the FMUs' log messages, the exceptions
(`FMUError` with its function, status, FMU and reason; `Terminated`; a refused input), the rows a
runaway leaves and its `Status`, and the clocks the loop and its units are left at. FMI 2.0 and 3.0,
both orderings, the plant's and the controller's Model Exchange interfaces; issue 28: the loop
through the actuator (controller → actuator → plant) the same way."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from wingrock_fmu import ClosedLoop, FMUError, Terminated, nominal_times, simulate, step_sizes
from wingrock_fmu import sweep as fmu_sweep

LARGE = {"alpha": 25, "phi0": 1.8, "p0": 1.0}
RUNAWAY = {"alpha": 15, "phi0": 1.8, "p0": 1.0}
OPEN_LOOP = {"u_max": 1e-6}
#: Extra outputs that exercise the selection's picks: FMI 3.0 array elements out of order (`c[1,2]`,
#: then `c[1,1]`, read with the whole array once) and a whole array.
EXTRA = ("kp", "c[1,2]", "theta", "c[1,1]")


def bits(run: Any) -> np.ndarray:
    """A run's rows as the raw bits of their float64 values (a NaN equals itself only if its
    payload does)."""
    raw = np.ascontiguousarray(run.rows).view(np.float64).reshape(len(run), -1)
    return raw.view(np.uint64)


def described(error: BaseException) -> tuple[Any, ...]:
    cause = error.__cause__
    return (type(error), str(error), getattr(error, "function", None), getattr(error, "status", None),
            getattr(error, "fmu", None), getattr(error, "reason", None), getattr(error, "time", None),
            type(cause), str(cause) if cause is not None else None)


def outcome(make: Callable[..., ClosedLoop], reference: bool, steps: Any, times: Any = None,
            prepare: Callable[[ClosedLoop], None] | None = None) -> dict[str, Any]:
    """One loop made by `make(logger=...)`, run the reference or the fast way: what came out of it."""
    records: list[tuple[str, int, str, str]] = []
    with make(logger=lambda *r: records.append(r)) as loop:
        if prepare is not None:
            prepare(loop)
        assert loop.runs_fast(), "the fast loop would not run for this loop"
        got: dict[str, Any] = {}
        try:
            run = loop.run(steps, times, reference=reference)
            got.update(names=run.names, status=run.status, bits=bits(run))
        except Exception as e:  # compared between the two paths below
            got.update(raised=described(e))
        got.update(clocks=(loop.time, *(unit.time for _, unit in loop.units())), records=records,
                   kept=tuple(list(unit.messages) for _, unit in loop.units()))
    return got


def assert_same(make: Callable[..., ClosedLoop], steps: Any, times: Any = None,
                prepare: Callable[[ClosedLoop], None] | None = None) -> dict[str, Any]:
    before = outcome(make, True, steps, times, prepare)
    now = outcome(make, False, steps, times, prepare)
    assert now.keys() == before.keys(), (before.get("raised"), now.get("raised"))
    for key in before:
        if key == "bits":
            assert now[key].shape == before[key].shape, (now[key].shape, before[key].shape)
            assert np.array_equal(now[key], before[key]), f"rows differ at {np.argwhere(now[key] != before[key])[:5]}"
        else:
            assert now[key] == before[key], (key, before[key], now[key])
    return now


def loop_of(plant_fmu: str, controller_fmu: str, **options: Any) -> Callable[..., ClosedLoop]:
    return lambda **more: ClosedLoop(plant_fmu, controller_fmu, **{**options, **more})


@pytest.fixture(params=["2.0", "3.0"])
def fmus(request, plant_fmu, controller_fmu, plant_fmu3, controller_fmu3) -> tuple[str, str]:
    return (plant_fmu, controller_fmu) if request.param == "2.0" else (plant_fmu3, controller_fmu3)


ORDERINGS = ["gauss-seidel", "jacobi"]


@pytest.mark.parametrize("ordering", ORDERINGS)
def test_the_large_case_is_bit_identical(fmus, ordering):
    now = assert_same(loop_of(*fmus, plant=LARGE, ordering=ordering), step_sizes(1e-3, 20.0), nominal_times(1e-3, 20.0))
    assert not now["status"].terminated and now["bits"].shape == (20001, 9)


@pytest.mark.parametrize("ordering", ORDERINGS)
def test_extras_inputs_uneven_steps_and_the_masters_clock(fmus, ordering):
    """Picked extras (an array element, a whole array, u again), per-step inputs of both FMUs
    (a function and samples), steps of several sizes, the `t` column from the master's clock."""
    rng = np.random.default_rng(3)
    steps = rng.uniform(2e-4, 2e-3, 2000)
    inputs = {"d_ext": lambda t: 0.3 * (t > 0.5), "phi_ref": ([0.0, 1.0, 3.0], [0.0, 0.2, -0.1])}
    now = assert_same(loop_of(*fmus, plant=LARGE, controller={"external_reference": True}, ordering=ordering,
                              extra=EXTRA, inputs=inputs), steps)
    assert now["bits"].shape[1] == 9 + 1 + 1 + 4 + 1 and not now["status"].terminated


@pytest.mark.long
@pytest.mark.parametrize("ordering", ORDERINGS)
def test_a_runaway_ends_both_the_same_way(fmus, ordering):
    """fmi2Discard with fmi2Terminated (fmi3Discard with terminateSimulation): the same rows up to
    the last point, the same status, log messages and clocks."""
    now = assert_same(loop_of(*fmus, plant=RUNAWAY, controller=OPEN_LOOP, ordering=ordering),
                      step_sizes(1e-3, 20.0), nominal_times(1e-3, 20.0))
    assert now["status"].terminated and now["status"].fmu == "plant" and "ran away" in now["status"].reason
    assert 100 < len(now["bits"]) < 20001 and now["records"], now["status"]


@pytest.mark.parametrize("ordering", ORDERINGS)
def test_a_refused_step_raises_the_same_fmu_error(fmus, ordering):
    """The controller's clock put off the FMU's (a misuse the FMU refuses with an error): the same
    FMUError (function, status, FMU, reason), message and clocks."""
    def off(loop: ClosedLoop) -> None:
        loop.controller.time = 0.5

    now = assert_same(loop_of(*fmus, plant=LARGE, ordering=ordering), step_sizes(1e-3, 1.0), prepare=off)
    kind, _, function, status, fmu, reason, *_ = now["raised"]
    assert kind is FMUError and function.endswith("DoStep") and status == 3 and fmu == "controller" and reason


@pytest.mark.long
def test_a_run_after_the_end_is_refused_the_same_way(fmus):
    """A second run after a runaway: the terminated plant refuses a call of the second run."""
    def ended(loop: ClosedLoop) -> None:
        assert loop.run(step_sizes(1e-3, 20.0)).status.terminated

    now = assert_same(loop_of(*fmus, plant=RUNAWAY, controller=OPEN_LOOP), step_sizes(1e-3, 0.1), prepare=ended)
    assert now["raised"][0] is FMUError and now["raised"][4] == "plant", now["raised"]


def test_a_refused_input_value_is_refused_at_the_same_point(fmus):
    now = assert_same(loop_of(*fmus, plant=LARGE, inputs={"d_ext": lambda t: float("nan") if t > 0.05 else 0.0}),
                      step_sizes(1e-3, 1.0))
    assert now["raised"][0] is ValueError and "is nan at t = 0.05" in now["raised"][1], now["raised"]


@pytest.mark.parametrize("ordering", ORDERINGS)
def test_the_model_exchange_plant(fmus, ordering):
    now = assert_same(loop_of(*fmus, plant=LARGE, ordering=ordering, plant_interface="model-exchange"),
                      step_sizes(1e-3, 1.0), nominal_times(1e-3, 1.0))
    assert now["bits"].shape == (1001, 9)


@pytest.mark.long
def test_the_model_exchange_plant_runaway(fmus):
    now = assert_same(loop_of(*fmus, plant=RUNAWAY, controller=OPEN_LOOP, plant_interface="model-exchange"),
                      step_sizes(1e-3, 20.0), nominal_times(1e-3, 20.0))
    assert now["status"].terminated and "admissible region" in now["status"].reason


@pytest.mark.parametrize("plant_interface", ["co-simulation", "model-exchange"])
def test_the_model_exchange_controller(fmus, plant_interface):
    now = assert_same(loop_of(*fmus, plant=LARGE, plant_interface=plant_interface, step=2e-3,
                              controller_interface="model-exchange", extra=EXTRA),
                      step_sizes(2e-3, 1.0), nominal_times(2e-3, 1.0))
    assert now["bits"].shape[0] == 501


def test_a_replaced_method_runs_the_reference_loop(plant_fmu, controller_fmu, monkeypatch):
    """A loop whose unit's step was patched (as tests do) is not replicated: run() takes the
    reference path, which calls the patched method."""
    with ClosedLoop(plant_fmu, controller_fmu) as loop:
        calls = []
        real = loop.plant.step
        monkeypatch.setattr(loop.plant, "step", lambda h: (calls.append(h), real(h)))
        assert not loop.runs_fast()
        run = loop.run(np.full(10, 1e-3))
    assert len(run) == 11 and len(calls) == 10


# ---------------------------------------------------------------- one archive: simulate

def _simulate_both(archive: str, **options: Any) -> tuple[Any, Any]:
    out = []
    for reference in (True, False):
        records: list[tuple[str, int, str, str]] = []
        try:
            run = simulate(archive, logger=lambda *r: records.append(r), reference=reference, **options)
            out.append((run.names, run.status, bits(run), records))
        except Exception as e:
            out.append((described(e), records))
    return out[0], out[1]


@pytest.mark.long
def test_simulate_is_bit_identical(plant_fmu, controller_fmu, plant_fmu3, controller_fmu3):
    for controller in (controller_fmu, controller_fmu3):
        before, now = _simulate_both(controller, start_values={"algorithm": "mfsmc"}, stop=1.0,
                                     inputs={"phi": lambda t: 0.3 - 0.1 * t, "p": ([0.0, 1.0], [0.1, -0.1])},
                                     outputs=["u", "e1", "c[2,1]", "theta", "c[1,1]"])
        assert before[:2] == now[:2] and np.array_equal(before[2], now[2]) and before[3] == now[3]
    for plant in (plant_fmu, plant_fmu3):  # the open-loop runaway: fmi2Discard / fmi3Discard, terminate
        before, now = _simulate_both(plant, start_values=RUNAWAY, stop=20.0, inputs={"d_ext": lambda t: 0.0})
        assert before[1].terminated and before[:2] == now[:2] and np.array_equal(before[2], now[2])
        assert before[3] == now[3] and before[3]


# ---------------------------------------------------------------- the Dask sweep's cases

@pytest.mark.long
def test_sweep_cases_give_the_same_figures(plant_fmu, controller_fmu):
    """`run_case` on this process's cached instances, both ways (a finished run, a runaway, Jacobi,
    the ME plant): the same metric columns, compared as bits."""
    plant, controller = (("p", plant_fmu), ("c", controller_fmu))
    cases = [{"alpha": 25.0, "phi0": 1.8, "p0": 1.0}, {**RUNAWAY, **OPEN_LOOP},
             {"phi0": 0.2, "p0": 0.05, "ordering": "jacobi"}, {"phi0": 1.0, "p0": 0.0, "interface": "me"}]
    try:
        for case in cases:
            stop = 11.0 if case.get("interface") == "me" else 20.0
            got = [fmu_sweep.run_case(dict(case), plant, controller, 1e-3, stop, reference=r) for r in (True, False)]
            assert got[0].keys() == got[1].keys(), got
            for key, value in got[0].items():
                other = got[1][key]
                if isinstance(value, float):
                    assert np.float64(value).view(np.uint64) == np.float64(other).view(np.uint64), (key, got)
                else:
                    assert value == other, (key, got)
    finally:
        fmu_sweep.release_worker()


# ---------------------------------------------------------------- issue 28: through the actuator

#: The paper's small start at 25°: through the default actuator it runs away within 2 s
#: (docs/model.md §9.7); with the rate limit lifted to 200 rad/s³ at 50 ms it tracks.
SMALL = {"alpha": 25, "phi0": 0.2, "p0": 0.05}
LIFTED = {"tau": 0.05, "rate_max": 200.0}


@pytest.fixture(params=["2.0", "3.0"])
def three(request, plant_fmu, controller_fmu, actuator_fmu, plant_fmu3, controller_fmu3,
          actuator_fmu3) -> tuple[str, str, str]:
    """(plant, controller, actuator) archives of one FMI version."""
    if request.param == "2.0":
        return plant_fmu, controller_fmu, actuator_fmu
    return plant_fmu3, controller_fmu3, actuator_fmu3


def actuated_loop_of(plant_fmu: str, controller_fmu: str, actuator_fmu: str, **options: Any) -> Callable[..., ClosedLoop]:
    return lambda **more: ClosedLoop(plant_fmu, controller_fmu, actuator_fmu=actuator_fmu, **{**options, **more})


@pytest.mark.parametrize("ordering", ORDERINGS)
def test_the_actuated_loop_is_bit_identical(three, ordering):
    """20 s through an actuator that lets MF-SMC track; the applied u is the column after COLUMNS."""
    now = assert_same(actuated_loop_of(*three, plant=SMALL, actuator=LIFTED, ordering=ordering),
                      step_sizes(1e-3, 20.0), nominal_times(1e-3, 20.0))
    assert not now["status"].terminated and now["bits"].shape == (20001, 10)
    assert now["names"][9] == "u_applied" and len(now["clocks"]) == 4 and len(now["kept"]) == 3


@pytest.mark.parametrize("ordering", ORDERINGS)
def test_the_actuated_loop_with_extras_inputs_and_uneven_steps(three, ordering):
    rng = np.random.default_rng(28)
    steps = rng.uniform(2e-4, 2e-3, 2000)
    inputs = {"d_ext": lambda t: 0.3 * (t > 0.5), "phi_ref": ([0.0, 1.0, 3.0], [0.0, 0.2, -0.1])}
    now = assert_same(actuated_loop_of(*three, plant=SMALL, actuator=LIFTED, controller={"external_reference": True},
                                       ordering=ordering, extra=EXTRA, inputs=inputs), steps)
    assert now["bits"].shape[1] == 9 + 1 + 1 + 1 + 4 + 1 and now["names"][9:11] == ("u_applied", "kp")


@pytest.mark.parametrize("ordering", ORDERINGS)
def test_the_runaway_through_the_default_actuator_ends_both_the_same_way(three, ordering):
    now = assert_same(actuated_loop_of(*three, plant=SMALL, ordering=ordering),
                      step_sizes(1e-3, 20.0), nominal_times(1e-3, 20.0))
    assert now["status"].terminated and now["status"].fmu == "plant" and "ran away" in now["status"].reason
    assert 1000 < len(now["bits"]) < 2500 and now["records"], now["status"]


@pytest.mark.parametrize("ordering", ORDERINGS)
def test_a_refused_actuator_step_raises_the_same_fmu_error(three, ordering):
    def off(loop: ClosedLoop) -> None:
        assert loop.actuator is not None
        loop.actuator.time = 0.5

    now = assert_same(actuated_loop_of(*three, plant=SMALL, ordering=ordering), step_sizes(1e-3, 1.0), prepare=off)
    kind, _, function, status, fmu, reason, *_ = now["raised"]
    assert kind is FMUError and function.endswith("DoStep") and status == 3 and fmu == "actuator" and reason


def test_the_actuated_loop_with_the_model_exchange_plant(three):
    now = assert_same(actuated_loop_of(*three, plant=SMALL, actuator=LIFTED, plant_interface="model-exchange"),
                      step_sizes(1e-3, 1.0), nominal_times(1e-3, 1.0))
    assert now["bits"].shape == (1001, 10)


def test_the_actuated_loop_with_the_model_exchange_controller(three):
    now = assert_same(actuated_loop_of(*three, plant=SMALL, actuator=LIFTED, step=2e-3,
                                       controller_interface="model-exchange", extra=EXTRA),
                      step_sizes(2e-3, 1.0), nominal_times(2e-3, 1.0))
    assert now["bits"].shape[0] == 501


def test_an_fmi3_actuator_in_an_fmi2_loop(plant_fmu, controller_fmu, actuator_fmu3):
    now = assert_same(actuated_loop_of(plant_fmu, controller_fmu, actuator_fmu3, plant=SMALL, actuator=LIFTED),
                      step_sizes(1e-3, 2.0), nominal_times(1e-3, 2.0))
    assert now["bits"].shape == (2001, 10)


def test_a_replaced_actuator_method_runs_the_reference_loop(plant_fmu, controller_fmu, actuator_fmu, monkeypatch):
    with ClosedLoop(plant_fmu, controller_fmu, actuator_fmu=actuator_fmu) as loop:
        assert loop.actuator is not None and loop.runs_fast()
        calls = []
        real = loop.actuator.step
        monkeypatch.setattr(loop.actuator, "step", lambda h: (calls.append(h), real(h)))
        assert not loop.runs_fast()
        run = loop.run(np.full(10, 1e-3))
    assert len(run) == 11 and len(calls) == 10
