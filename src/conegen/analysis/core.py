"""Rotordynamic analyses of an assembled rotor (the analysis layer): complex modes,
Campbell diagram with critical speeds, unbalance response, stability, static deflection.

Equations (``conegen.system``), fixed frame, free DOFs q:

    M q'' + C(Omega) q' + K(Omega) q = Re(F e^{i Omega t}),
    C = Cb + Dv - Omega G (+ Dh / |omega - Omega|),
    K = KE + KA + Kb - Omega KCv (- Omega KCh / |omega - Omega|),

and in the rotating frame (isotropic supports) ``RotorSystem.rotating_frame``.

Modes: q = x e^{lambda t}; the first-order (state-space) form with z = [x; lambda x]

    A z = lambda B z,   A = [[0, I], [-K, -C]],   B = [[I, 0], [0, M]],

solved densely (``scipy.linalg.eig`` of B^-1 A, M by Cholesky) or by sparse shift-invert:
mu = 1 / (lambda - sigma) are the largest eigenvalues of (A - sigma B)^-1 B
(``scipy.sparse.linalg.eigs`` on a ``LinearOperator``, a fixed start vector), sigma = 0
(the roots closest to the origin, i.e. the lowest frequencies of a lightly damped rotor;
shifted off the origin if A is singular there, a free rotor). A solve with A - s B
reduces to one with the quadratic pencil P(s) = K + s C + s^2 M on the n DOFs
(``_Pencil``), factorised once per shift as a band by LAPACK (the node order along the
shaft keeps it banded). ``solver="auto"``: dense up to DENSE_LIMIT = 400 free DOFs.
Either way each reported root is then refined by one shift-invert step at itself
(``_refine``), which makes the two solvers agree to ~1e-10. Sweeps over speed
(``campbell``) compute each speed's modes by continuation from the previous speed's
(``_Sweep``: Rayleigh-Ritz on their span, the same refinement, checks that fall back to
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

Whirl. With q = Re(x e^{i omega t}), omega > 0, a node's orbit v = Re(V e^{i omega t}),
w = Re(W e^{i omega t}) has the mean angular rate v w' - w v' = omega Im(V conj(W)),
so the orbit turns in the spin sense (from v towards w, the sense of the quarter
turn N: (v, w) -> (-w, v) and of q = R(Omega t) p) when Im(V conj(W)) > 0 --
equivalently Im(conj(V) W) < 0: a forward circle is W = -i V, the eigenvector of
N with eigenvalue +i. "forward" / "backward" when every node with a non-negligible
orbit (|V|^2 + |W|^2 > 1e-4 of the largest) turns the same way, "mixed" otherwise
(also for purely straight-line orbits). Tested by gyroscopic stiffening: the
forward frequency of a disk rotor rises with speed, the backward one falls.

Repeated roots (an isotropic rotor at rest, a double root in any frame) have an
arbitrary eigenvector basis; when the free DOFs hold whole (v, w) pairs the pair
is split into its forward and backward circular parts P+- x, P+- = (I -+ i N) / 2
(N P+- x = +-i P+- x), kept when they are eigenvectors (residual check).

Hysteretic internal damping (``system.hysteretic``) depends on the whirl speed of
the mode itself: per mode a fixed-point iteration omega_{k+1} = s Im lambda(omega_k)
with s = +1 forward, -1 backward (signed whirl), the roots of the equations with
Dh / |omega_k - Omega| and Omega KCh / |omega_k - Omega|, the mode followed by its
shape (MAC), started from the modes without hysteretic damping, until
|omega_{k+1} - omega_k| <= 1e-10 |omega_k| (at most 100 iterations; a mode whose
whirl reaches the spin speed exactly, a synchronous forward whirl, has a singular
factor and is not supported). In the rotating frame the same iteration runs on the
rotating-frame frequency, which is the relative whirl there; the whirl labels of
rotating-frame modes describe orbits relative to the rotor.
"""

from __future__ import annotations

import contextlib
import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Literal

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps
import scipy.sparse.linalg as spla
from scipy.linalg import lapack
from scipy.sparse.csgraph import min_weight_full_bipartite_matching

from ..system import RotorSystem
from .results import Campbell, CriticalSpeed, ModalResult, Mode, Response, Stability, Static

from threadpoolctl import ThreadpoolController

Solver = Literal["auto", "dense", "sparse"]
Frame = Literal["fixed", "rotating"]
#: Free DOFs up to which ``solver="auto"`` takes the dense eigensolver.
DENSE_LIMIT = 400
#: Relative accuracy asked of ARPACK; each root is then refined by a shift-invert step (``_refine``).
ARPACK_TOL = 1e-10
#: The pencil K + s C + s^2 M is factorised as a band (LAPACK gbtrf) when its band
#: (lower + upper + 1 diagonals) is at most this fraction of the DOFs, else by SuperLU.
BAND_FRACTION = 0.25
#: Sweeps (``campbell``): modes computed in the span of the previous speed's modes are accepted
#: when every refined root has a backward error below this (the full solve reaches ~1e-11).
CONTINUATION_TOL = 1e-9
#: ... and each refined root lies within this relative distance of its Ritz value.
CONTINUATION_STEP = 1e-4
#: Modes carried by a sweep beyond those reported (the margin that keeps the set complete).
CONTINUATION_MARGIN = 4
#: Shift-invert steps ``_Sweep.follow`` may take to follow one root to a nearby speed.
FOLLOW_STEPS = 6
#: ... and stops at a step that changes the root by at most this (relative): the steps converge
#: quadratically, so the root is then at the steps' own noise floor (~1e-11 relative, observed:
#: further steps move it by that much in no particular direction).
FOLLOW_TOL = 1e-10
#: Relative amplitude (|V|^2 + |W|^2 over the largest) of the nodes that vote on the whirl.
WHIRL_AMPLITUDE = 1e-4
#: |Im(V conj W)| / (|V|^2 + |W|^2) below which a node's orbit is a straight line (no vote).
WHIRL_PLANAR = 1e-6
#: Roots with a damping ratio -Re lambda / |lambda| above this are not reported as modes: heavily
#: overdamped roots that a circulatory term (internal damping) or the rotating frame turns slightly
#: complex (Im lambda ~ a fraction of Omega, log decrement ~ 1e6), not vibration modes.
MAX_DAMPING_RATIO = 0.999
#: Log decrement below -STABILITY_TOL counts as unstable (round-off of undamped modes is ~1e-12).
STABILITY_TOL = 1e-8


# --------------------------------------------------------------------------- helpers

def _assignment(table: np.ndarray) -> np.ndarray:
    """The column assigned to each row (rows <= columns) maximising the total of ``table`` >= 0
    (a MAC table): ``scipy.sparse.csgraph.min_weight_full_bipartite_matching`` on 1 + table,
    every edge present (a MAC of exactly 0 stays an edge), unless every row's largest entry is in
    a column of its own (then that is the optimum: each row has its maximum; the usual case of a
    sweep, where each mode is closest to itself). scipy.sparse.csgraph rather than
    ``scipy.optimize.linear_sum_assignment`` (the same optimum, tested): importing
    scipy.optimize costs ~0.35 s of a ~2.9 s ``conegen campbell`` command here."""
    best = np.argmax(table, axis=1)
    if np.unique(best).size == best.size:  # every row has its own maximum: the optimum
        return best
    rows, cols = min_weight_full_bipartite_matching(sps.csr_matrix(1.0 + table), maximize=True)
    return cols[np.argsort(rows)]


