"""Packaging: the sdist is a complete, testable source tree; the wheel is the runtime only.

The sdist (MANIFEST.in) holds every source file of the tree -- what git tracks,
less the VCS/CI plumbing (dot files: .gitignore, .ci/) -- so that pytest runs on
the unpacked sdist exactly as on a clone: tests/conftest.py, tests/reference/,
tests/c/driver.c, derive/ with its templates, bench/, generated/, the Makefile.
The wheel holds the runtime packages (conegen and its layers, conegen.data, conegen.generated) and
nothing else (no tests/, derive/, bench/). Installed into a fresh environment with
its base dependencies only, its ``conegen report`` names the missing packages of the
``paper`` extra in one line.

Everything is built with the build-system backend (``setuptools.build_meta``, in
a subprocess with cwd = the source tree) into tmp directories; the egg-info and
build directories are redirected there too, so the source tree is never written
to.  setuptools is in the ``test`` extra: without it these tests fail, they do
not skip.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tarfile
import textwrap
import tomllib
import venv
import zipfile
from pathlib import Path, PurePosixPath
from types import SimpleNamespace

import pytest

import conegen

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
DIST = f"{PROJECT['name']}-{conegen.__version__}"  # the version's one home (pyproject: dynamic)

# What the tests, the derivation check and the benchmarks need (a floor; the
# exact comparison with the tree is in test_sdist_is_the_source_tree).
REQUIRED = (
    "pyproject.toml", "MANIFEST.in", "Makefile", "README.md", "LICENSE",
    "tests/conftest.py", "tests/reference/__init__.py", "tests/reference/geometries.py",
    "tests/reference/nelson1980.py", "tests/reference/ross_adapter.py", "tests/c/driver.c",
    "tests/test_packaging.py",
    "derive/__init__.py", "derive/__main__.py", "derive/emit.py", "derive/representation.py",
    "derive/templates/kernels.c.jinja", "derive/templates/kernels.py.jinja",
    "derive/templates/appendix.md.jinja", "derive/templates/macros.jinja",
    "bench/__init__.py", "bench/run.py", "bench/quadrature.py", "bench/README.md",
    "generated/__init__.py", "generated/kernels.c", "generated/kernels.h",
    "generated/kernels.cdef", "generated/kernels.py", "generated/coefficients.json",
    "generated/appendix.md", "generated/appendix.tex", "generated/derivation.md",
    "src/conegen/__init__.py", "src/conegen/data/printed_appendix.toml",
)
# Written by the backend into every sdist.
SDIST_METADATA = {"PKG-INFO", "setup.cfg"}
# Debris of a working tree (the .gitignore patterns); only used where there is no git.
DEBRIS_DIRS = {".git", ".venv", "build", "dist", "__pycache__", ".pytest_cache", ".hypothesis"}
DEBRIS_SUFFIXES = (".pyc", ".pyo", ".pyd", ".so", ".o")

BUILD = textwrap.dedent("""
    import sys
    import setuptools.build_meta as backend

    kind, out, scratch = sys.argv[1:]
    # egg-info and build/ go to scratch, not into the source tree.
    options = ["egg_info", "--egg-base", scratch]
    if kind == "wheel":
        options += ["build", "--build-base", scratch]
    hook = backend.build_sdist if kind == "sdist" else backend.build_wheel
    print(hook(out, {"--global-option": options}))
