"""The closed loop in masters we did not write: FMPy's SSP master and OSP libcosim (libcosimpy); the
loop through the actuator (WingRockActuatedLoop.ssp) in FMPy's SSP master.

FMUs and the SSP come from $WINGROCK_DIST (default <repo>/dist), built by `fmu-build`.
Tracking criterion (docs/model.md §4): |e1| = |phi - sin t| <= 0.01 rad for t >= 2 s, computed from the
plant's phi so every master is judged on the same signal.
"""

from __future__ import annotations

import os
import zipfile
from pathlib import Path

import numpy as np
import pytest

from wingrock_fmu import Slave, cosimulate

REPO = Path(__file__).resolve().parents[2]

DIST = Path(os.environ.get("WINGROCK_DIST", REPO / "dist"))
PLANT = DIST / "WingRockPlant.fmu"
CONTROLLER = DIST / "WingRockController.fmu"
ACTUATOR = DIST / "WingRockActuator.fmu"
SSP = DIST / "WingRockClosedLoop.ssp"
ACTUATED_SSP = DIST / "WingRockActuatedLoop.ssp"
#: Each SSP: its components (element name, archive) in the SSD's order.
SSPS = {SSP: [("plant", PLANT), ("controller", CONTROLLER)],
        ACTUATED_SSP: [("plant", PLANT), ("controller", CONTROLLER), ("actuator", ACTUATOR)]}

H = 1e-3  # communication step (docs/model.md §5.3)
STOP = 20.0
N = round(STOP / H)
TOL_E1 = 0.01
K1, K2 = 1.0, 60.0  # controller defaults (docs/model.md §3)
# Value references (modelDescription/*.xml): plant phi, p, u; controller phi, p, u.
PLANT_PHI, PLANT_P, PLANT_U = 0, 1, 10
CTRL_PHI, CTRL_P, CTRL_U = 0, 1, 10
# The actuator's u (its state, the output) and u_cmd.
ACT_U, ACT_U_CMD = 0, 10

CONNECTIONS = [("plant", "phi", "controller", "phi"), ("plant", "p", "controller", "p"),
               ("controller", "u", "plant", "u")]


@pytest.fixture(scope="module", autouse=True)
def _artifacts():
    missing = [p for p in (PLANT, CONTROLLER, ACTUATOR, SSP, ACTUATED_SSP) if not p.is_file()]
    if missing:
        pytest.fail(f"missing {', '.join(map(str, missing))}: run `cargo run --release -p fmu-build`")


def max_e1_after(t, phi, t0=2.0):
    t, phi = np.asarray(t), np.asarray(phi)
    return float(np.max(np.abs(phi - np.sin(t))[t >= t0 - 1e-9]))


def reference_jacobi(consistent_start: bool, grid_times: bool, plant: dict | None = None) -> np.ndarray:
    """A Jacobi loop through FMPy's FMU2Slave that mimics a master's start-up and time arithmetic.

    consistent_start: u(0) computed from phi(0), p(0) (libcosim's initialisation passes) instead of
    connectors that start at 0 (FMPy's simulate_ssp). grid_times: t_k = k/1000 and h = t_{k+1} - t_k
    (libcosim's integer-nanosecond clock) instead of t += h. Returns phi(t_k), k = 0..N.
    """
    p = Slave.load(str(PLANT), "plant", plant)
    c = Slave.load(str(CONTROLLER), "controller")
    try:
        x = p.fmu.getReal([PLANT_PHI, PLANT_P])
        if consistent_start:
            c.fmu.setReal([CTRL_PHI, CTRL_P], x)
            p.fmu.setReal([PLANT_U], c.fmu.getReal([CTRL_U]))
        else:
            c.fmu.setReal([CTRL_PHI, CTRL_P], [0.0, 0.0])
            p.fmu.setReal([PLANT_U], [0.0])
        phi = np.empty(N + 1)
        phi[0] = x[0]
        t = 0.0
        for k in range(N):
            h = (k + 1) / 1000 - k / 1000 if grid_times else H
            t = k / 1000 if grid_times else t
            c.fmu.doStep(t, h)
            p.fmu.doStep(t, h)
            t += h
            x = p.fmu.getReal([PLANT_PHI, PLANT_P])
            u = c.fmu.getReal([CTRL_U])  # before the new inputs: Jacobi
            c.fmu.setReal([CTRL_PHI, CTRL_P], x)
            p.fmu.setReal([PLANT_U], u)
            phi[k + 1] = x[0]
        return phi
    finally:
        p.close()
        c.close()