def _root(f: Callable[[float], float], low: float, high: float, xtol: float, rtol: float = 4e-16) -> float:
    """A root of f bracketed by [low, high] (f(low) f(high) <= 0), to a last step (or bracket)
    <= xtol + rtol |x|:
    the Illinois variant of regula falsi (Dowell & Jarratt 1971; superlinear, never leaves the
    bracket; bisection where an interpolate falls outside it). Here rather than ``scipy.optimize.brentq`` for the
    import cost (``_assignment``); tests/test_analysis.py holds it against brentq."""
    a, b, fa, fb = low, high, f(low), f(high)
    if fa == 0:
        return a
    if fb == 0:
        return b
    if fa * fb > 0:
        raise ValueError(f"_root: [{low!r}, {high!r}] does not bracket a root")
    for _ in range(200):
        c = b - fb * (b - a) / (fb - fa)
        if not (a < c < b or b < c < a):
            c = (a + b) / 2
        fc = f(c)
        if fc == 0 or min(abs(c - b), abs(b - a)) <= xtol + rtol * abs(c):
            return c
        if fc * fb < 0:  # the root is between b and c: a takes b's place
            a, fa = b, fb
        else:  # a is kept once more: halve its value (Illinois)
            fa /= 2
        b, fb = c, fc
    return b


def mac(x: np.ndarray, y: np.ndarray) -> float:
    """Modal assurance criterion of two complex shapes: |x^H y|^2 / ((x^H x)(y^H y))."""
    num = abs(np.vdot(x, y)) ** 2
    den = np.vdot(x, x).real * np.vdot(y, y).real
    return float(num / den) if den > 0 else 0.0


def _mac_matrix(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """MAC of the columns of X against the columns of Y."""
    num = np.abs(X.conj().T @ Y) ** 2
    den = np.outer(np.sum(np.abs(X) ** 2, axis=0), np.sum(np.abs(Y) ** 2, axis=0))
    return num / np.where(den > 0, den, 1.0)


def _quarter_free(system: RotorSystem) -> sps.csr_matrix | None:
    """N on the free DOFs, or None when a support fixes one DOF of a pair only."""
    N = system.quarter_turn
    free = np.zeros(system.n_dofs, dtype=bool)
    free[system.free] = True
    partner = np.abs(N).tocsr()
    coupled = partner @ free.astype(float)
    if np.any((coupled > 0) != free):
        return None
    return N[system.free][:, system.free].tocsr()


def _whirls(system: RotorSystem, shapes: np.ndarray) -> list[str]:
    """"forward" | "backward" | "mixed" of each column of ``shapes`` (full shapes), from the
    translation orbits (module docstring)."""
    V = shapes[system.dofs.lateral("v")]
    W = shapes[system.dofs.lateral("w")]
    amplitude = np.abs(V) ** 2 + np.abs(W) ** 2
    top = amplitude.max(axis=0, initial=0.0)
    sense = np.imag(V * np.conj(W)) / np.where(amplitude > 0, amplitude, 1.0)
    voting = (amplitude > WHIRL_AMPLITUDE * top) & (np.abs(sense) > WHIRL_PLANAR) & (top > 0)
    forward = voting.any(axis=0) & ~np.any(voting & (sense < 0), axis=0)
    backward = voting.any(axis=0) & ~np.any(voting & (sense > 0), axis=0)
    return ["forward" if f else "backward" if b else "mixed" for f, b in zip(forward, backward)]


def _normalise(system: RotorSystem, shapes: np.ndarray) -> np.ndarray:
    """Full shapes (columns) scaled so that the largest translation is exactly 1."""
    translations = np.concatenate([system.dofs.lateral("v"), system.dofs.lateral("w")])
    columns = np.arange(shapes.shape[1])
    top = translations[np.argmax(np.abs(shapes[translations]), axis=0)]
    pivot = shapes[top, columns]
    none = pivot == 0
    if np.any(none):
        pivot[none] = shapes[np.argmax(np.abs(shapes[:, none]), axis=0), columns[none]]
    out = shapes / np.where(pivot == 0, 1.0, pivot)
    out[top[~none], columns[~none]] = 1.0  # exactly, not 1 - 1 ulp
    return out


def _residual(M, C, K, lam: complex, x: np.ndarray) -> float:
    """Backward error of (lambda^2 M + lambda C + K) x = 0."""
    return float(_residuals(M, C, K, np.array([lam]), x[:, None])[0])


def _residuals(M, C, K, lam: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``_residual`` of each root and column."""
    mx, cx, kx = M @ X, C @ X, K @ X
    r = np.linalg.norm(lam * lam * mx + lam * cx + kx, axis=0)
    scale = (np.abs(lam) ** 2 * np.linalg.norm(mx, axis=0) + np.abs(lam) * np.linalg.norm(cx, axis=0)
             + np.linalg.norm(kx, axis=0))
    return np.divide(r, scale, out=np.zeros_like(r), where=scale > 0)


_CONTROLLER: list = []


def _one_thread():
    """A context holding BLAS to one thread (threadpoolctl): OpenBLAS threads on matrices
    of a few hundred rows are slower, and on a loaded machine 10-40x slower."""
    if not _CONTROLLER:
        _CONTROLLER.append(ThreadpoolController())
    return _CONTROLLER[0].limit(limits=1, user_api="blas")


def _dense_eig(M, C, K) -> tuple[np.ndarray, np.ndarray]:
    """All roots and free-DOF eigenvectors of the first-order form, dense."""
    if M.shape[0] <= DENSE_LIMIT:
        with _one_thread():
            return _dense_eig_unlimited(M, C, K)
    return _dense_eig_unlimited(M, C, K)


def _state_form(M, C, K) -> tuple[np.ndarray, np.ndarray | None]:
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


def _dense_eig_unlimited(M, C, K) -> tuple[np.ndarray, np.ndarray]:
    A, B = _state_form(M, C, K)
    lam, Z = sla.eig(A, B)
    return lam, Z[:A.shape[0] // 2]


def _dense_eigvals(M, C, K) -> np.ndarray:
    """All roots of the (small, dense) first-order pencil, without vectors (``_dense_eig``)."""
    A, B = _state_form(M, C, K)
    return sla.eigvals(A, B, overwrite_a=True, check_finite=False)


class _Pattern:
    """The sparsity structure of one matrix on n DOFs: the nonzero entries of the matrices
    it is the sum of (and ``extra`` positions, e.g. bearing slots), as sorted keys
    row * n + col and CSR arrays; a matrix with entries there is a data array on it
    (``data``), so that sums of such matrices are sums of data arrays."""

    def __init__(self, n: int, matrices: Sequence = (),
                 extra: tuple[np.ndarray, np.ndarray] = (np.zeros(0, int), np.zeros(0, int))):
        self.n = n
        coos = [sps.coo_matrix(a) for a in matrices]
        keys = [c.row[c.data != 0].astype(np.int64) * n + c.col[c.data != 0] for c in coos]
        self.keys = np.unique(np.concatenate(keys + [np.asarray(extra[0], np.int64) * n + np.asarray(extra[1])]))
        self.rows, self.cols = np.divmod(self.keys, n)
        index = np.int32 if self.keys.size < 2**31 else np.int64
        self.indices = self.cols.astype(index)
        self.indptr = np.searchsorted(self.rows, np.arange(n + 1)).astype(index)

    def positions(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Where the entries (rows, cols), all in the pattern, lie in its data arrays."""
        return np.searchsorted(self.keys, np.asarray(rows, np.int64) * self.n + cols)

    def data(self, matrix) -> np.ndarray:
        """A matrix (sparse or dense, its nonzero entries in the pattern) as a data array."""
        coo = sps.coo_matrix(matrix)
        nonzero = coo.data != 0
        out = np.zeros(self.keys.size, dtype=np.result_type(coo.dtype, float))
        np.add.at(out, self.positions(coo.row[nonzero], coo.col[nonzero]), coo.data[nonzero])
        return out

    def matrix(self, data: np.ndarray) -> sps.csr_matrix:
        return sps.csr_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))