""")

COLLECT = (sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider")


def quiet_env() -> dict[str, str]:
    """The environment of the subprocesses: no bytecode written into any tree."""
    return {**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}


def build(kind: str, source: Path, out: Path, scratch: Path) -> Path:
    """Build an sdist or a wheel of ``source`` into ``out``; fails (never skips)."""
    scratch.mkdir(parents=True, exist_ok=True)
    result = subprocess.run([sys.executable, "-c", BUILD, kind, str(out), str(scratch)],
                            cwd=source, env=quiet_env(), capture_output=True, text=True,
                            timeout=240, check=False)
    assert result.returncode == 0, (
        f"cannot build the {kind} of {source} (setuptools>=77 is in the 'test' extra):\n"
        f"{result.stdout[-3000:]}\n{result.stderr[-3000:]}")
    return out / result.stdout.strip().splitlines()[-1]


def is_plumbing(path: str) -> bool:
    """VCS/CI files (.gitignore, .ci/run): tracked, not shipped."""
    return any(part.startswith(".") for part in PurePosixPath(path).parts)


def source_files(root: Path) -> set[str]:
    """The source files of a tree, relative POSIX paths, plumbing excluded.

    In a git work tree: what git would commit (tracked and untracked-but-not-
    ignored files that exist).  In a tree without git (an unpacked sdist): the
    files on disk, less the working-tree debris that .gitignore lists.
    """
    git = shutil.which("git")
    if git and (root / ".git").exists():
        listed = subprocess.run([git, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                                cwd=root, capture_output=True, text=True, check=True).stdout
        files = {p for p in listed.split("\0") if p and (root / p).is_file()}
    else:
        files = set()
        for folder, dirs, names in os.walk(root):
            dirs[:] = [d for d in dirs if d not in DEBRIS_DIRS and not d.endswith(".egg-info")
                       and not d.startswith(("generated.staging-", "generated.previous-"))]
            rel = Path(folder).relative_to(root)
            files |= {(rel / n).as_posix() for n in names if not n.endswith(DEBRIS_SUFFIXES)}
        files -= SDIST_METADATA
    return {p for p in files if not is_plumbing(p)}


def wheel_runtime_files(root: Path) -> set[str]:
    """What the wheel must hold outside its .dist-info: the three packages' files."""
    files = source_files(root)
    runtime = {"conegen/" + p.removeprefix("src/conegen/") for p in files
               if p.startswith("src/conegen/")}
    generated = {"conegen/generated/" + p.removeprefix("generated/") for p in files
                 if p.startswith("generated/")}
    return runtime | generated


def extract(archive: Path, into: Path) -> None:
    with tarfile.open(archive) as tar:
        if hasattr(tarfile, "data_filter"):
            tar.extractall(into, filter="data")
        else:  # pragma: no cover - Python < 3.11.4
            tar.extractall(into)


def collect(cwd: Path) -> subprocess.Popen:
    return subprocess.Popen(COLLECT, cwd=cwd, env=quiet_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)


def collected(process: subprocess.Popen, where: str) -> list[str]:
    """The node ids a ``--collect-only -q`` run listed; fails on any collection error."""
    try:
        output, _ = process.communicate(timeout=300)
    except subprocess.TimeoutExpired:
        process.kill()
        output, _ = process.communicate()
        pytest.fail(f"pytest --collect-only in {where} timed out:\n{output[-3000:]}")
    summary = re.search(r"^(\d+) tests? collected(?: in [\d.]+s(?: \([\d:]+\))?)?$", output, re.M)
    assert process.returncode == 0 and summary, (
        f"pytest --collect-only in {where} exited {process.returncode}:\n{output[-5000:]}")
    assert not re.search(r"\berrors?\b", summary.group(0)) and "ERROR collecting" not in output, output
    ids = [line for line in output.splitlines() if "::" in line]
    assert ids and len(ids) == int(summary.group(1)), output[-5000:]
    return ids


@pytest.fixture(scope="module")
def sdist(tmp_path_factory):
    """The sdist of the tree, its member files (relative) and the unpacked tree."""
    base = tmp_path_factory.mktemp("sdist")
    assert not base.resolve().is_relative_to(ROOT), "the build must not land inside the tree"
    archive = build("sdist", ROOT, base / "dist", base / "scratch")
    assert archive.name == f"{DIST}.tar.gz"
    with tarfile.open(archive) as tar:
        members = [m for m in tar.getmembers() if m.isfile()]
    names = [m.name for m in members]
    assert all(n.startswith(f"{DIST}/") for n in names), names
    extract(archive, base / "unpacked")
    return SimpleNamespace(archive=archive, files={n.removeprefix(f"{DIST}/") for n in names},
                           tree=base / "unpacked" / DIST, base=base)


