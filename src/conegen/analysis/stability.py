"""Stability: the onset speed of instability, where the lowest log decrement crosses zero."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ..rotor.system import RotorSystem
from ..units import check_speeds
from .eigen import blas_threads
from .results import Mode, Stability
from .roots import bracketed_root
from .sweep import Carried, Sweep
from .tolerances import STABILITY_TOL


def stability(system: RotorSystem, speeds: Sequence[float], k: int = 12, *,
              progress: Callable[[int, int], None] | None = None) -> Stability:
    """Onset of instability: the first speed where the lowest log decrement of the ``k``
    lowest modes falls below zero. The modes at the sampled ``speeds`` come from one sweep
    (``Sweep``: each speed continued from the one before, the modes ``modes`` gives); they
    bracket the onset (the first sample with log decrement < -STABILITY_TOL after one with
    >= -STABILITY_TOL; tolerance of the round-off of undamped modes), refined by
    ``bracketed_root`` on min log_dec(Omega) + STABILITY_TOL to 1e-6 relative (the shift moves the
    root by STABILITY_TOL / slope, negligible), each evaluation continued from the bracket's left
    sample. If the first sample is already unstable the onset is that sample; None if every
    sample is stable. ``progress(i, total)`` is called after each sampled speed (not during the
    refinement)."""
    speeds = check_speeds(speeds)
    if k < 1:
        raise ValueError(f"k: must be >= 1 ({k!r})")
    with blas_threads(system.free.size, "auto"):
        return _stability(system, speeds, k, progress)


def _stability(system: RotorSystem, speeds: np.ndarray, k: int,
               progress: Callable[[int, int], None] | None) -> Stability:
    sweep = Sweep(system, k)

    def lowest(speed: float, carried: Carried | None) -> tuple[float, Mode, Carried | None]:
        found, carried = sweep.modes(speed, carried)
        mode = min(found, key=lambda m: m.log_dec)
        return mode.log_dec, mode, carried

    sampled, carried = [], [None]
    for i, speed in enumerate(speeds):
        log_dec, mode, after = lowest(speed, carried[-1])
        sampled.append((log_dec, mode))
        carried.append(after)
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
    left = carried[i]  # what the sweep carried from sample i - 1
    onset = bracketed_root(lambda s: lowest(s, left)[0] + STABILITY_TOL, speeds[i - 1], speeds[i],
                           xtol=1e-7 * speeds[i], rtol=1e-6)
    return Stability(float(onset), lowest(onset, left)[1], log_dec)
