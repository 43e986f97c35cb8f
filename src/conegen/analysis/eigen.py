"""Eigensolvers of the quadratic pencil lambda^2 M + lambda C + K: dense state-space, sparse
shift-invert (ARPACK) on the banded pencil, the refinement step, and BLAS thread control.

Modes: q = x e^{lambda t}; the first-order (state-space) form with z = [x; lambda x]

    A z = lambda B z,   A = [[0, I], [-K, -C]],   B = [[I, 0], [0, M]],

solved densely (``scipy.linalg.eig`` of B^-1 A, M by Cholesky) or by sparse shift-invert:
mu = 1 / (lambda - sigma) are the largest eigenvalues of (A - sigma B)^-1 B
(``scipy.sparse.linalg.eigs`` on a ``LinearOperator``, a fixed start vector), sigma = 0
(the roots closest to the origin, i.e. the lowest frequencies of a lightly damped rotor;
shifted off the origin if A is singular there, a free rotor). A solve with A - s B
reduces to one with the quadratic pencil P(s) = K + s C + s^2 M on the n DOFs
(``Pencil``), factorised once per shift as a band by LAPACK (the node order along the
shaft keeps it banded). ``solver="auto"``: dense up to DENSE_LIMIT = 400 free DOFs.
Either way each reported root is then refined by one shift-invert step at itself
(``refine``), which makes the two solvers agree to ~1e-10. Sweeps over speed
(``campbell``) compute each speed's modes by continuation from the previous speed's
(``Sweep``: Rayleigh-Ritz on their span, the same refinement, checks that fall back to
the full solve), which gives the same modes several times faster.

Threads: ``modes`` and ``campbell`` hold BLAS to one thread while they run (threadpoolctl;
restored afterwards), except for an explicit dense solve above DENSE_LIMIT: OpenBLAS threads
on matrices of a few hundred rows (the dense pencil of a small model; ARPACK's Ritz
problems, dneupd, for every size) are slower, on a loaded machine 10-40x slower.

A mode is underdamped when Im lambda > 0 (its conjugate root is dropped) and its
damping ratio is below MAX_DAMPING_RATIO = 0.999 (overdamped roots made slightly
complex by internal damping or the rotating frame are not modes); the k modes
reported are those of smallest |lambda| (undamped natural frequency, so that a
heavily damped high mode with a low damped frequency does not displace the
lowest modes), listed in ascending damped frequency;
frequency |Im lambda| / 2 pi (damped natural frequency, Hz), logarithmic
decrement -2 pi Re lambda / |Im lambda|, damping ratio -Re lambda / |lambda|.
"""

from __future__ import annotations

import contextlib
import math
import warnings

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps
import scipy.sparse.linalg as spla
from threadpoolctl import ThreadpoolController

from ..rotor.pencil import Pencil, pivot_ratio
from .shapes import split_pairs
from .tolerances import ARPACK_TOL, DENSE_LIMIT, MAX_DAMPING_RATIO

_CONTROLLER: list = []


def one_blas_thread():
    """A context holding BLAS to one thread (threadpoolctl): OpenBLAS threads on matrices
    of a few hundred rows are slower, and on a loaded machine 10-40x slower."""
    if not _CONTROLLER:
        _CONTROLLER.append(ThreadpoolController())
    return _CONTROLLER[0].limit(limits=1, user_api="blas")


def blas_threads(free_dofs: int, solver: str):
    """One BLAS thread for an analysis of ``free_dofs`` unknowns (see ``one_blas_thread``), but for a
    dense solve of a large model."""
    if solver == "dense" and free_dofs > DENSE_LIMIT:
        return contextlib.nullcontext()
    return one_blas_thread()


def dense_eig(M, C, K) -> tuple[np.ndarray, np.ndarray]:
    """All roots and free-DOF eigenvectors of the first-order form, dense."""
    if M.shape[0] <= DENSE_LIMIT:
        with one_blas_thread():
            return dense_eig_unlimited(M, C, K)
    return dense_eig_unlimited(M, C, K)


