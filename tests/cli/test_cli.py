"""The command line: negative numbers, every backend, --version and --help, and one clean
line (exit 2, no traceback) for every bad input."""

from __future__ import annotations

import json
import subprocess
import sys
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
