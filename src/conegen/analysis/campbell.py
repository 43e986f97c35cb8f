"""Campbell diagrams: modes tracked over speed by shape (MAC), and critical speeds, the
crossings of tracked modes with the excitation orders."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from ..rotor.system import RotorSystem
from ..units import check_speeds
from .eigen import blas_threads
from .results import Campbell, CriticalSpeed, Mode
from .roots import bracketed_root
from .sweep import Carried, Sweep


def campbell(system: RotorSystem, speeds: Sequence[float], k: int = 12, *, orders: Sequence[float] = (1.0,),
             progress: Callable[[int, int], None] | None = None) -> Campbell:
    """Campbell diagram: the lowest ``k`` modes at the first speed, followed over ``speeds``
    (increasing, rad/s) by shape correlation, not by frequency order: at each speed the
    k + 4 lowest modes are candidates, and the MAC matrix between the tracked shapes at
    the previous speed and the candidates is assigned one to one
    (``assignment``, maximising the total MAC). The modes at each
    speed are those ``modes`` gives, computed by continuation from the previous speed
    (``Sweep``).

    Critical speeds: where a tracked mode's frequency crosses the excitation
    order * Omega / 2 pi, bracketed by neighbouring samples (sign change of
    2 pi f(Omega) - order Omega) and refined by ``bracketed_root`` (regula falsi) on the tracked
    mode (the candidate with the largest MAC to the bracket's left shape, continued from
    the bracket's left sample) to ~1e-12 relative. ``progress(i, total)`` is called after
    each speed."""
    speeds = check_speeds(speeds)
    with blas_threads(system.free.size, "auto"):
        return _campbell(system, speeds, k, tuple(float(o) for o in orders), progress)


def _campbell(system: RotorSystem, speeds: np.ndarray, k: int, orders: tuple[float, ...],
              progress: Callable[[int, int], None] | None) -> Campbell:
    total = speeds.size
    sweep = Sweep(system, k + 4)
    carried: list[Carried | None] = [None] * total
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


def _critical(sweep: Sweep, bracket: np.ndarray, roots: np.ndarray, shape: np.ndarray, carried: Carried | None,
              order: float) -> tuple[float, Mode]:
    """The crossing of order * Omega by a tracked mode inside ``bracket`` (its two samples), the
    mode's ``roots`` at both samples and its ``shape`` and what was ``carried`` at the left one:
    ``bracketed_root`` on |Im lambda(Omega)| - order Omega with lambda followed (``Sweep.follow``) from
    the vector of the evaluation before and the root predicted linearly in Omega from the two
    known roots nearest (the samples', then the evaluations'), the root then checked by the
    shape-tracked mode (``Sweep.tracked``, Rayleigh-Ritz on the left sample's modes): when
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
        crossing = bracketed_root(followed, low, high, xtol=1e-12 * high, rtol=1e-14)
        mode = sweep.tracked(crossing, carried, shape)
        found = sweep.follow(crossing, *latest)
        if found is not None and abs(mode.eigenvalue - found[0]) <= 1e-9 * abs(found[0]):
            return crossing, mode
    except _FollowFailed:
        pass
    crossing = bracketed_root(tracked, low, high, xtol=1e-12 * high, rtol=1e-14)
    return crossing, sweep.tracked(crossing, carried, shape)


class _FollowFailed(Exception):
    """``Sweep.follow`` did not converge: the critical-speed search tracks by shape instead."""