# --- the SSP archive ---------------------------------------------------------------------------

def fmpy_schema(name: str):
    from lxml import etree
    import fmpy.ssp

    return etree.XMLSchema(file=str(Path(fmpy.ssp.__file__).parent / "schema" / name))


@pytest.mark.parametrize("ssp", SSPS, ids=lambda p: p.stem)
def test_ssp_layout_is_deterministic_and_carries_the_built_fmus(ssp):
    fmus = [f"resources/{fmu.name}" for _, fmu in SSPS[ssp]]
    with zipfile.ZipFile(ssp) as z:
        names = z.namelist()
        assert names[:1 + len(fmus)] == ["SystemStructure.ssd", *fmus]
        assert all(i.date_time == (1980, 1, 1, 0, 0, 0) for i in z.infolist())
        for name, (_, fmu) in zip(fmus, SSPS[ssp]):
            assert z.read(name) == fmu.read_bytes(), name


@pytest.mark.parametrize("ssp", SSPS, ids=lambda p: p.stem)
def test_ssd_and_ssvs_are_schema_valid(ssp):
    from lxml import etree

    ssd_schema = fmpy_schema("SystemStructureDescription.xsd")
    ssv_schema = fmpy_schema("SystemStructureParameterValues.xsd")
    with zipfile.ZipFile(ssp) as z:
        ssd = etree.fromstring(z.read("SystemStructure.ssd"))
        assert ssd_schema.validate(ssd), ssd_schema.error_log
        ssvs = [n for n in z.namelist() if n.endswith(".ssv")]
        assert len(ssvs) == 7  # the bound default and the six paper cases
        for n in ssvs:
            doc = etree.fromstring(z.read(n))
            assert ssv_schema.validate(doc), (n, ssv_schema.error_log)


def test_ssd_wires_spec_5():
    from fmpy.ssp.ssd import read_ssd  # validates against the schema again

    ssd = read_ssd(str(SSP))
    comps = {c.name: c for c in ssd.system.elements}
    assert set(comps) == {"plant", "controller"}
    assert comps["plant"].source == "resources/WingRockPlant.fmu"
    assert comps["controller"].source == "resources/WingRockController.fmu"
    assert all(c.type == "application/x-fmu-sharedlibrary" for c in comps.values())
    wired = [(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections]
    assert sorted(wired) == sorted(CONNECTIONS)
    kinds = {(c.name, k.name): k.kind for c in comps.values() for k in c.connectors}
    assert kinds == {("plant", "phi"): "output", ("plant", "p"): "output", ("plant", "u"): "input",
                     ("controller", "phi"): "input", ("controller", "p"): "input", ("controller", "u"): "output",
                     ("controller", "e1"): "output"}
    from lxml import etree

    with zipfile.ZipFile(SSP) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}
    exp = root.find("ssd:DefaultExperiment", ns)
    assert float(exp.get("startTime")) == 0.0 and float(exp.get("stopTime")) == STOP
    units = {k.getparent().get("name"): k.get("unit")
             for k in root.iterfind(".//ssd:Connector/ssc:Real", ns)}
    assert units == {"phi": "rad", "p": "rad/s", "u": "rad/s2", "e1": "rad"}


ACTUATED_CONNECTIONS = [("plant", "phi", "controller", "phi"), ("plant", "p", "controller", "p"),
                        ("controller", "u", "actuator", "u_cmd"), ("actuator", "u", "plant", "u")]


