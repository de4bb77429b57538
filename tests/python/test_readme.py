"""Every Python snippet of README.md and of the pages under docs/ runs as written (with the package
installed, from a folder whose dist/ holds the FMUs, as from the repository root)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def snippets(path: Path) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", path.read_text(), flags=re.S | re.M)


SNIPPETS = [(doc.relative_to(ROOT).as_posix(), k + 1, code) for doc in DOCUMENTS for k, code in enumerate(snippets(doc))]


def test_the_readme_has_a_python_quick_start():
    assert snippets(ROOT / "README.md"), "README.md has no Python snippet"
    assert len(SNIPPETS) >= 5


def test_the_first_command_comes_early_and_the_readme_is_short():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= 250, f"README.md has {len(lines)} lines (at most 250: move reference material to docs/)"
    first = next(i for i, line in enumerate(lines) if line.startswith("```sh"))
    assert first < 40, f"the README's first command starts at line {first + 2}"


@pytest.mark.parametrize("doc,k,code", SNIPPETS, ids=[f"{doc}:{k}" for doc, k, _ in SNIPPETS])
def test_snippet_runs_as_written(doc, k, code, dist, tmp_path):
    (tmp_path / "dist").symlink_to(dist, target_is_directory=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, f"{doc}, snippet {k}:\n{code}\n{done.stderr}"


@pytest.mark.parametrize("doc", DOCUMENTS, ids=[d.relative_to(ROOT).as_posix() for d in DOCUMENTS])
def test_relative_links_resolve(doc):
    """Every relative link and image of the page names a file or folder of the repository (or one
    the main command writes: results/)."""
    targets = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", doc.read_text())
    broken = [t for t in targets if "://" not in t and not (doc.parent / t).exists()]
    assert not broken, f"{doc.name}: {broken}"
