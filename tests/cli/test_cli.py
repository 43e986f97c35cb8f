"""The command line: negative numbers, every backend, --version and --help, one clean
line (exit 2, no traceback) for every bad input, and the audit's progress display."""

from __future__ import annotations

import fcntl
import io
import json
import os
import pty
import re
import struct
import subprocess
import sys
import termios
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from conegen import Cone, Material, __version__, element_matrices

CONE = ["--ri", "0.01", "--Ri", "0.03", "--rj", "0.012", "--Rj", "0.02", "--length", "0.1",
        "--E", "2.1e11", "--G", "8.1e10", "--rho", "7850", "--shear-factor", "0.8"]


def conegen(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "conegen", *args], capture_output=True, text=True,
                          timeout=120)


def element_json(*args: str) -> dict:
    result = conegen("element", *CONE, *args, "--json")
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def expected(axial_load=0.0, eccentricity=(0.0, 0.0, 0.0, 0.0)):
    return element_matrices(Cone(0.01, 0.03, 0.012, 0.02, 0.1), Material(2.1e11, 8.1e10, 7850.0, 0.8),
                            axial_load, eccentricity)


@pytest.mark.parametrize("args", [("--axial-load", "-1e5"), ("--axial-load=-1e5"), ("--axial-load", "-100000"),
                                  ("--axial-load", "-100000.0"), ("--axial-load", "-1E+05")])
def test_a_compressive_load_in_every_form(args):
    args = (args,) if isinstance(args, str) else args
    out = element_json(*args)
    np.testing.assert_array_equal(np.array(out["matrices"]["KA"]), expected(axial_load=-1e5)["KA"][0])


def test_negative_eccentricities():
    out = element_json("--e-i", "-1e-4", "--e-j", "-.5e-4", "--f-i=-2e-5", "--f-j", "-0")
    np.testing.assert_array_equal(np.array(out["vectors"]["Qc"]),
                                  expected(eccentricity=(-1e-4, -0.5e-4, -2e-5, 0.0))["Qc"][0])


def test_a_negative_radius_is_read_as_a_number_and_rejected_by_name():
    args = list(CONE)
    args[args.index("--ri") + 1] = "-1e-3"
    result = conegen("element", *args)
    assert result.returncode == 2 and result.stderr.count("\n") == 1
    assert "Cone.ri: must be >= 0" in result.stderr


def test_backend_auto_is_accepted_and_equals_numpy():
    auto, numpy_out = element_json("--backend", "auto"), element_json("--backend", "numpy")
    for name, value in numpy_out["matrices"].items():
        np.testing.assert_allclose(auto["matrices"][name], value, rtol=1e-13,
                                   atol=1e-13 * np.abs(value).max(), err_msg=name)