def test_actuated_ssd_wires_spec_9_5():
    """docs/model.md §9.5: the closed loop's wiring with the actuator in the command's path."""
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(ACTUATED_SSP))
    comps = {c.name: c for c in ssd.system.elements}
    assert {n: c.source for n, c in comps.items()} == {n: f"resources/{f.name}" for n, f in SSPS[ACTUATED_SSP]}
    wired = [(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections]
    assert sorted(wired) == sorted(ACTUATED_CONNECTIONS)
    kinds = {(c.name, k.name): k.kind for c in comps.values() for k in c.connectors}
    assert kinds == {("plant", "phi"): "output", ("plant", "p"): "output", ("plant", "u"): "input",
                     ("controller", "phi"): "input", ("controller", "p"): "input", ("controller", "u"): "output",
                     ("controller", "e1"): "output", ("actuator", "u_cmd"): "input", ("actuator", "u"): "output"}
    from lxml import etree

    with zipfile.ZipFile(ACTUATED_SSP) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}
    units = {(c.get("name"), k.get("name")): k.find("ssc:Real", ns).get("unit")
             for c in root.iterfind(".//ssd:Component", ns) for k in c.iterfind("ssd:Connectors/ssd:Connector", ns)}
    assert units[("actuator", "u_cmd")] == units[("actuator", "u")] == units[("plant", "u")] == "rad/s2"


@pytest.mark.parametrize("ssp", SSPS, ids=lambda p: p.stem)
def test_ssd_binds_the_default_set_and_ships_the_others(ssp):
    """The system binds resources/default.ssv (the FMUs' defaults); the case sets are shipped, unbound."""
    from fmpy import read_model_description
    from fmpy.ssp.ssd import read_ssd, read_ssv

    ssd = read_ssd(str(ssp))
    (binding,) = ssd.system.parameterBindings
    assert binding.source == "resources/default.ssv" and not binding.prefix
    (default,) = binding.parameterValues
    plant_md = read_model_description(str(PLANT))
    starts = {v.name: float(v.start) for v in plant_md.modelVariables if v.causality == "parameter"
              and v.type == "Real"}
    assert {p.name: float(p.value) for p in default.parameters} == {
        f"plant.{n}": starts[n] for n in ("alpha", "phi0", "p0")}
    assert all(not c.parameterBindings for c in ssd.system.elements)
    with zipfile.ZipFile(ssp) as z:
        cases = sorted(n for n in z.namelist() if n.endswith(".ssv") and n != binding.source)
    assert cases == sorted(f"resources/alpha{a}_{s}.ssv" for a in ("15", "21p5", "25") for s in ("small", "large"))
    assert read_ssv(str(ssp), resource="resources/alpha15_large.ssv").parameters


@pytest.mark.parametrize("ssp", SSPS, ids=lambda p: p.stem)
def test_ssd_has_geometry_for_graphical_editors(ssp):
    """Each component has an ElementGeometry, inside the SystemGeometry and not overlapping; each
    connector a ConnectorGeometry on the left (inputs) or right (outputs) edge."""
    from lxml import etree

    with zipfile.ZipFile(ssp) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    box = lambda e: [float(e.get(k)) for k in ("x1", "y1", "x2", "y2")]  # noqa: E731
    system = box(root.find("ssd:System/ssd:SystemGeometry", ns))
    boxes = []
    for c in root.iterfind(".//ssd:Component", ns):
        b = box(c.find("ssd:ElementGeometry", ns))
        assert system[0] <= b[0] < b[2] <= system[2] and system[1] <= b[1] < b[3] <= system[3]
        boxes.append(b)
        for k in c.iterfind("ssd:Connectors/ssd:Connector", ns):
            g = k.find("ssd:ConnectorGeometry", ns)
            x, y = float(g.get("x")), float(g.get("y"))
            assert x == (0.0 if k.get("kind") == "input" else 1.0) and 0 < y < 1, k.get("name")
    assert len(boxes) == len(SSPS[ssp])
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1], "components overlap"


