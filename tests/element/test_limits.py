"""Limits of the conical Timoshenko element: cylinder, shear-rigid, Euler-Bernoulli.

(a) Cylinder: static condensation of the four shear coordinates (9..12) with
    K = KB + KS,  T = [[I_8], [-Kss^-1 Ksq]],  Kc = T^T K T, Mc = T^T M T,
    Gc = T^T G T, must reproduce Nelson's (1980) uniform Timoshenko element
    (Phi = 12 E I / (k G A l^2)) -- and ROSS's, with ROSS's Cowper kappa.
(b) Shear-rigid limit k G -> oo, taken symbolically (exact rationals, symbolic
    kG) for tapered hollow geometries, equals the Hermite (Euler-Bernoulli)
    tapered element integrated here exactly (SymPy polynomials); numerically it equals
    ``nelson1980.euler_bernoulli_tapered_element`` and ROSS with
    ``shear_effects=False``.
(c) The condensed cylinder, symbolic in Phi, has the classical Timoshenko
    stiffness EI/(l^3 (1+Phi)) [12, 6l, (4+Phi) l^2, (2-Phi) l^2] and at Phi = 0
    the classical Hermite matrices (12EI/l^3, 156 mu A l/420, 36 mu I/(30 l), ...).

Numerical tolerance 1e-12 relative to each matrix's largest |entry|: double
rounding of the closed-form entries (~1e-16) amplified by the condensation.
The amplification grows like Phi: at the extreme Phi = 346 (kappa = 0.1, short
thick tube) the condensed MR and G differ from Nelson by 3.7e-13, and a
40-digit condensation of the same double-precision 12x12 inputs gives 3.1e-13,
so this is input rounding times conditioning, not the solve and not the
element; for Phi < 10 the errors are below 5e-14.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
import sympy as sp

from conftest import element_matrices, section_from_radii
from derive.kinematics import l as L_SYM
from derive.section import AREA_COEFFICIENTS, INERTIA_COEFFICIENTS
from reference.nelson1980 import euler_bernoulli_tapered_element, nelson1980_element

from reference.geometries import CYLINDERS, E, G_S, RHO, RTOL
from reference.geometries import TAPERS as _TAPERS

pytestmark = pytest.mark.verification

TAPERS = [*_TAPERS, (0.02, 0.05, 0.0, 0.0, 0.2)]  # the last closing to a point


def relerr(a, b):
    return np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(b).max()


# ---------------------------------------------------------------------------
# numeric element and condensation
# ---------------------------------------------------------------------------

@lru_cache(maxsize=None)
def _lambdified(name):
    m = element_matrices()[name]
    return sp.lambdify((L_SYM, *m.parameters), m.exact, modules="numpy"), m.parameters


def element(ri, Ri, rj, Rj, length, kG):
    """Physical 12x12 MT, MR, G, KB, KS of our element (mu = RHO, E, k G = kG)."""
    A_i, I_i, a, d = section_from_radii(ri, Ri, rj, Rj)
    values = {**a, **d}
    constants = {"MT": RHO * A_i, "MR": RHO * I_i, "G": RHO * I_i,
                 "KB": E * I_i, "KS": kG * A_i}
    out = {}
    for name, c in constants.items():
        fn, params = _lambdified(name)
        out[name] = c * np.array(fn(length, *[values[str(p)] for p in params]), dtype=float)
    return out


def condense(mats):
    """Static condensation of the shear coordinates with K = KB + KS."""
    K = mats["KB"] + mats["KS"]
    T = np.vstack([np.eye(8), -np.linalg.solve(K[8:, 8:], K[8:, :8])])
    return {"MT": T.T @ mats["MT"] @ T, "MR": T.T @ mats["MR"] @ T,
            "G": T.T @ mats["G"] @ T, "K": T.T @ K @ T, "T": T}


# ---------------------------------------------------------------------------
# (a) cylinder vs Nelson 1980 and ROSS
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("kappa", [0.9, 0.5, 0.1])
@pytest.mark.parametrize("ri,Ro,length", CYLINDERS)
def test_condensed_cylinder_equals_nelson1980(ri, Ro, length, kappa):
    c = condense(element(ri, Ro, ri, Ro, length, kappa * G_S))
    n = nelson1980_element(ri, Ro, length, E, G_S, RHO, kappa)
    assert n["Phi"] > 0
    for key in ("MT", "MR", "G", "K"):
        assert relerr(c[key], n[key]) < RTOL, key
    # the condensed K is exactly symmetric up to rounding and has 4 rigid modes
    assert relerr(c["K"], c["K"].T) < 1e-14


@pytest.mark.ross
@pytest.mark.parametrize("ri,Ro,length", CYLINDERS)
def test_condensed_cylinder_equals_ross_timoshenko(ri, Ro, length):
    from reference.ross_adapter import ross_shaft_matrices

    r = ross_shaft_matrices(ri, Ro, ri, Ro, length, E, G_S, RHO, shear_effects=True)
    assert r["kappa"] is not None and r["phi"] > 0
    c = condense(element(ri, Ro, ri, Ro, length, r["kappa"] * G_S))
    for key in ("MT", "MR", "G", "K"):
        assert relerr(c[key], r[key]) < RTOL, key
    assert relerr(c["MT"] + c["MR"], r["M"]) < RTOL


# ---------------------------------------------------------------------------
# (b) shear-rigid limit, symbolic
# ---------------------------------------------------------------------------

R = sp.Rational
#: rational tapered geometries (ri, Ri, rj, Rj, l) for the exact limit
RATIONAL_TAPERS = [
    (R(1, 100), R(3, 100), R(1, 200), R(1, 20), R(3, 10)),
    (R(0), R(1, 50), R(0), R(1, 25), R(1, 5)),  # solid
    (R(1, 50), R(1, 20), R(0), R(0), R(1, 5)),  # closing to a point
]


def _hermite_reference(a_coeffs, d_coeffs, length):
    """Shear-rigid Hermite element, exact polynomial integration (8 DOFs, Nelson
    order).  Written from scratch: v = psi1 v_i + psi2 Gamma_i + psi3 v_j + psi4 Gamma_j,
    w = psi1 w_i - psi2 B_i + psi3 w_j - psi4 B_j (B = -dw/ds), Gamma = dv/ds."""
    x = sp.Symbol("x")
    h = [1 - 3 * x**2 + 2 * x**3, length * (x - 2 * x**2 + x**3),
         3 * x**2 - 2 * x**3, length * (x**3 - x**2)]
    v = sp.Matrix([[h[0], 0, 0, h[1], h[2], 0, 0, h[3]]])
    w = sp.Matrix([[0, h[0], -h[1], 0, 0, h[2], -h[3], 0]])
    dds = lambda M: M.diff(x) / length  # noqa: E731
    Gam, B = dds(v), -dds(w)
    area = 1 + a_coeffs[0] * x + a_coeffs[1] * x**2
    inertia = 1 + sum(c * x**k for k, c in enumerate(d_coeffs, 1))

    def integ(weight, M):
        # exact antiderivative of the polynomial integrand (sympy.integrate on
        # a Poly is the same but ~50x slower here)
        def one(e):
            P = sp.Poly(sp.expand(weight * e), x).integrate()
            return length * (P.eval(1) - P.eval(0))
        return M.applyfunc(one)

    return {
        "MT": integ(area, v.T * v + w.T * w),
        "MR": integ(inertia, B.T * B + Gam.T * Gam),
        "G": integ(2 * inertia, Gam.T * B - B.T * Gam),
        "KB": integ(inertia, dds(dds(v)).T * dds(dds(v)) + dds(dds(w)).T * dds(dds(w))),
    }


def _limit_at_infinity(element, field):
    """Exact lim_{kG -> oo} of an element of QQ(kG): the ratio of leading
    coefficients when numerator and denominator have the same degree, 0 when
    the numerator's is lower (asserted finite)."""
    num, den = element.numer, element.denom
    if num == 0:
        return sp.Integer(0)
    assert num.degree() <= den.degree(), element
    if num.degree() < den.degree():
        return sp.Integer(0)
    return field.domain.to_sympy(num.LC) / field.domain.to_sympy(den.LC)


