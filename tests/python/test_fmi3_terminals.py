"""The FMI 3.0 archives' terminals (terminalsAndIcons/terminalsAndIcons.xml): schema-valid, every
member an input or output of its model, and enough to wire the loops: a master that knows nothing
but the archives pairs terminals of one kind, member by member from output to input, each terminal
with exactly one other of another archive. Of plant and controller that is the closed loop, which
runs as the package's Gauss–Seidel loop; with the actuator among them the only pairing that
connects every terminal is controller → actuator → plant."""

from __future__ import annotations

import zipfile
from pathlib import Path
from typing import NamedTuple

import fmpy
import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave
from lxml import etree
from wingrock_fmu import cosimulate

PATH = "terminalsAndIcons/terminalsAndIcons.xml"
SCHEMA = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"


class Terminal(NamedTuple):
    rule: str
    kind: str
    #: member name → variable name
    members: dict[str, str]


def terminals(archive: str) -> dict[str, Terminal]:
    """Terminal name → its matching rule, kind and members."""
    root = etree.fromstring(zipfile.ZipFile(archive).read(PATH))
    return {t.get("name"): Terminal(t.get("matchingRule"), t.get("terminalKind"),
                                    {m.get("memberName"): m.get("variableName")
                                     for m in t.findall("TerminalMemberVariable")})
            for t in root.find("Terminals").findall("Terminal")}


@pytest.fixture(scope="module")
def archives(plant_fmu3, controller_fmu3, actuator_fmu3) -> list[str]:
    return [plant_fmu3, controller_fmu3, actuator_fmu3]


def test_terminals_are_schema_valid(archives):
    schema = etree.XMLSchema(file=str(SCHEMA))
    for archive in archives:
        doc = etree.fromstring(zipfile.ZipFile(archive).read(PATH))
        assert schema.validate(doc), (archive, schema.error_log)


def test_the_schema_check_can_fail(archives):
    schema = etree.XMLSchema(file=str(SCHEMA))
    doc = etree.fromstring(zipfile.ZipFile(archives[0]).read(PATH))
    del doc.find("Terminals").find("Terminal").attrib["matchingRule"]
    assert not schema.validate(doc)


def test_members_are_inputs_or_outputs(archives):
    for archive in archives:
        variables = {v.name: v for v in read_model_description(archive).modelVariables}
        for name, t in terminals(archive).items():
            assert t.rule == "plug", name
            for member, variable in t.members.items():
                assert variables[variable].causality in ("input", "output"), (archive, name, member)


Wire = tuple[int, int, int, int]  # (source archive, its value reference, destination archive, its value reference)


def candidate_pairs(archives: list[str]) -> dict[frozenset, list[Wire]]:
    """{(archive, terminal), (archive, terminal)} → its wires, for every two terminals of two archives
    that may be connected: one kind, `plug` (the same member names), each member an output on one
    side and an input on the other."""
    mds = [{v.name: v for v in read_model_description(a).modelVariables} for a in archives]
    ts = [terminals(a) for a in archives]
    found = {}
    for i in range(len(archives)):
        for j in range(i + 1, len(archives)):
            for na, ta in ts[i].items():
                for nb, tb in ts[j].items():
                    if ta.kind != tb.kind or ta.members.keys() != tb.members.keys() or "plug" != ta.rule != tb.rule:
                        continue
                    wires = []
                    for member, va in ta.members.items():
                        a, b = mds[i][va], mds[j][tb.members[member]]
                        if (a.causality, b.causality) == ("output", "input"):
                            wires.append((i, a.valueReference, j, b.valueReference))
                        elif (a.causality, b.causality) == ("input", "output"):
                            wires.append((j, b.valueReference, i, a.valueReference))
                        else:
                            break
                    else:
                        found[frozenset([(i, na), (j, nb)])] = wires
    return found


def pairings(archives: list[str]) -> list[list[frozenset]]:
    """Every way to pair each terminal of the archives with exactly one candidate partner."""
    pairs = candidate_pairs(archives)
    everything = [(i, name) for i, a in enumerate(archives) for name in terminals(a)]

    def complete(rest: list) -> list[list[frozenset]]:
        if not rest:
            return [[]]
        first = rest[0]
        return [[p] + more for p in pairs if first in p and p <= set(rest)
                for more in complete([t for t in rest if t not in p])]

    return complete(everything)


def connections(archives: list[str]) -> list[Wire]:
    """The wires of the one pairing that connects every terminal (it must be the only one)."""
    (pairing,) = pairings(archives)
    pairs = candidate_pairs(archives)
    return [w for p in pairing for w in pairs[p]]


def named(archives: list[str], wires: list[Wire]) -> set[tuple[str, str, str, str]]:
    """The wires as (source model, variable, destination model, variable)."""
    mds = [read_model_description(a) for a in archives]
    name = {(k, v.valueReference): v.name for k, md in enumerate(mds) for v in md.modelVariables}
    model = [md.modelName for md in mds]
    return {(model[i], name[i, a], model[j], name[j, b]) for i, a, j, b in wires}


