"""Matching and root finding: the modal assurance criterion (MAC), the one-to-one assignment
of modes by largest total MAC, and a bracketed scalar root finder."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sps
from scipy.sparse.csgraph import min_weight_full_bipartite_matching


def assignment(table: np.ndarray) -> np.ndarray:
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


def bracketed_root(f: Callable[[float], float], low: float, high: float, xtol: float, rtol: float = 4e-16) -> float:
    """A root of f bracketed by [low, high] (f(low) f(high) <= 0), to a last step (or bracket)
    <= xtol + rtol |x|:
    the Illinois variant of regula falsi (Dowell & Jarratt 1971; superlinear, never leaves the
    bracket; bisection where an interpolate falls outside it). Here rather than ``scipy.optimize.brentq`` for the
    import cost (``assignment``); tests/test_analysis.py holds it against brentq."""
    a, b, fa, fb = low, high, f(low), f(high)
    if fa == 0:
        return a
    if fb == 0:
        return b
    if fa * fb > 0:
        raise ValueError(f"bracketed_root: [{low!r}, {high!r}] does not bracket a root")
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


def mac_matrix(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """MAC of the columns of X against the columns of Y."""
    num = np.abs(X.conj().T @ Y) ** 2
    den = np.outer(np.sum(np.abs(X) ** 2, axis=0), np.sum(np.abs(Y) ** 2, axis=0))
    return num / np.where(den > 0, den, 1.0)