# --- FMPy's SSP master -------------------------------------------------------------------------

def fmpy_ssp(parameter_set=None):
    from fmpy.ssp.simulation import simulate_ssp

    # simulate_ssp ignores the SSD's DefaultExperiment: stop_time defaults to 1 s and step_size to
    # stop_time/100, so both are given. Each row holds the connector values *after* the step that
    # starts at row["time"]; connectors start at 0 (no initial exchange); ordering is Jacobi.
    return simulate_ssp(str(SSP), stop_time=STOP, step_size=H, parameter_set=parameter_set)


def test_fmpy_ssp_master_tracks():
    r = fmpy_ssp()
    t = r["time"] + H
    assert len(r) == N and abs(t[-1] - STOP) < 1e-9
    assert np.array_equal(r["plant.phi"], r["controller.phi"])  # the wire really carries phi
    assert max_e1_after(t, r["plant.phi"]) <= TOL_E1
    print(f"FMPy SSP: final e1 = {r['plant.phi'][-1] - np.sin(t[-1]):.3e} rad")


def test_fmpy_ssp_master_is_jacobi_from_zero_connectors():
    """simulate_ssp reproduces, bit for bit, a Jacobi loop whose connectors start at 0."""
    r = fmpy_ssp()
    ref = reference_jacobi(consistent_start=False, grid_times=False)
    assert np.array_equal(r["plant.phi"], ref[1:])


def test_fmpy_ssp_applies_a_case_parameter_set():
    from fmpy.ssp.ssd import read_ssv

    ps = read_ssv(str(SSP), resource="resources/alpha25_large.ssv")
    r = fmpy_ssp(parameter_set=ps)
    ref = reference_jacobi(False, False, plant={"alpha": 25.0, "phi0": 1.8, "p0": 1.0})
    assert np.array_equal(r["plant.phi"], ref[1:])
    assert max_e1_after(r["time"] + H, r["plant.phi"]) <= TOL_E1


def actuated_jacobi(n: int) -> dict[str, np.ndarray]:
    """The loop through the actuator as FMPy's simulate_ssp runs it, by hand through FMU2Slave:
    connectors from 0, each step sets every component's inputs from the connectors, steps each
    and reads its outputs, then the connections carry the outputs over (Jacobi). Returns the
    connectors after each step k = 0..n-1."""
    p, c, a = Slave.load(str(PLANT), "plant"), Slave.load(str(CONTROLLER), "controller"), \
        Slave.load(str(ACTUATOR), "actuator")
    try:
        phi_p, u_cmd, u = [0.0, 0.0], [0.0], [0.0]
        out = {k: np.empty(n) for k in ("plant.phi", "controller.u", "actuator.u")}
        t = 0.0
        for k in range(n):
            c.fmu.setReal([CTRL_PHI, CTRL_P], phi_p)
            a.fmu.setReal([ACT_U_CMD], u_cmd)
            p.fmu.setReal([PLANT_U], u)
            for s in (p, c, a):
                s.fmu.doStep(t, H)
            phi_p, u_cmd, u = p.fmu.getReal([PLANT_PHI, PLANT_P]), c.fmu.getReal([CTRL_U]), a.fmu.getReal([ACT_U])
            out["plant.phi"][k], out["controller.u"][k], out["actuator.u"][k] = phi_p[0], u_cmd[0], u[0]
            t += H
        return out
    finally:
        for s in (p, c, a):
            s.close()


