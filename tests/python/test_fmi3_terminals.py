"""The FMI 3.0 archives' terminals (terminalsAndIcons/terminalsAndIcons.xml): schema-valid, every
member an input or output of its model, and enough to wire the closed loop: a master that knows
nothing but the two archives connects them by terminal name and member name and gets the same
run as the package's Gauss–Seidel loop."""

from __future__ import annotations

import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave
from lxml import etree
from wingrock_fmu import cosimulate

PATH = "terminalsAndIcons/terminalsAndIcons.xml"
SCHEMA = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"


def terminals(archive: str) -> dict[str, tuple[str, dict[str, str]]]:
    """Terminal name → (matching rule, member name → variable name)."""
    root = etree.fromstring(zipfile.ZipFile(archive).read(PATH))
    return {t.get("name"): (t.get("matchingRule"), {m.get("memberName"): m.get("variableName")
                                                     for m in t.findall("TerminalMemberVariable")})
            for t in root.find("Terminals").findall("Terminal")}


@pytest.fixture(scope="module")
def archives(plant_fmu3, controller_fmu3) -> list[str]:
    return [plant_fmu3, controller_fmu3]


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
        for name, (rule, members) in terminals(archive).items():
            assert rule == "plug", name
            for member, variable in members.items():
                assert variables[variable].causality in ("input", "output"), (archive, name, member)


def connections(archives: list[str]) -> list[tuple[int, int, int, int]]:
    """(source archive, source value reference, destination archive, destination value reference)
    for every member of every terminal that two archives share, output to input: the terminals'
    `plug` rule asks for all members on both sides."""
    mds = [read_model_description(a) for a in archives]
    found = []
    for i, a in enumerate(archives):
        for j, b in enumerate(archives):
            if i == j:
                continue
            ta, tb = terminals(a), terminals(b)
            for name in ta.keys() & tb.keys():
                assert ta[name][1].keys() == tb[name][1].keys(), f"terminal {name}: members differ"
                for member, variable in ta[name][1].items():
                    source = next(v for v in mds[i].modelVariables if v.name == variable)
                    dest = next(v for v in mds[j].modelVariables if v.name == tb[name][1][member])
                    if source.causality == "output" and dest.causality == "input":
                        found.append((i, source.valueReference, j, dest.valueReference))
    return found


def test_the_closed_loop_runs_wired_from_the_terminals_alone(archives, tmp_path):
    wires = connections(archives)
    assert len(wires) == 3  # phi, p one way, u back
    start = {0: {"phi0": 1.8, "p0": 1.0}}  # the paper's large start at the defaults (alpha 25)
    h, n = 1e-3, 2000
    fmus = []
    for k, archive in enumerate(archives):
        md = read_model_description(archive)
        fmu = FMU3Slave(guid=md.guid, unzipDirectory=extract(archive, str(tmp_path / str(k))),
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=f"fmu{k}")
        fmu.instantiate()
        fmu.enterInitializationMode(startTime=0.0)
        for name, value in start.get(k, {}).items():
            vr = next(v.valueReference for v in md.modelVariables if v.name == name)
            fmu.setFloat64([vr], [value])
        fmu.exitInitializationMode()
        fmus.append(fmu)
    phi_vr = next(v.valueReference for v in read_model_description(archives[0]).modelVariables if v.name == "phi")
    phi = []
    try:
        for step in range(n + 1):
            # Propagate until the values settle: outputs that follow their inputs directly (the
            # controller's u) are read after those inputs are set (Gauss–Seidel).
            for _ in range(len(archives)):
                for i, vr, j, dest in wires:
                    fmus[j].setFloat64([dest], fmus[i].getFloat64([vr]))
            phi.append(fmus[0].getFloat64([phi_vr])[0])
            if step < n:
                for fmu in fmus:
                    fmu.doStep(currentCommunicationPoint=step * h, communicationStepSize=h)
    finally:
        for fmu in fmus:
            fmu.terminate()
            fmu.freeInstance()
    run = cosimulate(archives[0], archives[1], plant=start[0], step=h, stop=n * h)
    assert np.max(np.abs(np.array(phi) - run["phi"])) <= 1e-12
    assert abs(run.e1[-1]) < 0.01  # and the loop tracks