@lru_cache(maxsize=None)
def _symbolic_shear_rigid_limit(geometry):
    """Condense with a symbolic kG, exactly in the field QQ(kG) (DomainMatrix),
    then let kG -> oo entry by entry."""
    from sympy.polys.matrices import DomainMatrix

    ri, Ri, rj, Rj, length = geometry
    A_i, I_i, a, d = section_from_radii(ri, Ri, rj, Rj)
    subs = {L_SYM: length, **{s: a[str(s)] for s in AREA_COEFFICIENTS},
            **{s: d[str(s)] for s in INERTIA_COEFFICIENTS}}
    el = element_matrices()
    ex = {name: el[name].exact.xreplace(subs) for name in ("MT", "MR", "G", "KB", "KS")}
    kg = sp.Symbol("kG", positive=True)
    field = sp.QQ.frac_field(kg)
    # K / (E I_i) = KB + (kG A_i / (E I_i)) KS and the condensation is invariant
    # under scaling K, so the symbol kG here stands for kG A_i / (E I_i).
    K = DomainMatrix.from_Matrix(ex["KB"] + kg * ex["KS"]).convert_to(field)
    s, q = list(range(8, 12)), list(range(8))
    X = K.extract(s, s).inv() * K.extract(s, q)
    T = DomainMatrix.eye(8, field).vstack(-X)
    Tt = T.transpose()
    condensed = {name: Tt * DomainMatrix.from_Matrix(ex[name]).convert_to(field) * T
                 for name in ("MT", "MR", "G")}
    condensed["KB"] = Tt * K * T
    limits = {}
    for name, M in condensed.items():
        rows = M.to_dense().rep.to_ddm() if hasattr(M.to_dense().rep, "to_ddm") else M.to_dense().rep
        limits[name] = sp.Matrix(8, 8, [_limit_at_infinity(e, field) for row in rows for e in row])
    X_sympy = X.to_Matrix()
    return limits, X_sympy, a, d, length


