"""The README's code blocks run as written: every ``python`` block (in a fresh interpreter, from the
repository root, so that ``examples/...`` paths resolve) and every ``conegen`` command of the ``sh``
blocks (the ``make`` lines are the README's own two commands: CI runs the second, which runs this).
A block that uses ROSS is marked ``ross`` (ROSS's first import compiles for ~10 s)."""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BLOCK = re.compile(r"^```(\w+)\n(.*?)^```", re.MULTILINE | re.DOTALL)


def blocks(language: str) -> list[str]:
    return [text for lang, text in BLOCK.findall((ROOT / "README.md").read_text(encoding="utf-8"))
            if lang == language]


def commands() -> list[str]:
    """The ``conegen`` command lines of the sh blocks (a trailing ``# comment`` dropped, ``\\``
    continuations joined)."""
    out = []
    for text in blocks("sh"):
        for line in text.replace("\\\n", " ").splitlines():
            line = line.split(" #")[0].strip()
            if line.startswith("conegen "):
                out.append(line)
    return out


def _marks(text: str) -> list:
    return [pytest.mark.ross] if "ross" in text else []


PYTHON = [pytest.param(text, id=f"python-{i}", marks=_marks(text)) for i, text in enumerate(blocks("python"))]


def test_the_readme_has_code_to_run():
    assert len(PYTHON) >= 3 and len(commands()) >= 5


@pytest.mark.parametrize("code", PYTHON)
def test_python_block_runs(code):
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                            timeout=600, env={**os.environ, "MPLBACKEND": "Agg"})
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize("command", commands())
def test_command_runs(command):
    """From the repository root; a command that writes files writes them under build/ (ignored by git)."""
    words = shlex.split(command)
    executable = Path(sys.executable).with_name("conegen")
    result = subprocess.run([str(executable), *words[1:]], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
