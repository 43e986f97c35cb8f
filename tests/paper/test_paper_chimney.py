"""Example 1 of the paper (Table 1, the tapered chimney) on substitute data: the Chebyshev
reference (``conegen.paper.spectral``) against closed forms, and conegen's conical element
converging to it (``conegen.paper.chimney``).

The closed forms are written here from scratch (SciPy's brentq on 4 x 4 frequency
determinants), not taken from the module under test.
"""

from __future__ import annotations

import ast
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import ive, jv, kve, yv
from threadpoolctl import threadpool_limits

from conegen.paper import chimney as ch
from conegen.paper import spectral as sp

SPECTRAL = Path(sp.__file__)


@pytest.fixture(autouse=True, scope="module")
def _one_blas_thread():
    with threadpool_limits(limits=1):
        yield


def _roots(function, grid: np.ndarray, count: int) -> np.ndarray:
    """The first ``count`` sign changes of ``function`` on ``grid``, refined by brentq."""
    values = np.array([function(x) for x in grid])
    brackets = np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))
    assert brackets.size >= count, brackets.size
    return np.array([brentq(function, grid[i], grid[i + 1], xtol=1e-300, rtol=1e-15) for i in brackets[:count]])


# --------------------------------------------------------------------------- closed forms

def _uniform_timoshenko_determinant(omega: float, *, L, A, I, E, kappa, rho) -> float:
    """Clamped-free uniform Timoshenko beam below the cutoff sqrt(kappa / (rho I)), derived here:
    w, theta ~ e^{s x} gives kappa E I s^4 + omega^2 (kappa rho I + rho A E I) s^2
    + rho A omega^2 (rho I omega^2 - kappa) = 0, so s^2 = alpha^2 > 0 and -beta^2 < 0; from
    kappa (w'' - theta') + rho A omega^2 w = 0 each e^{s x} carries theta = (s^2 + p) / s e^{s x},
    p = rho A omega^2 / kappa. Basis e^{-alpha x}, e^{alpha (x - L)} (bounded), cos beta x,
    sin beta x; rows w(0), theta(0), theta'(L) (moment), w'(L) - theta(L) (shear force), the
    last two per column: (s^2 + p) e^{s x} and -(p / s) e^{s x} (Huang 1961's frequency
    equation, in determinant form)."""
    p = rho * A * omega**2 / kappa
    a4 = kappa * E * I
    b2 = omega**2 * (kappa * rho * I + rho * A * E * I)
    c0 = rho * A * omega**2 * (rho * I * omega**2 - kappa)
    assert c0 < 0, "above the cutoff frequency"
    root = math.sqrt(b2**2 - 4 * a4 * c0)
    alpha, beta = math.sqrt((root - b2) / (2 * a4)), math.sqrt((root + b2) / (2 * a4))
    decay, c, s = math.exp(-alpha * L), math.cos(beta * L), math.sin(beta * L)
    q = p - beta**2
    return float(np.linalg.det(np.array([
        [1.0, decay, 1.0, 0.0],
        [-(alpha**2 + p) / alpha, (alpha**2 + p) / alpha * decay, 0.0, -q / beta],
        [(alpha**2 + p) * decay, alpha**2 + p, q * c, q * s],
        [p / alpha * decay, -p / alpha, -p / beta * s, p / beta * c]])))


