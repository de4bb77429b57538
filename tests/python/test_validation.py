"""The archives pass FMPy's validation and fmu-manipulation-toolbox's `fmutool -check`; a broken
copy is caught by both (so the checks can fail)."""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmpy.validation import validate_fmu

ARCHIVES = ["WingRockPlant.fmu", "WingRockController.fmu", "WingRockActuator.fmu"]


def _fmutool():
    exe = Path(sys.executable).parent / "fmutool"
    found = str(exe) if exe.is_file() else shutil.which("fmutool")
    if not found:
        pytest.fail("fmutool not found (pip install fmu-manipulation-toolbox, see requirements.txt)", pytrace=False)
    return found


def _run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout + p.stderr


@pytest.fixture(scope="module")
def broken_fmu(dist, tmp_path_factory):
    """The plant with its <Outputs> pointing at an input (index 4 = u) instead of output f."""
    src = dist / "WingRockPlant.fmu"
    out = tmp_path_factory.mktemp("broken") / "Broken.fmu"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item)
            if item.filename == "modelDescription.xml":
                text = data.decode()
                outputs = text[text.index("<Outputs>"):text.index("</Outputs>")]
                assert '<Unknown index="3"' in outputs
                text = text.replace(outputs, outputs.replace('<Unknown index="3"', '<Unknown index="4"'))
                data = text.encode()
            zout.writestr(item, data)
    return str(out)


@pytest.mark.parametrize("name", ARCHIVES)
def test_fmpy_validate_fmu(dist, name):
    assert validate_fmu(str(dist / name)) == []


@pytest.mark.parametrize("name", ARCHIVES)
def test_fmpy_validate_cli(dist, name):
    rc, out = _run([sys.executable, "-m", "fmpy", "validate", str(dist / name)])
    assert rc == 0 and "No problems found" in out, out


@pytest.mark.parametrize("name", ARCHIVES)
def test_fmutool_check(dist, name):
    rc, out = _run([_fmutool(), "-input", str(dist / name), "-check"])
    assert rc == 0, out
    assert "compliant with FMI-2.0" in out, out
    assert "No semantic error" in out, out
    assert "ERROR" not in out, out


def test_validators_catch_a_broken_model_description(broken_fmu):
    assert validate_fmu(broken_fmu) != []
    rc, out = _run([_fmutool(), "-input", broken_fmu, "-check"])
    assert rc != 0 and "ERROR" in out, out