def gauss_seidel(archives: list[str], wires: list[Wire], start: dict, n: int, h: float, tmp_path, read):
    """Runs the FMI 3.0 archives wired by `wires` over n steps of h, Gauss–Seidel: the wires
    propagated until the values settle (an output that follows its inputs directly, the
    controller's u, read after those inputs are set), then every FMU steps. Returns, at every
    communication point, `read` (archive, variable name) → value."""
    mds = [read_model_description(a) for a in archives]
    vr = lambda k, name: next(v.valueReference for v in mds[k].modelVariables if v.name == name)  # noqa: E731
    fmus = []
    for k, archive in enumerate(archives):
        fmu = FMU3Slave(guid=mds[k].guid, unzipDirectory=extract(archive, str(tmp_path / str(k))),
                        modelIdentifier=mds[k].coSimulation.modelIdentifier, instanceName=f"fmu{k}")
        fmu.instantiate()
        fmu.enterInitializationMode(startTime=0.0)
        for name, value in start.get(k, {}).items():
            fmu.setFloat64([vr(k, name)], [value])
        fmu.exitInitializationMode()
        fmus.append(fmu)
    watched = {key: vr(*key) for key in read}
    out = {key: [] for key in read}
    try:
        for step in range(n + 1):
            for _ in range(len(archives)):
                for i, source, j, dest in wires:
                    fmus[j].setFloat64([dest], fmus[i].getFloat64([source]))
            for (k, name), r in watched.items():
                out[k, name].append(fmus[k].getFloat64([r])[0])
            if step < n:
                for fmu in fmus:
                    fmu.doStep(currentCommunicationPoint=step * h, communicationStepSize=h)
    finally:
        for fmu in fmus:
            fmu.terminate()
            fmu.freeInstance()
    return {key: np.array(v) for key, v in out.items()}


def test_the_closed_loop_runs_wired_from_the_terminals_alone(archives, tmp_path):
    two = archives[:2]
    wires = connections(two)
    assert named(two, wires) == {("WingRockPlant", "phi", "WingRockController", "phi"),
                                 ("WingRockPlant", "p", "WingRockController", "p"),
                                 ("WingRockController", "u", "WingRockPlant", "u")}
    start = {0: {"phi0": 1.8, "p0": 1.0}}  # the paper's large start at the defaults (alpha 25)
    h, n = 1e-3, 2000
    phi = gauss_seidel(two, wires, start, n, h, tmp_path, [(0, "phi")])[0, "phi"]
    run = cosimulate(two[0], two[1], plant=start[0], step=h, stop=n * h)
    assert np.max(np.abs(phi - run["phi"])) <= 1e-12
    assert abs(run.e1[-1]) < 0.01  # and the loop tracks


def test_the_actuator_goes_between_controller_and_plant_from_the_terminals_alone(archives):
    """With the actuator, the direct controller → plant pair is still a candidate, but no pairing
    that connects every terminal uses it: the only one is controller → actuator → plant."""
    direct = frozenset([(0, "roll_command"), (1, "roll_command")])
    assert direct in candidate_pairs(archives)
    assert len(pairings(archives)) == 1 and direct not in pairings(archives)[0]
    assert named(archives, connections(archives)) == {
        ("WingRockPlant", "phi", "WingRockController", "phi"), ("WingRockPlant", "p", "WingRockController", "p"),
        ("WingRockController", "u", "WingRockActuator", "u_cmd"), ("WingRockActuator", "u", "WingRockPlant", "u")}


def test_the_loop_through_the_actuator_runs_wired_from_the_terminals_alone(archives, tmp_path):
    """1 s of the three FMUs wired by their terminals: the plant is driven by the actuator's u, the
    actuator by the controller's u, and the applied u keeps the actuator's limits (docs/model.md §9.2:
    u_max 20 rad/s², rate_max 80 rad/s³) while the command goes far beyond them (§9.7)."""
    h, n = 1e-3, 1000
    read = [(0, "u"), (1, "u"), (2, "u_cmd"), (2, "u"), (0, "phi")]
    r = gauss_seidel(archives, connections(archives), {}, n, h, tmp_path, read)
    assert np.array_equal(r[0, "u"], r[2, "u"]) and np.array_equal(r[2, "u_cmd"], r[1, "u"])
    u = r[2, "u"]
    assert np.max(np.abs(u)) <= 20.0 and np.max(np.abs(np.diff(u))) <= 80.0 * h * (1 + 1e-12)
    assert np.max(np.abs(r[1, "u"])) > 100.0 and np.max(np.abs(u)) > 19.0
    assert np.all(np.isfinite(r[0, "phi"]))
