"""Generation: byte-determinism, no docstring read, the check, atomic writes, headers, runtime imports."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import derive
from conftest import element_matrices
from derive import emit, write

ROOT = Path(__file__).resolve().parents[2]
DERIVE_MODULES = [name for name in sys.modules if name == "derive" or name.startswith("derive.")]


@pytest.fixture(scope="module")
def files() -> dict[str, bytes]:
    """Every artifact, rendered with every docstring of derive/ removed: generation reads none
    (its prose is in templates/partials/), so the files must still equal generated/."""
    ir = tuple(element_matrices().values())
    with pytest.MonkeyPatch.context() as patch:
        for name in DERIVE_MODULES:
            patch.setattr(sys.modules[name], "__doc__", None)
        return emit.render(ir)


def test_every_module_of_derive_is_rendered_without_its_docstring() -> None:
    """Guard the guard: the fixture above blanks the docstrings of all of derive/."""
    stages = {p.stem for p in Path(derive.__file__).parent.glob("*.py")} - {"__init__", "__main__"}
    assert {f"derive.{stage}" for stage in stages} <= set(DERIVE_MODULES)


def test_generated_folder_is_up_to_date(files: dict[str, bytes]) -> None:
    on_disk = {p.name: p.read_bytes() for p in (ROOT / "generated").iterdir() if p.is_file()}
    assert set(on_disk) == set(files)
    for name in files:
        assert on_disk[name] == files[name], name


@pytest.mark.parametrize("seed", ["0", "12345"])
def test_check_is_independent_of_hash_seed(seed: str) -> None:
    env = dict(os.environ, PYTHONHASHSEED=seed)
    result = subprocess.run([sys.executable, "-m", "derive", "check"], cwd=ROOT, env=env,
                            capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr


def test_check_fails_on_one_changed_byte(tmp_path: Path, files: dict[str, bytes]) -> None:
    copy = tmp_path / "generated"
    shutil.copytree(ROOT / "generated", copy)
    data = bytearray((copy / "appendix.md").read_bytes())
    data[-2] ^= 1
    (copy / "appendix.md").write_bytes(bytes(data))
    result = subprocess.run([sys.executable, "-m", "derive", "check", "--against", str(copy)],
                            cwd=ROOT, capture_output=True, text=True, check=False)
    assert result.returncode == 1 and "appendix.md" in result.stderr
    update = subprocess.run([sys.executable, "-m", "derive", "check", "--against", str(copy), "--update"],
                            cwd=ROOT, capture_output=True, text=True, check=False)
    assert update.returncode == 0
    assert (copy / "appendix.md").read_bytes() == files["appendix.md"]


def test_every_file_has_a_do_not_edit_header(files: dict[str, bytes]) -> None:
    for name, data in files.items():
        head = data.decode("utf-8").splitlines()[0:2]
        text = " ".join(head)
        assert "Do not edit" in text and emit.ARTIFACTS[name] in text, name
        assert "20" not in text.split("Do not edit")[0].replace(emit.ARTIFACTS[name], ""), "no dates"


class Interrupted(Exception):
    pass


def test_interrupted_exchange_leaves_previous_tree(tmp_path: Path, monkeypatch) -> None:
    target = tmp_path / "generated"
    write.write_tree({"a.txt": b"old"}, target)

    def boom(a, b):
        raise Interrupted

    monkeypatch.setattr(write, "_exchange", boom)
    with pytest.raises(Interrupted):
        write.write_tree({"a.txt": b"new", "b.txt": b"new"}, target)
    assert sorted(p.name for p in target.iterdir()) == ["a.txt"]
    assert (target / "a.txt").read_bytes() == b"old"
    assert not list(tmp_path.glob("generated.staging-*"))


def test_interrupted_two_step_swap_is_recovered(tmp_path: Path, monkeypatch) -> None:
    target = tmp_path / "generated"
    write.write_tree({"a.txt": b"old"}, target)
    monkeypatch.setattr(write, "_exchange", lambda a, b: False)
    real_rename = Path.rename

    def rename(self, other):
        if ".staging-" in self.name:  # the second step: interrupted
            raise Interrupted
        return real_rename(self, other)

    monkeypatch.setattr(Path, "rename", rename)
    with pytest.raises(Interrupted):
        write.write_tree({"a.txt": b"new"}, target)
    monkeypatch.setattr(Path, "rename", real_rename)
    assert not target.exists()  # between the two renames
    write.recover(target)
    assert (target / "a.txt").read_bytes() == b"old"
    write.write_tree({"a.txt": b"new"}, target)
    assert (target / "a.txt").read_bytes() == b"new"


def test_runtime_needs_neither_sympy_nor_jinja2() -> None:
    code = (
        "import sys\n"
        "sys.modules['sympy'] = None\n"
        "sys.modules['jinja2'] = None\n"
        "import conegen, conegen.audit, conegen.cli\n"
        "assert conegen.audit.run_audit(with_layouts=False).summary.mismatch == 0\n"
        "assert 'sympy' not in [m for m in sys.modules if sys.modules[m] is not None]\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr


def test_kernel_section_moments_are_the_section_polynomials() -> None:
    from derive import codegen

    codegen.check_section_moments()


def test_kinematic_relations_of_the_layout() -> None:
    """Shear fields, nodal values and quarter-turn covariance of psi, phi, chi."""
    from derive import kinematics

    kinematics.check_kinematics()


def test_section_coefficients_reproduce_eqs_3_and_4() -> None:
    from derive import section

    section.check_section_polynomials()
