"""Closed loop of the two FMUs in FMPy: docs/model.md §4 acceptance for the six paper cases, both orderings,
variable steps, actuator limit, baselines, chattering, several instances per process."""

import numpy as np
import pytest

from support import CASES, assert_tracks, chattering_index, metrics
from wingrock_fmu import ClosedLoop, cosimulate, step_sizes

ORDERINGS = ("gauss-seidel", "jacobi")


@pytest.mark.parametrize("ordering", ORDERINGS)
@pytest.mark.parametrize("case,alpha,phi0,p0", CASES, ids=[c[0] for c in CASES])
def test_paper_case_tracks(run_case, case, alpha, phi0, p0, ordering):
    run = run_case(alpha, phi0, p0, ordering)
    assert len(run) == 20001
    assert run.phi[0] == phi0 and run.p[0] == p0
    assert_tracks(run)


@pytest.mark.parametrize("case,alpha,phi0,p0", CASES, ids=[c[0] for c in CASES])
def test_orderings_differ_only_by_the_sampling_delay(run_case, case, alpha, phi0, p0):
    """Gauss–Seidel: the controller sees φ(t_k) at t_k; Jacobi: φ(t_{k−1}) (one step late). (`t`
    is the nominal k·h; the FMUs' clock t += h differs by its rounding, < 4e-12 s over 20 s.)"""
    gs, ja = run_case(alpha, phi0, p0, "gauss-seidel"), run_case(alpha, phi0, p0, "jacobi")
    np.testing.assert_allclose(gs.e1, gs.phi - np.sin(gs.t), atol=1e-11)
    np.testing.assert_allclose(gs.e2, gs.p - np.cos(gs.t), atol=1e-11)
    np.testing.assert_allclose(ja.e1[1:], ja.phi[:-1] - np.sin(ja.t[1:]), atol=1e-11)
    np.testing.assert_allclose(ja.e2[1:], ja.p[:-1] - np.cos(ja.t[1:]), atol=1e-11)
    assert not np.array_equal(gs.phi, ja.phi)
    # both track the same reference, so after settling they stay within the tolerance band of each other
    late = gs.t >= 2.0
    assert np.max(np.abs(gs.phi[late] - ja.phi[late])) <= 2 * 0.01


def _alternating(stop=20.0):
    steps = np.tile([1e-3, 5e-4], int(stop / 1.5e-3))
    return np.append(steps, stop - steps.sum())


def _random(stop=20.0, seed=4):
    rng = np.random.default_rng(seed)
    steps = rng.uniform(2e-4, 2e-3, size=int(stop / 1e-3))
    t = np.cumsum(steps)
    n = np.searchsorted(t, stop)
    steps = steps[:n]
    return np.append(steps, stop - steps.sum())


@pytest.mark.parametrize("steps", [_alternating, _random], ids=["1ms-0.5ms-alternating", "random-0.2-2ms"])
@pytest.mark.parametrize("phi0,p0", [(0.2, 0.05), (1.8, 1.0)], ids=["small", "large"])
def test_variable_communication_steps_track(plant_fmu, controller_fmu, steps, phi0, p0):
    hs = steps()
    assert np.all(hs > 0) and len(np.unique(np.round(hs, 12))) > 1
    run = cosimulate(plant_fmu, controller_fmu, plant={"alpha": 25, "phi0": phi0, "p0": p0}, step=hs)
    assert len(run) == len(hs) + 1
    assert_tracks(run)


def test_open_loop_plant_result_is_independent_of_the_step_grid(unzipped, log):
    """With u held at 0 the plant's solution must not depend on the communication grid (docs/model.md §1.6, ~1e-8)."""
    from support import initialize, instantiate, vr

    d, md = unzipped["plant"]
    out_vrs = [vr(md, "phi"), vr(md, "p")]

    def run(hs):
        fmu = instantiate(d, md, log)
        try:
            initialize(fmu)
            t, samples = 0.0, {}
            for h in hs:
                fmu.doStep(t, h)
                t += h
                samples[round(t, 9)] = fmu.getReal(out_vrs)
            return samples
        finally:
            fmu.terminate()
            fmu.freeInstance()

    fixed = run(np.full(20000, 1e-3))
    alt = run(_alternating())
    common = sorted(set(fixed) & set(alt))
    assert len(common) > 10000 and 20.0 in common
    diff = max(abs(a - b) for t in common for a, b in zip(fixed[t], alt[t]))
    assert diff <= 1e-9, diff