def _cone_determinant(omega: float, *, a: float, b: float, A_b: float, I_b: float, E: float, rho: float) -> float:
    """Euler-Bernoulli truncated cone (radii proportional to the distance x from the apex, the
    beam a <= x <= b, clamped at the large end b, free at a). With I = I_b (x/b)^4, A = A_b (x/b)^2,
    (E I w'')'' = rho A omega^2 w becomes (x^4 w'')'' = k^4 x^2 w, k^4 = rho A_b b^2 omega^2 / (E I_b).
    With z = 2 k sqrt(x), d/dx = (2 k^2 / z) d/dz and d/dz (z^-n Z_n) = -z^-n Z_n+1 (J, Y, K),
    +z^-n I_n+1 (I), d/dz (z^n Z_n) = z^n Z_n-1 (J, Y, I), -z^n K_n-1 (K):
    w = z^-2 Z_2(z) satisfies it for Z = J_2, Y_2, I_2, K_2 ((x^4 w'')'' = z^2 Z_2 / 16 = k^4 x^2 w),
    and d^m w / dx^m = (-+2 k^2)^m z^-(2+m) Z_2+m (sign + for I only). Conditions w(b) = w'(b) = 0,
    w''(a) = w'''(a) = 0 (E I w'' = 0 and, then, (E I w'')' = E I w''' = 0), common row factors
    dropped; columns I and K scaled by e^-z_b and e^z_a (ive, kve) to stay bounded."""
    k = (rho * A_b * b**2 * omega**2 / (E * I_b)) ** 0.25
    za, zb = 2 * k * math.sqrt(a), 2 * k * math.sqrt(b)
    gap = math.exp(za - zb)
    return float(np.linalg.det(np.array([
        [jv(2, zb), yv(2, zb), ive(2, zb), kve(2, zb) * gap],
        [-jv(3, zb), -yv(3, zb), ive(3, zb), -kve(3, zb) * gap],
        [jv(4, za), yv(4, za), ive(4, za) * gap, kve(4, za)],
        [-jv(5, za), -yv(5, za), ive(5, za) * gap, -kve(5, za)]])))


# --------------------------------------------------------------------------- the reference

STEEL = {"E": 2.1e11, "G": 2.1e11 / 2.6, "rho": 7800.0}


def test_uniform_timoshenko_cantilever():
    """Hollow uniform steel tube, L = 1 m, radii 0.04 / 0.05 m, k = 0.53: shear and rotary inertia
    lower mode 10 by 59 % below Euler-Bernoulli (all ten modes below the cutoff 73.2e3 rad/s).
    Measured: the collocation matches the determinant's roots to <= 2e-13 (48 intervals) and
    <= 3e-13 (96); tolerance 1e-10, the brief's target and ~300x the QZ round-off floor. The
    Euler-Bernoulli switches (shear=False, rotary_inertia=False) reproduce cos(bL) cosh(bL) = -1
    to 1e-10 likewise (measured 1.4e-12)."""
    L, ro, ri, k = 1.0, 0.05, 0.04, 0.53
    A, I = math.pi * (ro**2 - ri**2), math.pi * (ro**4 - ri**4) / 4
    section = {"L": L, "A": A, "I": I, "E": STEEL["E"], "kappa": k * STEEL["G"] * A, "rho": STEEL["rho"]}
    exact = _roots(lambda w: _uniform_timoshenko_determinant(w, **section), np.linspace(1.0, 7.0e4, 14001), 10)
    beam = {"length": L, "ri0": ri, "ro0": ro, "riL": ri, "roL": ro, "shear_factor": k, **STEEL}
    for points in (48, 96):
        found = sp.cantilever_frequencies(**beam, points=points)
        np.testing.assert_allclose(found, exact, rtol=1e-10, atol=0)
    slender = sp.cantilever_frequencies(**beam, points=48, shear=False, rotary_inertia=False)
    assert exact[-1] / slender[-1] < 0.45  # the Timoshenko terms matter in this check
    bl = _roots(lambda x: math.cos(x) * math.cosh(x) + 1, np.linspace(0.5, 33.0, 3301), 10)
    euler_bernoulli = bl**2 * math.sqrt(STEEL["E"] * I / (STEEL["rho"] * A)) / L**2
    np.testing.assert_allclose(slender, euler_bernoulli, rtol=1e-10, atol=0)


