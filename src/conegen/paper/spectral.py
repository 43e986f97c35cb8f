"""Reference natural frequencies of a linearly tapered, hollow, circular Timoshenko cantilever
by Chebyshev collocation -- independent of the conical element (NumPy and SciPy only).

The beam: 0 <= x <= L, clamped at x = 0, free at x = L; outer and inner radii linear in x,
ro(x) = ro0 + (roL - ro0) x / L, ri(x) likewise, so the section properties are exact
polynomials, A(x) = pi (ro^2 - ri^2) (quadratic) and I(x) = pi (ro^4 - ri^4) / 4 (quartic)
-- the paper's equations (3) and (4). Constant E, G, rho and shear factor k.

Timoshenko equations (Thomas, Wilson & Wilson 1973), free vibration at omega, deflection w,
section rotation theta, kappa = k G A:

    (kappa (w' - theta))' + rho A omega^2 w = 0,
    (E I theta')' + kappa (w' - theta) + rho I omega^2 theta = 0,

written as a first-order system in w, theta, bending moment M = E I theta' and shear force
Q = kappa (w' - theta):

    w' = theta + Q / kappa,  theta' = M / (E I),  M' = -Q - rho I omega^2 theta,  Q' = -rho A omega^2 w,

with w = theta = 0 at x = 0 and M = Q = 0 at x = L. Scaled by the clamped end's section
(xi = x / L; w = L w^, M = (E I0 / L) M^, Q = (E I0 / L^2) Q^; a = A / A0, i = I / I0):

    w^' = theta + s Q^,  theta' = M^ / i,  M^' = -Q^ - lambda g i theta,  Q^' = -lambda a w^,
    lambda = rho A0 L^4 omega^2 / (E I0),  g = I0 / (A0 L^2),  s = E I0 / (L^2 kappa(xi)).

The Euler-Bernoulli limit is exact in this form: ``shear=False`` sets s = 0 (w' = theta,
G -> infinity), ``rotary_inertia=False`` drops the lambda g i theta term.

Discretisation: the four unknowns at the N + 1 Chebyshev-Gauss-Lobatto points
xi_j = (1 - cos(j pi / N)) / 2, d/dxi by the Chebyshev differentiation matrix (Trefethen,
Spectral Methods in MATLAB, 2000, cheb.m, diagonal by the negative-sum rule). Each
equation is collocated at every point, except that the w and theta rows at xi = 0 and the
M^ and Q^ rows at xi = 1 are replaced by the four boundary conditions (one per unknown,
at the end where it is prescribed). This gives the pencil A y = lambda B y, B singular:
the boundary rows and the w, theta rows carry no lambda, so the pencil has infinite
eigenvalues (beta = 0 of the QZ pair (alpha, beta), ``scipy.linalg.eig``); they and any
complex or negative spurious roots are discarded and the lowest ``count`` real positive
eigenvalues kept. The solution is analytic on [0, L] (A > 0 there), so the error falls
exponentially in N; ``converged_frequencies`` doubles N until two successive
discretisations agree, and reports the agreement.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

#: Relative imaginary part (|Im lambda| / |lambda|) above which a root is spurious.
REAL_TOL = 1e-8


def chebyshev(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev-Gauss-Lobatto points xi_j = (1 - cos(j pi / n)) / 2 on [0, 1] (increasing)
    and the differentiation matrix d/dxi there (Trefethen 2000, cheb.m, mapped x = 1 - 2 xi)."""
    if n < 2:
        raise ValueError(f"n: need at least 2 intervals ({n!r})")
    j = np.arange(n + 1)
    x = np.cos(np.pi * j / n)
    c = np.where((j == 0) | (j == n), 2.0, 1.0) * (-1.0) ** j
    # x_i - x_j = -2 sin((i + j) pi / 2n) sin((i - j) pi / 2n): no cancellation near the ends
    half = np.pi / (2 * n)
    diff = -2.0 * np.sin(half * (j[:, None] + j[None, :])) * np.sin(half * (j[:, None] - j[None, :]))
    np.fill_diagonal(diff, 1.0)
    D = np.outer(c, 1.0 / c) / diff
    np.fill_diagonal(D, 0.0)
    np.fill_diagonal(D, -D.sum(axis=1))
    return (1.0 - x) / 2.0, -2.0 * D


