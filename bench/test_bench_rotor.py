"""The rotor benchmark's measurement of compiled linear algebra (``bench.rotor.linear_algebra_time``,
which with the import floor bounds the ``conegen campbell`` command from below): it must see the
calls ``conegen.analysis`` makes, refuse when it does not, and leave nothing patched."""

from __future__ import annotations

import numpy as np
import pytest

from bench.rotor import linear_algebra_time, make_rotor
from conegen import analysis
from conegen.analysis import eigen, sweep
from conegen.rotor import pencil
from conegen.rotor.system import assemble


@pytest.fixture(scope="module")
def small():
    """The benchmark rotor at 30 elements: 124 free DOFs, banded (``conegen.rotor.pencil.Band``), 6 speeds."""
    return assemble(make_rotor(30)), np.linspace(0.0, 12000.0, 6) * np.pi / 30


def test_sees_the_banded_lu_and_the_ritz_problems(small):
    system, speeds = small
    spent, calls = linear_algebra_time(system, speeds, n_modes=4, repeats=1)
    # every speed after the first: one Ritz eigenvalue problem and QR, one banded LU per refined root
    assert calls["eigvals"] >= speeds.size - 1
    assert calls["qr"] == calls["eigvals"]
    assert calls["zgbtrf"] >= 4 * (speeds.size - 1)
    assert calls["zgbtrs"] >= calls["zgbtrf"]
    assert spent > 0


def test_leaves_nothing_patched(small):
    system, speeds = small
    before = (pencil.lapack, eigen.sla, sweep.sla, np.linalg.solve)
    reference = analysis.campbell(system, speeds, k=4)
    linear_algebra_time(system, speeds, n_modes=4, repeats=1)
    assert (pencil.lapack, eigen.sla, sweep.sla, np.linalg.solve) == before
    again = analysis.campbell(system, speeds, k=4)
    np.testing.assert_array_equal(again.frequency_hz, reference.frequency_hz)
    assert [c.speed for c in again.critical_speeds] == [c.speed for c in reference.critical_speeds]


def test_fails_when_the_calls_are_not_seen(small, monkeypatch):
    system, speeds = small
    # the Ritz problems no longer through eigen.sla: the measurement must refuse, not report ~0
    monkeypatch.setattr(sweep, "dense_eigvals", lambda M, C, K: eigen.dense_eig_unlimited(M, C, K)[0])
    with pytest.raises(RuntimeError, match="not seen"):
        linear_algebra_time(system, speeds, n_modes=4, repeats=1)