@pytest.mark.parametrize("geometry", RATIONAL_TAPERS)
def test_symbolic_shear_rigid_limit_is_hermite_element(geometry):
    limits, X, a, d, length = _symbolic_shear_rigid_limit(geometry)
    assert X != sp.zeros(4, 8)  # finite kG really shears: the limit is not vacuous
    ref = _hermite_reference((a["a1"], a["a2"]), tuple(d[f"d{k}"] for k in (1, 2, 3, 4)), length)
    for key in ("MT", "MR", "G", "KB"):
        assert all(v.is_Rational for v in limits[key]), key
        assert limits[key] == ref[key], key


@pytest.mark.ross
@pytest.mark.parametrize("geometry", RATIONAL_TAPERS)
def test_symbolic_shear_rigid_limit_equals_ross_conical(geometry):
    """The exact kG -> oo limit equals Genta & Gugliotta's conical element as ROSS builds it."""
    from reference.ross_adapter import ross_shaft_matrices

    limits, _, _, _, length = _symbolic_shear_rigid_limit(geometry)
    ri, Ri, rj, Rj, _ = (float(x) for x in geometry)
    A_i, I_i, _, _ = section_from_radii(*geometry[:4])
    scale = {"MT": RHO * float(A_i), "MR": RHO * float(I_i), "G": RHO * float(I_i), "KB": E * float(I_i)}
    r = ross_shaft_matrices(ri, Ri, rj, Rj, float(length), E, G_S, RHO, shear_effects=False)
    for key, ross_key in (("MT", "MT"), ("MR", "MR"), ("G", "G"), ("KB", "K")):
        ours = np.array(limits[key], dtype=float) * scale[key]
        assert relerr(ours, r[ross_key]) < RTOL, key


