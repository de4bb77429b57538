#!/usr/bin/env python3
"""The machine prerequisites of the build and the tests: each is detected by exactly what its
consumer looks for (the file, searched the way the consuming tool searches), installed when
missing (Debian packages through apt-get, Rust targets through rustup, cargo subcommands through
cargo install) and checked again after.

    python3 scripts/prereqs.py check   [--tests]   # report; exit 1 if something is missing
    python3 scripts/prereqs.py install [--tests]   # install what is missing, then check
    python3 scripts/prereqs.py table               # the Markdown table of docs/install.md

Without --tests: what `fmu-build` needs for every platform; with it, also what the tests run
(Wine for the win64 client, qemu-user and the aarch64 C runtime for the aarch64-linux client,
valgrind, Chromium for the documentation page, ShellCheck for the scripts). Standard library
only: this runs before the venv exists.
Every detector takes `root`, a folder standing for `/`, so tests can run them on a fake tree.
"""

from __future__ import annotations

import argparse
import fnmatch
import glob
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

# The cross targets whose standard library fmu-build links against (x86_64 Linux is the host's).
RUST_TARGETS = ("x86_64-pc-windows-gnu", "x86_64-apple-darwin", "aarch64-apple-darwin", "aarch64-unknown-linux-gnu")

# cargo-about, pinned (the licence listing it writes is part of every archive): fmu-build runs
# `cargo about generate` for each archive's documentation/licenses/.
CARGO_ABOUT_VERSION = "0.9.3"

# clang-sys 1.x (bindgen's loader, used by fmi-sys in the tests): on Linux, with the `runtime`
# feature, it globs these names in these folders unless LIBCLANG_PATH is set, skips names with
# "-cpp." (libclang-cpp is the C++ library, not libclang) and keeps only ELF files of the
# host's class. See clang-sys build/common.rs (DIRECTORIES_LINUX) and build/dynamic.rs.
# Debian's wine64 package puts its 64-bit loader here (not on PATH); the win64 C client test runs it.
WINE_LOADER = "/usr/lib/wine/wine64"

# The aarch64-linux C client test runs `qemu-aarch64 -L AARCH64_SYSROOT` (qemu-user, from PATH):
# qemu maps the program's interpreter /lib/ld-linux-aarch64.so.1 into that folder, where Debian's
# libc6-arm64-cross puts the aarch64 C runtime.
QEMU_AARCH64 = "qemu-aarch64"
AARCH64_SYSROOT = "/usr/aarch64-linux-gnu"
AARCH64_LOADER = AARCH64_SYSROOT + "/lib/ld-linux-aarch64.so.1"

LIBCLANG_DIRECTORIES = (
    "usr/local/llvm*/lib*",
    "usr/local/lib*/*/*",
    "usr/local/lib*/*",
    "usr/local/lib*",
    "usr/lib*/*/*",
    "usr/lib*/*",
    "usr/lib*",
)
LIBCLANG_NAMES = ("libclang.so", "libclang-*.so", "libclang.so.*", "libclang-*.so.*")


def _is_elf64(path: Path) -> bool:
    try:
        with open(path, "rb") as f:
            head = f.read(5)
    except OSError:
        return False
    return head[:4] == b"\x7fELF" and head[4:5] == b"\x02"


def _rooted(root: Path, path: str) -> Path:
    return root / path.lstrip("/")


def find_libclang(root: Path, env: dict[str, str]) -> Optional[Path]:
    """The libclang shared library clang-sys would load, or None."""
    if env.get("LIBCLANG_PATH"):
        given = _rooted(root, env["LIBCLANG_PATH"])
        folders = [given.parent] if given.is_file() else [given]
    else:
        folders = sorted({Path(p) for pattern in LIBCLANG_DIRECTORIES for p in glob.glob(str(root / pattern))})
    for folder in folders:
        if not folder.is_dir():
            continue
        for entry in sorted(folder.iterdir()):
            name = entry.name
            if "-cpp." in name or not any(fnmatch.fnmatchcase(name, n) for n in LIBCLANG_NAMES):
                continue
            if entry.is_file() and _is_elf64(entry):
                return entry
    return None


def find_clang_headers(root: Path, env: dict[str, str]) -> Optional[Path]:
    """clang's own `stddef.h` (its resource folder), which bindgen's parse of fmi2Functions.h
    includes: `<llvm>/lib/clang/<version>/include/stddef.h` next to the libclang found."""
    lib = find_libclang(root, env)
    if lib is None:
        return None
    folders = {lib.parent, lib.resolve().parent}
    folders |= {Path(p) for p in glob.glob(str(root / "usr/lib/llvm-*/lib"))}
    for folder in sorted(folders):
        hits = sorted(glob.glob(str(folder / "clang" / "*" / "include" / "stddef.h")))
        if hits:
            return Path(hits[-1])
    return None


