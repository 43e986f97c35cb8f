"""Structural properties of the derived element matrices.

* Symmetry (MT, MR, KB, KS, KA) and skew-symmetry (G, KCB, KCS) of the FULL
  matrices integrated without exploiting symmetry (both triangles computed
  independently and compared exactly).
* Rigid-body motions, derived by solving the kinematics for the field motions,
  lie in the null space of KB + KS exactly.
* Positive (semi)definiteness at random geometries.
* The identities KCB = KB N, KCS = KS N, G = 2 MR N of the derivation.
* Finite entries for solid sections and for a cone closing to a point.
* Sum rules: total mass, second moment, unbalance force and moment.
* A few entries against sympy.integrate of the printed shape functions.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
import sympy as sp

from conftest import element_matrices, section_from_radii
from derive import kinematics as kin
from derive.energy import ECCENTRICITY, TERMS, e_i, e_j, f_i, f_j
from derive.moments import element_integrals, to_matrix
from derive.section import (AREA_COEFFICIENTS, INERTIA_COEFFICIENTS, SECTION_COEFFICIENTS,
                            a1, a2, d1, d2, d3, d4, area_shape, inertia_shape, xi)

l = kin.l
SYMMETRIC = tuple(t.name for t in TERMS if t.symmetry == "symmetric")
SKEW = tuple(t.name for t in TERMS if t.symmetry == "skew")
ALL = tuple(t.name for t in TERMS)
MU, E, KG, P, OMEGA = 7810.0, 2.11e11, 0.85 * 8.12e10, 1.0e4, 300.0


# ---------------------------------------------------------------------------
# full-matrix integration: symmetry and skew-symmetry
# ---------------------------------------------------------------------------

@lru_cache(maxsize=None)
def _full(name):
    m = element_matrices()[name]
    full = element_integrals(m.term, m.parameters, exploit_symmetry=False)
    return full, to_matrix(full, m.parameters, (12, 12), "full")  # "full": no triangle fill


@pytest.mark.parametrize("name", SYMMETRIC + SKEW)
def test_full_matrix_symmetry(name):
    sign = 1 if name in SYMMETRIC else -1
    full, M = _full(name)
    # both triangles were integrated: every nonzero entry has its mirror
    for (r, c), (k, coefficients) in full.items():
        assert (c, r) in full, (name, r, c)
        k2, coefficients2 = full[(c, r)]
        assert k2 == k
        assert coefficients2 == {key: sign * v for key, v in coefficients.items()}, (name, r, c)
    # SymPy ==, entry by entry on the expanded (canonical) polynomials; for the
    # symmetric ones even the unexpanded expressions are structurally equal
    assert all(sp.expand(M[r, c]) == sp.expand(sign * M[c, r])
               for r in range(12) for c in range(12))
    if sign == 1:
        assert M == M.T
    if sign == -1:
        assert all(M[i, i] == 0 for i in range(12))
    # and the triangle-based matrix used everywhere is the same matrix
    exact = element_matrices()[name].exact
    assert (M - exact).applyfunc(sp.expand) == sp.zeros(12, 12)
    assert all(M[r, c] == exact[r, c] for r in range(12) for c in range(r + 1))  # stored triangle


# ---------------------------------------------------------------------------
# rigid-body motions from the kinematics
# ---------------------------------------------------------------------------

def _solve_for_fields(v, w, B, Gamma):
    """The unique q with PSI q = (v, w), PHI q = (B, Gamma), CHI q = 0 for all xi."""
    q = sp.symbols("q1:13")
    qv = sp.Matrix(q)
    residual = [*(kin.PSI * qv - sp.Matrix([v, w])), *(kin.PHI * qv - sp.Matrix([B, Gamma])),
                *(kin.CHI * qv)]
    equations = []
    for res in residual:
        equations.extend(sp.Poly(sp.expand(res), xi).all_coeffs())
    solutions = sp.linsolve(equations, q)
    assert len(solutions) == 1
    (sol,) = solutions
    assert not any(s.free_symbols & set(q) for s in sol), "rigid motion not unique"
    return sp.Matrix(sol)


@lru_cache(maxsize=None)
def rigid_vectors():
    s = l * xi
    return {
        "translation_Y": _solve_for_fields(1, 0, 0, 0),
        "translation_Z": _solve_for_fields(0, 1, 0, 0),
        "rotation_Z": _solve_for_fields(s, 0, 0, 1),   # v = s, Gamma = dv/ds = 1
        "rotation_Y": _solve_for_fields(0, -s, 1, 0),  # w = -s, B = -dw/ds = 1
    }


def test_rigid_vectors_are_the_expected_nodal_values():
    r = rigid_vectors()
    assert list(r["translation_Y"]) == [1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0]
    assert list(r["translation_Z"]) == [0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0]
    assert list(r["rotation_Z"]) == [0, 0, 0, 1, l, 0, 0, 1, 0, 0, 0, 0]
    assert list(r["rotation_Y"]) == [0, 0, 1, 0, 0, -l, 1, 0, 0, 0, 0, 0]


@pytest.mark.parametrize("motion", ["translation_Y", "translation_Z", "rotation_Z", "rotation_Y"])
def test_rigid_motions_in_null_space_of_stiffness(motion):
    el = element_matrices()
    ph = {k: sp.Symbol(k, positive=True) for k in ("E", "I_i", "k", "G", "A_i")}
    K = ph["E"] * ph["I_i"] * el["KB"].exact + ph["k"] * ph["G"] * ph["A_i"] * el["KS"].exact
    q = rigid_vectors()[motion]
    assert (K * q).applyfunc(sp.expand) == sp.zeros(12, 1)
    for name in ("KB", "KS", "KCB", "KCS"):
        assert (el[name].exact * q).applyfunc(sp.expand) == sp.zeros(12, 1), name
    # the axial-load matrix sees rotations (v_s != 0) but not translations
    KAq = (el["KA"].exact * q).applyfunc(sp.expand)
    if motion.startswith("translation"):
        assert KAq == sp.zeros(12, 1)
    else:
        assert sp.expand((q.T * el["KA"].exact * q)[0, 0]) == l


# ---------------------------------------------------------------------------
# definiteness at random geometries (numerical)
# ---------------------------------------------------------------------------

@lru_cache(maxsize=None)
def _lambdified(name):
    m = element_matrices()[name]
    return sp.lambdify((l, *m.parameters), m.exact, modules="numpy"), m.parameters


def numeric(name, ri, Ri, rj, Rj, length, ecc=(0.0, 0.0, 0.0, 0.0)):
    A_i, I_i, a, d = section_from_radii(ri, Ri, rj, Rj)
    values = {**a, **d, **{str(s): v for s, v in zip(ECCENTRICITY, ecc)}}
    fn, params = _lambdified(name)
    raw = np.array(fn(length, *[values[str(p)] for p in params]), dtype=float)
    constant = {"MT": MU * A_i, "MR": MU * I_i, "G": MU * I_i, "MTC": MU * A_i, "KB": E * I_i,
                "KS": KG * A_i, "KA": P, "KCB": E * I_i, "KCS": KG * A_i,
                "Qc": OMEGA**2 * MU * A_i, "Qs": OMEGA**2 * MU * A_i}[name]
    return constant * raw


def _random_geometry(seed):
    rng = np.random.default_rng(1000 + seed)
    Ri, Rj = rng.uniform(0.01, 0.1, size=2)
    ri, rj = rng.uniform(0.0, 0.9, size=2) * (Ri, Rj)
    return ri, Ri, rj, Rj, rng.uniform(0.02, 1.0)


GEOMETRIES = [_random_geometry(s) for s in range(12)] + [
    (0.0, 0.03, 0.0, 0.05, 0.3),  # solid
    (0.02, 0.05, 0.0, 0.0, 0.2),  # closing to a point
]


def _scaled_eigenvalues(M):
    """Eigenvalues of D^-1/2 M D^-1/2, D = diag(M): removes the unit disparity
    between translations and rotations (l^k scalings) before judging zeros."""
    dg = np.sqrt(np.diag(M))
    assert np.all(dg > 0)
    ev = np.linalg.eigvalsh(M / np.outer(dg, dg))
    return ev


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_definiteness(geometry):
    MT, MR = numeric("MT", *geometry), numeric("MR", *geometry)
    K = numeric("KB", *geometry) + numeric("KS", *geometry)
    for name, X in (("MT", MT), ("MR", MR), ("K", K)):
        ev = _scaled_eigenvalues(X)
        assert ev.min() > -1e-12 * ev.max(), name
    # K = KB + KS: exactly the 4 rigid-body modes are zero
    ev = _scaled_eigenvalues(K)
    assert np.sum(ev < 1e-10 * ev.max()) == 4
    # MT alone is singular (rank 8), see test_translational_mass_null_space;
    # the total mass MT + MR is positive definite, MT on the 8 Nelson DOFs too.
    ev = _scaled_eigenvalues(MT)
    assert np.sum(ev < 1e-10 * ev.max()) == 4
    assert _scaled_eigenvalues(MT + MR).min() > 1e-8
    assert _scaled_eigenvalues(MT[:8, :8]).min() > 1e-8


def test_translational_mass_null_space():
    """MT = int mu A PSI^T PSI is NOT positive definite on the 12 DOFs: the
    translations depend on rotation and shear coordinates only through the
    slopes Gamma - beta and B + gamma (psi2, psi4 columns appear twice with
    opposite signs), so the 4 motions 'rotation = shear' at an end, with no
    translation, have PSI q == 0 and MT q == 0 exactly.  MR (and KS) see them."""
    el = element_matrices()
    nulls = []
    for rot, shear in ((3, 8), (7, 10), (2, 9), (6, 11)):  # Gamma_i/beta_i, ...
        q = sp.zeros(12, 1)
        q[rot] = 1
        q[shear] = 1 if rot in (3, 7) else -1
        assert (kin.PSI * q).applyfunc(sp.expand) == sp.zeros(2, 1)
        assert (el["MT"].exact * q).applyfunc(sp.expand) == sp.zeros(12, 1)
        assert sp.expand((q.T * el["MR"].exact * q)[0, 0]) != 0
        nulls.append(q)
    assert sp.Matrix.hstack(*nulls).rank() == 4


# ---------------------------------------------------------------------------
# identities of the derivation
# ---------------------------------------------------------------------------

def test_circulation_and_gyroscopic_identities():
    el = element_matrices()
    N = kin.N_BLOCK
    zero = sp.zeros(12, 12)
    assert (el["KCB"].exact - el["KB"].exact * N).applyfunc(sp.expand) == zero
    assert (el["KCS"].exact - el["KS"].exact * N).applyfunc(sp.expand) == zero
    assert (el["G"].exact - 2 * el["MR"].exact * N).applyfunc(sp.expand) == zero
    assert (el["MTC"].exact - 2 * el["MT"].exact * N).applyfunc(sp.expand) == zero
    # and the matrices commute with the quarter turn (axisymmetric element)
    for name in ("MT", "MR", "KB", "KS", "KA"):
        X = el[name].exact
        assert (X * N - N * X).applyfunc(sp.expand) == zero, name


# ---------------------------------------------------------------------------
# degenerate sections stay finite
# ---------------------------------------------------------------------------

DEGENERATE = {
    "solid_taper": (0.0, 0.03, 0.0, 0.05, 0.3),
    "solid_cylinder": (0.0, 0.03, 0.0, 0.03, 0.3),
    "solid_cone_to_point": (0.0, 0.04, 0.0, 0.0, 0.25),
    "hollow_cone_to_point": (0.015, 0.04, 0.0, 0.0, 0.25),
}


@pytest.mark.parametrize("geometry_id", list(DEGENERATE))
def test_degenerate_sections_finite(geometry_id):
    g = DEGENERATE[geometry_id]
    A_i, I_i, a, d = section_from_radii(*g[:4])
    assert np.isfinite([A_i, I_i, *a.values(), *d.values()]).all()
    for name in ALL:
        X = numeric(name, *g, ecc=(1e-5, 2e-5, -1e-5, 3e-5))
        assert np.all(np.isfinite(X)), name
        assert np.abs(X).max() > 0, name
    # exactly, too: rational radii, every entry a finite Rational
    R = sp.Rational
    ri, Ri, rj, Rj, length = (sp.nsimplify(R(str(v))) for v in g)
    _, _, a, d = section_from_radii(ri, Ri, rj, Rj)
    subs = {l: length, **{s: a[str(s)] for s in AREA_COEFFICIENTS},
            **{s: d[str(s)] for s in INERTIA_COEFFICIENTS}}
    if rj == Rj == 0:
        assert (a["a1"], a["a2"]) == (-2, 1)
        assert tuple(d[f"d{k}"] for k in (1, 2, 3, 4)) == (-4, 6, -4, 1)
    for name in ALL:
        X = element_matrices()[name].exact.xreplace(subs)
        for entry in X:
            assert entry.free_symbols <= set(ECCENTRICITY), (name, entry)
            assert not entry.has(sp.zoo, sp.nan, sp.oo), (name, entry)


def test_section_coefficients_agree_for_hollow_section():
    """derive.section.SECTION_COEFFICIENTS (ratios rho, sigma) == direct expansion."""
    from derive import section as sec

    R = sp.Rational
    ri, Ri, rj, Rj = R(1, 100), R(3, 100), R(1, 200), R(1, 20)
    _, _, a, d = section_from_radii(ri, Ri, rj, Rj)
    values = {sec.r_i: ri, sec.R_i: Ri, sec.rho: rj / ri, sec.sigma: Rj / Ri}
    for key, expr in SECTION_COEFFICIENTS.items():
        assert sp.nsimplify(expr.subs(values)) == {**a, **d}[key], key


# ---------------------------------------------------------------------------
# sum rules (exact)
# ---------------------------------------------------------------------------

def _int_ds(integrand_in_xi):
    """int_0^l f ds with s = l xi, by sympy.integrate."""
    return sp.expand(l * sp.integrate(sp.expand(integrand_in_xi), (xi, 0, 1)))


def test_mass_sum_rules():
    el = element_matrices()
    r = rigid_vectors()
    MT, MR = el["MT"].exact, el["MR"].exact
    ty, tz, rz, ry = r["translation_Y"], r["translation_Z"], r["rotation_Z"], r["rotation_Y"]
    mass = _int_ds(area_shape)  # int A ds / A_i
    assert sp.expand((ty.T * MT * ty)[0, 0] - mass) == 0
    assert sp.expand((tz.T * MT * tz)[0, 0] - mass) == 0
    assert sp.expand((ty.T * MT * tz)[0, 0]) == 0
    # first and second moments of the mass about the left end
    assert sp.expand((ty.T * MT * rz)[0, 0] - _int_ds(area_shape * l * xi)) == 0
    assert sp.expand((rz.T * MT * rz)[0, 0] - _int_ds(area_shape * (l * xi) ** 2)) == 0
    assert sp.expand((ry.T * MT * ry)[0, 0] - _int_ds(area_shape * (l * xi) ** 2)) == 0
    # rotary inertia of a rigid rotation: int I ds / I_i; translations carry none
    assert sp.expand((rz.T * MR * rz)[0, 0] - _int_ds(inertia_shape)) == 0
    assert sp.expand((ry.T * MR * ry)[0, 0] - _int_ds(inertia_shape)) == 0
    assert (MR * ty).applyfunc(sp.expand) == sp.zeros(12, 1)


def test_unbalance_sum_rules():
    el = element_matrices()
    Qc, Qs = el["Qc"].exact, el["Qs"].exact
    e = e_i * (1 - xi) + e_j * xi
    f = f_i * (1 - xi) + f_j * xi
    A = 1 + a1 * xi + a2 * xi**2
    # total force: the v rows (1, 5) and the w rows (2, 6)
    assert sp.expand(Qc[0] + Qc[4] - _int_ds(A * e)) == 0
    assert sp.expand(Qc[1] + Qc[5] - _int_ds(A * f)) == 0
    assert sp.expand(Qs[0] + Qs[4] + _int_ds(A * f)) == 0
    assert sp.expand(Qs[1] + Qs[5] - _int_ds(A * e)) == 0
    # moment about the left end: virtual work of the rigid rotations
    rz, ry = rigid_vectors()["rotation_Z"], rigid_vectors()["rotation_Y"]
    assert sp.expand((rz.T * Qc)[0, 0] - _int_ds(A * e * l * xi)) == 0
    assert sp.expand((ry.T * Qc)[0, 0] + _int_ds(A * f * l * xi)) == 0


# ---------------------------------------------------------------------------
# a few entries by sympy.integrate of the printed shape functions, eqs (6)-(8)
# ---------------------------------------------------------------------------

def test_entries_against_hand_integrals():
    x = xi
    psi1 = 1 - 3 * x**2 + 2 * x**3
    psi2 = l * (x - 2 * x**2 + x**3)
    psi3 = 3 * x**2 - 2 * x**3
    phi1 = 6 * (x - x**2) / l
    phi2 = 1 - 4 * x + 3 * x**2
    phi4 = 3 * x - 3 * x**2
    A = 1 + a1 * x + a2 * x**2
    I = 1 + d1 * x + d2 * x**2 + d3 * x**3 + d4 * x**4
    e = e_i * (1 - x) + e_j * x
    D = lambda g: sp.diff(g, x) / l  # noqa: E731  d/ds
    R = sp.Rational
    el = {k: m.exact for k, m in element_matrices().items()}
    expected = {
        ("MT", 0, 0): _int_ds(A * psi1**2),
        ("MT", 3, 0): _int_ds(A * psi2 * psi1),
        ("MT", 4, 0): _int_ds(A * psi3 * psi1),
        ("MT", 8, 8): _int_ds(A * psi2**2),
        ("MR", 0, 0): _int_ds(I * phi1**2),
        ("MR", 8, 8): _int_ds(I * phi4**2),
        ("G", 3, 2): _int_ds(2 * I * phi2**2),
        ("KB", 2, 2): _int_ds(I * D(phi2) ** 2),
        ("KB", 0, 0): _int_ds(I * D(phi1) ** 2),
        ("KS", 8, 8): _int_ds(A * (1 - x) ** 2),
        ("KS", 10, 8): _int_ds(A * (1 - x) * x),
        ("KA", 0, 0): _int_ds(D(psi1) ** 2),
        ("Qc", 0, 0): _int_ds(A * e * psi1),
    }
    for (name, r, c), value in expected.items():
        assert sp.expand(el[name][r, c] - value) == 0, (name, r, c)
    # spelled-out closed forms (cross-checked against the appendix's integers)
    assert sp.expand(el["MT"][0, 0] - l * (R(13, 35) + R(3, 35) * a1 + R(19, 630) * a2)) == 0
    assert el["MT"][0, 0].subs({a1: 0, a2: 0}) == R(13, 35) * l
    assert sp.expand(el["KA"][0, 0]) == R(6, 5) / l
    assert sp.expand(el["KS"][8, 8] - l * (R(1, 3) + a1 / 12 + a2 / 30)) == 0
    # exact Rational type for a numeric geometry
    value = el["MT"][0, 0].subs({a1: R(1, 2), a2: R(-1, 3), l: R(2)})
    assert value.is_Rational and value == 2 * (R(13, 35) + R(3, 70) - R(19, 1890))