@pytest.mark.parametrize("ri_l,Ro_l,ri_r,Ro_r,length", TAPERS)
def test_numeric_shear_rigid_limit_equals_eb_tapered(ri_l, Ro_l, ri_r, Ro_r, length):
    # kG so large that E I/(kG A l^2) ~ 1e-30: the limit to double precision.
    c = condense(element(ri_l, Ro_l, ri_r, Ro_r, length, 1e40))
    eb = euler_bernoulli_tapered_element(ri_l, Ro_l, ri_r, Ro_r, length, E, RHO)
    for key in ("MT", "MR", "G", "K"):
        assert relerr(c[key], eb[key]) < RTOL, key


@pytest.mark.ross
@pytest.mark.parametrize("ri_l,Ro_l,ri_r,Ro_r,length", TAPERS)
def test_numeric_shear_rigid_limit_equals_ross(ri_l, Ro_l, ri_r, Ro_r, length):
    from reference.ross_adapter import ross_shaft_matrices

    r = ross_shaft_matrices(ri_l, Ro_l, ri_r, Ro_r, length, E, G_S, RHO, shear_effects=False)
    assert r["phi"] == 0
    c = condense(element(ri_l, Ro_l, ri_r, Ro_r, length, 1e40))
    for key in ("MT", "MR", "G", "K"):
        assert relerr(c[key], r[key]) < RTOL, key
    assert relerr(c["MT"] + c["MR"], r["M"]) < RTOL


# ---------------------------------------------------------------------------
# (c) cylinder, symbolic in Phi; Euler-Bernoulli at Phi = 0
# ---------------------------------------------------------------------------

PHI = sp.Symbol("Phi", nonnegative=True)


@lru_cache(maxsize=None)
def _symbolic_cylinder():
    """Condensed exact cylinder (a = d = 0) with kG A = 12 E I/(Phi l^2), per unit
    E I (K), mu A (MT), mu I (MR, G)."""
    el = element_matrices()
    zero = {s: 0 for s in (*AREA_COEFFICIENTS, *INERTIA_COEFFICIENTS)}
    ex = {name: el[name].exact.subs(zero) for name in ("MT", "MR", "G", "KB", "KS")}
    K = ex["KB"] + 12 / (PHI * L_SYM**2) * ex["KS"]
    X = K[8:, 8:].LUsolve(K[8:, :8]).applyfunc(sp.cancel)
    T = sp.eye(8).col_join(-X)
    return {"K": (T.T * K * T).applyfunc(sp.cancel),
            "MT": (T.T * ex["MT"] * T).applyfunc(sp.cancel),
            "MR": (T.T * ex["MR"] * T).applyfunc(sp.cancel),
            "G": (T.T * ex["G"] * T).applyfunc(sp.cancel)}


def _embed(planar):
    """A 4x4 planar matrix on [u_i, slope_i, u_j, slope_j] into the 8 Nelson
    DOFs, both planes: v-plane [v_i, Gamma_i, v_j, Gamma_j] (slope = Gamma),
    w-plane [w_i, B_i, w_j, B_j] with slope dw/ds = -B."""
    out = sp.zeros(8, 8)
    v_idx, w_idx = (0, 3, 4, 7), (1, 2, 5, 6)
    s_w = (1, -1, 1, -1)
    for a in range(4):
        for b in range(4):
            out[v_idx[a], v_idx[b]] = planar[a, b]
            out[w_idx[a], w_idx[b]] = s_w[a] * s_w[b] * planar[a, b]
    return out


def test_symbolic_cylinder_stiffness_is_classical_timoshenko():
    l = L_SYM
    planar = sp.Matrix([
        [12, 6 * l, -12, 6 * l],
        [6 * l, (4 + PHI) * l**2, -6 * l, (2 - PHI) * l**2],
        [-12, -6 * l, 12, -6 * l],
        [6 * l, (2 - PHI) * l**2, -6 * l, (4 + PHI) * l**2],
    ]) / (l**3 * (1 + PHI))
    diff = (_symbolic_cylinder()["K"] - _embed(planar)).applyfunc(sp.cancel)
    assert diff == sp.zeros(8, 8)


