#!/usr/bin/env python3
"""Writes the Python wheel with the built archives inside, for users without a Rust toolchain:
DIST/wingrock_fmu-<version>-py3-none-any.whl holds the package `wingrock_fmu` and, as its package
data `wingrock_fmu/archives/`, the FMI 2.0 and 3.0 archives and the SSPs of DIST (the names and
folders of `wingrock_fmu.archives`, which `archive()` reads back).

    .venv/bin/python scripts/wheel.py DIST

The package is staged in a scratch folder, so the checkout's (editable) package stays as it is.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))

from wingrock_fmu.archives import FILES, FMI_VERSIONS, relative_path  # noqa: E402


def bundled(dist: Path) -> list[str]:
    """Every archive of DIST that the wheel carries, relative to DIST; fails on a missing one."""
    names = []
    for name in FILES:
        for fmi in FMI_VERSIONS:
            try:
                rel = relative_path(name, fmi)
            except ValueError:
                continue  # no such archive (the SSPs in FMI 3.0)
            if not (dist / rel).is_file():
                sys.exit(f"wheel: {dist / rel} is missing: build the archives first (cargo run --release -p fmu-build)")
            names.append(rel)
    return names


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dist", type=Path, help="the folder fmu-build wrote (and where the wheel goes)")
    dist = parser.parse_args().dist.resolve()
    with tempfile.TemporaryDirectory(prefix="wingrock-wheel-") as scratch:
        stage = Path(scratch)
        for name in ("pyproject.toml", "README.md", "LICENSE-MIT", "LICENSE-APACHE"):
            shutil.copy2(ROOT / name, stage / name)
        package = stage / "python" / "wingrock_fmu"
        shutil.copytree(ROOT / "python" / "wingrock_fmu", package, ignore=shutil.ignore_patterns("__pycache__"))
        for rel in bundled(dist):
            (package / "archives" / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(dist / rel, package / "archives" / rel)
        for old in dist.glob("wingrock_fmu-*.whl"):
            old.unlink()
        subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--disable-pip-version-check", "--no-deps",
                        "--no-build-isolation", "-w", str(dist), str(stage)], check=True)
    wheel = next(dist.glob("wingrock_fmu-*.whl"))
    print(f"wheel: {wheel}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
