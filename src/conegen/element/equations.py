"""The equations of motion, element or system: the one physics definition of M, C, K.

Fixed frame (q), Nelson (1980) and Zorzi & Nelson (1977), the paper's equations of
motion with internal damping:

    M q'' + (D - Omega G) q' + (K - Omega KC_eta) q = F(t),

with K = KE + KA (elastic KE = KB + KS, axial load KA), D = eta KE and KC_eta = eta KC,
eta = eta_v (viscous) or eta_h / |omega - Omega| (hysteretic, at whirl speed omega).
Rotating frame (p, q = R(Omega t) p with [R] = cos I + sin N, the appendix):

    M p'' + (2 Omega M N + D - Omega G) p' + (K - Omega^2 (M + G N)) p = Omega^2 Qc.

``fixed_frame`` and ``rotating_frame`` form (M, C, K) from the parts for any array
type: dense arrays, scipy.sparse matrices, or 1-D data arrays on a common sparsity
pattern (the fixed frame uses only +, - and scalar *; the rotating frame also @).
``element_equations`` is the element-level convenience built on them, with
validation and the unbalance force.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, TypeVar

import numpy as np

from .result import ElementMatrices
from .validate import InvalidInputType, describe, real_scalar

Frame = Literal["fixed", "rotating"]
#: Any array type closed under +, - and multiplication by a float (dense, sparse, data arrays).
Array = TypeVar("Array")


def fixed_frame(mass: Array, stiffness: Array, gyroscopic: Array, damping: Array, circulation: Array,
                spin: float) -> tuple[Array, Array, Array]:
    """Fixed frame: M q'' + (D - Omega G) q' + (K - Omega KC_eta) q (Zorzi & Nelson 1977; the
    paper's equations of motion): returns (M, C, K) with C = damping - spin*gyroscopic,
    K = stiffness - spin*circulation. stiffness = KE + KA, damping = eta KE, circulation = eta KC.
    """
    return mass, damping - spin * gyroscopic, stiffness - spin * circulation


def rotating_frame(mass: Array, stiffness: Array, gyroscopic: Array, damping: Array, spin: float,
                   quarter_turn: Array) -> tuple[Array, Array, Array]:
    """Rotating frame p, q = R(Omega t) p: C = 2 Omega M N + damping - Omega G,
    K = stiffness - Omega^2 (M + G N), N = ``quarter_turn``; returns (M, C, K). (Needs @.)
    """
    damping = 2 * spin * mass @ quarter_turn + damping - spin * gyroscopic
    return mass, damping, stiffness - spin * spin * (mass + gyroscopic @ quarter_turn)


@dataclass(frozen=True)
class ElementEquations:
    """M q'' + C q' + K q = Fc cos(w t) + Fs sin(w t), w = ``forcing_frequency``; arrays read-only.

    Fixed frame: w = Omega, Fc = Omega^2 Qc, Fs = Omega^2 Qs. Rotating frame: the
    unbalance is stationary, w = 0, Fc = Omega^2 Qc, Fs = 0.
    """

    frame: str
    spin: float
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    Fc: np.ndarray
    Fs: np.ndarray
    forcing_frequency: float


_EQUATION_NAMES = ("MT", "MR", "G", "KB", "KS", "KA", "Qc", "Qs")


def _damping_factor(spin: float, eta_v, eta_h, whirl) -> tuple[float, float]:
    """(eta_v, eta) validated: eta = eta_v + eta_h / |whirl - spin|."""
    eta_v, eta_h = real_scalar("eta_v", eta_v), real_scalar("eta_h", eta_h)
    if eta_v < 0 or eta_h < 0:
        raise ValueError(f"eta_v, eta_h: must be >= 0 ({eta_v!r}, {eta_h!r})")
    eta = eta_v
    if eta_h:
        whirl = None if whirl is None else real_scalar("whirl", whirl)
        if whirl is None or whirl == spin:
            raise ValueError("whirl: hysteretic damping needs a whirl speed different from the spin")
        eta += eta_h / abs(whirl - spin)
    return eta_v, eta


def element_equations(m: ElementMatrices, spin: float, *, eta_v: float = 0.0,
                      eta_h: float = 0.0, whirl: float | None = None,
                      frame: Frame = "fixed") -> ElementEquations:
    """Mass, damping and stiffness of the element equations, and the unbalance force.

    ``fixed_frame`` (q) or ``rotating_frame`` (p) of the element's matrices, with
    M = MT + MR, KE = KB + KS, K = KE + KA, D = eta KE, KC_eta = eta KC; the force is
    Omega^2 (Qc cos(Omega t) + Qs sin(Omega t)) in the fixed frame, Omega^2 Qc in
    the rotating one. eta = eta_v + eta_h / |omega - Omega| (hysteretic needs
    ``whirl`` omega). ``spin`` Omega in rad/s, one number. Needs MT, MR, G, KB, KS,
    KA, Qc, Qs, and KC (or KCB, KCS) for internal damping in the fixed frame;
    raises ValueError naming what is missing.
    """
    if not isinstance(m, ElementMatrices):
        raise InvalidInputType(f"m: expected conegen.ElementMatrices, got {describe(m)}")
    if frame not in ("fixed", "rotating"):
        raise ValueError(f"frame: expected 'fixed' or 'rotating', got {frame!r}")
    spin = real_scalar("spin", spin)
    eta_v, eta = _damping_factor(spin, eta_v, eta_h, whirl)
    if m.condensed and eta:
        raise ValueError("internal damping needs the 12-DOF matrices (condense_shear=False)")
    needed = _EQUATION_NAMES + (("KC",) if eta and frame == "fixed" else ())
    missing = [name for name in needed if name not in m]
    if missing:
        raise ValueError(f"element_equations: {', '.join(missing)} not computed; request them with "
                         f"element_matrices(..., names={needed!r})")
    with np.errstate(all="ignore"):
        elastic = m["KB"] + m["KS"]
        parts = (m["MT"] + m["MR"], elastic + m["KA"], m["G"], eta * elastic)
        if frame == "fixed":
            circulation = eta * m["KC"] if eta else np.zeros_like(elastic)
            mass, damping, stiffness = fixed_frame(*parts, circulation, spin)
            forces = spin * spin * m["Qc"], spin * spin * m["Qs"]
            frequency = spin
        else:
            quarter = np.kron(np.eye(len(m.dofs) // 2), np.array([[0.0, -1.0], [1.0, 0.0]]))
            mass, damping, stiffness = rotating_frame(*parts, spin, quarter)
            forces = spin * spin * m["Qc"], np.zeros_like(m["Qs"])
            frequency = 0.0
    arrays = (mass, damping, stiffness, *forces)
    if not all(np.isfinite(a).all() for a in arrays):
        with np.errstate(all="ignore"):
            damping_overflows = not np.isfinite(eta * np.abs(elastic).max(initial=0.0))
        culprit = ("spin" if not damping_overflows else "eta_v" if eta_v >= eta - eta_v
                   else "eta_h" if np.isfinite(eta) else "whirl")
        raise ValueError(f"{culprit}: out of range: the element equations overflow double precision "
                         f"(spin {spin!r}, eta {eta!r})")
    for array in arrays:
        array.setflags(write=False)
    return ElementEquations(frame, spin, mass, damping, stiffness, *forces, frequency)
