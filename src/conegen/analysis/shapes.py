"""Mode shapes: residuals of eigenpairs, whirl direction, normalisation, the split of repeated
roots into circular parts, and the ``Mode`` records made from roots and vectors.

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
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sps

from ..rotor.system import RotorSystem
from .results import Mode
from .tolerances import WHIRL_AMPLITUDE, WHIRL_PLANAR


def quarter_turn_free(system: RotorSystem) -> sps.csr_matrix | None:
    """N on the free DOFs, or None when a support fixes one DOF of a pair only."""
    N = system.quarter_turn
    free = np.zeros(system.n_dofs, dtype=bool)
    free[system.free] = True
    partner = np.abs(N).tocsr()
    coupled = partner @ free.astype(float)
    if np.any((coupled > 0) != free):
        return None
    return N[system.free][:, system.free].tocsr()


def whirls(system: RotorSystem, shapes: np.ndarray) -> list[str]:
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


def normalise(system: RotorSystem, shapes: np.ndarray) -> np.ndarray:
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


def residual(M, C, K, lam: complex, x: np.ndarray) -> float:
    """Backward error of (lambda^2 M + lambda C + K) x = 0."""
    return float(residuals(M, C, K, np.array([lam]), x[:, None])[0])


def residuals(M, C, K, lam: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``residual`` of each root and column."""
    mx, cx, kx = M @ X, C @ X, K @ X
    r = np.linalg.norm(lam * lam * mx + lam * cx + kx, axis=0)
    scale = (np.abs(lam) ** 2 * np.linalg.norm(mx, axis=0) + np.abs(lam) * np.linalg.norm(cx, axis=0)
             + np.linalg.norm(kx, axis=0))
    return np.divide(r, scale, out=np.zeros_like(r), where=scale > 0)


def split_pairs(lam: np.ndarray, X: np.ndarray, M, C, K, N) -> np.ndarray:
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
            before = max(residual(M, C, K, lam[i], pair[:, 0]), residual(M, C, K, lam[i + 1], pair[:, 1]))
            if (min(np.linalg.norm(y_plus), np.linalg.norm(y_minus)) > 1e-3 * norm
                    and max(residual(M, C, K, lam[i], y_plus), residual(M, C, K, lam[i + 1], y_minus))
                    <= 100 * before + 1e-10):
                X[:, i], X[:, i + 1] = y_plus, y_minus
            i += 2
        else:
            i += 1
    return X


def make_mode(system: RotorSystem, lam: complex, x_free: np.ndarray, spin: float = 0.0) -> Mode:
    return make_modes(system, np.array([lam]), x_free[:, None], spin)[0]


def make_modes(system: RotorSystem, lam: np.ndarray, X: np.ndarray, spin: float = 0.0) -> list[Mode]:
    """The modes of roots ``lam`` and free-DOF vectors (columns of ``X``): full normalised
    shapes (read-only), frequency, log decrement, damping ratio, whirl relative to the spin
    (``whirls`` names the sense against v -> w; a negative ``spin`` turns the other way, so
    forward and backward swap: forward is always the spin's sense)."""
    shapes = normalise(system, system.expand(X))
    labels = whirls(system, shapes)
    if spin < 0:
        labels = [{"forward": "backward", "backward": "forward"}.get(label, label) for label in labels]
    modes = []
    for j, l in enumerate(lam):
        shape = shapes[:, j].copy()
        shape.setflags(write=False)
        wd = abs(l.imag)
        modes.append(Mode(complex(l), wd / (2 * math.pi), -2 * math.pi * l.real / wd, -l.real / abs(l),
                          labels[j], shape))
    return modes


def signed_whirl(mode: Mode, system: RotorSystem) -> float:
    V = mode.shape[system.dofs.lateral("v")]
    W = mode.shape[system.dofs.lateral("w")]
    sign = 1.0 if np.sum(np.imag(V * np.conj(W))) >= 0 else -1.0
    return sign * abs(mode.eigenvalue.imag)
