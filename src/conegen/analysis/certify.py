"""The completeness certificate of a partial eigensolution: every root of det P(lambda) inside a
circle is among those found, by the argument principle.

For the real pencil P(z) = K + z C + z^2 M, det P is a polynomial whose zeros are the roots.
Deflated by the roots found, f(z) = det P(z) / prod_j (z - lambda_j) (the found set closed under
conjugation), the winding number of f around |z| = r is the number of roots inside the circle
that were *not* found. As f(conj z) = conj f(z), it is twice the change of arg f along the upper
half circle over 2 pi. arg f is sampled at points r e^{i theta}, 0 <= theta <= pi, refined
where two neighbours differ by more than CERTIFY_STEP (an unfound root near the circle turns the
argument quickly; far roots only slowly), and the wrapped differences summed: CERTIFY_START to
CERTIFY_POINTS samples. A root missed deep inside the
circle (what a wrong shift does: the lowest modes lost) adds 2 pi steadily and is always
counted; one within a sample spacing of the circle could escape the count. The radius is
taken in the first gap (ratio of consecutive |lambda_j| of at least CERTIFY_GAP) above the
radius that must be covered, away from every root found and as far as possible inside the
largest found (the unfound roots lie beyond it). Each sample is one LU (``log_determinant``).
"""

from __future__ import annotations

import math

import numpy as np

from ..rotor.pencil import Pencil, log_determinant
from .tolerances import CERTIFY_GAP, CERTIFY_POINTS, CERTIFY_START, CERTIFY_STEP


def certify(pencil: Pencil, roots: np.ndarray, needed: float) -> bool:
    """True when ``roots`` (found; any finite values) hold every root of the pencil with
    |lambda| <= ``needed`` (inf: every root), proved by the winding number on a circle of radius
    between ``needed`` and the largest |root| found; False when no such circle exists among the
    roots (too few found) or a root inside was not found."""
    finite = roots[np.isfinite(roots)]
    known = _conjugate_closed(finite)
    sizes = np.sort(np.abs(known))
    if not math.isfinite(needed):
        return sizes.size == 2 * pencil.n
    radius = _radius(sizes, needed)
    return radius is not None and unfound_inside(pencil, known, radius) == 0


def _radius(sizes: np.ndarray, needed: float) -> float | None:
    """A circle radius above ``needed`` in the first gap between consecutive found |lambda|
    (``sizes``, ascending) whose ratio (from ``needed`` where it lies inside the gap) is at least
    CERTIFY_GAP: as far inside the largest found as possible (the unfound roots lie beyond it and
    turn the argument the less the farther they are); None if there is none below the largest."""
    for below, above in zip(sizes[:-1], sizes[1:]):
        low = max(below, needed)
        if above > low * CERTIFY_GAP:
            return math.sqrt(low * above)
    return None


def _conjugate_closed(roots: np.ndarray) -> np.ndarray:
    """``roots`` with the conjugate of each root whose conjugate is not already there (1e-8)."""
    out = list(roots)
    for z in roots:
        if abs(z.imag) > 1e-12 * abs(z) and not np.any(np.abs(roots - np.conj(z)) <= 1e-8 * abs(z)):
            out.append(np.conj(z))
    return np.array(out, dtype=complex)


def unfound_inside(pencil: Pencil, known: np.ndarray, radius: float) -> int:
    """The number of roots of det P inside |z| = ``radius`` not in ``known`` (conjugate-closed):
    the winding number of det P(z) / prod (z - known) (module docstring); -1 when the samples do
    not resolve it. A count other than 0 is recounted from a grid four times as fine before it is
    believed: a step that turns the argument by a whole turn or more aliases (one seen: unfound
    roots just outside the circle turning it by 26 rad per rad near the imaginary axis)."""

    def phase(theta: float) -> float:
        z = radius * complex(math.cos(theta), math.sin(theta))
        return float((log_determinant(pencil, z) - np.sum(np.log((z - known).astype(complex)))).imag)

    count = _winding(phase, CERTIFY_START)
    return count if count == 0 else _winding(phase, 4 * CERTIFY_START - 3)


def _winding(phase, start: int) -> int:
    thetas = list(np.linspace(0.0, math.pi, start))
    phases = [phase(t) for t in thetas]
    total, i = 0.0, 0
    while i < len(thetas) - 1:
        step = _wrapped(phases[i + 1] - phases[i])
        if abs(step) > CERTIFY_STEP and len(thetas) < CERTIFY_POINTS:
            middle = (thetas[i] + thetas[i + 1]) / 2
            thetas.insert(i + 1, middle)
            phases.insert(i + 1, phase(middle))
            continue
        total += step
        i += 1
    if len(thetas) >= CERTIFY_POINTS:
        return -1  # not resolved: no proof
    winding = total / math.pi  # twice the half-circle change over 2 pi
    count = round(winding)
    return count if abs(winding - count) < 0.25 else -1


def _wrapped(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi
