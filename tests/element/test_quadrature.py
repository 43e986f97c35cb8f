"""Closed-form element matrices vs an independent Gauss-Legendre quadrature.

The closed forms (``ElementMatrix.exact``, built by ``derive.moments``) are
evaluated numerically at concrete tapered geometries and compared with a NumPy
quadrature of the energy integrals written out here from their definitions:

    MT  = mu   int A  PSI^T PSI ds              MR  = mu int I PHI^T PHI ds
    G   = mu   int Ip (Gamma^T B - B^T Gamma) ds, Ip = 2 I  (from T_gyro, Lagrange)
    MTC = mu   int 2A PSI^T N PSI ds             (rotating-frame Coriolis)
    KB  = E    int I  PHI_s^T PHI_s ds          KS  = kG int A CHI^T CHI ds
    KA  = P    int    PSI_s^T PSI_s ds
    KCB = E    int I  PHI_s^T N PHI_s ds        KCS = kG int A CHI^T N CHI ds
    Qc  = Omega^2 mu int A PSI^T [e, f] ds      Qs  = Omega^2 mu int A PSI^T [-f, e] ds

with N = [[0, -1], [1, 0]], the true section A = pi (R^2 - r^2),
I = pi (R^4 - r^4)/4 evaluated from the (linear) radii at each Gauss point --
not from a1..d4 -- and the shape functions (lambdified from
``derive.kinematics``) and their xi-derivatives.  ``derive.moments`` is not used.

The integrands are polynomials in xi of degree <= 8 (MT: 3+3+2, MR/G: 2+2+4),
so a 10-point rule (exact to degree 19) integrates them exactly; the only
difference is floating-point rounding.

Tolerance 1e-12 relative to each matrix's largest |entry|: an entry of the
closed form is a sum of up to ~100 rational-times-monomial terms (e.g.
l^k (c0 + c1 d1 + ... + c4 d4) with c's up to ~1e5/9!), and the quadrature a sum
of 10 products of a few factors; each side carries a rounding error of at most
~(number of terms) * eps * (largest term) ~ 1e2 * 2.2e-16 * O(10) relative to the
largest entry for the geometries used (section coefficients up to ~O(100)
for the strongest taper), i.e. ~1e-13.  1e-12 leaves an order of magnitude of
margin while any wrong rational coefficient (relative error >= ~1e-6 for
denominators up to 9!) would be caught by six orders of magnitude.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
import sympy as sp

from conegen.element import MATRIX_NAMES, VECTOR_NAMES
from conftest import element_matrices, section_from_radii
from derive import kinematics as kin
from derive.energy import ECCENTRICITY
from derive.section import xi

pytestmark = pytest.mark.verification

RTOL = 1e-12
N_GAUSS = 10

# Physical constants (SI, steel-like); kG = k * G_shear.
MU, E, KG, P, OMEGA = 7810.0, 2.11e11, 0.85 * 8.12e10, -3.7e4, 314.0
NAMES = MATRIX_NAMES + VECTOR_NAMES


# ---------------------------------------------------------------------------
# geometries: (ri, Ri, rj, Rj, l, e_i, e_j, f_i, f_j)
# ---------------------------------------------------------------------------

def _random_geometry(seed):
    rng = np.random.default_rng(seed)
    Ri = rng.uniform(0.01, 0.1)
    Rj = rng.uniform(0.01, 0.1)
    ri = rng.uniform(0.0, 0.9) * Ri
    rj = rng.uniform(0.0, 0.9) * Rj
    length = rng.uniform(0.02, 1.0)
    ecc = rng.uniform(-1e-4, 1e-4, size=4)
    return (ri, Ri, rj, Rj, length, *ecc)


_ECC = (2e-5, -3e-5, 1e-5, 4e-5)
GEOMETRIES = {f"random{seed}": _random_geometry(seed) for seed in range(24)}
GEOMETRIES.update({
    "solid_taper": (0.0, 0.03, 0.0, 0.05, 0.3, *_ECC),
    "solid_cylinder": (0.0, 0.04, 0.0, 0.04, 0.2, *_ECC),
    "hollow_cylinder": (0.02, 0.04, 0.02, 0.04, 0.15, *_ECC),
    "nearly_cylindrical": (0.02, 0.04, 0.02 * (1 + 1e-9), 0.04 * (1 - 1e-9), 0.25, *_ECC),
    "strong_taper_up": (0.005, 0.01, 0.04, 0.06, 0.2, *_ECC),      # sigma = 6
    "strong_taper_down": (0.05, 0.08, 0.002, 0.008, 0.3, *_ECC),   # sigma = 0.1
    "closing_solid": (0.0, 0.05, 0.0, 0.0, 0.2, *_ECC),            # cone to a point
    "closing_hollow": (0.02, 0.05, 0.0, 0.0, 0.2, *_ECC),          # R_j = r_j = 0
    "tube_thickening": (0.03, 0.032, 0.01, 0.032, 0.1, *_ECC),     # inner shrinks only
    "short_stubby": (0.01, 0.06, 0.02, 0.05, 0.02, *_ECC),
    "long_slender": (0.005, 0.012, 0.004, 0.009, 2.0, *_ECC),
})


# ---------------------------------------------------------------------------
# closed form, evaluated numerically
# ---------------------------------------------------------------------------

@lru_cache(maxsize=None)
def _closed_form_function(name):
    m = element_matrices()[name]
    return sp.lambdify((kin.l, *m.parameters), m.exact, modules="numpy"), m.parameters


def closed_form(name, geometry):
    ri, Ri, rj, Rj, length, *ecc = geometry
    A_i, I_i, a, d = section_from_radii(ri, Ri, rj, Rj)
    values = {**a, **d, **{str(s): v for s, v in zip(ECCENTRICITY, ecc)}}
    fn, parameters = _closed_form_function(name)
    raw = np.array(fn(length, *[values[str(p)] for p in parameters]), dtype=float)
    constant = {
        "MT": MU * A_i, "MR": MU * I_i, "G": MU * I_i, "MTC": MU * A_i,
        "KB": E * I_i, "KS": KG * A_i, "KA": P,
        "KCB": E * I_i, "KCS": KG * A_i,
        "Qc": OMEGA**2 * MU * A_i, "Qs": OMEGA**2 * MU * A_i,
    }[name]
    return constant * raw


# ---------------------------------------------------------------------------
# independent quadrature
# ---------------------------------------------------------------------------

@lru_cache(maxsize=None)
def _shape_functions():
    """Lambdified PSI, PHI, CHI and their xi-derivatives, each (xi, l) -> 2 x 12."""
    out = {}
    for key, mat in (("PSI", kin.PSI), ("PHI", kin.PHI), ("CHI", kin.CHI)):
        out[key] = sp.lambdify((xi, kin.l), mat, modules="numpy")
        out[key + "_xi"] = sp.lambdify((xi, kin.l), mat.diff(xi), modules="numpy")
    return out


@lru_cache(maxsize=None)
def _gauss(n):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w  # on [0, 1]


N2 = np.array([[0.0, -1.0], [1.0, 0.0]])


def quadrature(name, geometry, n_gauss=N_GAUSS):
    ri, Ri, rj, Rj, length, e_i, e_j, f_i, f_j = geometry
    sf = _shape_functions()
    xs, ws = _gauss(n_gauss)
    out = np.zeros((12, 1) if name in ("Qc", "Qs") else (12, 12))
    for x, w in zip(xs, ws):
        ds = w * length
        R = Ri + (Rj - Ri) * x
        r = ri + (rj - ri) * x
        A = np.pi * (R**2 - r**2)
        I = np.pi * (R**4 - r**4) / 4.0
        psi = np.array(sf["PSI"](x, length), dtype=float)
        psi_s = np.array(sf["PSI_xi"](x, length), dtype=float) / length
        phi = np.array(sf["PHI"](x, length), dtype=float)
        phi_s = np.array(sf["PHI_xi"](x, length), dtype=float) / length
        chi = np.array(sf["CHI"](x, length), dtype=float)
        B, Gam = phi[0:1, :], phi[1:2, :]
        e = e_i * (1 - x) + e_j * x
        f = f_i * (1 - x) + f_j * x
        if name == "MT":
            out += ds * MU * A * psi.T @ psi
        elif name == "MR":
            out += ds * MU * I * phi.T @ phi
        elif name == "G":
            out += ds * MU * 2 * I * (Gam.T @ B - B.T @ Gam)
        elif name == "MTC":  # rotating-frame Coriolis: 2 int mu A psi^T N psi
            out += ds * MU * 2 * A * psi.T @ N2 @ psi
        elif name == "KB":
            out += ds * E * I * phi_s.T @ phi_s
        elif name == "KS":
            out += ds * KG * A * chi.T @ chi
        elif name == "KA":
            out += ds * P * psi_s.T @ psi_s
        elif name == "KCB":
            out += ds * E * I * phi_s.T @ N2 @ phi_s
        elif name == "KCS":
            out += ds * KG * A * chi.T @ N2 @ chi
        elif name == "Qc":
            out += ds * OMEGA**2 * MU * A * psi.T @ np.array([[e], [f]])
        elif name == "Qs":
            out += ds * OMEGA**2 * MU * A * psi.T @ np.array([[-f], [e]])
        else:  # pragma: no cover
            raise KeyError(name)
    return out


def relative_error(a, b):
    scale = np.abs(b).max()
    assert scale > 0
    return np.abs(a - b).max() / scale


#: max relative error per matrix over all geometries (filled as tests run).
MAX_ERRORS: dict[str, float] = {}


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("geometry_id", list(GEOMETRIES))
def test_closed_form_equals_quadrature(geometry_id, name):
    geometry = GEOMETRIES[geometry_id]
    exact = closed_form(name, geometry)
    numeric = quadrature(name, geometry)
    assert np.all(np.isfinite(exact))
    err = relative_error(exact, numeric)
    MAX_ERRORS[name] = max(MAX_ERRORS.get(name, 0.0), err)
    assert err < RTOL, (geometry_id, name, err)


@pytest.mark.parametrize("geometry_id", ["random0", "strong_taper_up", "closing_hollow"])
def test_quadrature_is_converged(geometry_id):
    """The reference itself: 10 and 16 Gauss points agree (degree <= 8 integrands)."""
    geometry = GEOMETRIES[geometry_id]
    for name in NAMES:
        a = quadrature(name, geometry, 10)
        b = quadrature(name, geometry, 16)
        assert relative_error(a, b) < 1e-13, name


def test_quadrature_sees_the_taper():
    """Guard against a vacuous comparison: the quadrature of a tapered element
    differs from the cylinder one with the left-end section by far more than RTOL."""
    g = GEOMETRIES["strong_taper_up"]
    cyl = (g[0], g[1], g[0], g[1], *g[4:])
    for name in ("MT", "MR", "KB", "KS", "Qc"):
        assert relative_error(quadrature(name, cyl), quadrature(name, g)) > 1e-2, name


@pytest.mark.parametrize("backend", ["numpy", "c"])
def test_generated_kernels_equal_quadrature(backend):
    """The generated kernels, batched over every geometry above, against the quadrature."""
    import conegen

    ids = list(GEOMETRIES)
    columns = np.array([GEOMETRIES[g] for g in ids]).T
    ri, Ri, rj, Rj, length, *ecc = columns
    m = conegen.element_matrices(
        conegen.Cone(ri, Ri, rj, Rj, length),
        conegen.Material(E=E, G=8.12e10, rho=MU, shear_factor=0.85),
        axial_load=P, eccentricity=ecc, backend=backend)
    for name in NAMES:
        for k, geometry_id in enumerate(ids):
            expected = quadrature(name, GEOMETRIES[geometry_id])
            scale = OMEGA**2 if name in VECTOR_NAMES else 1.0  # the kernels give Q per unit Omega^2
            got = scale * m[name][k].reshape(expected.shape)
            assert relative_error(got, expected) < RTOL, (backend, name, geometry_id)