class _Band:
    """LAPACK's band storage for the sum of matrices on ``patterns`` (gbtrf layout: entry (i, j)
    at row lower + upper + i - j, column j; lower extra rows for the fill-in), used when the band
    (lower + upper + 1 diagonals) is at most BAND_FRACTION of the DOFs; ``index``: each
    pattern's entries as flat positions in it."""

    def __init__(self, patterns: Sequence[_Pattern]):
        n = patterns[0].n
        self.lower = max((int(np.max(p.rows - p.cols, initial=0)) for p in patterns), default=0)
        self.upper = max((int(np.max(p.cols - p.rows, initial=0)) for p in patterns), default=0)
        self.banded = self.lower + self.upper + 1 <= BAND_FRACTION * n
        self.shape = (2 * self.lower + self.upper + 1, n)
        self.index = tuple((self.lower + self.upper + p.rows - p.cols) * n + p.cols for p in patterns)


class _Pencil:
    """The quadratic pencil P(s) = K + s C + s^2 M of one speed on the free DOFs (each matrix a
    data array on its ``_Pattern``), and its factorisation at a chosen s: LAPACK's banded LU with
    partial pivoting (gbtrf / gbtrs) when the DOF order is banded (node by node along a shaft:
    half-bandwidth 7 condensed, 13 nodal; ``_Band``), SuperLU otherwise. The first-order pencil
    A - s B of the module docstring reduces to it: (A - s B) [z1; z2] = [b1; b2] is
    P(s) z1 = -b2 - (C + s M) b1, z2 = b1 + s z1 -- n unknowns instead of 2n."""

    def __init__(self, patterns: tuple[_Pattern, _Pattern, _Pattern], data: tuple[np.ndarray, ...], band: _Band,
                 mass: sps.csr_matrix | None = None):
        self.patterns, self.data, self.band = patterns, data, band
        self.n = patterns[0].n
        self.banded = band.banded
        if mass is not None:  # M as a matrix already (a sweep's M does not change): the cached ``M``
            self.__dict__["M"] = mass

    @classmethod
    def of(cls, M, C, K) -> _Pencil:
        """The pencil of three matrices (sparse or dense)."""
        patterns = tuple(_Pattern(M.shape[0], [a]) for a in (M, C, K))
        return cls(patterns, tuple(p.data(a) for p, a in zip(patterns, (M, C, K))), _Band(patterns))

    @cached_property
    def M(self) -> sps.csr_matrix:
        return self.patterns[0].matrix(self.data[0])

    @cached_property
    def C(self) -> sps.csr_matrix:
        return self.patterns[1].matrix(self.data[1])

    @cached_property
    def K(self) -> sps.csr_matrix:
        return self.patterns[2].matrix(self.data[2])

    @cached_property
    def bands(self) -> np.ndarray:
        """M, C and K (stacked) in the band storage of ``_Band``, real."""
        out = np.zeros((3,) + self.band.shape)
        for band, index, data in zip(out, self.band.index, self.data):
            band.reshape(-1)[index] = data
        return out

    @cached_property
    def complex_bands(self) -> np.ndarray:
        """``bands`` as complex numbers (what a complex shift combines: mixed real-complex
        ufuncs are several times slower)."""
        return self.bands.astype(complex)

    def factor(self, s: complex) -> Callable[[np.ndarray], np.ndarray]:
        """x = P(s)^-1 b (b of shape (n,) or (n, r)); real arithmetic for a real s.
        ``np.linalg.LinAlgError`` when P(s) is exactly singular; a banded solver also carries
        ``pivots``, the diagonal u_ii of its LU (``_pivot_ratio``)."""
        real = complex(s).imag == 0
        s = complex(s).real if real else complex(s)
        if not self.banded:
            P = (self.K + s * self.C + (s * s) * self.M).astype(float if real else complex).tocsc()
            try:
                lu = spla.splu(P)
            except RuntimeError as error:
                raise np.linalg.LinAlgError(str(error)) from None
            if real:
                return lambda b: (lu.solve(b.real) + 1j * lu.solve(b.imag)) if np.iscomplexobj(b) else lu.solve(b)
            return lambda b: lu.solve(np.asarray(b, dtype=complex))
        mass, damping, stiffness = self.bands if real else self.complex_bands
        ab = np.multiply(mass, s * s)
        ab += stiffness
        ab += np.multiply(damping, s, out=np.empty_like(ab))
        lower, upper = self.band.lower, self.band.upper
        trf, trs = (lapack.dgbtrf, lapack.dgbtrs) if real else (lapack.zgbtrf, lapack.zgbtrs)
        lu, pivots, info = trf(ab, lower, upper, overwrite_ab=1)
        if info != 0:
            raise np.linalg.LinAlgError(f"the pencil is singular at s = {s!r}")

        def solve(b: np.ndarray) -> np.ndarray:
            if real and np.iscomplexobj(b):
                return trs(lu, lower, upper, b.real, pivots)[0] + 1j * trs(lu, lower, upper, b.imag, pivots)[0]
            return trs(lu, lower, upper, b, pivots)[0]
        solve.pivots = lu[lower + upper]
        return solve


def _pivot_ratio(solve: Callable[[np.ndarray], np.ndarray]) -> float:
    """min |u_ii| / max |u_ii| of a banded ``_Pencil.factor``'s LU (1 for SuperLU): ~eps when
    P(s) is singular to working precision (K of a free rotor)."""
    pivots = getattr(solve, "pivots", None)
    if pivots is None:
        return 1.0
    diagonal = np.abs(pivots)
    return float(diagonal.min() / diagonal.max()) if diagonal.max() > 0 else 0.0


