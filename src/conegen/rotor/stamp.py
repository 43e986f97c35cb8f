"""Node elements placed in global matrices: where each bearing's (or seal's) 2x2 stiffness and
damping blocks on (v, w) land, on one DOF numbering (the full DOF set or the free DOFs). The one
place bearing coefficients enter a matrix: ``RotorSystem.bearing_matrices``, the per-speed pencil
family and every analysis read them from here."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.sparse as sps

from .model import BearingLaw


class BearingStamp:
    """The bearings' blocks on a numbering of ``n`` DOFs: ``slots`` (bearings, 2) holds the
    positions of each bearing node's v and w there (-1: not in the numbering, e.g. fixed by a
    support; that entry is left out)."""

    def __init__(self, bearings: Sequence[BearingLaw], slots: np.ndarray, n: int):
        self.bearings = tuple(bearings)
        self.n = n
        slots = np.asarray(slots, dtype=np.intp).reshape(-1, 2)
        rows = np.broadcast_to(slots[:, :, None], (slots.shape[0], 2, 2))
        cols = np.broadcast_to(slots[:, None, :], (slots.shape[0], 2, 2))
        self.keep = (rows >= 0) & (cols >= 0)
        self.rows, self.cols = rows[self.keep], cols[self.keep]

    def values(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """The kept entries of the stiffness and of the damping blocks at a spin speed (rad/s),
        in the order of ``rows``, ``cols``."""
        if not self.bearings:
            return np.zeros(0), np.zeros(0)
        coefficients = [b.coefficients(speed) for b in self.bearings]
        return tuple(np.array([c[part] for c in coefficients], dtype=float).reshape(-1, 2, 2)[self.keep]
                     for part in (0, 1))

    def matrices(self, speed: float) -> tuple[sps.csr_matrix, sps.csr_matrix]:
        """(Kb, Cb): the bearings' stiffness and damping as sparse n x n matrices."""
        index = (self.rows, self.cols)
        return tuple(sps.csr_matrix((values, index), shape=(self.n, self.n)) for values in self.values(speed))