def test_symbolic_cylinder_mass_is_nelson_polynomials():
    """MT(1,1), MT(1,4), MR(1,1), MR(4,4) as rational functions of Phi (Nelson 1980)."""
    l, P = L_SYM, PHI
    c = _symbolic_cylinder()
    d2 = (1 + P) ** 2
    expected = {
        ("MT", 0, 0): l * (R(13, 35) + R(7, 10) * P + R(1, 3) * P**2) / d2,
        ("MT", 0, 3): l**2 * (R(11, 210) + R(11, 120) * P + R(1, 24) * P**2) / d2,
        ("MT", 0, 4): l * (R(9, 70) + R(3, 10) * P + R(1, 6) * P**2) / d2,
        ("MT", 3, 3): l**3 * (R(1, 105) + R(1, 60) * P + R(1, 120) * P**2) / d2,
        ("MR", 0, 0): R(6, 5) / (l * d2),
        ("MR", 0, 3): (R(1, 10) - P / 2) / d2,
        ("MR", 3, 3): l * (R(2, 15) + P / 6 + P**2 / 3) / d2,
        ("MR", 3, 7): l * (-R(1, 30) - P / 6 + P**2 / 6) / d2,
        ("G", 1, 0): 2 * R(6, 5) / (l * d2),
    }
    for (key, r, col), value in expected.items():
        assert sp.cancel(c[key][r, col] - value) == 0, (key, r, col)


def test_cylinder_at_phi_zero_is_classical_hermite():
    l = L_SYM
    c = {k: M.subs(PHI, 0) for k, M in _symbolic_cylinder().items()}
    K = sp.Matrix([[12, 6 * l, -12, 6 * l], [6 * l, 4 * l**2, -6 * l, 2 * l**2],
                   [-12, -6 * l, 12, -6 * l], [6 * l, 2 * l**2, -6 * l, 4 * l**2]]) / l**3
    MT = sp.Matrix([[156, 22 * l, 54, -13 * l], [22 * l, 4 * l**2, 13 * l, -3 * l**2],
                    [54, 13 * l, 156, -22 * l], [-13 * l, -3 * l**2, -22 * l, 4 * l**2]]) * l / 420
    MR = sp.Matrix([[36, 3 * l, -36, 3 * l], [3 * l, 4 * l**2, -3 * l, -l**2],
                    [-36, -3 * l, 36, -3 * l], [3 * l, -l**2, -3 * l, 4 * l**2]]) / (30 * l)
    assert (c["K"] - _embed(K)).applyfunc(sp.cancel) == sp.zeros(8, 8)
    assert (c["MT"] - _embed(MT)).applyfunc(sp.cancel) == sp.zeros(8, 8)
    assert (c["MR"] - _embed(MR)).applyfunc(sp.cancel) == sp.zeros(8, 8)
    assert c["K"][0, 0] == 12 / l**3
    # G at Phi = 0 vs Nelson's closed form (numeric, G has no simple planar form)
    for ri, Ro, length in CYLINDERS[:3]:
        n = nelson1980_element(ri, Ro, length, E, G_S, RHO, np.inf)
        I = np.pi * (Ro**4 - ri**4) / 4
        G_num = np.array(c["G"].subs(L_SYM, length), dtype=float) * RHO * I
        assert relerr(G_num, n["G"]) < RTOL


@pytest.mark.parametrize("ri,Ro,length", CYLINDERS)
def test_numeric_cylinder_large_kappa_tends_to_euler_bernoulli(ri, Ro, length):
    c = condense(element(ri, Ro, ri, Ro, length, 1e40))
    n = nelson1980_element(ri, Ro, length, E, G_S, RHO, np.inf)
    for key in ("MT", "MR", "G", "K"):
        assert relerr(c[key], n[key]) < RTOL, key
    K = c["K"]
    assert K[0, 0] == pytest.approx(12 * E * n["I"] / length**3, rel=1e-13)