class _PencilFamily:
    """The fixed-frame pencil of a system without hysteretic damping at any speed, as
    ``RotorSystem.fixed_frame`` forms it: C = Cb(Omega) + Dv - Omega G,
    K = KE + KA + Kb(Omega) - Omega KCv, each on one ``_Pattern`` (its parts' nonzeros and the
    bearing slots) -- per speed a few data-array sums and the bearings' coefficients, what a
    sweep's every speed and every critical-speed evaluation needs."""

    def __init__(self, system: RotorSystem):
        parts = system._free_parts
        n = system.free.size
        slots = system._bearing_slots
        rows = np.broadcast_to(slots[:, :, None], (slots.shape[0], 2, 2))
        cols = np.broadcast_to(slots[:, None, :], (slots.shape[0], 2, 2))
        self.keep = (rows >= 0) & (cols >= 0)
        extra = (rows[self.keep], cols[self.keep])
        self.patterns = (_Pattern(n, [parts["M"]]), _Pattern(n, [parts["Dv"], parts["G"]], extra),
                         _Pattern(n, [parts["K"], parts["KCv"]], extra))
        self.band = _Band(self.patterns)
        mass, damping, stiffness = self.patterns
        self.mass = mass.data(parts["M"])
        self.damping, self.gyroscopic = damping.data(parts["Dv"]), damping.data(parts["G"])
        self.stiffness, self.circulatory = stiffness.data(parts["K"]), stiffness.data(parts["KCv"])
        self.slots = (damping.positions(*extra), stiffness.positions(*extra))
        self.bearings = system.rotor.bearings

    def at(self, speed: float) -> _Pencil:
        damping = self.damping - speed * self.gyroscopic
        stiffness = self.stiffness - speed * self.circulatory
        if self.bearings:
            coefficients = [b.coefficients(speed) for b in self.bearings]
            for part, data, slots in ((0, stiffness, self.slots[1]), (1, damping, self.slots[0])):
                values = np.array([c[part] for c in coefficients], dtype=float).reshape(-1, 2, 2)
                np.add.at(data, slots, values[self.keep])
        return _Pencil(self.patterns, (self.mass, damping, stiffness), self.band, self.mass_matrix)

    @cached_property
    def mass_matrix(self) -> sps.csr_matrix:
        return self.patterns[0].matrix(self.mass)


def _null_vectors(M, C, K, lam: np.ndarray) -> np.ndarray:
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


def _refine(M, C, K, lam: np.ndarray, X: np.ndarray, pencil: _Pencil | None = None
            ) -> tuple[np.ndarray, np.ndarray]:
    """One shift-invert step per root of the first-order pencil (a computed root carries an
    error ~ eps ||A|| times its condition, ||A|| set by the highest frequency):
    y = (A - lambda0 B)^-1 B z0, mu = z0^H y / z0^H z0, lambda = lambda0 + 1 / mu; the error
    becomes ~ |error|^2 / gap. The solve is reduced to the n DOFs (``_Pencil``)."""
    if lam.size == 0:
        return lam, X
    pencil = pencil if pencil is not None else _Pencil.of(M, C, K)
    with _one_thread():
        return _refine_steps(pencil, lam, X)