def find_program(name: str) -> Callable[[Path, dict[str, str]], Optional[Path]]:
    """An executable `name` on PATH (each PATH folder taken under `root`)."""

    def find(root: Path, env: dict[str, str]) -> Optional[Path]:
        for folder in env.get("PATH", "").split(os.pathsep):
            if not folder:
                continue
            candidate = _rooted(root, folder) / name
            if candidate.is_file() and os.access(candidate, os.X_OK):
                return candidate
        return None

    return find


def find_cargo_subcommand(name: str, version: str) -> Callable[[Path, dict[str, str]], Optional[Path]]:
    """`cargo <name>` as cargo finds it (`cargo-<name>` in `$CARGO_HOME/bin`, then on PATH), if
    `cargo-<name> <name> --version` (what cargo runs) says `version`."""

    def find(root: Path, env: dict[str, str]) -> Optional[Path]:
        home = env.get("CARGO_HOME") or os.path.join(env.get("HOME", "/root"), ".cargo")
        for folder in [os.path.join(home, "bin"), *env.get("PATH", "").split(os.pathsep)]:
            candidate = _rooted(root, folder) / f"cargo-{name}" if folder else None
            if candidate is None or not (candidate.is_file() and os.access(candidate, os.X_OK)):
                continue
            try:
                out = subprocess.run([str(candidate), name, "--version"], capture_output=True, text=True, timeout=30)
            except OSError:
                return None
            return candidate if out.stdout.split()[1:2] == [version] else None
        return None

    return find


def find_file(path: str) -> Callable[[Path, dict[str, str]], Optional[Path]]:
    def find(root: Path, env: dict[str, str]) -> Optional[Path]:
        candidate = _rooted(root, path)
        return candidate if candidate.is_file() else None

    return find


def rust_sysroot() -> Optional[str]:
    rustc = shutil.which("rustc")
    if rustc is None:
        return None
    out = subprocess.run([rustc, "--print", "sysroot"], capture_output=True, text=True)
    return out.stdout.strip() if out.returncode == 0 else None


def find_rust_std(target: str) -> Callable[[Path, dict[str, str]], Optional[Path]]:
    """rustc's standard library for `target`: `<sysroot>/lib/rustlib/<target>/lib/libstd-*.rlib`,
    where rustc looks for it (the sysroot is taken under `root`; RUST_SYSROOT overrides it)."""

    def find(root: Path, env: dict[str, str]) -> Optional[Path]:
        sysroot = env.get("RUST_SYSROOT") or rust_sysroot()
        if not sysroot:
            return None
        hits = sorted(glob.glob(str(_rooted(root, sysroot) / "lib/rustlib" / target / "lib" / "libstd-*.rlib")))
        return Path(hits[0]) if hits else None

    return find


def find_python_module(module: str) -> Callable[[Path, dict[str, str]], Optional[Path]]:
    """A module of the Python that runs this script (`ensurepip`, which `python3 -m venv` runs)."""

    def find(root: Path, env: dict[str, str]) -> Optional[Path]:
        import importlib.util

        spec = importlib.util.find_spec(module)
        return Path(spec.origin) if spec and spec.origin else None

    return find


@dataclass
class Prereq:
    name: str
    needed_by: str
    detect: Callable[[Path, dict[str, str]], Optional[Path]]
    apt: tuple[str, ...] = ()
    rustup_target: Optional[str] = None
    cargo_install: tuple[str, ...] = ()  # arguments of `cargo install`
    tests_only: bool = False


