"""Shared test setup: import paths and cached derivation objects.

Puts the repository root (for ``import derive``) and ``tests/`` (for
``from reference.nelson1980 import ...``) on ``sys.path``.  ROSS is imported
lazily inside the tests marked ``ross`` only, so the other tests run under any
interpreter with SymPy/NumPy; the ``ross`` ones need the ROSS venv
(``/tmp/rossvenv/bin/python -m pytest -m ross``) and fail, not skip, without it.
"""

from __future__ import annotations

import sys
from functools import lru_cache
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
ROOT = TESTS.parent
for _p in (str(TESTS), str(ROOT)):
    if _p not in sys.path:
        sys.path.insert(0, _p)


@lru_cache(maxsize=None)
def element_matrices():
    """``{name: ElementMatrix}`` for every matrix and vector of the derivation (built once)."""
    from derive.representation import build_all

    return {m.name: m for m in build_all()}


@pytest.fixture(scope="session")
def elements():
    return element_matrices()


def section_from_radii(ri, Ri, rj, Rj):
    """A_i, I_i and the normalized coefficients from the end radii, by expanding
    pi (R(xi)^2 - r(xi)^2) and pi (R^4 - r^4)/4 with linear radii in xi.

    Works for numbers (float or SymPy Rational).  Unlike
    ``derive.section.SECTION_COEFFICIENTS`` it needs no radius ratio, so solid
    sections (r = 0) and a zero-area right end are fine; only A_i > 0 is needed.
    Returns ``(A_i, I_i, {"a1", "a2": ...}, {"d1".."d4": ...})``.  Integer or
    Rational input gives exact SymPy values (A_i, I_i carry a symbolic pi);
    float input is expanded in 30-digit arithmetic and returned as floats.
    """
    import sympy as sp

    x = sp.Symbol("x")
    exact = all(isinstance(v, (int, sp.Rational)) for v in (ri, Ri, rj, Rj))
    vals = [sp.Rational(v) if exact else sp.Float(v, 30) for v in (ri, Ri, rj, Rj)]
    ri_, Ri_, rj_, Rj_ = vals
    R = Ri_ + (Rj_ - Ri_) * x
    r = ri_ + (rj_ - ri_) * x
    area = sp.Poly(sp.expand(R**2 - r**2), x)
    inertia = sp.Poly(sp.expand(R**4 - r**4), x)
    a0 = area.coeff_monomial(1)
    i0 = inertia.coeff_monomial(1)
    a = {f"a{k}": area.coeff_monomial(x**k) / a0 for k in (1, 2)}
    d = {f"d{k}": inertia.coeff_monomial(x**k) / i0 for k in (1, 2, 3, 4)}
    A_i, I_i = sp.pi * a0, sp.pi * i0 / 4
    if not exact:
        A_i, I_i = float(A_i), float(I_i)
        a = {k: float(v) for k, v in a.items()}
        d = {k: float(v) for k, v in d.items()}
    return A_i, I_i, a, d