def _pencil(points: int, *, length: float, ri0: float, ro0: float, riL: float, roL: float, E: float,
            G: float, rho: float, shear_factor: float, shear: bool, rotary_inertia: bool):
    xi, D = chebyshev(points)
    ro = ro0 + (roL - ro0) * xi
    ri = ri0 + (riL - ri0) * xi
    area = math.pi * (ro**2 - ri**2)
    inertia = math.pi * (ro**4 - ri**4) / 4.0
    if np.any(area <= 0) or np.any(ri < 0):
        raise ValueError("radii: need 0 <= ri < ro along the whole beam")
    a, i = area / area[0], inertia / inertia[0]
    g = inertia[0] / (area[0] * length**2)
    s = E * inertia[0] / (length**2 * shear_factor * G * area) if shear else np.zeros_like(xi)
    m = points + 1
    Z, I = np.zeros((m, m)), np.eye(m)
    # unknowns [w^, theta, M^, Q^]; rows: the four equations
    A = np.block([[D, -I, Z, -np.diag(s)],
                  [Z, D, -np.diag(1.0 / i), Z],
                  [Z, Z, D, I],
                  [Z, Z, Z, D]])
    B = np.zeros_like(A)
    if rotary_inertia:
        B[2 * m:3 * m, m:2 * m] = -g * np.diag(i)
    B[3 * m:, :m] = -np.diag(a)
    for row, unknown, end in ((0, 0, 0), (1, 1, 0), (2, 2, points), (3, 3, points)):
        r = row * m + end
        A[r], B[r] = 0.0, 0.0
        A[r, unknown * m + end] = 1.0
    scale = E * inertia[0] / (rho * area[0] * length**4)  # omega^2 = scale * lambda
    return A, B, scale


def cantilever_frequencies(*, length: float, ri0: float, ro0: float, riL: float, roL: float, E: float,
                           G: float, rho: float, shear_factor: float, count: int = 10, points: int = 64,
                           shear: bool = True, rotary_inertia: bool = True) -> np.ndarray:
    """The lowest ``count`` natural frequencies (rad/s, ascending) of the clamped-free tapered
    hollow Timoshenko beam of the module docstring, collocated at ``points`` + 1 Chebyshev points."""
    A, B, scale = _pencil(points, length=length, ri0=ri0, ro0=ro0, riL=riL, roL=roL, E=E, G=G, rho=rho,
                          shear_factor=shear_factor, shear=shear, rotary_inertia=rotary_inertia)
    alpha, beta = sla.eig(A, B, right=False, homogeneous_eigvals=True)
    finite = np.abs(beta) > 1e-12 * np.abs(alpha)
    lam = alpha[finite] / beta[finite]
    lam = np.sort(lam.real[(np.abs(lam.imag) <= REAL_TOL * np.abs(lam)) & (lam.real > 0)])
    if lam.size < count:
        raise ValueError(f"points: {points} Chebyshev intervals resolve only {lam.size} modes (< {count})")
    return np.sqrt(scale * lam[:count])


@dataclass(frozen=True)
class Converged:
    """Frequencies (rad/s) at ``points`` intervals, and ``change``: their largest relative change
    from ``points`` / 2 (an upper estimate of the error of the coarser set, and so of these)."""

    omega: np.ndarray
    points: int
    change: float


def converged_frequencies(*, tol: float = 1e-11, start: int = 24, max_points: int = 384, **beam) -> Converged:
    """``cantilever_frequencies(**beam)`` with the number of Chebyshev intervals doubled from
    ``start`` until two successive sets agree to ``tol`` relative (ValueError past ``max_points``)."""
    points = start
    previous = cantilever_frequencies(points=points, **beam)
    while points < max_points:
        points *= 2
        current = cantilever_frequencies(points=points, **beam)
        change = float(np.max(np.abs(current - previous) / current))
        if change <= tol:
            current.setflags(write=False)
            return Converged(current, points, change)
        previous = current
    raise ValueError(f"tol: no agreement to {tol:g} up to {max_points} Chebyshev intervals")
