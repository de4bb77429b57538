"""The prerequisite detection of scripts/prereqs.py, run on fake root folders: a file that only
looks like the prerequisite (libclang-cpp for libclang, a text file named libclang.so, a
non-executable program) never satisfies it, and the real thing, where its consumer looks, does."""

import importlib.util
import subprocess
import sys
from pathlib import Path


ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("prereqs", ROOT / "scripts" / "prereqs.py")
prereqs = importlib.util.module_from_spec(spec)
sys.modules["prereqs"] = prereqs  # dataclasses look the module up while the class is made
spec.loader.exec_module(prereqs)

ELF64 = b"\x7fELF\x02\x01\x01" + bytes(57)


def put(root: Path, path: str, data: bytes = ELF64, mode: int = 0o644) -> Path:
    p = root / path.lstrip("/")
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_bytes(data)
    p.chmod(mode)
    return p


def test_libclang_cpp_is_not_libclang(tmp_path):
    # What the base image ships: the C++ library, which bindgen cannot use.
    put(tmp_path, "/usr/lib/x86_64-linux-gnu/libclang-cpp.so.14")
    put(tmp_path, "/usr/lib/llvm-14/lib/libclang-cpp.so.14")
    assert prereqs.find_libclang(tmp_path, {}) is None


def test_libclang_is_found_where_clang_sys_looks(tmp_path):
    put(tmp_path, "/usr/lib/x86_64-linux-gnu/libclang-cpp.so.14")
    lib = put(tmp_path, "/usr/lib/llvm-14/lib/libclang-14.so.1")
    assert prereqs.find_libclang(tmp_path, {}) == lib


def test_a_libclang_that_is_not_a_64_bit_elf_is_refused(tmp_path):
    put(tmp_path, "/usr/lib/libclang.so", b"INPUT(-lclang)\n")  # a linker script, not a library
    put(tmp_path, "/usr/lib/i386-linux-gnu/libclang.so.1", b"\x7fELF\x01" + bytes(59))  # 32-bit
    assert prereqs.find_libclang(tmp_path, {}) is None


def test_libclang_outside_the_searched_folders_is_not_found(tmp_path):
    put(tmp_path, "/opt/llvm/lib/libclang.so")
    assert prereqs.find_libclang(tmp_path, {}) is None
    assert prereqs.find_libclang(tmp_path, {"LIBCLANG_PATH": "/opt/llvm/lib"}) == tmp_path / "opt/llvm/lib/libclang.so"


def test_libclang_path_is_the_only_folder_searched_when_set(tmp_path):
    put(tmp_path, "/usr/lib/llvm-14/lib/libclang.so")
    (tmp_path / "empty").mkdir()
    assert prereqs.find_libclang(tmp_path, {"LIBCLANG_PATH": "/empty"}) is None


def test_clang_headers_must_sit_beside_libclang(tmp_path):
    put(tmp_path, "/usr/lib/llvm-14/lib/libclang-14.so.1")
    assert prereqs.find_clang_headers(tmp_path, {}) is None  # libclang1 alone: no stddef.h
    put(tmp_path, "/usr/include/stddef.h", b"/* gcc's, not clang's */")
    assert prereqs.find_clang_headers(tmp_path, {}) is None
    h = put(tmp_path, "/usr/lib/llvm-14/lib/clang/14.0.6/include/stddef.h", b"/* clang */")
    assert prereqs.find_clang_headers(tmp_path, {}) == h


def test_programs_are_found_on_path_and_must_be_executable(tmp_path):
    find = prereqs.find_program("x86_64-w64-mingw32-gcc")
    env = {"PATH": "/usr/local/bin:/usr/bin"}
    put(tmp_path, "/usr/bin/x86_64-w64-mingw32-gcc", b"#!/bin/sh\n", mode=0o644)
    assert find(tmp_path, env) is None
    exe = put(tmp_path, "/usr/bin/x86_64-w64-mingw32-gcc", b"#!/bin/sh\n", mode=0o755)
    assert find(tmp_path, env) == exe
    assert find(tmp_path, {"PATH": "/usr/local/bin"}) is None


def test_wine_loader_is_the_file_the_test_runs(tmp_path):
    wine = next(p for p in prereqs.prerequisites() if "Wine" in p.name)
    put(tmp_path, "/usr/bin/wine", b"#!/bin/sh\n", mode=0o755)  # the 32-bit wrapper package
    assert wine.detect(tmp_path, {"PATH": "/usr/bin"}) is None
    put(tmp_path, prereqs.WINE_LOADER, mode=0o755)
    assert wine.detect(tmp_path, {"PATH": "/usr/bin"}) is not None


