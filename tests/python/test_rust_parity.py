"""The FMPy closed loop (Gauss–Seidel) reproduces the Rust monolithic loop (`wingrock simulate`)."""

import subprocess

import numpy as np
import pytest

from wingrock_fmu import COLUMNS, cosimulate

RUNS = [
    # (id, plant, controller, CLI flags)
    ("alpha25-large-mfsmc", {"alpha": 25, "phi0": 1.8, "p0": 1.0}, {}, ["--alpha", "25", "--phi0", "1.8", "--p0", "1.0"]),
    ("alpha15-small-mfsmc", {"alpha": 15, "phi0": 0.2, "p0": 0.05}, {}, ["--alpha", "15", "--phi0", "0.2", "--p0", "0.05"]),
    ("alpha21.5-large-afsmc", {"alpha": 21.5, "phi0": 1.8, "p0": 1.0}, {"algorithm": "afsmc"},
     ["--alpha", "21.5", "--phi0", "1.8", "--p0", "1.0", "--algorithm", "afsmc"]),
    ("alpha15-small-smc-umax", {"alpha": 15, "phi0": 0.2, "p0": 0.05},
     {"algorithm": "smc", "model_alpha": 15, "u_max": 40.0},
     ["--alpha", "15", "--phi0", "0.2", "--p0", "0.05", "--algorithm", "smc", "--model-alpha", "15", "--u-max", "40"]),
    # The pair: no model_alpha given, so both keep the controller FMU's default (25).
    ("alpha15-smc-default-model", {"alpha": 15}, {"algorithm": "smc"}, ["--alpha", "15", "--algorithm", "smc"]),
]


@pytest.mark.parametrize("case,plant,controller,flags", RUNS, ids=[r[0] for r in RUNS])
def test_fmpy_matches_rust_cli(wingrock_bin, plant_fmu, controller_fmu, tmp_path, case, plant, controller, flags):
    out = tmp_path / "rust.csv"
    subprocess.run([wingrock_bin, "simulate", *flags, "--step", "1e-3", "--stop", "20", "--out", str(out)],
                   check=True, capture_output=True)
    rust = np.genfromtxt(out, delimiter=",", names=True)
    assert rust.dtype.names == COLUMNS
    fmi = cosimulate(plant_fmu, controller_fmu, plant=plant, controller=controller, step=1e-3, stop=20.0)
    assert len(rust) == len(fmi) == 20001
    # Same sampled-data semantics and the same clock (t += h): the same numbers, bit for bit.
    for name in COLUMNS:
        np.testing.assert_array_equal(fmi[name], rust[name], err_msg=name)