def test_the_console_script_is_the_same_command():
    """``conegen`` (the [project.scripts] entry point, beside this Python) and ``python -m conegen``."""
    script = Path(sys.executable).with_name("conegen")
    assert script.exists(), "the package is installed with its console script (make .venv/.installed-stamp)"
    result = subprocess.run([str(script), "--version"], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and result.stdout == conegen("--version").stdout == f"conegen {__version__}\n"


def test_version_and_help():
    version = conegen("--version")
    assert version.returncode == 0 and version.stdout.strip() == f"conegen {__version__}"
    helptext = conegen("--help")
    assert helptext.returncode == 0
    for command in ("element", "audit", "report"):
        assert command in helptext.stdout
    assert "``" not in helptext.stdout and "--version" in helptext.stdout
    assert "auto" in conegen("element", "--help").stdout


@pytest.mark.parametrize("change, field", [
    (("--ri", "3e78"), "Cone.ri"),  # inner above outer: caught before any range problem
    (("--Ri", "3e78"), "Cone.Ri: out of range"),
    (("--length", "1e-300"), "Cone.length: out of range"),
    (("--length", "inf"), "Cone.length: must be finite"),
    (("--rho", "-nan"), "Material.rho"),
    (("--E", ""), "--E"),
    (("--G", "0x10"), "--G"),
])
def test_bad_values_give_one_line_and_exit_2(change, field):
    args = list(CONE)
    args[args.index(change[0]) + 1] = change[1]
    result = conegen("element", *args, "--json")
    assert result.returncode == 2, result.stderr
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and "Traceback" not in result.stderr, result.stderr


@pytest.mark.parametrize("args", [(), ("element",), ("element", "--ri"), ("nonsense",),
                                  ("element", *CONE, "--backend", "fortran"),
                                  ("element", *CONE, "--axial"),  # no abbreviations
                                  ("report", "--out")])
def test_usage_errors_are_one_clean_message(args):
    result = conegen(*args)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr and result.stderr.strip()


def _on_a_terminal(*args: str) -> tuple[subprocess.CompletedProcess, list[tuple[float, bytes]]]:
    """Run ``conegen ARGS`` with stderr a 100-column pseudo-terminal, read as it comes (time, bytes)."""
    controller, terminal = pty.openpty()
    fcntl.ioctl(terminal, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))
    chunks: list[tuple[float, bytes]] = []
    start = time.perf_counter()

    def read() -> None:
        while True:
            try:
                chunk = os.read(controller, 4096)
            except OSError:
                return
            if not chunk:
                return
            chunks.append((time.perf_counter() - start, chunk))

    try:
        process = subprocess.Popen([sys.executable, "-m", "conegen", *args], stdout=subprocess.PIPE,
                                   stderr=terminal, text=True)
        os.close(terminal)
        terminal = None
        reader = threading.Thread(target=read)
        reader.start()
        stdout, _ = process.communicate(timeout=300)
        reader.join(timeout=10)
    finally:
        if terminal is not None:
            os.close(terminal)
        os.close(controller)
    return subprocess.CompletedProcess(process.args, process.returncode, stdout, None), chunks


def test_audit_shows_its_progress_on_a_terminal():
    """`conegen audit` with stderr a terminal: a progress display from the start (before the first
    second of a run of several) to the last step, redrawn a bounded number of times, then cleared;
    stdout is the same summary as without a terminal (which gets no display: test_audit.py)."""
    result, chunks = _on_a_terminal("audit")
    assert result.returncode == 0 and result.stdout.startswith("audit of the printed appendix: exact 24")
    shown = b"".join(chunk for _, chunk in chunks).decode(errors="replace")
    assert "audit" in shown and "\r" in shown, shown
    counts = re.findall(r"(\d+)/(\d+)", shown)
    done, total = counts[-1]
    assert done == total and int(total) > 3000, counts[-1]  # the 3072 layouts and more
    assert len(counts) < 200, len(counts)  # redrawn at most every 0.1 s, not at each of the steps
    assert chunks[0][0] < 0.5 * chunks[-1][0]  # shown long before the end
    assert shown.rstrip(" ").endswith("\r")  # the line cleared at the end


def test_progress_without_tqdm_is_a_throttled_counter(monkeypatch):
    """Without tqdm the display is a plain counter; thousands of steps in a moment are drawn a few times
    (the first and the last always), and the line is cleared at the end."""
    from conegen.cli.progress import Progress

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    stream = Terminal()
    monkeypatch.setattr(sys, "stderr", stream)
    monkeypatch.setitem(sys.modules, "tqdm", None)  # import tqdm fails
    with Progress("audit", None, unit="step") as progress:
        for done in range(1, 10001):
            progress.callback(done, 10000)
    frames = stream.getvalue().split("\r")
    counters = [frame for frame in frames if frame.startswith("audit: ") and "/" in frame]
    assert counters[0] == "audit: 1/10000" and counters[-1] == "audit: 10000/10000"
    assert len(counters) < 20, len(counters)
    assert frames[-1] == "" and frames[-2].strip() == ""