def _refine_steps(pencil: _Pencil, lam: np.ndarray, X: np.ndarray,
                  products: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``_refine`` on a pencil (``products``: M X and C X when the caller has them)."""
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


def _sparse_eig(M, C, K, count: int, sigma: complex = 0.0, pencil: _Pencil | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """``count`` roots nearest sigma and their free-DOF eigenvectors, sparse shift-invert."""
    n = M.shape[0]
    pencil = pencil if pencil is not None else _Pencil.of(M, C, K)
    sigma = complex(sigma)
    try:
        solve = pencil.factor(sigma)
    except np.linalg.LinAlgError:
        solve = None
    if solve is None or (sigma == 0 and _pivot_ratio(solve) < 1e-13):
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


def _is_underdamped(lam: np.ndarray, M, K) -> np.ndarray:
    """Im lambda > 0 (not real, not a rigid-body zero) and damping ratio below MAX_DAMPING_RATIO."""
    diag_m, diag_k = np.abs(M.diagonal()).max(), np.abs(K.diagonal()).max()
    scale = math.sqrt(diag_k / diag_m) if diag_m > 0 else 1.0
    with np.errstate(all="ignore"):
        return (np.isfinite(lam) & (lam.imag > 1e-9 * np.abs(lam)) & (np.abs(lam) > 1e-9 * scale)
                & (-lam.real < MAX_DAMPING_RATIO * np.abs(lam)))


def _underdamped(lam: np.ndarray, X: np.ndarray, M, K) -> tuple[np.ndarray, np.ndarray]:
    """The underdamped roots (``_is_underdamped``) and their vectors, ascending |Im lambda|."""
    keep = _is_underdamped(lam, M, K)
    lam, X = lam[keep], X[:, keep]
    order = np.argsort(lam.imag, kind="stable")
    return lam[order], X[:, order]


def _split_pairs(lam: np.ndarray, X: np.ndarray, M, C, K, N) -> np.ndarray:
    """Repeated roots: their eigenvector pair replaced by the circular parts P+- x."""
    if N is None or lam.size < 2:
        return X
    X = X.copy()
    i = 0
    while i < lam.size - 1:
        if abs(lam[i + 1] - lam[i]) <= 1e-6 * abs(lam[i]):
            pair = X[:, i:i + 2]
            turned = N @ pair
            plus, minus = (pair - 1j * turned) / 2, (pair + 1j * turned) / 2
            y_plus = plus[:, np.argmax(np.linalg.norm(plus, axis=0))]
            y_minus = minus[:, np.argmax(np.linalg.norm(minus, axis=0))]
            norm = np.linalg.norm(pair, axis=0).max()
            before = max(_residual(M, C, K, lam[i], pair[:, 0]), _residual(M, C, K, lam[i + 1], pair[:, 1]))
            if (min(np.linalg.norm(y_plus), np.linalg.norm(y_minus)) > 1e-3 * norm
                    and max(_residual(M, C, K, lam[i], y_plus), _residual(M, C, K, lam[i + 1], y_minus))
                    <= 100 * before + 1e-10):
                X[:, i], X[:, i + 1] = y_plus, y_minus
            i += 2
        else:
            i += 1
    return X


def _make_mode(system: RotorSystem, lam: complex, x_free: np.ndarray) -> Mode:
    return _make_modes(system, np.array([lam]), x_free[:, None])[0]


def _make_modes(system: RotorSystem, lam: np.ndarray, X: np.ndarray) -> list[Mode]:
    """The modes of roots ``lam`` and free-DOF vectors (columns of ``X``): full normalised
    shapes (read-only), frequency, log decrement, damping ratio, whirl."""
    shapes = _normalise(system, system.expand(X))
    whirls = _whirls(system, shapes)
    modes = []
    for j, l in enumerate(lam):
        shape = shapes[:, j].copy()
        shape.setflags(write=False)
        wd = abs(l.imag)
        modes.append(Mode(complex(l), wd / (2 * math.pi), -2 * math.pi * l.real / wd, -l.real / abs(l),
                          whirls[j], shape))
    return modes


def _matrices(system: RotorSystem, speed: float, frame: str, whirl: float | None = None):
    if frame == "fixed":
        return system.fixed_frame(speed, whirl)
    if frame == "rotating":
        return system.rotating_frame(speed, whirl)
    raise ValueError(f"frame: expected 'fixed' or 'rotating', got {frame!r}")


def _solve(system: RotorSystem, M, C, K, count: int, solver: str, N, sigma: complex = 0.0,
           pencil: _Pencil | None = None):
    """The ``count`` underdamped roots of smallest |lambda| (the natural frequency; what the
    shift-invert at sigma = 0 finds first) and their free-DOF vectors, ascending Im lambda
    (``pencil``: the pencil of M, C, K when the caller has it)."""
    pencil = pencil if pencil is not None else _Pencil.of(M, C, K)
    if solver == "dense":
        lam, X = _dense_eig(M, C, K)
    else:
        lam, X = _sparse_eig(M, C, K, 2 * count + 10, sigma, pencil)
    lam, X = _underdamped(lam, X, M, K)
    nearest = np.sort(np.argsort(np.abs(lam), kind="stable")[:count])  # lowest |lambda|, by Im
    lam, X = lam[nearest], X[:, nearest]
    lam, X = _refine(M, C, K, lam, X, pencil)
    order = np.argsort(lam.imag, kind="stable")
    lam, X = lam[order], X[:, order]
    X = _split_pairs(lam, X, M, C, K, N)
    return lam, X


def _without_hysteretic(system: RotorSystem) -> RotorSystem:
    zero = sps.csr_matrix(system.Dh.shape)
    return replace(system, Dh=zero, KCh=zero)


def modes(system: RotorSystem, speed: float, k: int = 12, *, solver: Solver = "auto",
          frame: Frame = "fixed") -> ModalResult:
    """The lowest ``k`` underdamped modes at spin speed ``speed`` (rad/s), ascending damped
    frequency, from the fixed-frame (``system.fixed_frame``) or rotating-frame
    (``system.rotating_frame``) equations; the eigenproblem, solvers, whirl and the
    hysteretic iteration are in the module docstring. ``solver="auto"``: dense up to
    ``DENSE_LIMIT`` free DOFs, sparse shift-invert above."""
    if k < 1:
        raise ValueError(f"k: must be >= 1 ({k!r})")
    if solver not in ("auto", "dense", "sparse"):
        raise ValueError(f"solver: expected 'auto', 'dense' or 'sparse', got {solver!r}")
    with _blas_threads(system, solver):
        return _modes(system, float(speed), k, solver, frame)


def _blas_threads(system: RotorSystem, solver: str):
    """One BLAS thread for an analysis (see ``_one_thread``), but for a dense solve of a large model."""
    if solver == "dense" and system.free.size > DENSE_LIMIT:
        return contextlib.nullcontext()
    return _one_thread()


def _modes(system: RotorSystem, speed: float, k: int, solver: str, frame: str) -> ModalResult:
    chosen = solver if solver != "auto" else ("dense" if system.free.size <= DENSE_LIMIT else "sparse")
    N = _quarter_free(system)
    base = _without_hysteretic(system) if system.hysteretic else system
    M, C, K = _matrices(base, speed, frame)
    lam, X = _solve(system, M, C, K, k, chosen, N)
    result = _make_modes(system, lam, X)
    if system.hysteretic:
        result = [_hysteretic_mode(system, speed, mode, chosen, frame, N) for mode in result]
        result.sort(key=lambda m: m.frequency_hz)
    return ModalResult(speed, tuple(result), chosen, frame)


def _signed_whirl(mode: Mode, system: RotorSystem) -> float:
    V = mode.shape[system.dofs.lateral("v")]
    W = mode.shape[system.dofs.lateral("w")]
    sign = 1.0 if np.sum(np.imag(V * np.conj(W))) >= 0 else -1.0
    return sign * abs(mode.eigenvalue.imag)


def _hysteretic_mode(system: RotorSystem, speed: float, mode: Mode, solver: str, frame: str, N) -> Mode:
    """Fixed point on the whirl speed of one mode (module docstring). In the rotating frame the
    signed rotating-frame frequency omega_r is the relative whirl: the fixed-frame whirl passed
    to ``rotating_frame`` is omega_r + Omega."""
    whirl = _signed_whirl(mode, system)
    reference = mode.shape[system.free]
    shift = speed if frame == "rotating" else 0.0
    for _ in range(100):
        absolute = whirl + shift
        if absolute == speed:
            absolute = speed * (1 + 1e-12) + 1e-12
        M, C, K = _matrices(system, speed, frame, absolute)
        if solver == "dense":
            lam, X = _dense_eig(M, C, K)
        else:
            lam, X = _sparse_eig(M, C, K, 12, 1j * abs(whirl))
        lam, X = _underdamped(lam, X, M, K)
        if lam.size == 0:
            break
        j = int(np.argmax(_mac_matrix(reference[:, None], X)[0]))
        lam, X = _refine(M, C, K, lam[j:j + 1], X[:, j:j + 1])
        mode = _make_mode(system, lam[0], X[:, 0])
        reference = mode.shape[system.free]
        new = _signed_whirl(mode, system)
        if abs(new - whirl) <= 1e-10 * abs(whirl):
            return mode
        whirl = new
    warnings.warn(f"hysteretic damping: the whirl iteration did not converge at {speed!r} rad/s "
                  f"(mode at {mode.frequency_hz:.6g} Hz)", RuntimeWarning, stacklevel=3)
    return mode


# --------------------------------------------------------------------------- sweeps over speed

@dataclass(frozen=True)
class _Carried:
    """What a sweep carries from one speed to the next: the ``keep`` refined roots of smallest
    |lambda| (ascending |lambda|) and their free-DOF vectors."""

    roots: np.ndarray
    vectors: np.ndarray


class _Sweep:
    """Modes of a rotor at many speeds (Campbell diagram, critical speeds) by continuation.

    At the first speed (and wherever continuation is refused) the roots come from the full
    solve of ``modes``. At a next speed the pencil is projected on the span of the real and
    imaginary parts of the ``keep`` = count + CONTINUATION_MARGIN vectors carried from a
    neighbouring speed (Rayleigh-Ritz: W^T M W, W^T C W, W^T K W with W orthonormal, solved
    densely); the ``keep`` Ritz roots of smallest |lambda| are carried on, and the ``count``
    reported ones are refined on the full pencil by the shift-invert step of ``_refine``
    (the step the full solve ends with; the margin roots stay Ritz values, the next basis).
    The result is accepted when (i) every refined root has a backward error below
    CONTINUATION_TOL, (ii) it lies within CONTINUATION_STEP (relative) of its Ritz value (the
    Ritz vector was close: the step did not jump to another root), (iii) no two refined roots
    are one mode (the same root with MAC > 0.99) and (iv) the set is complete with margin,
    on the assumption that a root not carried moves with speed at most twice as far as the
    carried ones do: such a root had |lambda| >= the largest carried one, a_max, and enters
    the lowest ``count`` (|lambda| <= b_count) only by moving more than a_max - b_count,
    which must exceed twice the largest move of the carried roots (ordered |lambda|).
    Otherwise the full solve is used at that speed. Each speed's pencil comes from one
    ``_PencilFamily`` (no sparse arithmetic per speed). A sweep over a hysteretic system (the
    whirl iteration per mode) uses ``modes`` at every speed."""

    def __init__(self, system: RotorSystem, count: int):
        self.system, self.count = system, count
        self.keep = count + CONTINUATION_MARGIN
        self.solver = "dense" if system.free.size <= DENSE_LIMIT else "sparse"
        self.N = _quarter_free(system)
        self.family = None if system.hysteretic else _PencilFamily(system)
        self.continued = 0
        self.solved = 0

    def modes(self, speed: float, carried: _Carried | None) -> tuple[tuple[Mode, ...], _Carried | None]:
        """The lowest ``count`` modes at ``speed`` (as ``modes`` lists them) and what to carry on."""
        if self.system.hysteretic:
            return modes(self.system, speed, self.count).modes, None
        pencil = self.family.at(speed)
        M, C, K = pencil.M, pencil.C, pencil.K
        continued = self._continue(pencil, carried) if carried is not None else None
        if continued is None:
            found = self._solved(pencil)
        else:
            self.continued += 1
            found = continued[0]
        lam, X = found.roots[:self.count], found.vectors[:, :self.count]
        order = np.argsort(lam.imag, kind="stable")
        lam, X = lam[order], X[:, order]
        X = _split_pairs(lam, X, M, C, K, self.N)
        return tuple(_make_modes(self.system, lam, X)), found

    def _solved(self, pencil: _Pencil) -> _Carried:
        """The full solve (``modes``'s) of the ``keep`` lowest roots, ascending |lambda|."""
        self.solved += 1
        lam, X = _solve(self.system, pencil.M, pencil.C, pencil.K, self.keep, self.solver, self.N, pencil=pencil)
        order = np.argsort(np.abs(lam), kind="stable")
        return _Carried(lam[order], X[:, order])

    def track(self, speed: float, carried: _Carried | None, previous: np.ndarray
              ) -> tuple[list[Mode], np.ndarray, _Carried | None]:
        """The modes at ``speed`` assigned one to one to the tracked shapes ``previous`` (full
        shapes, one column per track) among the lowest ``count``: the assignment of largest total
        MAC (``_assignment``) on the Ritz vectors, then only the
        assigned roots refined. Returns the modes in the order of the tracks, the MAC of each
        with its previous shape, and what to carry on."""
        if self.system.hysteretic:
            candidates = modes(self.system, speed, self.count).modes
            table = _mac_matrix(previous, np.array([m.shape for m in candidates]).T)
            assigned = _assignment(table)
            return [candidates[c] for c in assigned], table[np.arange(len(assigned)), assigned], None
        free = previous[self.system.free]

        def assign(X: np.ndarray) -> np.ndarray:
            return _assignment(_mac_matrix(free, X))

        pencil = self.family.at(speed)
        M, C, K = pencil.M, pencil.C, pencil.K
        continued = self._continue(pencil, carried, assign) if carried is not None else None
        if continued is None:
            found = self._solved(pencil)
            assigned = assign(found.vectors[:, :self.count])
            lam, X = found.roots[assigned], found.vectors[:, assigned]
        else:
            self.continued += 1
            found, lam, X = continued
        order = np.argsort(lam.imag, kind="stable")  # repeated roots: their circular parts
        X = X.copy()
        X[:, order] = _split_pairs(lam[order], X[:, order], M, C, K, self.N)
        tracked = _make_modes(self.system, lam, X)
        macs = np.array([mac(m.shape, previous[:, j]) for j, m in enumerate(tracked)])
        return tracked, macs, found

    def tracked(self, speed: float, carried: _Carried | None, reference: np.ndarray) -> Mode:
        """The mode at ``speed`` among the lowest ``count`` whose shape is closest (MAC) to
        ``reference`` (a full shape); continued from ``carried``, only that root refined."""
        free = reference[self.system.free][:, None]

        def pick(X: np.ndarray) -> np.ndarray:
            return np.array([np.argmax(_mac_matrix(free, X)[0])])

        if carried is not None and not self.system.hysteretic:
            continued = self._continue(self.family.at(speed), carried, pick)
            if continued is not None:
                self.continued += 1
                return _make_mode(self.system, continued[1][0], continued[2][:, 0])
        candidates, _ = self.modes(speed, None)
        return max(candidates, key=lambda m: mac(m.shape, reference))

    def follow(self, speed: float, root: complex, vector: np.ndarray) -> tuple[complex, np.ndarray] | None:
        """The eigenpair at ``speed`` reached from (``root``, free-DOF ``vector``) of a nearby
        speed by repeated shift-invert steps of ``_refine`` (quadratic convergence: until a
        step changes the root by <= FOLLOW_TOL relative, at most FOLLOW_STEPS), if it ends with a
        backward error below CONTINUATION_TOL; else None. Cheap (a few band LUs): what the
        critical-speed search evaluates, its result then checked by ``tracked``."""
        if self.family is None:  # hysteretic: the whirl iteration per mode (``tracked``)
            return None
        pencil = self.family.at(speed)
        lam, X = np.array([complex(root)]), vector[:, None].astype(complex)
        for _ in range(FOLLOW_STEPS):
            new, X = _refine_steps(pencil, lam, X)
            converged = abs(new[0] - lam[0]) <= FOLLOW_TOL * abs(new[0])
            lam = new
            if converged:
                break
        if _residual(pencil.M, pencil.C, pencil.K, lam[0], X[:, 0]) > CONTINUATION_TOL:
            return None
        return complex(lam[0]), X[:, 0]

    def _continue(self, pencil: _Pencil, carried: _Carried,
                  choose: Callable[[np.ndarray], np.ndarray] | None = None
                  ) -> tuple[_Carried, np.ndarray, np.ndarray] | None:
        """Rayleigh-Ritz on the carried span and the checks (class docstring); the roots refined
        are those ``choose`` picks among the lowest ``count`` Ritz vectors (default: all).
        Returns what to carry on and the refined roots and vectors, in the order chosen."""
        basis = np.hstack([carried.vectors.real, carried.vectors.imag])
        Q, R, _ = sla.qr(basis, mode="economic", pivoting=True, check_finite=False)
        diagonal = np.abs(np.diag(R))
        W = Q[:, diagonal > 1e-10 * diagonal[0]]  # an orthonormal basis of the span (at rest: real modes)
        MW, CW, KW = (a @ W for a in (pencil.M, pencil.C, pencil.K))
        Mr, Cr, Kr = W.T @ MW, W.T @ CW, W.T @ KW
        try:
            lam = _dense_eigvals(Mr, Cr, Kr)
        except (np.linalg.LinAlgError, ValueError):
            return None
        lam = lam[_is_underdamped(lam, pencil.M, pencil.K)]
        if lam.size < min(self.keep, carried.roots.size):
            return None
        lam = lam[np.argsort(np.abs(lam), kind="stable")[:self.keep]]
        Z = _null_vectors(Mr, Cr, Kr, lam)
        X = W @ Z
        before, after = np.abs(carried.roots), np.abs(lam)
        common = min(before.size, after.size)
        drift = float(np.max(np.abs(after[:common] - before[:common])))
        if after.size > self.count and before[-1] - after[self.count - 1] <= 2 * drift:
            return None
        chosen = (np.arange(min(self.count, lam.size)) if choose is None
                  else np.asarray(choose(X[:, :self.count]), dtype=int))
        ritz = lam[chosen]
        refined, vectors = _refine_steps(pencil, ritz, X[:, chosen], (MW @ Z[:, chosen], CW @ Z[:, chosen]))
        if np.any(np.abs(refined - ritz) > CONTINUATION_STEP * np.abs(refined)):
            return None
        if np.max(_residuals(pencil.M, pencil.C, pencil.K, refined, vectors)) > CONTINUATION_TOL:
            return None
        close = np.abs(refined[:, None] - refined[None, :]) <= 1e-8 * np.abs(refined)[:, None]
        np.fill_diagonal(close, False)
        if np.any(close & (_mac_matrix(vectors, vectors) > 0.99)):
            return None
        lam, X = lam.copy(), X.copy()
        lam[chosen], X[:, chosen] = refined, vectors
        order = np.argsort(np.abs(lam), kind="stable")
        return _Carried(lam[order], X[:, order]), refined, vectors


# --------------------------------------------------------------------------- Campbell

def campbell(system: RotorSystem, speeds: Sequence[float], k: int = 12, *, orders: Sequence[float] = (1.0,),
             progress: Callable[[int, int], None] | None = None) -> Campbell:
    """Campbell diagram: the lowest ``k`` modes at the first speed, followed over ``speeds``
    (increasing, rad/s) by shape correlation, not by frequency order: at each speed the
    k + 4 lowest modes are candidates, and the MAC matrix between the tracked shapes at
    the previous speed and the candidates is assigned one to one
    (``_assignment``, maximising the total MAC). The modes at each
    speed are those ``modes`` gives, computed by continuation from the previous speed
    (``_Sweep``).

    Critical speeds: where a tracked mode's frequency crosses the excitation
    order * Omega / 2 pi, bracketed by neighbouring samples (sign change of
    2 pi f(Omega) - order Omega) and refined by ``_root`` (regula falsi) on the tracked
    mode (the candidate with the largest MAC to the bracket's left shape, continued from
    the bracket's left sample) to ~1e-12 relative. ``progress(i, total)`` is called after
    each speed."""
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or speeds.size < 1 or np.any(np.diff(speeds) <= 0):
        raise ValueError("speeds: a 1-D increasing array")
    with _blas_threads(system, "auto"):
        return _campbell(system, speeds, k, tuple(float(o) for o in orders), progress)


def _campbell(system: RotorSystem, speeds: np.ndarray, k: int, orders: tuple[float, ...],
              progress: Callable[[int, int], None] | None) -> Campbell:
    total = speeds.size
    sweep = _Sweep(system, k + 4)
    carried: list[_Carried | None] = [None] * total
    candidates, carried[0] = sweep.modes(speeds[0], None)
    first = sorted(sorted(candidates, key=lambda m: abs(m.eigenvalue))[:k], key=lambda m: m.eigenvalue.imag)
    K = len(first)
    frequency = np.empty((total, K))
    log_dec = np.empty((total, K))
    whirl = np.empty((total, K), dtype=object)
    macs = np.ones((max(total - 1, 0), K))
    shapes = np.empty((total, K, system.n_dofs), dtype=complex)
    roots = np.empty((total, K), dtype=complex)
    current = list(first)

    def store(i: int, tracked: list[Mode]) -> None:
        for j, m in enumerate(tracked):
            frequency[i, j], log_dec[i, j], whirl[i, j] = m.frequency_hz, m.log_dec, m.whirl
            shapes[i, j], roots[i, j] = m.shape, m.eigenvalue

    store(0, current)
    if progress is not None:
        progress(1, total)
    for i in range(1, total):
        current, macs[i - 1], carried[i] = sweep.track(speeds[i], carried[i - 1],
                                                       np.array([m.shape for m in current]).T)
        store(i, current)
        if progress is not None:
            progress(i + 1, total)

    criticals = []
    for order in orders:
        for j in range(K):
            gap = 2 * math.pi * frequency[:, j] - order * speeds
            for i in range(total - 1):
                a, b = gap[i], gap[i + 1]
                if a == 0 and i == 0 and speeds[0] > 0:
                    criticals.append(CriticalSpeed(float(speeds[0]), order, j, float(frequency[0, j]),
                                                   str(whirl[0, j])))
                if not (a > 0 >= b or a < 0 <= b):
                    continue
                if b == 0:
                    criticals.append(CriticalSpeed(float(speeds[i + 1]), order, j, float(frequency[i + 1, j]),
                                                   str(whirl[i + 1, j])))
                    continue
                root, mode = _critical(sweep, speeds[i:i + 2], roots[i:i + 2, j], shapes[i, j], carried[i], order)
                criticals.append(CriticalSpeed(float(root), order, j, mode.frequency_hz, mode.whirl))
    criticals.sort(key=lambda c: (c.speed, c.order, c.track))
    for array in (frequency, log_dec, whirl, macs):
        array.setflags(write=False)
    speeds = speeds.copy()
    speeds.setflags(write=False)
    return Campbell(speeds, frequency, log_dec, whirl, orders, tuple(criticals), macs)


def _critical(sweep: _Sweep, bracket: np.ndarray, roots: np.ndarray, shape: np.ndarray, carried: _Carried | None,
              order: float) -> tuple[float, Mode]:
    """The crossing of order * Omega by a tracked mode inside ``bracket`` (its two samples), the
    mode's ``roots`` at both samples and its ``shape`` and what was ``carried`` at the left one:
    ``_root`` on |Im lambda(Omega)| - order Omega with lambda followed (``_Sweep.follow``) from
    the vector of the evaluation before and the root predicted linearly in Omega from the two
    known roots nearest (the samples', then the evaluations'), the root then checked by the
    shape-tracked mode (``_Sweep.tracked``, Rayleigh-Ritz on the left sample's modes): when
    following fails or lands on another root (1e-9 relative), the search is repeated on the
    tracked mode itself."""
    low, high = float(bracket[0]), float(bracket[1])
    known = [(low, complex(roots[0])), (high, complex(roots[1]))]
    latest = [complex(roots[0]), shape[sweep.system.free]]  # each evaluation starts from the one before

    def predicted(speed: float) -> complex:
        (a, la), (b, lb) = sorted(known, key=lambda point: abs(point[0] - speed))[:2]
        return la + (lb - la) * (speed - a) / (b - a) if a != b else la

    def followed(speed: float) -> float:
        found = sweep.follow(speed, predicted(speed), latest[1])
        if found is None:
            raise _FollowFailed
        latest[:] = found
        known.append((speed, found[0]))
        return abs(found[0].imag) - order * speed

    def tracked(speed: float) -> float:
        return abs(sweep.tracked(speed, carried, shape).eigenvalue.imag) - order * speed

    try:
        crossing = _root(followed, low, high, xtol=1e-12 * high, rtol=1e-14)
        mode = sweep.tracked(crossing, carried, shape)
        found = sweep.follow(crossing, *latest)
        if found is not None and abs(mode.eigenvalue - found[0]) <= 1e-9 * abs(found[0]):
            return crossing, mode
    except _FollowFailed:
        pass
    crossing = _root(tracked, low, high, xtol=1e-12 * high, rtol=1e-14)
    return crossing, sweep.tracked(crossing, carried, shape)


class _FollowFailed(Exception):
    """``_Sweep.follow`` did not converge: the critical-speed search tracks by shape instead."""


# --------------------------------------------------------------------------- unbalance response

def _response_matrix(system: RotorSystem, speed: float, N) -> sps.csc_matrix:
    """Z(Omega) on the free DOFs: K_eff + i Omega C_eff - Omega^2 M (unbalance_response)."""
    Kb, Cb = system.bearing_matrices(speed)
    K = system.KE + system.KA + Kb - speed * system.KCv
    C = Cb + system.Dv - speed * system.G
    Z = system.reduce(K).astype(complex) + 1j * speed * system.reduce(C) - speed**2 * system.reduce(system.M)
    if system.hysteretic:
        if N is None:
            raise ValueError("hysteretic damping in the unbalance response needs supports that fix "
                             "whole (v, w) and (B, Gamma) pairs")
        n = system.free.size
        backward = (sps.identity(n, format="csr") + 1j * N) / 2   # P-: N P- x = -i P- x
        Z = Z + 1j * (system.reduce(system.Dh) @ backward)
    return Z.tocsc()


def unbalance_response(system: RotorSystem, speeds: Sequence[float], nodes: Sequence[int], *,
                       progress: Callable[[int, int], None] | None = None) -> Response:
    """Steady synchronous response to the unbalance, q = Re(X e^{i Omega t}):

        (K_eff + i Omega C_eff - Omega^2 M) X = F(Omega) = Omega^2 (Qc - i Qs)

    (``system.unbalance_force``), K_eff = KE + KA + Kb(Omega) - Omega KCv,
    C_eff = Cb(Omega) + Dv - Omega G, one sparse LU (``splu``) per speed on the free DOFs.

    Viscous internal damping needs nothing more: on X = X+ + X-, N X+- = +-i X+-,
    i Omega Dv X - Omega KCv X = i Omega Dv (I + i N) X = 2 i Omega Dv P- X (KC = KE N), so the
    forward part (relative whirl 0) is undamped and the backward part (relative whirl
    -2 Omega) sees 2 i Omega eta_v KE.

    Hysteretic internal damping, eta_h / |omega - Omega| at the relative whirl, is applied to
    the two parts separately with P+- = (I -+ i N) / 2. Forward part, omega = Omega:
    (i Omega Dh - Omega Dh N) X+ / |omega - Omega| = (i Omega - i Omega) Dh X+ / 0 -> 0 (no
    internal damping of a synchronous forward whirl). Backward part, omega = -Omega,
    |omega - Omega| = 2 Omega: (i Omega Dh - Omega Dh N) X- / (2 Omega) = (i Dh + i Dh) X- / 2
    = i eta_h KE P- X. So Z gains + i Dh P- (needs supports fixing whole pairs).
    ``progress(i, total)`` is called after each speed."""
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    nodes = tuple(int(n) for n in nodes)
    N = _quarter_free(system) if system.hysteretic else None
    iv = system.dofs.lateral("v")[list(nodes)]
    iw = system.dofs.lateral("w")[list(nodes)]
    v = np.empty((speeds.size, len(nodes)), dtype=complex)
    w = np.empty_like(v)
    for s, speed in enumerate(speeds):
        Z = _response_matrix(system, speed, N)
        X = system.expand(spla.splu(Z).solve(system.unbalance_force(speed).astype(complex)))
        v[s], w[s] = X[iv], X[iw]
        if progress is not None:
            progress(s + 1, speeds.size)
    for a in (speeds, v, w):
        a.setflags(write=False)
    return Response(speeds, nodes, v, w)


# --------------------------------------------------------------------------- stability

def stability(system: RotorSystem, speeds: Sequence[float], k: int = 12, *,
              progress: Callable[[int, int], None] | None = None) -> Stability:
    """Onset of instability: the first speed where the lowest log decrement of the ``k``
    lowest modes falls below zero. The sampled ``speeds`` bracket it (the first sample
    with log decrement < -STABILITY_TOL after one with >= -STABILITY_TOL; tolerance of the
    round-off of undamped modes), refined by ``_root`` on
    min log_dec(Omega) + STABILITY_TOL to 1e-6 relative (the shift moves the root by
    STABILITY_TOL / slope, negligible). If the first sample is already unstable the
    onset is that sample; None if every sample is stable. ``progress(i, total)`` is called
    after each sampled speed (not during the refinement)."""
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or speeds.size < 1 or np.any(np.diff(speeds) <= 0):
        raise ValueError("speeds: a 1-D increasing array")

    def lowest(speed: float) -> tuple[float, Mode]:
        result = modes(system, speed, k).modes
        mode = min(result, key=lambda m: m.log_dec)
        return mode.log_dec, mode

    sampled = []
    for i, speed in enumerate(speeds):
        sampled.append(lowest(speed))
        if progress is not None:
            progress(i + 1, speeds.size)
    log_dec = np.array([d for d, _ in sampled])
    log_dec.setflags(write=False)
    unstable = np.flatnonzero(log_dec < -STABILITY_TOL)
    if unstable.size == 0:
        return Stability(None, None, log_dec)
    i = int(unstable[0])
    if i == 0:
        return Stability(float(speeds[0]), sampled[0][1], log_dec)
    onset = _root(lambda s: lowest(s)[0] + STABILITY_TOL, speeds[i - 1], speeds[i],
                   xtol=1e-7 * speeds[i], rtol=1e-6)
    return Stability(float(onset), lowest(onset)[1], log_dec)


# --------------------------------------------------------------------------- static deflection

def static_deflection(system: RotorSystem, gravity: tuple[float, float] = (-9.80665, 0.0),
                      speed: float = 0.0) -> Static:
    """Static deflection under gravity (m/s^2 along v, w): K q = F on the free DOFs with
    K = KE + KA + Kb(speed), F = M g (``system.gravity_force``, the consistent load).

    Reactions (forces on the rotor): at a support, R = (K q - F) at its fixed v, w DOFs
    (including the bearing stiffness of that node: the support carries what its fixed DOF
    would have carried); at a bearing, -Kb q at its free v, w. As KE and KA have the rigid
    translation in their null space, the reactions and the weight sum to zero."""
    Kb, _ = system.bearing_matrices(speed)
    K = (system.KE + system.KA + Kb).tocsr()
    F = system.gravity_force(gravity)
    q_free = spla.splu(system.reduce(K).tocsc()).solve(system.reduce(F))
    q = system.expand(q_free)
    residual = K @ q - F
    free = np.zeros(system.n_dofs, dtype=bool)
    free[system.free] = True
    bearing_force = -(Kb @ q)
    reactions = []
    for support in system.rotor.supports:
        forces = []
        for kind in ("v", "w"):
            index = system.dofs.index(support.node, kind)
            forces.append(float(residual[index]) if not free[index] else 0.0)
        reactions.append((support.label, support.node, forces[0], forces[1]))
    for bearing in system.rotor.bearings:
        forces = []
        for kind in ("v", "w"):
            index = system.dofs.index(bearing.node, kind)
            forces.append(float(bearing_force[index]) if free[index] else 0.0)
        reactions.append((bearing.label, bearing.node, forces[0], forces[1]))
    q.setflags(write=False)
    return Static(q, tuple(reactions))