def test_fmpy_ssp_runs_the_loop_through_the_actuator_as_jacobi():
    """simulate_ssp runs WingRockActuatedLoop.ssp: 1.5 s, bit for bit the Jacobi loop of the three
    FMUs wired as its SSD says (before the runaway of docs/model.md §9.7 at about 2 s)."""
    from fmpy.ssp.simulation import simulate_ssp

    stop = 1.5
    r = simulate_ssp(str(ACTUATED_SSP), stop_time=stop, step_size=H)
    n = len(r)  # FMPy's clock, t += h, may take one step past stop - h
    assert n in (round(stop / H), round(stop / H) + 1)
    assert np.array_equal(r["plant.u"], r["actuator.u"]) and np.array_equal(r["actuator.u_cmd"], r["controller.u"])
    ref = actuated_jacobi(n)
    for name, values in ref.items():
        assert np.array_equal(r[name], values), name
    # The actuator holds its limits while the command winds up beyond them.
    assert np.max(np.abs(r["actuator.u"])) <= 20.0 < np.max(np.abs(r["controller.u"]))


def test_fmpy_ssp_stops_on_the_runaway_through_the_actuator():
    """Run on, the loop through the default actuator runs away (docs/model.md §9.7) and FMPy's SSP
    master stops on the plant's fmi2Discard, as in test_failure_semantics."""
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import fmi2Discard
    from fmpy.ssp.simulation import simulate_ssp

    with pytest.raises(FMICallException) as e:
        simulate_ssp(str(ACTUATED_SSP), stop_time=3.0, step_size=H)
    assert e.value.status == fmi2Discard


# --- OSP libcosim ------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def cosim():
    try:
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

        log_output_level(CosimLogLevel.WARNING)  # its default level traces every FMI call
    except (ImportError, OSError) as e:  # package missing, or libcosimc.so cannot be loaded here
        pytest.skip(f"libcosimpy unavailable: {e}")
    from libcosimpy import CosimEnums, CosimExecution, CosimObserver, CosimSlave

    return CosimExecution.CosimExecution, CosimObserver.CosimObserver, CosimSlave.CosimLocalSlave, CosimEnums


def run_cosim(cosim, execution, plant: int, controller: int) -> dict:
    """Runs `execution` to STOP and returns phi(t_k), u(t_k), k = 0..N, from a time-series observer."""
    _, Observer, _, enums = cosim
    obs = Observer.create_time_series(buffer_size=N + 10)
    assert execution.add_observer(obs)
    signals = {"phi": (plant, PLANT_PHI), "u": (controller, CTRL_U)}
    for slave, vr in signals.values():
        obs.start_time_series(slave, vr, enums.CosimVariableType.REAL)
    assert execution.simulate_until(int(STOP * 1e9))
    out = {}
    for name, (slave, vr) in signals.items():
        # Read in chunks: libcosimc 0.0.6 leaves the newest sample out of a read that starts at step 0.
        steps, values, start = [], [], 0
        while start <= N:
            _, s, v = obs.time_series_real_samples(slave, vr, from_step=start, sample_count=N + 1 - start)
            assert s and s[0] == start
            steps += s
            values += v
            start = s[-1] + 1
        assert steps == list(range(N + 1))
        out[name] = np.array(values)
    return out


@pytest.fixture(scope="module")
def cosim_ssp(cosim):
    Execution = cosim[0]
    # SSP 1.0 has no step size; libcosim takes it from the SSD's OSP annotation (checked in
    # test_libcosim_takes_the_step_from_the_ssp), here it is passed explicitly as well.
    ex = Execution.from_ssp_file(str(SSP), step_size=int(H * 1e9))
    return run_cosim(cosim, ex, ex.slave_index_from_instance_name("plant"),
                     ex.slave_index_from_instance_name("controller"))


_STEP_FROM_SSP = r"""
import sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
log_output_level(CosimLogLevel.WARNING)
ex = CosimExecution.from_ssp_file(ssp_path=sys.argv[1])
assert ex.step(1)
print(ex.status().current_time)
"""


def test_libcosim_takes_the_step_from_the_ssp(cosim):
    """No step given: libcosim reads 1 ms from the SSD annotation (run apart: libcosimpy 0.0.6
    crashes the process when an SSP carries no step)."""
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-c", _STEP_FROM_SSP, str(SSP)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    assert int(r.stdout.split()[-1]) == int(round(H * 1e9))


