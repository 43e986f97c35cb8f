"""Modes over many speeds by continuation (``Sweep``): Rayleigh-Ritz on the previous speed's
modes, refinement, the checks that fall back to the full solve, and root following."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..rotor.pencil import Pencil
from ..rotor.system import RotorSystem
from .eigen import (
    dense_eigvals,
    is_underdamped,
    lowest_roots,
    null_vectors,
    refine_steps,
)
from .modal import modes
from .results import Mode
from .rigid import free_motions, zero_root_count
from .roots import assignment, mac, mac_matrix
from .shapes import (
    make_mode,
    make_modes,
    quarter_turn_free,
    residual,
    residuals,
    split_pairs,
)
from .tolerances import (
    CONTINUATION_MARGIN,
    CONTINUATION_STEP,
    CONTINUATION_TOL,
    DENSE_LIMIT,
    FOLLOW_STEPS,
    FOLLOW_TOL,
)


@dataclass(frozen=True)
class Carried:
    """What a sweep carries from one speed to the next: the ``keep`` refined roots of smallest
    |lambda| (ascending |lambda|) and their free-DOF vectors."""

    roots: np.ndarray
    vectors: np.ndarray


class Sweep:
    """Modes of a rotor at many speeds (Campbell diagram, critical speeds) by continuation.

    At the first speed (and wherever continuation is refused) the roots come from the full
    solve of ``modes``. At a next speed the pencil is projected on the span of the real and
    imaginary parts of the ``keep`` = count + CONTINUATION_MARGIN vectors carried from a
    neighbouring speed (Rayleigh-Ritz: W^T M W, W^T C W, W^T K W with W orthonormal, solved
    densely); the ``keep`` Ritz roots of smallest |lambda| are carried on, and the ``count``
    reported ones are refined on the full pencil by the shift-invert step of ``refine``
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
    ``PencilFamily`` (``system.pencils``: no sparse arithmetic per speed). A sweep over a hysteretic system (the
    whirl iteration per mode) uses ``modes`` at every speed."""

    def __init__(self, system: RotorSystem, count: int):
        self.system, self.count = system, count
        self.keep = count + CONTINUATION_MARGIN
        self.solver = "dense" if system.free.size <= DENSE_LIMIT else "sparse"
        self.N = quarter_turn_free(system)
        self.family = None if system.hysteretic else system.pencils
        self.continued = 0
        self.solved = 0

    def modes(self, speed: float, carried: Carried | None) -> tuple[tuple[Mode, ...], Carried | None]:
        """The lowest ``count`` modes at ``speed`` (as ``modes`` lists them) and what to carry on."""
        if self.system.hysteretic:
            return modes(self.system, speed, self.count).modes, None
        pencil = self.family.at(speed)
        M, C, K = pencil.M, pencil.C, pencil.K
        continued = self._continue(pencil, carried) if carried is not None else None
        if continued is None:
            found = self._solved(pencil, speed)
        else:
            self.continued += 1
            found = continued[0]
        lam, X = found.roots[:self.count], found.vectors[:, :self.count]
        order = np.argsort(lam.imag, kind="stable")
        lam, X = lam[order], X[:, order]
        X = split_pairs(lam, X, M, C, K, self.N)
        return tuple(make_modes(self.system, lam, X)), found

    def _solved(self, pencil: Pencil, speed: float) -> Carried:
        """The full solve (``modes``'s) of the ``keep`` lowest roots, ascending |lambda|, without
        the rigid-body zero roots (``conegen.analysis.rigid``)."""
        self.solved += 1
        zero_roots = zero_root_count(self.system, speed, free_motions(self.system, speed)[0])
        lam, X = lowest_roots(pencil.M, pencil.C, pencil.K, self.keep, self.solver, self.N, pencil=pencil,
                              zero_roots=zero_roots)
        order = np.argsort(np.abs(lam), kind="stable")
        return Carried(lam[order], X[:, order])

    def track(self, speed: float, carried: Carried | None, previous: np.ndarray
              ) -> tuple[list[Mode], np.ndarray, Carried | None]:
        """The modes at ``speed`` assigned one to one to the tracked shapes ``previous`` (full
        shapes, one column per track) among the lowest ``count``: the assignment of largest total
        MAC (``assignment``) on the Ritz vectors, then only the
        assigned roots refined. Returns the modes in the order of the tracks, the MAC of each
        with its previous shape, and what to carry on."""
        if self.system.hysteretic:
            candidates = modes(self.system, speed, self.count).modes
            table = mac_matrix(previous, np.array([m.shape for m in candidates]).T)
            assigned = assignment(table)
            return [candidates[c] for c in assigned], table[np.arange(len(assigned)), assigned], None
        free = previous[self.system.free]

        def assign(X: np.ndarray) -> np.ndarray:
            return assignment(mac_matrix(free, X))

        pencil = self.family.at(speed)
        M, C, K = pencil.M, pencil.C, pencil.K
        continued = self._continue(pencil, carried, assign) if carried is not None else None
        if continued is None:
            found = self._solved(pencil, speed)
            assigned = assign(found.vectors[:, :self.count])
            lam, X = found.roots[assigned], found.vectors[:, assigned]
        else:
            self.continued += 1
            found, lam, X = continued
        order = np.argsort(lam.imag, kind="stable")  # repeated roots: their circular parts
        X = X.copy()
        X[:, order] = split_pairs(lam[order], X[:, order], M, C, K, self.N)
        tracked = make_modes(self.system, lam, X)
        macs = np.array([mac(m.shape, previous[:, j]) for j, m in enumerate(tracked)])
        return tracked, macs, found

    def tracked(self, speed: float, carried: Carried | None, reference: np.ndarray) -> Mode:
        """The mode at ``speed`` among the lowest ``count`` whose shape is closest (MAC) to
        ``reference`` (a full shape); continued from ``carried``, only that root refined."""
        free = reference[self.system.free][:, None]

        def pick(X: np.ndarray) -> np.ndarray:
            return np.array([np.argmax(mac_matrix(free, X)[0])])

        if carried is not None and not self.system.hysteretic:
            continued = self._continue(self.family.at(speed), carried, pick)
            if continued is not None:
                self.continued += 1
                return make_mode(self.system, continued[1][0], continued[2][:, 0])
        candidates, _ = self.modes(speed, None)
        return max(candidates, key=lambda m: mac(m.shape, reference))

    def follow(self, speed: float, root: complex, vector: np.ndarray) -> tuple[complex, np.ndarray] | None:
        """The eigenpair at ``speed`` reached from (``root``, free-DOF ``vector``) of a nearby
        speed by repeated shift-invert steps of ``refine`` (quadratic convergence: until a
        step changes the root by <= FOLLOW_TOL relative, at most FOLLOW_STEPS), if it ends with a
        backward error below CONTINUATION_TOL; else None. Cheap (a few band LUs): what the
        critical-speed search evaluates, its result then checked by ``tracked``."""
        if self.family is None:  # hysteretic: the whirl iteration per mode (``tracked``)
            return None
        pencil = self.family.at(speed)
        lam, X = np.array([complex(root)]), vector[:, None].astype(complex)
        for _ in range(FOLLOW_STEPS):
            new, X = refine_steps(pencil, lam, X)
            converged = abs(new[0] - lam[0]) <= FOLLOW_TOL * abs(new[0])
            lam = new
            if converged:
                break
        if residual(pencil.M, pencil.C, pencil.K, lam[0], X[:, 0]) > CONTINUATION_TOL:
            return None
        return complex(lam[0]), X[:, 0]

    def _continue(self, pencil: Pencil, carried: Carried,
                  choose: Callable[[np.ndarray], np.ndarray] | None = None
                  ) -> tuple[Carried, np.ndarray, np.ndarray] | None:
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
            lam = dense_eigvals(Mr, Cr, Kr)
        except (np.linalg.LinAlgError, ValueError):
            return None
        lam = lam[is_underdamped(lam, pencil.M, pencil.K)]
        if lam.size < min(self.keep, carried.roots.size):
            return None
        lam = lam[np.argsort(np.abs(lam), kind="stable")[:self.keep]]
        Z = null_vectors(Mr, Cr, Kr, lam)
        X = W @ Z
        before, after = np.abs(carried.roots), np.abs(lam)
        common = min(before.size, after.size)
        drift = float(np.max(np.abs(after[:common] - before[:common])))
        if after.size > self.count and before[-1] - after[self.count - 1] <= 2 * drift:
            return None
        chosen = (np.arange(min(self.count, lam.size)) if choose is None
                  else np.asarray(choose(X[:, :self.count]), dtype=int))
        ritz = lam[chosen]
        refined, vectors = refine_steps(pencil, ritz, X[:, chosen], (MW @ Z[:, chosen], CW @ Z[:, chosen]))
        if np.any(np.abs(refined - ritz) > CONTINUATION_STEP * np.abs(refined)):
            return None
        if np.max(residuals(pencil.M, pencil.C, pencil.K, refined, vectors)) > CONTINUATION_TOL:
            return None
        close = np.abs(refined[:, None] - refined[None, :]) <= 1e-8 * np.abs(refined)[:, None]
        np.fill_diagonal(close, False)
        if np.any(close & (mac_matrix(vectors, vectors) > 0.99)):
            return None
        lam, X = lam.copy(), X.copy()
        lam[chosen], X[:, chosen] = refined, vectors
        order = np.argsort(np.abs(lam), kind="stable")
        return Carried(lam[order], X[:, order]), refined, vectors