def test_tapered_euler_bernoulli_cone():
    """Euler-Bernoulli limit of a tapered hollow beam: a truncated cone, radii halving over
    L = 10 m (outer 0.2 -> 0.1 m, inner 0.8 of outer; apex 20 m beyond the clamped end, so
    a = 10, b = 20 m), clamped at the large end, against the Bessel frequency determinant.
    Measured: <= 1.3e-13 (48 intervals), <= 1.2e-12 (96); tolerance 1e-10 (round-off floor x ~100;
    the brief asked ~1e-8)."""
    L, ro0, roL, m = 10.0, 0.2, 0.1, 0.8
    b = L * ro0 / (ro0 - roL)
    cone = {"a": b - L, "b": b, "A_b": math.pi * ro0**2 * (1 - m**2), "I_b": math.pi * ro0**4 * (1 - m**4) / 4,
            "E": STEEL["E"], "rho": STEEL["rho"]}
    exact = _roots(lambda w: _cone_determinant(w, **cone), np.geomspace(1.0, 6.0e3, 8001), 10)
    beam = {"length": L, "ri0": m * ro0, "ro0": ro0, "riL": m * roL, "roL": roL, "shear_factor": 1.0, **STEEL}
    for points in (48, 96):
        found = sp.cantilever_frequencies(**beam, points=points, shear=False, rotary_inertia=False)
        np.testing.assert_allclose(found, exact, rtol=1e-10, atol=0)


def test_reference_self_convergence():
    """The substitute chimney (Timoshenko, tapered): largest relative change of the ten
    frequencies against 96 intervals -- 0.86 (12), 0.105 (24), 1.4e-13 (48): exponential
    convergence down to round-off. ``converged_frequencies`` stops at 96 (48 vs 96 agree to
    1e-11). Pinned: 24 intervals still wrong by > 1e-2 (mode 10), 48 within 1e-11 of 96."""
    beam = ch.SUBSTITUTE_CHIMNEY.beam()
    fine = sp.cantilever_frequencies(**beam, points=96)
    change = {n: np.max(np.abs(sp.cantilever_frequencies(**beam, points=n) / fine - 1)) for n in (24, 48)}
    assert change[24] > 1e-2 and change[48] < 1e-11, change
    converged = sp.converged_frequencies(**beam)
    assert converged.points == 96 and converged.change < 1e-11
    np.testing.assert_array_equal(converged.omega, fine)
    assert np.all(np.diff(fine) > 0)


