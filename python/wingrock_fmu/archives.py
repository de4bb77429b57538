"""The built archives: `archive("plant", fmi=3)` is the path of dist/fmi3/WingRockPlant.fmu,
`archive("actuator")` of dist/WingRockActuator.fmu, `archive("actuated_ssp")` of
dist/WingRockActuatedLoop.ssp.

An installed wheel carries them as package data (`wingrock_fmu/archives/`, written by
scripts/wheel.py); an editable install from a checkout reads the checkout's dist/, or
$WINGROCK_DIST where that is set.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Literal

Name = Literal["plant", "controller", "actuator", "ssp", "actuated_ssp"]

FILES: dict[str, str] = {
    "plant": "WingRockPlant.fmu",
    "controller": "WingRockController.fmu",
    "actuator": "WingRockActuator.fmu",
    "ssp": "WingRockClosedLoop.ssp",
    "actuated_ssp": "WingRockActuatedLoop.ssp",
}
#: The SSP systems (of the FMI 2.0 archives only): the closed loop, and the loop through the actuator.
SSPS = ("ssp", "actuated_ssp")
FMI_VERSIONS = (2, 3)

_PACKAGED = Path(__file__).resolve().parent / "archives"
_CHECKOUT_DIST = Path(__file__).resolve().parents[2] / "dist"


def relative_path(name: str, fmi: int = 2) -> str:
    """Where `name` of FMI version `fmi` lies below a dist/ folder (FMI 3.0 under fmi3/)."""
    if name not in FILES:
        raise ValueError(f"unknown archive {name!r}: one of {', '.join(FILES)}")
    if fmi not in FMI_VERSIONS:
        raise ValueError(f"fmi={fmi!r}: the archives are FMI 2 or 3")
    if name in SSPS and fmi != 2:
        raise ValueError("the SSP systems hold the FMI 2.0 archives only (fmi=2)")
    return FILES[name] if fmi == 2 else f"fmi3/{FILES[name]}"


def search_folders() -> list[Path]:
    """The folders `archive` looks in, first match wins: the wheel's package data, then
    $WINGROCK_DIST, then the dist/ of the checkout this package was installed from."""
    folders = [_PACKAGED]
    if os.environ.get("WINGROCK_DIST"):
        folders.append(Path(os.environ["WINGROCK_DIST"]))
    folders.append(_CHECKOUT_DIST)
    return folders


def archive(name: Name, fmi: int = 2) -> str:
    """The path of an archive, as the string FMPy and `cosimulate` take: `name` is "plant",
    "controller", "actuator", "ssp" (the closed loop) or "actuated_ssp" (the loop through the
    actuator); `fmi` is 2 or 3 (the SSPs: 2)."""
    rel = relative_path(name, fmi)
    for folder in search_folders():
        if (folder / rel).is_file():
            return str(folder / rel)
    looked = ", ".join(str(f) for f in search_folders())
    raise FileNotFoundError(f"{rel} is in none of {looked}: install the wheel that scripts/study.sh writes "
                            "into dist/, or build the archives with `cargo run --release -p fmu-build`")