def state_form(M, C, K) -> tuple[np.ndarray, np.ndarray | None]:
    """The dense first-order pencil (A, B) of the module docstring: B^-1 A with B = None when M
    is positive definite (Cholesky), else (A, B) as they are (a generalised problem)."""
    Md, Cd, Kd = (a.toarray() if sps.issparse(a) else np.asarray(a) for a in (M, C, K))
    n = Md.shape[0]
    try:
        factor = sla.cho_factor(Md)
    except np.linalg.LinAlgError:  # M not positive definite: the generalised form
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Kd, -Cd]])
        B = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), Md]])
        return A, B
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -sla.cho_solve(factor, Kd)
    A[n:, n:] = -sla.cho_solve(factor, Cd)
    return A, None


def dense_eig_unlimited(M, C, K) -> tuple[np.ndarray, np.ndarray]:
    A, B = state_form(M, C, K)
    lam, Z = sla.eig(A, B)
    return lam, Z[:A.shape[0] // 2]


def dense_eigvals(M, C, K) -> np.ndarray:
    """All roots of the (small, dense) first-order pencil, without vectors (``dense_eig``)."""
    A, B = state_form(M, C, K)
    return sla.eigvals(A, B, overwrite_a=True, check_finite=False)


def null_vectors(M, C, K, lam: np.ndarray) -> np.ndarray:
    """A vector of the null space of lambda^2 M + lambda C + K for each root (small, dense):
    one inverse-iteration step at the root from a fixed start, different per root (so that
    the roots of a double root get independent vectors), all roots in one batched solve;
    unit norm."""
    n = M.shape[0]
    s = lam[:, None, None]
    Q = s * (s * M.astype(complex) + C) + K
    starts = np.cos(np.outer(np.arange(1, lam.size + 1), np.arange(n)) + 0.5)[:, :, None]
    try:
        with np.errstate(all="ignore"):
            Z = np.linalg.solve(Q, starts)[:, :, 0].T
    except np.linalg.LinAlgError:  # a root singular to working precision: its null space
        Z = np.stack([sla.null_space(q, rcond=1e-12)[:, 0] for q in Q], axis=1)
    bad = ~np.all(np.isfinite(Z), axis=0)
    for j in np.flatnonzero(bad):
        Z[:, j] = sla.null_space(Q[j], rcond=1e-12)[:, 0]
    return Z / np.linalg.norm(Z, axis=0)


def refine(M, C, K, lam: np.ndarray, X: np.ndarray, pencil: Pencil | None = None
            ) -> tuple[np.ndarray, np.ndarray]:
    """One shift-invert step per root of the first-order pencil (a computed root carries an
    error ~ eps ||A|| times its condition, ||A|| set by the highest frequency):
    y = (A - lambda0 B)^-1 B z0, mu = z0^H y / z0^H z0, lambda = lambda0 + 1 / mu; the error
    becomes ~ |error|^2 / gap. The solve is reduced to the n DOFs (``Pencil``)."""
    if lam.size == 0:
        return lam, X
    pencil = pencil if pencil is not None else Pencil.of(M, C, K)
    with one_blas_thread():
        return refine_steps(pencil, lam, X)


def refine_steps(pencil: Pencil, lam: np.ndarray, X: np.ndarray,
                  products: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``refine`` on a pencil (``products``: M X and C X when the caller has them)."""
    lam, X = lam.astype(complex), X.astype(complex)
    MX, CX = products if products is not None else (pencil.M @ X, pencil.C @ X)
    # B z0 = [x; s M x] and (A - s B)^-1 of it: P(s) y1 = -(2 s M x + C x), y2 = x + s y1
    rhs = -(2 * lam * MX + CX)
    Y = np.zeros_like(X)
    solved = np.ones(lam.size, dtype=bool)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for j, s in enumerate(lam):
            try:
                Y[:, j] = pencil.factor(s)(rhs[:, j])
            except np.linalg.LinAlgError:  # singular: lambda0 is a root to working precision
                solved[j] = False
        # mu = z0^H y / z0^H z0 with z0 = [x; s x], y = [y1; x + s y1]
        xx = np.sum(np.abs(X) ** 2, axis=0)
        xy = np.sum(X.conj() * Y, axis=0)
        square = np.abs(lam) ** 2
        mu = (xy + lam.conj() * xx + square * xy) / (xx * (1 + square))
        good = solved & np.all(np.isfinite(Y), axis=0) & np.isfinite(mu) & (mu != 0)
        lam[good] += 1.0 / mu[good]
        X[:, good] = Y[:, good] / np.linalg.norm(Y[:, good], axis=0)
    return lam, X


def sparse_eig(M, C, K, count: int, sigma: complex = 0.0, pencil: Pencil | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """``count`` roots nearest sigma and their free-DOF eigenvectors, sparse shift-invert."""
    n = M.shape[0]
    pencil = pencil if pencil is not None else Pencil.of(M, C, K)
    sigma = complex(sigma)
    try:
        solve = pencil.factor(sigma)
    except np.linalg.LinAlgError:
        solve = None
    if solve is None or (sigma == 0 and pivot_ratio(solve) < 1e-13):
        # singular at the shift (a rigid-body root at 0, a free rotor): shift off it
        sigma += 1e-3j * math.sqrt(abs(K.diagonal()).max() / abs(M.diagonal()).max())
        solve = pencil.factor(sigma)
    s = sigma.real if sigma.imag == 0 else sigma
    dtype = float if sigma.imag == 0 else complex
    Mc, Cc = pencil.M, pencil.C

    def matvec(y: np.ndarray) -> np.ndarray:  # (A - sigma B)^-1 B y
        y1, y2 = y[:n], y[n:]
        z1 = solve(-(Mc @ y2) - Cc @ y1 - s * (Mc @ y1))
        return np.concatenate([z1, y1 + s * z1])

    op = spla.LinearOperator((2 * n, 2 * n), matvec=matvec, dtype=dtype)
    count = min(count, 2 * n - 2)
    ncv = min(2 * n, max(2 * count + 1, 40))
    start = np.cos(np.arange(2 * n) + 0.5).astype(dtype)  # a fixed start vector: reproducible
    mu, Z = spla.eigs(op, k=count, which="LM", ncv=ncv, tol=ARPACK_TOL, maxiter=100 * 2 * n, v0=start)
    with np.errstate(divide="ignore", invalid="ignore"):
        return sigma + 1.0 / mu, Z[:n]


def is_underdamped(lam: np.ndarray, M, K) -> np.ndarray:
    """Im lambda > 0 (not real, not a rigid-body zero) and damping ratio below MAX_DAMPING_RATIO."""
    diag_m, diag_k = np.abs(M.diagonal()).max(), np.abs(K.diagonal()).max()
    scale = math.sqrt(diag_k / diag_m) if diag_m > 0 else 1.0
    with np.errstate(all="ignore"):
        return (np.isfinite(lam) & (lam.imag > 1e-9 * np.abs(lam)) & (np.abs(lam) > 1e-9 * scale)
                & (-lam.real < MAX_DAMPING_RATIO * np.abs(lam)))


def underdamped(lam: np.ndarray, X: np.ndarray, M, K) -> tuple[np.ndarray, np.ndarray]:
    """The underdamped roots (``is_underdamped``) and their vectors, ascending |Im lambda|."""
    keep = is_underdamped(lam, M, K)
    lam, X = lam[keep], X[:, keep]
    order = np.argsort(lam.imag, kind="stable")
    return lam[order], X[:, order]


def lowest_roots(M, C, K, count: int, solver: str, N, sigma: complex = 0.0,
           pencil: Pencil | None = None):
    """The ``count`` underdamped roots of smallest |lambda| (the natural frequency; what the
    shift-invert at sigma = 0 finds first) and their free-DOF vectors, ascending Im lambda
    (``pencil``: the pencil of M, C, K when the caller has it)."""
    pencil = pencil if pencil is not None else Pencil.of(M, C, K)
    if solver == "dense":
        lam, X = dense_eig(M, C, K)
    else:
        lam, X = sparse_eig(M, C, K, 2 * count + 10, sigma, pencil)
    lam, X = underdamped(lam, X, M, K)
    nearest = np.sort(np.argsort(np.abs(lam), kind="stable")[:count])  # lowest |lambda|, by Im
    lam, X = lam[nearest], X[:, nearest]
    lam, X = refine(M, C, K, lam, X, pencil)
    order = np.argsort(lam.imag, kind="stable")
    lam, X = lam[order], X[:, order]
    X = split_pairs(lam, X, M, C, K, N)
    return lam, X