def prerequisites() -> list[Prereq]:
    items = [
        Prereq("C compiler `cc`", "fmi-sys's build script (cc crate), the C test clients", find_program("cc"), ("gcc",)),
        Prereq("C library headers", "every C compile (stdio.h)", find_file("/usr/include/stdio.h"), ("libc6-dev",)),
        Prereq("libclang", "fmi-sys's bindgen (the `fmi` crate in the Rust tests)", find_libclang, ("libclang-dev",)),
        Prereq("clang's stddef.h", "bindgen parsing the FMI 2.0 headers", find_clang_headers, ("libclang-dev",)),
        Prereq("Python venv (ensurepip)", "`python3 -m venv .venv`", find_python_module("ensurepip"), ("python3-venv",)),
        Prereq(
            "MinGW-w64 linker `x86_64-w64-mingw32-gcc`",
            "rustc linking the win64 DLLs, the win64 C client",
            find_program("x86_64-w64-mingw32-gcc"),
            ("gcc-mingw-w64-x86-64",),
        ),
    ]
    items += [
        Prereq(f"Rust std for {t}", f"cargo build --target {t}", find_rust_std(t), rustup_target=t) for t in RUST_TARGETS
    ]
    items.append(
        Prereq(
            f"cargo-about {CARGO_ABOUT_VERSION}",
            "fmu-build's documentation/licenses/ (cargo about generate)",
            find_cargo_subcommand("about", CARGO_ABOUT_VERSION),
            cargo_install=("--locked", "cargo-about", "--version", CARGO_ABOUT_VERSION, "--features", "cli"),
        )
    )
    items += [
        Prereq(
            "Wine loader /usr/lib/wine/wine64",
            "the win64 C client test (fmu-build/tests/masters/c_client.rs)",
            find_file(WINE_LOADER),
            ("wine64",),
            tests_only=True,
        ),
        Prereq(
            f"qemu-user `{QEMU_AARCH64}`",
            "the aarch64-linux C client test (fmu-build/tests/masters/c_client.rs)",
            find_program(QEMU_AARCH64),
            ("qemu-user",),
            tests_only=True,
        ),
        Prereq(
            "aarch64 C runtime (ld-linux-aarch64.so.1)",
            "the aarch64-linux C client under qemu-user (-L " + AARCH64_SYSROOT + ")",
            find_file(AARCH64_LOADER),
            ("libc6-arm64-cross",),
            tests_only=True,
        ),
        Prereq("valgrind", "the memcheck test of the C client", find_program("valgrind"), ("valgrind",), tests_only=True),
        Prereq(
            "Chromium /usr/bin/chromium",
            "the headless render of the archives' documentation page (tests/python/test_documentation.py)",
            find_file("/usr/bin/chromium"),
            ("chromium",),
            tests_only=True,
        ),
        Prereq(
            "ShellCheck `shellcheck`",
            "the lint of scripts/ and .ci/ in the test command (scripts/test.sh)",
            find_program("shellcheck"),
            ("shellcheck",),
            tests_only=True,
        ),
    ]
    return items


def missing(items: list[Prereq], root: Path, env: dict[str, str]) -> list[Prereq]:
    return [p for p in items if p.detect(root, env) is None]


def report(items: list[Prereq], root: Path, env: dict[str, str]) -> None:
    for p in items:
        found = p.detect(root, env)
        print(f"  {'ok     ' if found else 'MISSING'} {p.name:45} {found or '(for ' + p.needed_by + ')'}")


def installed_from(p: Prereq) -> str:
    if p.apt:
        return ", ".join(f"`{pkg}`" for pkg in p.apt)
    if p.rustup_target:
        return f"`rustup target add {p.rustup_target}`"
    return "`cargo install " + " ".join(p.cargo_install) + "`"


def markdown(items: list[Prereq]) -> str:
    """The table of docs/install.md (checked by tests/python/test_prereqs.py)."""
    rows = ["| prerequisite, as detected | needed by | installed from |", "|---|---|---|"]
    for p in items:
        rows.append(f"| {p.name}{' (tests only)' if p.tests_only else ''} | {p.needed_by} | {installed_from(p)} |")
    return "\n".join(rows) + "\n"


def run(cmd: list[str]) -> None:
    print("prereqs: $", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)


def install(todo: list[Prereq]) -> None:
    sudo = [] if os.geteuid() == 0 else ["sudo"]
    packages = sorted({pkg for p in todo for pkg in p.apt})
    if packages:
        env_cmd = ["env", "DEBIAN_FRONTEND=noninteractive"]
        run(sudo + ["apt-get", "update", "-qq"])
        run(sudo + env_cmd + ["apt-get", "install", "-y", "-qq", "--no-install-recommends", *packages])
    targets = [p.rustup_target for p in todo if p.rustup_target]
    if targets:
        run(["rustup", "target", "add", *targets])
    for p in todo:
        if p.cargo_install:
            run(["cargo", "install", *p.cargo_install])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("action", choices=["check", "install", "table"])
    parser.add_argument("--tests", action="store_true", help="also what the test suite runs")
    args = parser.parse_args()
    root, env = Path("/"), dict(os.environ)
    if args.action == "table":
        print(markdown(prerequisites()), end="")
        return 0
    items = [p for p in prerequisites() if args.tests or not p.tests_only]
    todo = missing(items, root, env)
    if todo and args.action == "install":
        print("prereqs: missing: " + ", ".join(p.name for p in todo))
        install(todo)
        todo = missing(items, root, env)
    if todo:
        print("prereqs: still missing after installing:" if args.action == "install" else "prereqs: missing:")
        report(todo, root, env)
        return 1
    if args.action == "check":
        report(items, root, env)
    return 0


if __name__ == "__main__":
    sys.exit(main())