def test_qemu_is_the_program_the_test_runs(tmp_path):
    qemu = next(p for p in prereqs.prerequisites() if p.name.startswith("qemu-user"))
    env = {"PATH": "/usr/bin"}
    put(tmp_path, "/usr/bin/qemu-aarch64-static", b"#!/bin/sh\n", mode=0o755)  # qemu-user-static's name
    put(tmp_path, "/usr/bin/qemu-img", b"#!/bin/sh\n", mode=0o755)  # qemu-utils, on the base image
    assert qemu.detect(tmp_path, env) is None
    put(tmp_path, "/usr/bin/qemu-aarch64", b"#!/bin/sh\n", mode=0o755)
    assert qemu.detect(tmp_path, env) == tmp_path / "usr/bin/qemu-aarch64"


def test_aarch64_runtime_is_the_loader_qemu_maps_into_its_sysroot(tmp_path):
    runtime = next(p for p in prereqs.prerequisites() if p.name.startswith("aarch64 C runtime"))
    # The host's own loader and an aarch64 libc without its loader do not run the client.
    put(tmp_path, "/lib64/ld-linux-x86-64.so.2")
    put(tmp_path, "/usr/aarch64-linux-gnu/lib/libc.so.6")
    assert runtime.detect(tmp_path, {}) is None
    loader = put(tmp_path, "/usr/aarch64-linux-gnu/lib/ld-linux-aarch64.so.1")
    assert runtime.detect(tmp_path, {}) == loader


def test_rust_std_is_the_rlib_in_the_sysroot(tmp_path):
    find = prereqs.find_rust_std("x86_64-pc-windows-gnu")
    env = {"RUST_SYSROOT": "/toolchain"}
    (tmp_path / "toolchain/lib/rustlib/x86_64-pc-windows-gnu/lib").mkdir(parents=True)
    assert find(tmp_path, env) is None  # an empty target folder (e.g. an interrupted rustup)
    rlib = put(tmp_path, "/toolchain/lib/rustlib/x86_64-pc-windows-gnu/lib/libstd-0123abcd.rlib", b"!<arch>\n")
    assert find(tmp_path, env) == rlib


def test_cargo_about_must_be_the_pinned_version_where_cargo_looks(tmp_path):
    find = prereqs.find_cargo_subcommand("about", "0.9.3")
    env = {"CARGO_HOME": "/home/u/.cargo", "PATH": "/usr/bin"}
    put(tmp_path, "/opt/cargo-about", b"#!/bin/sh\necho cargo-about 0.9.3\n", mode=0o755)
    assert find(tmp_path, env) is None  # not where cargo looks
    put(tmp_path, "/usr/bin/cargo-about", b"#!/bin/sh\necho cargo-about 0.8.0\n", mode=0o755)
    assert find(tmp_path, env) is None  # another version
    exe = put(tmp_path, "/home/u/.cargo/bin/cargo-about", b"#!/bin/sh\n[ \"$1\" = about ] && echo cargo-about 0.9.3\n", mode=0o755)
    assert find(tmp_path, env) == exe  # $CARGO_HOME/bin first, called as cargo calls it


def test_missing_lists_what_an_empty_machine_lacks(tmp_path):
    env = {"PATH": "/usr/bin", "RUST_SYSROOT": "/toolchain"}
    names = {p.name for p in prereqs.missing(prereqs.prerequisites(), tmp_path, env)}
    # Everything but the Python module check (which looks at the running interpreter).
    assert names == {p.name for p in prereqs.prerequisites()} - {"Python venv (ensurepip)"}


def test_this_machine_has_everything_after_setup():
    """scripts/setup.sh --tests ran before the suite: its own check must now agree."""
    out = subprocess.run([sys.executable, ROOT / "scripts/prereqs.py", "check", "--tests"], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "MISSING" not in out.stdout


def test_the_install_page_table_is_the_generated_one():
    page = (ROOT / "docs" / "install.md").read_text()
    begin, end = "<!-- BEGIN generated: python3 scripts/prereqs.py table -->\n", "<!-- END generated -->"
    block = page[page.index(begin) + len(begin):page.index(end)]
    assert block == prereqs.markdown(prereqs.prerequisites()), "regenerate: python3 scripts/prereqs.py table"
