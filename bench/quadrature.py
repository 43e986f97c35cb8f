"""Vectorized Gauss-Legendre quadrature of the element integrals (benchmark baseline).

The same energy integrals as ``tests/test_quadrature.py``, written from their
definitions and evaluated for N elements at once in NumPy:

    MT  = rho  int A  PSI^T PSI ds            MR  = rho int I PHI^T PHI ds
    G   = rho  int 2I (Gamma^T B - B^T Gamma) ds    MTC = rho int 2A PSI^T N PSI ds
    KB  = E    int I  PHI_s^T PHI_s ds        KS  = kG  int A CHI^T CHI ds
    KA  = P    int    PSI_s^T PSI_s ds
    KCB = E    int I  PHI_s^T N PHI_s ds      KCS = kG  int A CHI^T N CHI ds
    Qc  = rho  int A  PSI^T [e, f] ds         Qs  = rho int A PSI^T [-f, e] ds

(Qc, Qs per unit Omega^2, as the kernels return them), N = [[0, -1], [1, 0]],
A = pi (R^2 - r^2), I = pi (R^4 - r^4)/4 from the linear radii at each Gauss
point, e, f linear between the ends. The shape functions of ``derive.kinematics``
and their xi-derivatives are lambdified once, entry by entry (so an entry that
is constant or zero broadcasts over the batch). The integrands have degree <= 8
in xi, so ``N_GAUSS = 5`` points (exact to degree 9) integrate them exactly --
the cheapest exact rule, i.e. the strongest honest baseline. Elements are
processed in blocks of ``BLOCK`` (cache-sized temporaries), each written into
its slice of the preallocated (N, 12, 12) outputs.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from conegen.element import MATRIX_NAMES, VECTOR_NAMES

N_GAUSS = 5
BLOCK = 2048
#: Every generated matrix and vector (the quadrature below has an integral for each).
NAMES = MATRIX_NAMES + VECTOR_NAMES


@lru_cache(maxsize=None)
def shape_functions():
    """{key: function(xi, l) -> list of 2 rows of 12 values} for PSI, PHI, CHI and d/dxi."""
    import sympy as sp

    from derive import kinematics as kin
    from derive.section import xi

    out = {}
    for key, mat in (("PSI", kin.PSI), ("PHI", kin.PHI), ("CHI", kin.CHI)):
        for suffix, m in (("", mat), ("_xi", mat.diff(xi))):
            entries = [[sp.lambdify((xi, kin.l), m[a, j], modules="numpy") for j in range(12)]
                       for a in range(2)]
            out[key + suffix] = entries
    return out


def _rows(entries, x, length):
    """(n, 2, 12) values of a lambdified 2 x 12 field at the scalar point x."""
    n = length.shape[0]
    out = np.empty((n, 2, 12))
    for a in range(2):
        for j in range(12):
            out[:, a, j] = entries[a][j](x, length)
    return out


@lru_cache(maxsize=None)
def gauss(n=N_GAUSS):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w  # on [0, 1]


def _outer(left, right, weight):
    """sum_a weight[n] left[n, a, i] right[n, a, j] -> (n, 12, 12)."""
    return np.einsum("n,nai,naj->nij", weight, left, right, optimize=False)


def _block(out, sl, ri, Ri, rj, Rj, length, rho, E, kG, P, ecc, n_gauss):
    sf = shape_functions()
    e_i, e_j, f_i, f_j = ecc
    xs, ws = gauss(n_gauss)
    for x, w in zip(xs, ws):
        ds = w * length
        R = Ri + (Rj - Ri) * x
        r = ri + (rj - ri) * x
        R2, r2 = R * R, r * r
        A = np.pi * (R2 - r2)
        I = np.pi * (R2 * R2 - r2 * r2) / 4.0
        psi = _rows(sf["PSI"], x, length)
        psi_s = _rows(sf["PSI_xi"], x, length) / length[:, None, None]
        phi = _rows(sf["PHI"], x, length)
        phi_s = _rows(sf["PHI_xi"], x, length) / length[:, None, None]
        chi = _rows(sf["CHI"], x, length)
        rhoA, rhoI, EI, kGA = ds * rho * A, ds * rho * I, ds * E * I, ds * kG * A
        # N applied to the right rows: (N X)[0] = -X[1], (N X)[1] = X[0]
        turn_phi_s = np.stack([-phi_s[:, 1], phi_s[:, 0]], axis=1)
        turn_chi = np.stack([-chi[:, 1], chi[:, 0]], axis=1)
        turn_psi = np.stack([-psi[:, 1], psi[:, 0]], axis=1)
        B, Gam = phi[:, 0:1], phi[:, 1:2]
        out["MT"][sl] += _outer(psi, psi, rhoA)
        out["MR"][sl] += _outer(phi, phi, rhoI)
        gyro = _outer(Gam, B, 2.0 * rhoI)
        out["G"][sl] += gyro - gyro.transpose(0, 2, 1)
        out["MTC"][sl] += _outer(psi, turn_psi, 2.0 * rhoA)
        out["KB"][sl] += _outer(phi_s, phi_s, EI)
        out["KS"][sl] += _outer(chi, chi, kGA)
        out["KA"][sl] += _outer(psi_s, psi_s, ds * P)
        out["KCB"][sl] += _outer(phi_s, turn_phi_s, EI)
        out["KCS"][sl] += _outer(chi, turn_chi, kGA)
        e = e_i * (1 - x) + e_j * x
        f = f_i * (1 - x) + f_j * x
        load_c = np.stack([e, f], axis=1)
        load_s = np.stack([-f, e], axis=1)
        out["Qc"][sl] += np.einsum("n,nai,na->ni", rhoA, psi, load_c, optimize=False)
        out["Qs"][sl] += np.einsum("n,nai,na->ni", rhoA, psi, load_s, optimize=False)


def quadrature_matrices(ri, Ri, rj, Rj, length, rho, E, G, kappa, P, ecc,
                        n_gauss=N_GAUSS, block=BLOCK):
    """All ten matrices/vectors for N elements (1-D arrays, or scalars for the material)."""
    ri, Ri, rj, Rj, length = (np.asarray(a, dtype=float) for a in (ri, Ri, rj, Rj, length))
    n = length.shape[0]

    def full(v):
        return np.broadcast_to(np.asarray(v, dtype=float), (n,))

    rho, E, kG, P = full(rho), full(E), full(np.asarray(kappa) * np.asarray(G)), full(P)
    ecc = [full(v) for v in ecc]
    out = {name: np.zeros((n, 12) if name in ("Qc", "Qs") else (n, 12, 12)) for name in NAMES}
    for start in range(0, n, block):
        sl = slice(start, min(start + block, n))
        _block(out, sl, ri[sl], Ri[sl], rj[sl], Rj[sl], length[sl], rho[sl], E[sl], kG[sl],
               P[sl], [v[sl] for v in ecc], n_gauss)
    return out