def test_sdist_is_the_source_tree(sdist):
    shipped = {f for f in sdist.files if not f.split("/")[0].endswith(".egg-info")}
    missing = sorted(f for f in REQUIRED if f not in shipped)
    assert not missing, f"the sdist lacks what the tests need: {missing}"
    assert "PKG-INFO" in shipped
    expected = source_files(ROOT)
    extra = sorted(shipped - expected - SDIST_METADATA)
    absent = sorted(expected - shipped)
    assert not absent and not extra, (
        f"the sdist differs from the source tree (MANIFEST.in):\n"
        f"  not shipped: {absent}\n  shipped but not a source file: {extra}")
    # Byte for byte what the tree holds (the generated files are audited).
    for name in ("generated/kernels.c", "generated/coefficients.json", "tests/c/driver.c",
                 "derive/templates/kernels.c.jinja", "Makefile"):
        assert (sdist.tree / name).read_bytes() == (ROOT / name).read_bytes(), name


def test_unpacked_sdist_collects_the_same_tests(sdist):
    # Both collections at once: each imports SymPy, ROSS, ... (most of the time).
    in_tree, in_sdist = collect(ROOT), collect(sdist.tree)
    try:
        tree_ids = collected(in_tree, "the source tree")
    finally:
        sdist_ids = collected(in_sdist, "the unpacked sdist")
    assert all(i.startswith(("tests/", "bench/")) for i in tree_ids), "the tree's run collected outside tests/, bench/"
    assert any(i.startswith("bench/") for i in tree_ids), "the benchmarks' tests were not collected"
    only_tree = sorted(set(tree_ids) - set(sdist_ids))
    only_sdist = sorted(set(sdist_ids) - set(tree_ids))
    assert len(sdist_ids) == len(tree_ids) and not only_tree and not only_sdist, (
        f"{len(tree_ids)} tests in the tree, {len(sdist_ids)} in the unpacked sdist;\n"
        f"  only in the tree: {only_tree[:20]}\n  only in the sdist: {only_sdist[:20]}")


def test_wheel_holds_only_the_runtime_packages(sdist):
    """Both ways a wheel is made (from the tree, from the sdist) give the same runtime-only wheel."""
    from_tree = build("wheel", ROOT, sdist.base / "wheel-tree", sdist.base / "scratch-tree")
    from_sdist = build("wheel", sdist.tree, sdist.base / "wheel-sdist", sdist.base / "scratch-sdist")
    dist_info = f"{DIST}.dist-info"
    expected = wheel_runtime_files(ROOT)
    assert {"conegen/__init__.py", "conegen/data/printed_appendix.toml",
            "conegen/generated/kernels.c", "conegen/generated/kernels.cdef"} <= expected
    contents = {}
    for wheel in (from_tree, from_sdist):
        with zipfile.ZipFile(wheel) as zf:
            names = {n for n in zf.namelist() if not n.endswith("/")}
        top = {n.split("/")[0] for n in names}
        assert top == {"conegen", dist_info}, f"{wheel.name}: top-level entries {sorted(top)}"
        assert not any(n.startswith(("tests/", "derive/", "bench/", "generated/")) for n in names)
        runtime = {n for n in names if not n.startswith(dist_info + "/")}
        assert runtime == expected, (
            f"{wheel}: missing {sorted(expected - runtime)}, extra {sorted(runtime - expected)}")
        contents[wheel.parent.name] = names
    assert contents["wheel-tree"] == contents["wheel-sdist"]


def test_installed_wheel_names_the_missing_paper_extra(sdist, tmp_path):
    """A fresh environment with the wheel and its base dependencies (no extra): `conegen report`
    fails with one line naming the paper extra's packages and the install command, exit 2, and
    writes nothing."""
    wheel = build("wheel", ROOT, sdist.base / "wheel-install", sdist.base / "scratch-install")
    environment = tmp_path / "fresh"
    venv.EnvBuilder(with_pip=True).create(environment)
    python = environment / "bin" / "python"
    installed = subprocess.run([python, "-m", "pip", "install", "--quiet", "--no-compile", wheel],
                               env=quiet_env(), capture_output=True, text=True, timeout=600, check=False)
    assert installed.returncode == 0, installed.stdout[-3000:] + installed.stderr[-3000:]
    out = tmp_path / "report"
    result = subprocess.run([environment / "bin" / "conegen", "report", "--out", out], cwd=tmp_path,
                            env=quiet_env(), capture_output=True, text=True, timeout=120, check=False)
    assert (result.returncode, result.stdout) == (2, ""), result.stderr
    assert result.stderr == ("conegen report: needs matplotlib, scikit-fem, markdown "
                             "(pip install 'conegen[paper]')\n")
    assert not out.exists()