def test_actuator_limit_binds_and_holds(plant_fmu, controller_fmu):
    plant = {"alpha": 25, "phi0": 0.2, "p0": 0.05}
    free = cosimulate(plant_fmu, controller_fmu, plant=plant)
    limited = cosimulate(plant_fmu, controller_fmu, plant=plant, controller={"u_max": 30.0})
    assert np.max(np.abs(free.u)) > 30.0  # the limit matters for this case
    assert np.max(np.abs(limited.u)) <= 30.0
    assert np.count_nonzero(np.abs(limited.u) >= 30.0 - 1e-12) >= 1  # it binds
    assert not np.array_equal(free.u, limited.u)
    assert_tracks(limited)


@pytest.mark.parametrize("algorithm", ["smc", "afsmc"])
@pytest.mark.parametrize("case,alpha,phi0,p0", [CASES[0], CASES[1], CASES[4], CASES[5]],
                         ids=[CASES[i][0] for i in (0, 1, 4, 5)])
def test_baselines_track(plant_fmu, controller_fmu, algorithm, case, alpha, phi0, p0):
    controller = {"algorithm": algorithm}
    if algorithm == "smc":
        controller["model_alpha"] = alpha
    run = cosimulate(plant_fmu, controller_fmu, plant={"alpha": alpha, "phi0": phi0, "p0": p0},
                     controller=controller)
    assert_tracks(run)


def test_baselines_are_different_controllers(run_case, plant_fmu, controller_fmu):
    """The algorithm enumeration really switches the law (not silently mfsmc)."""
    plant = {"alpha": 25, "phi0": 0.2, "p0": 0.05}
    mf = run_case(25, 0.2, 0.05)
    for alg in ("afsmc", "smc"):
        other = cosimulate(plant_fmu, controller_fmu, plant=plant, controller={"algorithm": alg}, stop=1.0)
        assert not np.allclose(other.u[:200], mf.u[:200], atol=1e-6), alg


@pytest.mark.parametrize("alpha", [15, 21.5, 25])
def test_sign_smc_chatters_mfsmc_does_not(run_case, plant_fmu, controller_fmu, alpha):
    mf = run_case(alpha, 0.2, 0.05)
    sign = cosimulate(plant_fmu, controller_fmu, plant={"alpha": alpha, "phi0": 0.2, "p0": 0.05},
                      controller={"algorithm": "smc", "model_alpha": alpha, "Phi": 0.0})
    assert np.all(np.isfinite(sign.u))
    assert chattering_index(sign.u) >= 10 * chattering_index(mf.u), (metrics(sign), metrics(mf))


def test_interleaved_instances_match_separate_runs(plant_fmu, controller_fmu, unzipped):
    """Two closed loops on the same loaded libraries, stepped alternately, equal one-at-a-time runs."""
    cases = [({"alpha": 15, "phi0": 0.2, "p0": 0.05}, {}),
             ({"alpha": 25, "phi0": 1.8, "p0": 1.0}, {"algorithm": "afsmc", "gamma_f": 5.0})]
    dirs = (unzipped["plant"][0], unzipped["controller"][0])
    extra = ("kp", "theta[1]")
    alone = [cosimulate(plant_fmu, controller_fmu, plant=p, controller=c, extra=extra) for p, c in cases]
    loops = [ClosedLoop(plant_fmu, controller_fmu, p, c, extra=extra, unzipdirs=dirs, names=(f"plant{i}", f"ctrl{i}"))
             for i, (p, c) in enumerate(cases)]
    try:
        rows = [[], []]
        hs = step_sizes(1e-3, 20.0)
        for h in hs:
            for i, loop in enumerate(loops):
                rows[i].append(loop.exchange())
                loop.step(h)
        for i, loop in enumerate(loops):
            rows[i].append(loop.exchange())
    finally:
        for loop in loops:
            loop.close()
    for i in range(2):
        together = np.array(rows[i])
        for k, name in enumerate(alone[i].names):
            if name == "t":  # the loop's clock against cosimulate's nominal k·h
                np.testing.assert_allclose(together[:, k], alone[i][name], rtol=0, atol=1e-11)
            else:
                np.testing.assert_array_equal(together[:, k], alone[i][name], err_msg=name)