@pytest.fixture(scope="module")
def cosim_by_hand(cosim):
    Execution, _, LocalSlave, _ = cosim
    ex = Execution.from_step_size(int(H * 1e9))
    slaves = [LocalSlave(str(PLANT), "plant"), LocalSlave(str(CONTROLLER), "controller")]
    plant, controller = (ex.add_local_slave(s) for s in slaves)
    assert plant >= 0 and controller >= 0
    for out_slave, out_vr, in_slave, in_vr in [(plant, PLANT_PHI, controller, CTRL_PHI),
                                               (plant, PLANT_P, controller, CTRL_P),
                                               (controller, CTRL_U, plant, PLANT_U)]:
        assert ex.connect_real_variables(out_slave, out_vr, in_slave, in_vr) == 0  # libcosimc: 0 = success
    return run_cosim(cosim, ex, plant, controller)


@pytest.fixture(scope="module")
def fmpy_jacobi():
    return cosimulate(str(PLANT), str(CONTROLLER), step=H, stop=STOP, ordering="jacobi")


T = np.arange(N + 1) / 1000


def test_libcosim_ssp_tracks(cosim_ssp):
    assert max_e1_after(T, cosim_ssp["phi"]) <= TOL_E1
    print(f"libcosim SSP: final e1 = {cosim_ssp['phi'][-1] - np.sin(STOP):.3e} rad")


def test_libcosim_by_hand_tracks_and_equals_the_ssp_run(cosim_by_hand, cosim_ssp):
    assert max_e1_after(T, cosim_by_hand["phi"]) <= TOL_E1
    # Same FMUs, same wiring, same algorithm: the SSP loader must add nothing.
    assert np.array_equal(cosim_by_hand["phi"], cosim_ssp["phi"])


def test_libcosim_is_jacobi_with_a_consistent_start(cosim_ssp):
    """libcosim = Jacobi after initialisation passes, on its nanosecond clock: bit for bit."""
    ref = reference_jacobi(consistent_start=True, grid_times=True)
    assert np.array_equal(cosim_ssp["phi"], ref)


def test_libcosim_agrees_with_fmpy_jacobi(cosim_ssp, fmpy_jacobi):
    j = fmpy_jacobi
    assert np.allclose(j["t"], T, rtol=0, atol=1e-9)
    # The two Jacobi runs differ in one place: u on the first step. libcosim's initialisation
    # passes give u(0) from phi(0), p(0); wingrock_cosim reads u(0) before the controller has
    # seen them. To first order that perturbs the plant at t = h by dp = du0*h, dphi = du0*h^2/2,
    # i.e. the sliding variable s = k1*e2 + k2*e1 by ds = k1*dp + k2*dphi. The controller drives s
    # back to 0 and k1*e1' + k2*e1 = s passes it to e1 with gain 1/k2, so |dphi(t)| <=
    # dphi(h) + ds/k2. The factor 2 covers what this linear estimate leaves out (the adaptive
    # laws see the perturbed s too; libcosim's clock t_k = k/1000 vs t += h, which alone moves phi
    # by < 1e-6 here).
    du0 = abs(cosim_ssp["u"][0] - j["u"][0])
    assert du0 > 0, "the start-up difference this bound is built on is gone: tighten the test"
    dphi_h, ds = du0 * H**2 / 2, K1 * du0 * H + K2 * du0 * H**2 / 2
    bound = 2 * (dphi_h + ds / K2)
    gap = np.abs(cosim_ssp["phi"] - j["phi"])
    print(f"libcosim vs FMPy Jacobi: du0 = {du0:.3g}, max |dphi| = {gap.max():.3e} "
          f"(at t = {T[gap.argmax()]:.3f} s), bound {bound:.3e}; final e1: libcosim "
          f"{cosim_ssp['phi'][-1] - np.sin(STOP):.3e}, FMPy Jacobi {j['phi'][-1] - np.sin(STOP):.3e}")
    assert gap.max() <= bound