def test_reference_uses_no_element_code():
    """spectral.py imports only the standard library, NumPy and SciPy (by its syntax tree), and,
    loaded as a stand-alone file in a fresh interpreter, computes without any conegen module
    (importing it as ``conegen.paper.spectral`` runs ``conegen/__init__``, which imports the
    element, so that route cannot show independence)."""
    tree = ast.parse(SPECTRAL.read_text(encoding="utf-8"))
    imported = {alias.name.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.Import)
                for alias in node.names}
    imported |= {node.module.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
    assert imported <= {"__future__", "math", "dataclasses", "numpy", "scipy"}, imported
    code = (
        "import importlib.util, sys\n"
        f"spec = importlib.util.spec_from_file_location('standalone_spectral', {str(SPECTRAL)!r})\n"
        "module = importlib.util.module_from_spec(spec)\n"
        "sys.modules['standalone_spectral'] = module\n"
        "spec.loader.exec_module(module)\n"
        "w = module.cantilever_frequencies(length=1.0, ri0=0.0, ro0=0.01, riL=0.0, roL=0.01, E=1.0, G=1.0,\n"
        "                                  rho=1.0, shear_factor=1.0, count=1, points=32, shear=False,\n"
        "                                  rotary_inertia=False)\n"
        "assert abs(w[0] / (1.8751040687119611**2 * 0.005) - 1) < 1e-12, w\n"
        "loaded = sorted(m for m in sys.modules if m == 'conegen' or m.startswith('conegen.'))\n"
        "assert not loaded, loaded\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


# --------------------------------------------------------------------------- the element against it

@pytest.fixture(scope="module")
def study() -> ch.ChimneyStudy:
    return ch.study()


def test_substitute_data_labelled():
    """The chimney is not the paper's: its label says so, and the geometry is as documented."""
    g = ch.SUBSTITUTE_CHIMNEY
    assert g.source.startswith("substitute") and g.bc == "cf"
    assert (g.L, g.ri0, g.ro0, g.riL, g.roL, g.E, g.G, g.rho) == (100.0, 3.6, 4.0, 2.3, 2.5, 30e9, 12.5e9, 2500.0)
    assert g.shear_factor == pytest.approx(0.5237201835, rel=1e-9)
    with pytest.raises(ValueError, match="bc"):
        ch.ChimneyGeometry(1.0, 0.1, 0.2, 0.1, 0.2, 1.0, 1.0, 1.0, 1.0, bc="ff")


# Measured relative errors (conegen - reference) / reference, modes 1 / 5 / 10:
#   nodal      5: 1.91e-5 6.69e-2 8.38e-1   10: 1.34e-6 2.80e-3 1.22e-1   20: 8.61e-8 1.69e-4 4.12e-3
#              40: 5.42e-9 1.05e-5 2.16e-4  80: 5.0e-10 (3.2e-10 elsewhere: the floor) 6.56e-7 1.29e-5
#   condensed  5: 1.28e-4 6.13e-2 9.99e-1   10: 2.88e-5 2.26e-2 1.18e-1   20: 6.97e-6 5.63e-3 5.15e-2
#              40: 1.73e-6 1.40e-3 1.30e-2  80: 4.31e-7 3.50e-4 3.26e-3
# Pinned at 20 and 80 elements: the measured value x 1.1 (above) and / 1.1 (below) -- the
# computation is deterministic, 10 % keeps BLAS/LAPACK differences from failing it while a
# change of the element or the reference by a tenth of an error shows.
# An entry below the pencil's floating-point floor (nan) is only bounded: below BELOW_FLOOR.
PINNED = {"nodal": {20: (8.61e-8, 1.690e-4, 4.120e-3), 80: (np.nan, 6.558e-7, 1.290e-5)},
          "condensed": {20: (6.975e-6, 5.634e-3, 5.147e-2), 80: (4.312e-7, 3.503e-4, 3.259e-3)}}
BELOW_FLOOR = 1e-9


@pytest.mark.parametrize("shear", ch.SHEAR_FORMS)
def test_errors_pinned(study, shear):
    """Errors of modes 1, 5, 10 at 20 and 80 elements within 10 % of the measured ones (above),
    except mode 1 nodal at 80 elements: its fourth-order value (8.61e-8 / 4^4 = 3.4e-10) is below
    the floating-point floor of the assembled pencil (6.5e-10, module docstring), so it is only
    bounded, by the two together: below BELOW_FLOOR (measured 5.0e-10 and 3.2e-10 on two machines)."""
    errors = study.relative_error[shear]
    for n, expected in PINNED[shear].items():
        row = errors[study.elements.index(n), [0, 4, 9]]
        expected = np.array(expected)
        within = np.where(np.isnan(expected), row < BELOW_FLOOR, (row < expected * 1.1) & (row > expected / 1.1))
        assert np.all(within), (n, row)


def test_nodal_fourth_order(study):
    """Nodal shear (12-DOF element): fitted orders (three finest meshes above ERROR_FLOOR) measured
    3.90 (mode 1: meshes 5-20, pre-asymptotic), 3.97, 3.99, 4.00, 4.00, 4.02, 4.04, 4.08, 4.11,
    4.16 (mode 10, approached from above: 4.89, 4.26, 4.06 on its last three halvings). Band
    3.85-4.2, i.e. fourth order as the cubic element (and the pinned-shaft study: 3.95-4.00);
    the observed order of the last halving usable (20 -> 40 for mode 1, whose 80-element error is
    at the noise floor; 40 -> 80 otherwise) within 3.95-4.1 (measured 3.99-4.06)."""
    fitted = study.fitted_order["nodal"]
    assert np.all((fitted > 3.85) & (fitted < 4.2)), fitted
    observed = study.observed_order["nodal"]
    last = np.concatenate([[observed[2, 0]], observed[3, 1:]])
    assert np.all((last > 3.95) & (last < 4.1)), last


def test_condensed_second_order(study):
    """Condensed shear (Nelson's 8 DOFs): fitted orders measured 1.99-2.01 for all ten modes;
    last halving 40 -> 80: 2.00 +- 0.003. Band 1.95-2.05 -- second order, as the pinned shaft
    (2.07-2.09 at 20 -> 40 there): the condensation keeps the shear strain constant per element."""
    fitted = study.fitted_order["condensed"]
    assert np.all((fitted > 1.95) & (fitted < 2.05)), fitted
    last = study.observed_order["condensed"][-1]
    assert np.all((last > 1.95) & (last < 2.05)), last


@pytest.mark.parametrize("shear", ch.SHEAR_FORMS)
def test_upper_bounds_decreasing(study, shear):
    """Both forms are conforming Ritz approximations of the Timoshenko functional (A, I integrated
    exactly; w, theta continuous; the condensed shear coordinates a subspace per element), so every
    frequency lies above the reference: error > -1e-9 (the noise floor, 6.5e-10 measured;
    smallest error 3.2e-10 to 5.0e-10 by machine). Errors fall monotonically with the element
    count for all ten modes (measured; not guaranteed, the element spaces are not nested -- the
    shape functions depend on each element's section)."""
    errors = study.relative_error[shear]
    assert np.all(errors > -1e-9), errors.min()
    assert np.all(np.diff(errors, axis=0) < 0), errors


def test_nodal_more_accurate(study):
    """From 20 elements up the nodal form beats the condensed one on every mode (measured: by
    81x at 20 elements, 860x at 80 for mode 1; 12x and 250x for mode 10). On the coarse meshes,
    where neither is converged, not always: at 5 elements mode 5 (6.7e-2 nodal, 6.1e-2
    condensed), at 10 elements mode 10 (0.122 and 0.118)."""
    nodal, condensed = study.relative_error["nodal"], study.relative_error["condensed"]
    assert np.all(nodal[2:] < condensed[2:])
    assert np.all(nodal[:2, :4] < condensed[:2, :4])


def test_outputs(study, tmp_path):
    """to_json (the agreed keys, strict JSON), the Markdown Table 1 and the PNG figure."""
    data = study.to_json()
    text = json.dumps(data, allow_nan=False)
    assert set(data["geometry"]) == {"L", "ri0", "ro0", "riL", "roL", "E", "G", "rho", "shear_factor", "bc"}
    assert data["geometry"]["bc"] == "cf" and data["source"].startswith("substitute")
    assert data["elements"] == [5, 10, 20, 40, 80] and len(data["reference_hz"]) == 10
    assert np.array(data["frequency_hz"]).shape == (5, 10)
    np.testing.assert_array_equal(data["frequency_hz"], study.frequency_hz["nodal"])
    np.testing.assert_array_equal(data["frequency_hz_condensed"], study.frequency_hz["condensed"])
    forms = {"nodal", "condensed"}
    assert set(data["relative_error"]) == set(data["observed_order"]) == set(data["fitted_order"]) == forms
    assert json.loads(text) == data
    table = ch.table_markdown(study)
    rows = [line for line in table.splitlines() if line.startswith("| ") and line[2].isdigit()]
    assert len(rows) == 10 and "substitute" in table
    assert rows[0].startswith("| 1 | 0.663242 | 0.663255 (+1.91e-05)")
    png = ch.figure(study, tmp_path / "chimney.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="PNG"):
        ch.figure(study, tmp_path / "chimney.pdf")
    with pytest.raises(ValueError):  # the study's arrays are read-only
        study.frequency_hz["nodal"][0, 0] = 0.0
