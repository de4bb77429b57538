"""The FMI Cross-Check tree `fmu-build` writes beside the archives (`<dist>/cross-check/`), for
FMI 2.0 (`fmus/2.0/`) and FMI 3.0 (`fmus/3.0/`): FMPy's own vendor-repository validator finds
nothing, the tree holds every interface of every FMU for each platform built, and its references
replay through FMPy within `_ref.opt`, in Co-Simulation and in Model Exchange."""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.cross_check.validate_vendor_repo import validate_repo
from fmpy.util import read_csv, read_ref_opt_file

from test_reference_material import assert_matches, replay

MODELS = ("WingRockPlant", "WingRockController", "WingRockActuator")
#: FMI version -> the archives' folder under dist.
VERSIONS = {"2.0": ".", "3.0": "fmi3"}


@pytest.fixture(scope="module")
def tree(dist) -> Path:
    t = dist / "cross-check"
    assert t.is_dir(), f"{t} missing: run cargo run --release -p fmu-build"
    return t


def model_dirs(tree, version="*"):
    return sorted(p for p in tree.glob(f"fmus/{version}/*/*/wingrock-fmu/*/*") if p.is_dir())


def test_fmpy_validator_finds_nothing(tree):
    fmu_count, result_count, problems = validate_repo(str(tree))
    assert problems == []
    assert fmu_count == len(model_dirs(tree)) and fmu_count >= 8
    assert {len(model_dirs(tree, v)) > 0 for v in VERSIONS} == {True}
    assert result_count == 0


@pytest.mark.parametrize("version", VERSIONS)
def test_tree_has_every_interface_and_platform(tree, dist, version):
    archives = dist / VERSIONS[version]
    for model in MODELS:
        with zipfile.ZipFile(archives / f"{model}.fmu") as z:
            platforms = {n.split("/")[1] for n in z.namelist() if n.startswith("binaries/")}
        md = read_model_description(str(archives / f"{model}.fmu"))
        assert md.fmiVersion == version
        kinds = {"cs"} | ({"me"} if md.modelExchange is not None else set())
        found = {(p.parts[-5], p.parts[-4]) for p in model_dirs(tree, version) if p.name == model}
        assert found == {(k, p) for k in kinds for p in platforms}, model
        for d in (p for p in model_dirs(tree, version) if p.name == model):
            names = {f.name for f in d.iterdir()}
            assert {f"{model}.fmu", f"{model}_ref.csv", f"{model}_in.csv", f"{model}_ref.opt", "ReadMe.txt"} <= names
            assert (d / f"{model}.fmu").read_bytes() == (archives / f"{model}.fmu").read_bytes()
            inputs = [v.name for v in md.modelVariables if v.causality == "input"]
            header = (d / f"{model}_in.csv").read_text().splitlines()[0]
            assert header == ",".join(f'"{n}"' for n in ["time"] + inputs), "the rules ask for every input"


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", MODELS)
def test_cs_reference_replays(tree, model, version):
    d = next(p for p in model_dirs(tree, version) if p.name == model and p.parts[-5] == "cs")
    fmu = str(d / f"{model}.fmu")
    opt = read_ref_opt_file(str(d / f"{model}_ref.opt"))
    stimuli = read_csv(str(d / f"{model}_in.csv"))
    ref = read_csv(str(d / f"{model}_ref.csv"))
    r = replay(fmu, {}, stimuli, opt["StopTime"], opt["StepSize"])
    assert np.isclose(r["time"][-1], opt["StopTime"])
    assert_matches(r, ref, opt["RelTol"], opt["AbsTol"], f"cross-check {model}")


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", MODELS)
def test_me_reference_replays(tree, model, version):
    """CVode at 1e-10; at an event time (the controller's samples) the row after the event."""
    d = next(p for p in model_dirs(tree, version) if p.name == model and p.parts[-5] == "me")
    fmu = str(d / f"{model}.fmu")
    opt = read_ref_opt_file(str(d / f"{model}_ref.opt"))
    assert opt["StepSize"] == 0.0, "a variable-step solver"
    r = simulate_fmu(fmu, fmi_type="ModelExchange", stop_time=opt["StopTime"], output_interval=1e-3,
                     relative_tolerance=1e-10, input=read_csv(str(d / f"{model}_in.csv")), validate=True)
    after_events = r[np.r_[r["time"][1:] != r["time"][:-1], True]]
    assert np.isclose(r["time"][-1], opt["StopTime"])
    assert_matches(after_events, read_csv(str(d / f"{model}_ref.csv")), opt["RelTol"], opt["AbsTol"],
                   f"cross-check ME {model} (FMI {version})")
